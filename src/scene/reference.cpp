// The key table seen from outside the scene library: the reference of docs/SCENES.md and
// the key of a core field.
#include <string>
#include <string_view>

#include "key_table.hpp"
#include "scene.hpp"

namespace sph::scene {

namespace {

std::string_view type_text(detail::KeyKind kind) {
  switch (kind) {
    case detail::KeyKind::number:
      return "number";
    case detail::KeyKind::integer:
      return "integer";
    case detail::KeyKind::boolean:
      return "boolean";
    case detail::KeyKind::text:
      return "string";
    case detail::KeyKind::expression:
      return "expression";
    case detail::KeyKind::pair:
      return "[number, number]";
    case detail::KeyKind::words:
      return "[string, ...]";
    case detail::KeyKind::segments:
      return "[[x0, y0, x1, y1], ...]";
  }
  return "?";
}

/// A Markdown table cell: '|' escaped, empty as "".
std::string cell(std::string_view text, bool code = false) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  if (out.empty()) return "";
  return code ? "`" + out + "`" : out;
}

}  // namespace

std::string scene_key_of_field(std::string_view field) {
  return std::string(detail::key_of_field(field));
}

std::string key_reference_markdown() {
  std::string out =
      "| key | type | unit | default | valid values | meaning |\n"
      "|---|---|---|---|---|---|\n";
  for (const detail::Key& key : detail::keys()) {
    // A default in TOML is code; one in words (derived from other keys) is not.
    const bool literal = !key.default_in_words;
    out += "| " + cell(key.path, true) + " | " + cell(type_text(key.kind)) + " | " +
           cell(key.unit) + " | " + cell(key.default_text, literal) + " | " + cell(key.rule) +
           " | " + cell(key.doc) + " |\n";
  }
  return out;
}

}  // namespace sph::scene
