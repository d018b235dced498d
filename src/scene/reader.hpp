#pragma once
/// \file reader.hpp
/// The TOML tree of a scene, read key by key with typed accessors that fail with a
/// SceneError naming the file, line, column and key. Private to src/scene.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "scene.hpp"
#include "text.hpp"

namespace sph::scene::detail {

/// The longest string a key takes [bytes]: a page of description, an expression far longer
/// than any scene's (the longest shipped one is under 200 bytes). With at most max_segments
/// wall segments, it keeps the resolved scene (to_toml, which may write a byte as a six-byte
/// \u escape) under structure.hpp's max_scene_bytes, so that it reads back.
inline constexpr std::size_t max_text_bytes = 16 * 1024;

/// The most wall segments walls.segments takes.
inline constexpr std::size_t max_segments = 1000;

/// A name of a choice key and the value it stands for.
template <class T>
struct Choice {
  std::string_view name;
  T value;
};

template <class T, std::size_t N>
std::string_view name_of(T value, const std::array<Choice<T>, N>& choices) {
  for (const auto& choice : choices) {
    if (choice.value == value) return choice.name;
  }
  return "unknown";
}

template <class T, std::size_t N>
std::array<std::string_view, N> names_of(const std::array<Choice<T>, N>& choices) {
  std::array<std::string_view, N> names;
  for (std::size_t i = 0; i < N; ++i)
    names[i] = choices[i].name;
  return names;
}

/// "a | b | c".
template <std::size_t N>
std::string alternatives(const std::array<std::string_view, N>& names) {
  std::string list;
  for (std::size_t i = 0; i < N; ++i)
    list += (i ? " | " : "") + std::string(names[i]);
  return list;
}

/// "fluid" for "fluid.viscosity"; "" for a top-level key.
inline std::string parent_of(std::string_view path) {
  const auto dot = path.rfind('.');
  return dot == std::string_view::npos ? std::string() : std::string(path.substr(0, dot));
}

inline std::string_view type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

/// A key segment as TOML writes it: bare (A-Z a-z 0-9 _ -) as it is, else quoted.
inline std::string key_segment(std::string_view name) {
  const bool bare = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
  return bare ? std::string(name) : toml_string(name);
}

/// The node at a dotted path of bare segments ("fluid.viscosity.alpha"): table by table,
/// each segment one key, or nullptr. (toml::at_path would also read "[n]" as an index.)
inline const toml::node* node_at(const toml::table& root, std::string_view path) {
  const toml::table* table = &root;
  for (;;) {
    const auto dot = path.find('.');
    const toml::node* node = table->get(path.substr(0, dot));
    if (node == nullptr || dot == std::string_view::npos) return node;
    table = node->as_table();
    if (table == nullptr) return nullptr;
    path.remove_prefix(dot + 1);
  }
}

inline std::string position_text(const std::string& file, const toml::source_position& position) {
  return file + ":" + std::to_string(position.line) + ":" + std::to_string(position.column);
}

/// The TOML tree of one scene file with its --set overrides applied.
class SceneReader {
 public:
  /// `file_root`: the file's own tree, before the overrides (null: the same as `root`).
  SceneReader(std::string file, const toml::table& root,
              std::map<std::string, std::string> overrides, const toml::table* file_root = nullptr)
      : file_(std::move(file)),
        root_(root),
        file_root_(file_root != nullptr ? *file_root : root),
        overrides_(std::move(overrides)) {}

  /// The node at a dotted path, or nullptr.
  const toml::node* find(std::string_view key) const { return node_at(root_, key); }
  /// The node the file itself wrote at a dotted path (no override), or nullptr.
  const toml::node* find_in_file(std::string_view key) const { return node_at(file_root_, key); }

  /// Where an error about `key` points: the override that set it, else `region` or the
  /// key's node, else the nearest enclosing table written in the file, else the file.
  std::string where(std::string_view key, const toml::source_region* region = nullptr) const {
    if (const auto it = overrides_.find(std::string(key)); it != overrides_.end()) {
      return "--set " + shown(it->second);
    }
    if (region == nullptr) {
      if (const toml::node* node = find(key)) region = &node->source();
    }
    if (region != nullptr && region->begin.line > 0) return position_text(file_, region->begin);
    for (std::string group = parent_of(key); !group.empty(); group = parent_of(group)) {
      const toml::node* node = find(group);
      if (node != nullptr && node->source().begin.line > 0) {
        return position_text(file_, node->source().begin);
      }
    }
    return file_;
  }

  [[noreturn]] void fail(std::string_view key, std::string_view message,
                         const toml::source_region* region = nullptr) const {
    throw SceneError(where(key, region), std::string(key), message);
  }

  /// Fails with `rule` and the offending value unless `ok`.
  void require(bool ok, std::string_view key, std::string_view rule, double value) const {
    if (!ok) fail(key, std::string(rule) + ", got " + number_text(value));
  }

  /// Unknown groups and keys, and known groups that are not tables; the first in the file.
  /// (key_table.cpp: it asks the table.)
  void reject_unknown_keys() const;

  /// A finite number; integers are accepted.
  double number(std::string_view key, double fallback) const {
    const toml::node* node = find(key);
    return node == nullptr ? fallback : number_at(key, *node);
  }

  std::int64_t integer(std::string_view key, std::int64_t fallback) const {
    const toml::node* node = find(key);
    if (node == nullptr) return fallback;
    if (const auto* value = node->as_integer()) return value->get();
    fail(key, "expected an integer, got " + std::string(type_name(*node)));
  }

  /// An integer that fits an int.
  int small_integer(std::string_view key, int fallback) const {
    const std::int64_t value = integer(key, fallback);
    if (value < INT_MIN || value > INT_MAX) {
      fail(key, "value " + std::to_string(value) + " is out of range");
    }
    return static_cast<int>(value);
  }

  bool boolean(std::string_view key, bool fallback) const {
    const toml::node* node = find(key);
    if (node == nullptr) return fallback;
    if (const auto* value = node->as_boolean()) return value->get();
    fail(key, "expected a boolean (true or false), got " + std::string(type_name(*node)));
  }

  /// A string of valid UTF-8, at most max_text_bytes long (run.json is JSON, and a
  /// checkpoint's resolved scene must read back).
  std::string text(std::string_view key, std::string fallback) const {
    const toml::node* node = find(key);
    if (node == nullptr) return fallback;
    if (const auto* value = node->as_string()) return checked_text(key, value->get());
    fail(key, "expected a string, got " + std::string(type_name(*node)));
  }

  /// The bounds of text(): valid UTF-8, at most max_text_bytes.
  const std::string& checked_text(std::string_view key, const std::string& value) const {
    if (value.size() > max_text_bytes) {
      fail(key, "is " + std::to_string(value.size()) + " bytes long, more than " +
                    std::to_string(max_text_bytes));
    }
    if (const auto at = invalid_utf8_at(value)) {
      fail(key, "is not valid UTF-8 (byte " + std::to_string(*at) + ")");
    }
    return value;
  }

  /// An expression: a string (bounded as text()), or a number (taken as its text).
  std::string expression(std::string_view key, std::string fallback) const {
    const toml::node* node = find(key);
    if (node == nullptr) return fallback;
    if (const auto* value = node->as_string()) return checked_text(key, value->get());
    if (const auto* value = node->as_integer()) return std::to_string(value->get());
    if (const auto* value = node->as_floating_point()) return number_text(value->get());
    fail(key, "expected an expression (a string), got " + std::string(type_name(*node)));
  }

  /// `[a, b]`, two finite numbers; nullopt when absent.
  std::optional<std::array<double, 2>> pair(std::string_view key) const {
    const toml::node* node = find(key);
    if (node == nullptr) return std::nullopt;
    const toml::array* array = node->as_array();
    if (array == nullptr) {
      fail(key, "expected an array of two numbers, got " + std::string(type_name(*node)));
    }
    if (array->size() != 2) {
      fail(key,
           "expected an array of two numbers, got " + std::to_string(array->size()) + " elements");
    }
    return std::array<double, 2>{number_at(key, *array->get(0)), number_at(key, *array->get(1))};
  }

  /// `["a", "b", ...]`, each out of `names` and none twice; empty when absent.
  template <std::size_t N>
  std::vector<std::string> words(std::string_view key,
                                 const std::array<std::string_view, N>& names) const {
    const toml::node* node = find(key);
    if (node == nullptr) return {};
    const toml::array* array = node->as_array();
    if (array == nullptr) {
      fail(key, "expected an array of strings, got " + std::string(type_name(*node)));
    }
    std::vector<std::string> out;
    for (const toml::node& element : *array) {
      const auto* value = element.as_string();
      if (value == nullptr) {
        fail(key, "expected an array of strings, got " + std::string(type_name(element)),
             &element.source());
      }
      if (std::find(names.begin(), names.end(), value->get()) == names.end()) {
        fail(key, "'" + shown(value->get()) + "' is not one of " + alternatives(names),
             &element.source());
      }
      if (std::find(out.begin(), out.end(), value->get()) != out.end()) {
        fail(key, "'" + shown(value->get()) + "' is listed twice", &element.source());
      }
      out.push_back(value->get());
    }
    return out;
  }

  /// `[[x0, y0, x1, y1], ...]`, finite numbers; empty when absent.
  std::vector<WallSegment> segments(std::string_view key) const {
    const toml::node* node = find(key);
    if (node == nullptr) return {};
    const toml::array* array = node->as_array();
    const std::string expected = "expected an array of [x0, y0, x1, y1] arrays, got ";
    if (array == nullptr) fail(key, expected + std::string(type_name(*node)));
    if (array->size() > max_segments) {
      fail(key,
           std::to_string(array->size()) + " segments, more than " + std::to_string(max_segments));
    }
    std::vector<WallSegment> out;
    for (const toml::node& element : *array) {
      const toml::array* four = element.as_array();
      if (four == nullptr || four->size() != 4) {
        fail(key,
             expected + (four ? std::to_string(four->size()) + " numbers in a segment"
                              : std::string(type_name(element))),
             &element.source());
      }
      out.push_back({number_at(key, *four->get(0)), number_at(key, *four->get(1)),
                     number_at(key, *four->get(2)), number_at(key, *four->get(3))});
    }
    return out;
  }

  /// A string out of `names`.
  template <std::size_t N>
  std::string word(std::string_view key, std::string_view fallback,
                   const std::array<std::string_view, N>& names) const {
    std::string value = text(key, std::string(fallback));
    if (std::find(names.begin(), names.end(), value) == names.end()) {
      fail(key, "'" + shown(value) + "' is not one of " + alternatives(names));
    }
    return value;
  }

  template <class T, std::size_t N>
  T choice(std::string_view key, T fallback, const std::array<Choice<T>, N>& choices) const {
    const std::string value = word(key, name_of(fallback, choices), names_of(choices));
    for (const auto& option : choices) {
      if (option.name == value) return option.value;
    }
    return fallback;  // not reached: word() accepted a listed name
  }

 private:
  double number_at(std::string_view key, const toml::node& node) const {
    double value = 0.0;
    if (const auto* real = node.as_floating_point()) {
      value = real->get();
    } else if (const auto* whole = node.as_integer()) {
      value = static_cast<double>(whole->get());
    } else {
      fail(key, "expected a number, got " + std::string(type_name(node)), &node.source());
    }
    if (!std::isfinite(value)) fail(key, "expected a finite number", &node.source());
    return value;
  }

  std::string file_;
  const toml::table& root_;
  const toml::table& file_root_;
  std::map<std::string, std::string> overrides_;
};

}  // namespace sph::scene::detail
