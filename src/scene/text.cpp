#include "text.hpp"

#include <array>
#include <charconv>
#include <cstdio>

namespace sph::scene::detail {

/// Shortest text that reads back to the same double.
std::string number_text(double value) {
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

/// A derived number for a message: six significant digits.
std::string approx_text(double value) {
  std::array<char, 32> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.6g", value);
  return buffer.data();
}

/// A TOML float literal: the shortest form, with ".0" where it would read as an integer.
std::string toml_float(double value) {
  std::string text = number_text(value);
  if (text.find_first_of(".eEni") == std::string::npos) text += ".0";
  return text;
}

/// The code point of the UTF-8 sequence at the start of `text` and its length in bytes, or
/// nullopt if the sequence is not valid UTF-8 (overlong, surrogate, truncated, > U+10FFFF).
std::optional<std::pair<char32_t, std::size_t>> decode_utf8(std::string_view text) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(0);
  if (lead < 0x80) return std::pair<char32_t, std::size_t>{lead, 1};
  std::size_t length = 0;
  unsigned char low = 0x80, high = 0xBF;  // allowed range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;
    if (lead == 0xED) high = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;
  } else {
    return std::nullopt;
  }
  if (text.size() < length || byte(1) < low || byte(1) > high) return std::nullopt;
  char32_t c = lead & (0x7F >> length);
  for (std::size_t k = 1; k < length; ++k) {
    if (byte(k) < 0x80 || byte(k) > 0xBF) return std::nullopt;
    c = (c << 6) | (byte(k) & 0x3F);
  }
  return std::pair<char32_t, std::size_t>{c, length};
}

std::optional<std::size_t> invalid_utf8_at(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto decoded = decode_utf8(text.substr(i));
    if (!decoded) return i;
    i += decoded->second;
  }
  return std::nullopt;
}

/// A TOML basic string of `text`, in ASCII: every non-ASCII character as a \u or \U
/// escape (so that the text always reads back; see find_unsafe_code_point), bytes that are
/// not UTF-8 as U+FFFD.
std::string toml_string(std::string_view text) {
  std::string out = "\"";
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    std::size_t length = 1;
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          std::array<char, 8> escape{};
          std::snprintf(escape.data(), escape.size(), "\\u%04x", static_cast<unsigned>(c));
          out += escape.data();
        } else if (static_cast<unsigned char>(c) >= 0x80) {
          const auto decoded = decode_utf8(text.substr(i));
          const char32_t code_point = decoded ? decoded->first : 0xFFFD;
          length = decoded ? decoded->second : 1;
          std::array<char, 16> escape{};
          std::snprintf(escape.data(), escape.size(), code_point > 0xFFFF ? "\\U%08X" : "\\u%04X",
                        static_cast<unsigned>(code_point));
          out += escape.data();
        } else {
          out += c;
        }
    }
    i += length;
  }
  return out + "\"";
}

std::string shown(std::string_view text) {
  if (text.size() <= quoted_limit) return std::string(text);
  std::size_t cut = quoted_limit;
  // Back to the start of a UTF-8 sequence (continuation bytes are 10xxxxxx).
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80)
    --cut;
  return std::string(text.substr(0, cut)) + "... (" + std::to_string(text.size()) + " bytes)";
}

}  // namespace sph::scene::detail
