// The key table seen from outside the scene library: the reference of docs/SCENES.md and
// the key of a core field.
#include <algorithm>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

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

/// A libFuzzer dictionary entry: "text", with '"' and '\\' escaped.
std::string dict_entry(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"\n";
}

}  // namespace

std::string fuzz_dictionary() {
  std::vector<std::string> entries;
  // Pieces appended, not string + string: GCC 12 warns falsely (-Wrestrict) on those.
  const auto add = [&](std::initializer_list<std::string_view> pieces) {
    std::string text;
    for (const std::string_view piece : pieces)
      text.append(piece);
    if (std::find(entries.begin(), entries.end(), text) == entries.end()) entries.push_back(text);
  };
  for (const detail::Key& key : detail::keys()) {
    const std::string_view path = key.path;
    const std::string group = detail::parent_of(path);
    const std::string_view leaf = path.substr(group.empty() ? 0 : group.size() + 1);
    // Headers of every enclosing group, bare and as an array of tables.
    for (std::string g = group; !g.empty(); g = detail::parent_of(g)) {
      add({"[", g, "]"});
      add({"[[", g, "]]"});
    }
    add({leaf});
    add({leaf, " = "});
    add({path});
    add({path, " = "});
    add({"#set ", path, "="});
    // The quoted spellings: "leaf" is the key, "group.leaf" another (unknown) one.
    add({"\"", leaf, "\""});
    add({"\"", path, "\""});
    if (!group.empty()) add({"\"", group, "\".", leaf});
    // The words a choice key takes (its rule "a | b | c"; a words key's "each of a | b once").
    std::string_view rule = key.rule;
    if (key.kind == detail::KeyKind::words && rule.starts_with("each of ")) {
      rule.remove_prefix(std::string_view("each of ").size());
      rule = rule.substr(0, rule.find(" once"));
    }
    if ((key.kind == detail::KeyKind::text || key.kind == detail::KeyKind::words) &&
        rule.find(" | ") != std::string_view::npos) {
      rule = rule.substr(0, rule.find(';'));
      for (std::size_t start = 0; start <= rule.size();) {
        const std::size_t bar = std::min(rule.find(" | ", start), rule.size());
        add({"\"", rule.substr(start, bar - start), "\""});
        start = bar + 3;
      }
    }
  }
  std::string out;
  for (const std::string& entry : entries)
    out += dict_entry(entry);
  return out;
}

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
