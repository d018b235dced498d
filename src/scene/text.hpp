#pragma once
/// \file text.hpp
/// Text helpers of the scene library: numbers and strings as TOML writes them, and values
/// quoted in error messages. Private to src/scene.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace sph::scene::detail {

/// Shortest text that reads back to the same double.
std::string number_text(double value);

/// A derived number for a message: six significant digits.
std::string approx_text(double value);

/// A TOML float literal: the shortest form, with ".0" where it would read as an integer.
std::string toml_float(double value);

/// The code point of the UTF-8 sequence at the start of `text` and its length in bytes, or
/// nullopt if the sequence is not valid UTF-8 (overlong, surrogate, truncated, > U+10FFFF).
std::optional<std::pair<char32_t, std::size_t>> decode_utf8(std::string_view text);

/// The offset of the first byte of `text` that does not start a valid UTF-8 sequence, or
/// nullopt when all of it is UTF-8.
std::optional<std::size_t> invalid_utf8_at(std::string_view text);

/// A TOML basic string of `text`, in ASCII: every non-ASCII character as a \u or \U
/// escape (so that the text always reads back), bytes that are not UTF-8 as U+FFFD.
std::string toml_string(std::string_view text);

/// The most bytes of a value a message quotes.
inline constexpr std::size_t quoted_limit = 60;

/// `text` for a message: at most quoted_limit bytes (cut at a character boundary, then
/// "... (N bytes)"), so that a huge value does not flood the error line.
std::string shown(std::string_view text);

}  // namespace sph::scene::detail
