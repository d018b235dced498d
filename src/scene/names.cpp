#include "names.hpp"

#include <string_view>

#include "text.hpp"

namespace sph::scene::detail {

std::string name_rule() {
  return "1 to " + std::to_string(max_name_bytes) +
         " bytes of UTF-8; no / \\ .. quotes or control characters; not starting with - or .";
}

std::optional<std::string> name_problem(std::string_view name) {
  if (name.empty()) return "must not be empty";
  if (name.size() > max_name_bytes) {
    return "is " + std::to_string(name.size()) + " bytes long, more than " +
           std::to_string(max_name_bytes);
  }
  // It is written to run.json (JSON) and compared with the checkpoint's on --resume.
  if (invalid_utf8_at(name)) return "must be valid UTF-8";
  for (const char c : name) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) return "must not hold control characters";
    if (c == '/' || c == '\\') return "must not hold a path separator ('/' or '\\')";
    if (c == '\'' || c == '"' || c == '`') return "must not hold quotes";
  }
  if (name.find("..") != std::string_view::npos) return "must not hold '..'";
  // A leading '-' reads as an option to the helper programs; a leading '.' hides the file.
  if (name.front() == '-' || name.front() == '.') return "must not start with '-' or '.'";
  return std::nullopt;
}

std::optional<std::string> video_name_problem(std::string_view name) {
  if (!name.ends_with(video_suffix)) {
    if (auto problem = name_problem(name)) return problem;
    return "must end in \"" + std::string(video_suffix) + "\", got \"" + shown(name) + "\"";
  }
  // The stem follows the rule of a name, so the default (name + ".mp4") passes with the name.
  return name_problem(name.substr(0, name.size() - video_suffix.size()));
}

std::optional<std::string> assignment_in(std::string_view expression) {
  for (std::size_t i = 0; i < expression.size(); ++i) {
    if (expression[i] != '=') continue;
    if (i + 1 < expression.size() && expression[i + 1] == '=') {
      ++i;  // "=="
      continue;
    }
    const char before = i > 0 ? expression[i - 1] : ' ';
    if (before == '<' || before == '>' || before == '!') continue;
    return "must be an expression of x and y, not an assignment ('=' at position " +
           std::to_string(i) + "; compare with '==')";
  }
  return std::nullopt;
}

}  // namespace sph::scene::detail
