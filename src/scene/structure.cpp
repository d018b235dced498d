#include "structure.hpp"

#include <algorithm>
#include <vector>

#include "text.hpp"

namespace sph::scene::detail {

namespace {

std::string trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return std::string(text.substr(first, last - first + 1));
}

std::string too_deep(std::string_view what) {
  return std::string(what) + " nested more than " + std::to_string(max_nesting) +
         " levels deep (a scene needs 3)";
}

/// The run of `quote` at the start of `rest`.
std::size_t quotes_at(std::string_view rest, char quote) {
  std::size_t n = 0;
  while (n < rest.size() && rest[n] == quote)
    ++n;
  return n;
}

}  // namespace

std::optional<StructureProblem> structure_problem(std::string_view text) {
  enum class In { code, comment, basic, literal, multi_basic, multi_literal } in = In::code;
  int line = 1, column = 1;
  std::vector<char> open;        // the value's unclosed '[' and '{'
  bool line_start = true;        // nothing but blanks yet on a line outside any value
  bool in_key = true;            // reading a key (of the line, or of an inline table)
  bool in_header = false;        // between a header's '[' and ']'
  int parts = 1;                 // dotted parts of the key or header being read
  std::size_t header_begin = 0;  // where the current table header's name starts
  std::string_view header;       // the current table's name, as written
  std::size_t key_begin = std::string_view::npos;  // where the line's key starts
  std::string key;                                 // the line's key, header included
  const auto problem = [&](std::string found_key, std::string message) {
    return StructureProblem{line, column, std::move(found_key), std::move(message)};
  };
  for (std::size_t i = 0; i < text.size(); ++column) {
    const char c = text[i];
    const std::string_view rest = text.substr(i);
    std::size_t length = 1;
    if (c == '\n') {
      ++line;
      column = 0;
      if (in != In::multi_basic && in != In::multi_literal) in = In::code;
      if (in == In::code && open.empty()) {
        line_start = in_key = true;
        in_header = false;
        parts = 1;
        key_begin = std::string_view::npos;
      }
    } else if (in == In::code) {
      const bool blank = c == ' ' || c == '\t' || c == '\r';
      if (c == '#') {
        in = In::comment;
      } else if (rest.starts_with("\"\"\"")) {
        in = In::multi_basic;
        length = 3;
      } else if (rest.starts_with("'''")) {
        in = In::multi_literal;
        length = 3;
      } else if (c == '"') {
        in = In::basic;
      } else if (c == '\'') {
        in = In::literal;
      } else if (line_start && c == '[') {
        in_header = true;
        parts = 1;
        length = rest.starts_with("[[") ? 2 : 1;
        header_begin = i + length;
      } else if (in_header && c == ']') {
        in_header = false;
        header = text.substr(header_begin, i - header_begin);
      } else if (c == '.' && (in_key || in_header)) {
        if (++parts > max_nesting) {
          return problem("", too_deep(in_header ? "table header" : "dotted key"));
        }
      } else if (in_key && c == '=') {
        in_key = false;
        if (open.empty() && key_begin != std::string_view::npos) {
          const std::string name = trimmed(text.substr(key_begin, i - key_begin));
          const std::string table = trimmed(header);
          key = table.empty() ? name : table + "." + name;
        }
      } else if (!in_key && !in_header && (c == '[' || c == '{')) {
        open.push_back(c);
        if (open.size() > static_cast<std::size_t>(max_nesting)) {
          return problem(key, too_deep("value"));
        }
        if (c == '{') {
          in_key = true;
          parts = 1;
        }
      } else if (!in_header && (c == ']' || c == '}')) {
        if (!open.empty()) open.pop_back();
        in_key = false;
      } else if (c == ',' && !open.empty() && open.back() == '{') {
        in_key = true;
        parts = 1;
      }
      if (line_start && !blank && !in_header && c != '[') {
        line_start = false;
        if (open.empty() && in_key) key_begin = i;
      }
      if (line_start && c == '[') line_start = false;
    } else if ((in == In::basic || in == In::multi_basic) && c == '\\') {
      // An escape: the next character does not end the string (a newline is still counted).
      if (rest.size() > 1 && rest[1] != '\n') length = 2;
    } else if ((in == In::basic && c == '"') || (in == In::literal && c == '\'')) {
      in = In::code;
    } else if ((in == In::multi_basic && rest.starts_with("\"\"\"")) ||
               (in == In::multi_literal && rest.starts_with("'''"))) {
      // Up to two quotes before the closing three belong to the string ("""a""""").
      in = In::code;
      length = std::min<std::size_t>(quotes_at(rest, c), 5);
    }
    i += std::min(length, rest.size());
  }
  return std::nullopt;
}

}  // namespace sph::scene::detail
