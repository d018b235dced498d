#include "scene.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
#include <sstream>
#include <utility>

#include <muParser.h>
#include <toml++/toml.h>

#include "sph/lattice.hpp"
#include "sph/walls.hpp"

namespace sph::scene {

namespace {

// ---------------------------------------------------------------------------------------------
// The schema: every key a scene file may hold. Groups are the prefixes of these paths; the
// order is the order of docs/SCENES.md and of to_toml().

enum class KeyKind { number, integer, boolean, text, expression, pair, words, segments };

struct KeySpec {
  std::string_view path;
  KeyKind kind;
};

constexpr std::array known_keys{
    KeySpec{"name", KeyKind::text},
    KeySpec{"description", KeyKind::text},
    KeySpec{"domain.size", KeyKind::pair},
    KeySpec{"domain.periodic_x", KeyKind::boolean},
    KeySpec{"domain.periodic_y", KeyKind::boolean},
    KeySpec{"fluid.rest_density", KeyKind::number},
    KeySpec{"fluid.eos", KeyKind::text},
    KeySpec{"fluid.sound_speed", KeyKind::number},
    KeySpec{"fluid.gamma", KeyKind::number},
    KeySpec{"fluid.density", KeyKind::text},
    KeySpec{"fluid.background_pressure", KeyKind::number},
    KeySpec{"fluid.gravity", KeyKind::pair},
    KeySpec{"fluid.initial_density", KeyKind::text},
    KeySpec{"fluid.viscosity.alpha", KeyKind::number},
    KeySpec{"fluid.viscosity.beta", KeyKind::number},
    KeySpec{"fluid.viscosity.eta2", KeyKind::number},
    KeySpec{"particles.lattice", KeyKind::text},
    KeySpec{"particles.spacing", KeyKind::number},
    KeySpec{"particles.h_over_dx", KeyKind::number},
    KeySpec{"particles.fill", KeyKind::expression},
    KeySpec{"particles.jitter", KeyKind::number},
    KeySpec{"particles.seed", KeyKind::integer},
    KeySpec{"initial.u", KeyKind::expression},
    KeySpec{"initial.v", KeyKind::expression},
    KeySpec{"walls.sides", KeyKind::words},
    KeySpec{"walls.segments", KeyKind::segments},
    KeySpec{"walls.region", KeyKind::expression},
    KeySpec{"walls.spacing", KeyKind::number},
    KeySpec{"walls.strength", KeyKind::number},
    KeySpec{"walls.cutoff", KeyKind::number},
    KeySpec{"walls.p1", KeyKind::number},
    KeySpec{"walls.p2", KeyKind::number},
    KeySpec{"walls.in_density", KeyKind::boolean},
    KeySpec{"shifting.coefficient", KeyKind::number},
    KeySpec{"shifting.anti_clumping", KeyKind::number},
    KeySpec{"shifting.anti_clumping_exponent", KeyKind::number},
    KeySpec{"shifting.max_shift", KeyKind::number},
    KeySpec{"shifting.correct_velocity", KeyKind::boolean},
    KeySpec{"time.integrator", KeyKind::text},
    KeySpec{"time.cfl", KeyKind::number},
    KeySpec{"time.adaptive", KeyKind::boolean},
    KeySpec{"time.force_factor", KeyKind::number},
    KeySpec{"time.t_end", KeyKind::number},
    KeySpec{"time.max_density_deviation", KeyKind::number},
    KeySpec{"output.csv_every", KeyKind::integer},
    KeySpec{"output.dump_every", KeyKind::integer},
    KeySpec{"output.fps", KeyKind::number},
    KeySpec{"output.color", KeyKind::text},
    KeySpec{"output.mode", KeyKind::text},
    KeySpec{"output.width", KeyKind::integer},
    KeySpec{"output.height", KeyKind::integer},
    KeySpec{"output.color_range", KeyKind::pair},
    KeySpec{"output.colormap", KeyKind::text},
    KeySpec{"output.video", KeyKind::boolean},
    KeySpec{"output.video_name", KeyKind::text},
};

const KeySpec* find_key(std::string_view path) {
  for (const KeySpec& spec : known_keys) {
    if (spec.path == path) return &spec;
  }
  return nullptr;
}

/// True for "fluid", "fluid.viscosity", ...: a strict prefix of a known key.
bool is_group(std::string_view path) {
  return std::any_of(known_keys.begin(), known_keys.end(), [&](const KeySpec& spec) {
    return spec.path.size() > path.size() && spec.path.starts_with(path) &&
           spec.path[path.size()] == '.';
  });
}

std::string parent_of(std::string_view path) {
  const auto dot = path.rfind('.');
  return dot == std::string_view::npos ? std::string() : std::string(path.substr(0, dot));
}

/// "keys of [time]: integrator, cfl, ..." (groups shown as [group]), for unknown-key messages.
std::string children_text(std::string_view group) {
  std::vector<std::string> children;
  for (const KeySpec& spec : known_keys) {
    std::string_view rest = spec.path;
    if (!group.empty()) {
      if (!(rest.size() > group.size() && rest.starts_with(group) && rest[group.size()] == '.')) {
        continue;
      }
      rest.remove_prefix(group.size() + 1);
    }
    const auto dot = rest.find('.');
    // Appending, not "[" + string: GCC 12 warns falsely (-Wrestrict) on char* + string.
    std::string child;
    if (dot == std::string_view::npos) {
      child = rest;
    } else {
      child.append("[").append(rest.substr(0, dot)).append("]");
    }
    if (std::find(children.begin(), children.end(), child) == children.end()) {
      children.push_back(std::move(child));
    }
  }
  std::string text =
      group.empty() ? "the top level holds: " : "[" + std::string(group) + "] holds: ";
  for (std::size_t i = 0; i < children.size(); ++i)
    text += (i ? ", " : "") + children[i];
  return text;
}

// ---------------------------------------------------------------------------------------------
// Enumerations: their names in scene files.

template <class T>
struct Choice {
  std::string_view name;
  T value;
};

constexpr std::array eos_choices{
    Choice<EquationOfState>{"isothermal", EquationOfState::isothermal},
    Choice<EquationOfState>{"tait", EquationOfState::tait},
};
constexpr std::array density_choices{
    Choice<DensityMethod>{"summation", DensityMethod::summation},
    Choice<DensityMethod>{"continuity", DensityMethod::continuity},
};
constexpr std::array integrator_choices{
    Choice<Integrator>{"euler", Integrator::euler},
    Choice<Integrator>{"modified_euler", Integrator::modified_euler},
    Choice<Integrator>{"predictor_corrector", Integrator::predictor_corrector},
    Choice<Integrator>{"leapfrog", Integrator::leapfrog},
};
constexpr std::array lattice_choices{
    Choice<Lattice>{"square", Lattice::square},
    Choice<Lattice>{"hex", Lattice::hex},
};
constexpr std::array initial_density_choices{
    Choice<InitialDensity>{"summation", InitialDensity::summation},
    Choice<InitialDensity>{"rest", InitialDensity::rest},
    Choice<InitialDensity>{"hydrostatic", InitialDensity::hydrostatic},
};
constexpr std::array<std::string_view, 4> side_names{"left", "right", "bottom", "top"};
constexpr std::array<std::string_view, 3> color_names{"density", "speed", "pressure"};
constexpr std::array<std::string_view, 2> mode_names{"field", "particles"};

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

// ---------------------------------------------------------------------------------------------
// Text helpers.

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

/// muParser's message, with the position where it lacks one.
std::string parser_message(const mu::Parser::exception_type& error) {
  std::string message = error.GetMsg();
  if (error.GetPos() >= 0 && message.find("position") == std::string::npos) {
    message += " at position " + std::to_string(error.GetPos());
  }
  return message;
}

/// A TOML float literal: the shortest form, with ".0" where it would read as an integer.
std::string toml_float(double value) {
  std::string text = number_text(value);
  if (text.find_first_of(".eEni") == std::string::npos) text += ".0";
  return text;
}

/// A TOML basic string, quoted and escaped.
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

std::string_view type_name(const toml::node& node) {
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

std::string position_text(const std::string& file, const toml::source_position& position) {
  return file + ":" + std::to_string(position.line) + ":" + std::to_string(position.column);
}

std::string trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return std::string(text.substr(first, last - first + 1));
}

// ---------------------------------------------------------------------------------------------
// Expressions: muParser with variables x, y and constants pi, Lx, Ly.

/// One compiled expression. muParser binds its variables by address, so the object neither
/// copies nor moves; it is not thread-safe (build_lattice calls it from one thread).
class Expression {
 public:
  /// \throws mu::Parser::exception_type when `text` does not parse.
  Expression(const std::string& text, double box_width, double box_height) {
    parser_.DefineVar("x", &x_);
    parser_.DefineVar("y", &y_);
    parser_.DefineConst("pi", std::numbers::pi);
    parser_.DefineConst("Lx", box_width);
    parser_.DefineConst("Ly", box_height);
    // muParser 2.3 lacks these; periodic patterns need them.
    parser_.DefineFun(
        "floor", +[](double a) { return std::floor(a); });
    parser_.DefineFun(
        "ceil", +[](double a) { return std::ceil(a); });
    parser_.DefineFun(
        "fmod", +[](double a, double b) { return std::fmod(a, b); });
    parser_.SetExpr(text);
    // muParser parses on the first evaluation: do it now, so errors surface at load time.
    (*this)(0.5 * box_width, 0.5 * box_height);
    if (parser_.GetNumResults() != 1) {
      throw mu::Parser::exception_type("expected one expression, not a comma-separated list");
    }
  }
  Expression(const Expression&) = delete;
  Expression& operator=(const Expression&) = delete;

  double operator()(double x, double y) {
    x_ = x;
    y_ = y;
    return parser_.Eval();
  }

 private:
  double x_ = 0.0;
  double y_ = 0.0;
  mu::Parser parser_;
};

// ---------------------------------------------------------------------------------------------
// Reading and validating the TOML tree.

class SceneReader {
 public:
  SceneReader(std::string file, const toml::table& root,
              std::map<std::string, std::string> overrides)
      : file_(std::move(file)), root_(root), overrides_(std::move(overrides)) {}

  /// The node at a dotted path, or nullptr.
  const toml::node* find(std::string_view key) const { return root_.at_path(key).node(); }

  /// Where an error about `key` points: the override that set it, else `region` or the
  /// key's node, else the nearest enclosing table written in the file, else the file.
  std::string where(std::string_view key, const toml::source_region* region = nullptr) const {
    if (const auto it = overrides_.find(std::string(key)); it != overrides_.end()) {
      return "--set " + it->second;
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
  void reject_unknown_keys() const {
    struct Problem {
      std::string key;
      toml::source_region region;
      std::string message;
    };
    std::vector<Problem> problems;
    const auto visit = [&](const auto& self, const toml::table& table,
                           const std::string& prefix) -> void {
      for (auto&& [name, node] : table) {
        const std::string path =
            prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
        if (find_key(path) != nullptr) continue;
        if (is_group(path)) {
          if (const toml::table* sub = node.as_table()) {
            self(self, *sub, path);
          } else {
            problems.push_back(
                {path, node.source(),
                 "expected a table [" + path + "], got " + std::string(type_name(node))});
          }
          continue;
        }
        const std::string what = node.is_table() ? "unknown group [" + path + "]" : "unknown key";
        problems.push_back({path, name.source(), what + "; " + children_text(prefix)});
      }
    };
    visit(visit, root_, std::string());
    if (problems.empty()) return;
    const auto earliest =
        std::min_element(problems.begin(), problems.end(), [](const Problem& a, const Problem& b) {
          return std::pair(a.region.begin.line, a.region.begin.column) <
                 std::pair(b.region.begin.line, b.region.begin.column);
        });
    fail(earliest->key, earliest->message, &earliest->region);
  }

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

  std::string text(std::string_view key, std::string fallback) const {
    const toml::node* node = find(key);
    if (node == nullptr) return fallback;
    if (const auto* value = node->as_string()) return value->get();
    fail(key, "expected a string, got " + std::string(type_name(*node)));
  }

  /// An expression: a string, or a number (taken as its text).
  std::string expression(std::string_view key, std::string fallback) const {
    const toml::node* node = find(key);
    if (node == nullptr) return fallback;
    if (const auto* value = node->as_string()) return value->get();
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
        std::string list;
        for (std::size_t i = 0; i < N; ++i)
          list += (i ? " | " : "") + std::string(names[i]);
        fail(key, "'" + value->get() + "' is not one of " + list, &element.source());
      }
      if (std::find(out.begin(), out.end(), value->get()) != out.end()) {
        fail(key, "'" + value->get() + "' is listed twice", &element.source());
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
      std::string list;
      for (std::size_t i = 0; i < N; ++i)
        list += (i ? " | " : "") + std::string(names[i]);
      fail(key, "'" + value + "' is not one of " + list);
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
  std::map<std::string, std::string> overrides_;
};

/// A --set value as a TOML node: a TOML value where the text is one, else the text as a
/// string. Keys that hold text take the raw text unless it is a quoted TOML string.
/// A code point toml++ 3.3 (Debian 12's libtomlplusplus) cannot be given: wherever its parser
/// asks whether a character is whitespace (between tokens, in quoted keys, after a
/// line-ending backslash), is_non_ascii_horizontal_whitespace() reaches TOML_UNREACHABLE
/// for U+00A1..U+0499, U+2C5E..U+3057 (but U+3000) and U+FB26..U+FEFE: undefined
/// behaviour (tomlplusplus issue #190; found by tests/fuzz/scene_fuzz.cpp). Comments are
/// read without that test.
struct UnsafeCodePoint {
  int line = 1;
  int column = 1;
  char32_t code_point = 0;
};

bool unsafe_for_toml(char32_t c) {
  // The code points whose 1018-wide block (counted from U+00A0) is not ruled out by the
  // function's bit mask nor handled by its switch.
  return (c >= 0xA1 && c <= 0x499) || (c >= 0x2C5E && c <= 0x3057 && c != 0x3000) ||
         (c >= 0xFB26 && c <= 0xFEFE);
}

/// The first unsafe code point of `text` outside its comments. A small lexer of TOML's
/// strings and comments: where it cannot tell, it takes the text for not a comment.
std::optional<UnsafeCodePoint> find_unsafe_code_point(std::string_view text) {
  enum class In { code, comment, basic, literal, multi_basic, multi_literal } in = In::code;
  int line = 1, column = 1;
  for (std::size_t i = 0; i < text.size(); ++column) {
    const auto byte = static_cast<unsigned char>(text[i]);
    const std::string_view rest = text.substr(i);
    std::size_t length = 1;
    if (byte == '\n') {
      ++line;
      column = 0;
      if (in != In::multi_basic && in != In::multi_literal) in = In::code;
    } else if (byte >= 0xC2 && byte <= 0xEF) {
      // UTF-8 lead byte of a 2- or 3-byte sequence (those hold every unsafe code point).
      length = byte < 0xE0 ? 2 : 3;
      if (rest.size() >= length) {
        char32_t c = byte & (length == 2 ? 0x1F : 0x0F);
        for (std::size_t k = 1; k < length; ++k)
          c = (c << 6) | (static_cast<unsigned char>(rest[k]) & 0x3F);
        if (in != In::comment && unsafe_for_toml(c)) return UnsafeCodePoint{line, column, c};
      }
    } else if (in == In::code) {
      if (byte == '#') {
        in = In::comment;
      } else if (rest.starts_with("\"\"\"")) {
        in = In::multi_basic;
        length = 3;
      } else if (rest.starts_with("'''")) {
        in = In::multi_literal;
        length = 3;
      } else if (byte == '"') {
        in = In::basic;
      } else if (byte == '\'') {
        in = In::literal;
      }
    } else if ((in == In::basic || in == In::multi_basic) && byte == '\\') {
      // An escape: the next character does not end the string (a newline is still counted,
      // a non-ASCII one still checked: toml++ tests it for whitespace).
      if (rest.size() > 1 && rest[1] != '\n' && static_cast<unsigned char>(rest[1]) < 0x80) {
        length = 2;
      }
    } else if ((in == In::basic && byte == '"') || (in == In::literal && byte == '\'')) {
      in = In::code;
    } else if ((in == In::multi_basic && rest.starts_with("\"\"\"")) ||
               (in == In::multi_literal && rest.starts_with("'''"))) {
      in = In::code;
      length = 3;
    }
    i += std::min(length, rest.size());
  }
  return std::nullopt;
}

std::string unsafe_message(char32_t c) {
  char hex[16];
  std::snprintf(hex, sizeof hex, "%04X", static_cast<unsigned>(c));
  return std::string("character U+") + hex +
         " outside a comment: the TOML library (toml++ 3.3) mishandles it; write it as \\u" + hex +
         " inside a \"string\", or keep it to comments";
}

void insert_override_value(toml::table& table, const std::string& name, const std::string& value,
                           KeyKind kind) {
  const bool wants_text = kind == KeyKind::text || kind == KeyKind::expression;
  // A value toml++ cannot be given (find_unsafe_code_point) is taken as text.
  if (value.find_first_of("\r\n") == std::string::npos && !find_unsafe_code_point(value)) {
    try {
      toml::table parsed = toml::parse("value = " + value);
      toml::node* node = parsed.get("value");
      if (parsed.size() == 1 && node != nullptr && (!wants_text || node->is_string())) {
        node->visit([&](auto&& concrete) { table.insert_or_assign(name, std::move(concrete)); });
        return;
      }
    } catch (const toml::parse_error&) {
      // Not a TOML value: a bare word such as `euler` or `sin(2*pi*x)`.
    }
  }
  table.insert_or_assign(name, value);
}

/// Applies "group.key=value" overrides to the tree; returns key -> override text.
std::map<std::string, std::string> apply_overrides(toml::table& root,
                                                   const std::vector<std::string>& overrides) {
  std::map<std::string, std::string> applied;
  for (const std::string& text : overrides) {
    const std::string where = "--set " + text;
    const auto equals = text.find('=');
    if (equals == std::string::npos) throw SceneError(where, "", "expected group.key=value");
    const std::string key = trim(std::string_view(text).substr(0, equals));
    const std::string value = trim(std::string_view(text).substr(equals + 1));
    const KeySpec* spec = find_key(key);
    if (spec == nullptr) {
      std::string group = parent_of(key);
      while (!group.empty() && !is_group(group))
        group = parent_of(group);
      throw SceneError(where, key, "unknown key '" + key + "'; " + children_text(group));
    }
    toml::table* table = &root;
    std::string path;
    std::string_view rest = key;
    for (auto dot = rest.find('.'); dot != std::string_view::npos; dot = rest.find('.')) {
      const std::string part(rest.substr(0, dot));
      rest.remove_prefix(dot + 1);
      path += (path.empty() ? "" : ".") + part;
      toml::node* node = table->get(part);
      if (node == nullptr) node = &table->insert(part, toml::table{}).first->second;
      table = node->as_table();
      if (table == nullptr) {
        throw SceneError(where, key, "'" + path + "' in the scene file is not a table");
      }
    }
    insert_override_value(*table, std::string(rest), value, spec->kind);
    applied[key] = text;
  }
  return applied;
}

std::string read_file(const std::filesystem::path& file) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    throw SceneError(file.string(), "", "cannot open scene file");
  }
  std::ifstream stream(file, std::ios::binary);
  std::ostringstream content;
  content << stream.rdbuf();
  if (!stream) throw SceneError(file.string(), "", "cannot open scene file");
  return content.str();
}

/// Compiles an expression of the scene, or fails naming its key.
std::unique_ptr<Expression> compile(const SceneReader& reader, std::string_view key,
                                    const std::string& text, const Domain& domain) {
  try {
    return std::make_unique<Expression>(text, domain.width, domain.height);
  } catch (const mu::Parser::exception_type& error) {
    reader.fail(key, "cannot parse expression \"" + text + "\": " + parser_message(error));
  }
}

/// The wall region's test (empty when the scene has none): muParser, one thread.
FillFunction region_function(const std::shared_ptr<Expression>& region) {
  if (!region) return {};
  return [region](double x, double y) {
    const double value = (*region)(x, y);
    return std::isfinite(value) && value != 0.0;
  };
}

/// Walks the lattice once: the fill must select a site, and the fill and velocity must be
/// finite at every filled site. Builds one particle only (the fill says yes once); the
/// smoothing length comes from the same call, so it is the one make_particles will set.
void check_lattice(const SceneReader& reader, Scene& scene) {
  const auto fill = compile(reader, "particles.fill", scene.fill, scene.sim.domain);
  const auto u = compile(reader, "initial.u", scene.velocity_u, scene.sim.domain);
  const auto v = compile(reader, "initial.v", scene.velocity_v, scene.sim.domain);
  std::shared_ptr<Expression> region;
  if (!scene.wall_region.empty()) {
    region = compile(reader, "walls.region", scene.wall_region, scene.sim.domain);
  }
  const FillFunction in_region = region_function(region);
  std::vector<WallPoint> walls;
  try {
    walls = sph::wall_points(scene.sim.domain, scene.walls, in_region);
  } catch (const std::invalid_argument& error) {
    reader.fail(scene.walls.segments.empty() ? "walls" : "walls.segments", error.what());
  }
  // Lattice sites in the wall region or within r0 of a wall particle stay empty.
  const FillFunction clear =
      sph::clear_of_walls([](double, double) { return true; }, scene.sim.domain, walls,
                          scene.sim.walls.cutoff, in_region);

  std::size_t selected = 0;
  std::optional<std::pair<std::string, std::string>> problem;  // key, message
  const auto note = [&](std::string_view key, double value, double x, double y) {
    if (std::isfinite(value) || problem) return;
    problem.emplace(std::string(key), "evaluates to " + number_text(value) + " at (x, y) = (" +
                                          number_text(x) + ", " + number_text(y) + ")");
  };
  const FillFunction counting_fill = [&](double x, double y) {
    const double inside = (*fill)(x, y);
    note("particles.fill", inside, x, y);
    if (!std::isfinite(inside) || inside == 0.0) return false;
    if (!clear(x, y)) return false;
    note("initial.u", (*u)(x, y), x, y);
    note("initial.v", (*v)(x, y), x, y);
    return selected++ == 0;
  };
  const VelocityFunction no_velocity = [](double, double) { return std::array<double, 2>{}; };

  SimulationParams sim = scene.sim;
  try {
    sph::build_lattice(sim, scene.lattice, counting_fill, no_velocity);
  } catch (const std::invalid_argument& error) {
    if (selected > 0 || problem) reader.fail("particles.spacing", error.what());
  }
  if (problem) reader.fail(problem->first, problem->second);
  if (selected == 0) {
    const LatticeLayout layout = sph::lattice_layout(scene.sim.domain, scene.lattice);
    reader.fail("particles.fill",
                "\"" + scene.fill + "\" selects no lattice site (it is 0 at all " +
                    std::to_string(layout.columns) + " x " + std::to_string(layout.rows) +
                    " sites" + (walls.empty() ? "" : " clear of the walls") + ")");
  }
  scene.sim.smoothing_length = sim.smoothing_length;
}

/// The [shifting] group (particle shifting, off unless coefficient > 0).
void read_shifting(const SceneReader& reader, Scene& scene) {
  ShiftingParams& shift = scene.sim.shifting;
  shift.coefficient = reader.number("shifting.coefficient", shift.coefficient);
  reader.require(shift.coefficient >= 0.0, "shifting.coefficient", "must be >= 0",
                 shift.coefficient);
  shift.anti_clumping = reader.number("shifting.anti_clumping", shift.anti_clumping);
  reader.require(shift.anti_clumping >= 0.0, "shifting.anti_clumping", "must be >= 0",
                 shift.anti_clumping);
  shift.anti_clumping_exponent =
      reader.number("shifting.anti_clumping_exponent", shift.anti_clumping_exponent);
  // Bounded: (W / W(dx))^n reaches ~1.7^n for two particles on top of each other, which
  // overflows for a huge n; Sun et al. (2017) and Monaghan (2000) take 4.
  reader.require(shift.anti_clumping_exponent > 0.0 && shift.anti_clumping_exponent <= 12.0,
                 "shifting.anti_clumping_exponent", "must lie in (0, 12]",
                 shift.anti_clumping_exponent);
  shift.max_shift = reader.number("shifting.max_shift", shift.max_shift);
  reader.require(shift.max_shift > 0.0 && shift.max_shift <= 0.5, "shifting.max_shift",
                 "must lie in (0, 0.5]", shift.max_shift);
  shift.correct_velocity = reader.boolean("shifting.correct_velocity", shift.correct_velocity);
  if (!shift.active()) return;
  // The core's own limits (simulation.cpp), reported here at the key.
  if (scene.sim.fluid.density != DensityMethod::summation) {
    reader.fail("shifting.coefficient",
                "needs fluid.density = \"summation\" (the shift does "
                "not correct an integrated density)");
  }
  const WallLayout& walls = scene.walls;
  if (walls.left || walls.right || walls.bottom || walls.top || !walls.segments.empty()) {
    reader.fail("shifting.coefficient",
                "is for wall-free (periodic) fluid only: at a wall or free surface the "
                "concentration gradient would push particles out");
  }
}

/// The [walls] group, with the defaults that depend on the fitted spacing dx and on c0.
void read_walls(const SceneReader& reader, Scene& scene, double dx, double h) {
  const Domain& domain = scene.sim.domain;
  WallLayout& layout = scene.walls;
  for (const std::string& side : reader.words("walls.sides", side_names)) {
    const bool along_x = side == "left" || side == "right";
    if (along_x ? domain.periodic_x : domain.periodic_y) {
      reader.fail("walls.sides", "'" + side + "' needs a closed axis: set domain." +
                                     (along_x ? "periodic_x" : "periodic_y") + " = false");
    }
    (side == "left"     ? layout.left
     : side == "right"  ? layout.right
     : side == "bottom" ? layout.bottom
                        : layout.top) = true;
  }
  layout.segments = reader.segments("walls.segments");
  scene.wall_region = reader.expression("walls.region", scene.wall_region);
  // Defaults: wall particles at half the fluid spacing (a smooth wall: the potential of the
  // discrete particles varies along the wall by a small fraction of D at r ~ r0), r0 = dx
  // (Monaghan 1994: the initial particle spacing), D = 0.05 c0^2 = 5 U^2 for the largest
  // speed U = c0 / 10 of a weakly compressible scene, which is 5 g H when c0 = 10 sqrt(g H).
  layout.spacing = reader.number("walls.spacing", 0.5 * dx);
  reader.require(layout.spacing > 0.0, "walls.spacing", "must be > 0", layout.spacing);
  WallParams& walls = scene.sim.walls;
  const double c0 = scene.sim.fluid.sound_speed;
  walls.strength = reader.number("walls.strength", 0.05 * c0 * c0);
  reader.require(walls.strength > 0.0, "walls.strength", "must be > 0", walls.strength);
  walls.cutoff = reader.number("walls.cutoff", dx);
  if (!(walls.cutoff > 0.0 && walls.cutoff <= 2.0 * h)) {
    reader.fail("walls.cutoff", "must lie in (0, 2h] = (0, " + approx_text(2.0 * h) + "], got " +
                                    number_text(walls.cutoff));
  }
  walls.exponent_1 = reader.number("walls.p1", walls.exponent_1);
  walls.exponent_2 = reader.number("walls.p2", walls.exponent_2);
  reader.require(walls.exponent_2 > 0.0, "walls.p2", "must be > 0", walls.exponent_2);
  reader.require(walls.exponent_1 > walls.exponent_2, "walls.p1", "must be > walls.p2",
                 walls.exponent_1);
  walls.in_density = reader.boolean("walls.in_density", walls.in_density);
}

Scene read_scene(const SceneReader& reader, const std::filesystem::path& file,
                 const LayoutCheck& check_layout) {
  Scene scene;
  scene.source = file;
  scene.name = reader.text("name", file.stem().string());
  if (scene.name.empty() || scene.name.find_first_of("/\\") != std::string::npos) {
    reader.fail("name", "must be a non-empty name without '/' or '\\'");
  }
  scene.description = reader.text("description", "");

  Domain& domain = scene.sim.domain;
  if (const auto size = reader.pair("domain.size")) {
    domain.width = (*size)[0];
    domain.height = (*size)[1];
  }
  reader.require(domain.width > 0.0, "domain.size", "width must be > 0", domain.width);
  reader.require(domain.height > 0.0, "domain.size", "height must be > 0", domain.height);
  domain.periodic_x = reader.boolean("domain.periodic_x", domain.periodic_x);
  domain.periodic_y = reader.boolean("domain.periodic_y", domain.periodic_y);

  FluidParams& fluid = scene.sim.fluid;
  fluid.rest_density = reader.number("fluid.rest_density", fluid.rest_density);
  reader.require(fluid.rest_density > 0.0, "fluid.rest_density", "must be > 0", fluid.rest_density);
  fluid.eos = reader.choice("fluid.eos", fluid.eos, eos_choices);
  fluid.sound_speed = reader.number("fluid.sound_speed", fluid.sound_speed);
  reader.require(fluid.sound_speed > 0.0, "fluid.sound_speed", "must be > 0", fluid.sound_speed);
  fluid.gamma = reader.number("fluid.gamma", fluid.gamma);
  reader.require(fluid.gamma > 0.0, "fluid.gamma", "must be > 0", fluid.gamma);
  if (fluid.eos == EquationOfState::tait) {
    // (S-16) internal energy has (gamma - 1) in a denominator; Tait's gamma is ~7.
    reader.require(fluid.gamma > 1.0, "fluid.gamma", "must be > 1 with eos = \"tait\"",
                   fluid.gamma);
  }
  fluid.density = reader.choice("fluid.density", fluid.density, density_choices);
  fluid.background_pressure = reader.number("fluid.background_pressure", fluid.background_pressure);
  reader.require(fluid.background_pressure >= 0.0, "fluid.background_pressure", "must be >= 0",
                 fluid.background_pressure);
  if (const auto gravity = reader.pair("fluid.gravity")) {
    fluid.gravity_x = (*gravity)[0];
    fluid.gravity_y = (*gravity)[1];
    // A body force along a periodic axis has no potential: the energy could not balance.
    if ((fluid.gravity_x != 0.0 && domain.periodic_x) ||
        (fluid.gravity_y != 0.0 && domain.periodic_y)) {
      reader.fail("fluid.gravity",
                  "gravity along a periodic axis is not supported; set domain.periodic_x / "
                  "periodic_y = false on that axis and close it with walls");
    }
  }
  fluid.initial_density =
      reader.choice("fluid.initial_density", fluid.initial_density, initial_density_choices);
  if (fluid.initial_density != InitialDensity::summation &&
      fluid.density != DensityMethod::continuity) {
    reader.fail("fluid.initial_density",
                "only the continuity density (fluid.density = \"continuity\") starts from it; "
                "summation density is recomputed from the positions");
  }

  ViscosityParams& viscosity = fluid.viscosity;
  viscosity.alpha = reader.number("fluid.viscosity.alpha", viscosity.alpha);
  reader.require(viscosity.alpha >= 0.0, "fluid.viscosity.alpha", "must be >= 0", viscosity.alpha);
  viscosity.beta = reader.number("fluid.viscosity.beta", viscosity.beta);
  reader.require(viscosity.beta >= 0.0, "fluid.viscosity.beta", "must be >= 0", viscosity.beta);
  viscosity.eta2 = reader.number("fluid.viscosity.eta2", viscosity.eta2);
  reader.require(viscosity.eta2 > 0.0, "fluid.viscosity.eta2", "must be > 0", viscosity.eta2);

  LatticeParams& lattice = scene.lattice;
  lattice.lattice = reader.choice("particles.lattice", lattice.lattice, lattice_choices);
  lattice.spacing = reader.number("particles.spacing", lattice.spacing);
  reader.require(lattice.spacing > 0.0, "particles.spacing", "must be > 0", lattice.spacing);
  lattice.h_over_dx = reader.number("particles.h_over_dx", lattice.h_over_dx);
  reader.require(lattice.h_over_dx > 0.0 && lattice.h_over_dx <= 3.0, "particles.h_over_dx",
                 "must lie in (0, 3]", lattice.h_over_dx);
  scene.fill = reader.expression("particles.fill", scene.fill);
  lattice.jitter = reader.number("particles.jitter", lattice.jitter);
  reader.require(lattice.jitter >= 0.0 && lattice.jitter < 0.5, "particles.jitter",
                 "must lie in [0, 0.5)", lattice.jitter);
  const std::int64_t seed = reader.integer("particles.seed", 1);
  if (seed < 0) reader.fail("particles.seed", "must be >= 0, got " + std::to_string(seed));
  lattice.seed = static_cast<std::uint64_t>(seed);

  scene.velocity_u = reader.expression("initial.u", scene.velocity_u);
  scene.velocity_v = reader.expression("initial.v", scene.velocity_v);

  TimeParams& time = scene.sim.time;
  time.integrator = reader.choice("time.integrator", time.integrator, integrator_choices);
  time.cfl = reader.number("time.cfl", time.cfl);
  reader.require(time.cfl > 0.0, "time.cfl", "must be > 0", time.cfl);
  time.adaptive = reader.boolean("time.adaptive", time.adaptive);
  time.force_factor = reader.number("time.force_factor", time.force_factor);
  reader.require(time.force_factor > 0.0, "time.force_factor", "must be > 0", time.force_factor);
  time.t_end = reader.number("time.t_end", time.t_end);
  reader.require(time.t_end > 0.0, "time.t_end", "must be > 0", time.t_end);
  double& deviation = scene.sim.divergence.max_density_deviation;
  deviation = reader.number("time.max_density_deviation", deviation);
  reader.require(deviation > 0.0, "time.max_density_deviation", "must be > 0", deviation);

  OutputParams& output = scene.output;
  output.csv_every = reader.small_integer("output.csv_every", output.csv_every);
  reader.require(output.csv_every >= 1, "output.csv_every", "must be >= 1", output.csv_every);
  output.dump_every = reader.small_integer("output.dump_every", output.dump_every);
  reader.require(output.dump_every >= 0, "output.dump_every", "must be >= 0", output.dump_every);
  output.fps = reader.number("output.fps", output.fps);
  reader.require(output.fps > 0.0, "output.fps", "must be > 0", output.fps);
  output.color = reader.word("output.color", output.color, color_names);
  output.mode = reader.word("output.mode", output.mode, mode_names);
  output.width = reader.small_integer("output.width", output.width);
  // Even sizes: H.264 with yuv420p needs them; 64 leaves room for the colour bar.
  reader.require(output.width >= 64 && output.width <= 8192 && output.width % 2 == 0,
                 "output.width", "must be even and lie in [64, 8192]", output.width);
  output.height = reader.small_integer("output.height", output.height);
  reader.require(output.height >= 64 && output.height <= 8192 && output.height % 2 == 0,
                 "output.height", "must be even and lie in [64, 8192]", output.height);
  if (const auto range = reader.pair("output.color_range")) {
    output.has_color_range = true;
    output.color_min = (*range)[0];
    output.color_max = (*range)[1];
    if (!(output.color_min < output.color_max)) {
      reader.fail("output.color_range", "needs min < max, got [" + number_text(output.color_min) +
                                            ", " + number_text(output.color_max) + "]");
    }
  }
  output.colormap = reader.text("output.colormap", output.colormap);
  if (output.colormap.empty()) reader.fail("output.colormap", "must not be empty");
  output.video = reader.boolean("output.video", output.video);
  output.video_name = reader.text("output.video_name", scene.name + ".mp4");
  if (output.video_name.empty()) reader.fail("output.video_name", "must not be empty");

  // The core's neighbour grid needs 3 cells of size >= 2h on each axis, i.e. a box >= 6h,
  // with h from the spacing after the lattice has been fitted to the box. The test is the
  // grid's own (floor(width / 2h) >= 3), so a box the scene accepts the core accepts.
  // Counted in floating point before the layout's int counts could overflow; the core
  // numbers particles with 32-bit ids.
  const double row_step =
      lattice.lattice == Lattice::hex ? lattice.spacing * std::sqrt(3.0) / 2.0 : lattice.spacing;
  const double sites =
      std::round(domain.width / lattice.spacing) * std::round(domain.height / row_step);
  if (!(sites < 4294967295.0)) {
    reader.fail("particles.spacing", "lays about " + approx_text(sites) +
                                         " lattice sites, more than the 4294967294 particles "
                                         "the core can number; increase the spacing");
  }
  LatticeLayout layout;
  try {
    layout = sph::lattice_layout(domain, lattice);
  } catch (const std::invalid_argument& error) {
    reader.fail("particles.spacing", error.what());
  }
  const double h = lattice.h_over_dx * layout.spacing;
  const double support = 2.0 * h;
  read_walls(reader, scene, layout.spacing, h);
  read_shifting(reader, scene);
  // Only a periodic axis needs the 3 cells (a closed one has no wrap).
  if ((domain.periodic_x && std::floor(domain.width / support) < 3.0) ||
      (domain.periodic_y && std::floor(domain.height / support) < 3.0)) {
    reader.fail("domain.size",
                "box " + number_text(domain.width) + " x " + number_text(domain.height) +
                    " is smaller than 6h = " + approx_text(6.0 * h) + " along a periodic axis" +
                    " (3 neighbour cells of size 2h, h = " + number_text(lattice.h_over_dx) +
                    " * " + approx_text(layout.spacing) +
                    "); enlarge the box or reduce particles.spacing");
  }
  if (check_layout) check_layout(scene, layout);
  check_lattice(reader, scene);
  return scene;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::string format_scene_error(std::string_view where, std::string_view key,
                               std::string_view message) {
  std::string text(where);
  text += ": ";
  if (!key.empty() && !where.starts_with("--set ")) text += "key '" + std::string(key) + "': ";
  text += message;
  std::replace_if(
      text.begin(), text.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  return text;
}

SceneError::SceneError(std::string where, std::string key, std::string_view message)
    : std::runtime_error(format_scene_error(where, key, message)),
      where_(std::move(where)),
      key_(std::move(key)) {}

Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                 const LayoutCheck& check_layout) {
  return parse_scene(read_file(file), file, overrides, check_layout);
}

Scene parse_scene(const std::string& content, const std::filesystem::path& file,
                  const std::vector<std::string>& overrides, const LayoutCheck& check_layout) {
  if (const auto unsafe = find_unsafe_code_point(content)) {
    throw SceneError(
        file.string() + ":" + std::to_string(unsafe->line) + ":" + std::to_string(unsafe->column),
        "", unsafe_message(unsafe->code_point));
  }
  toml::table root;
  try {
    root = toml::parse(content, file.string());
  } catch (const toml::parse_error& error) {
    throw SceneError(position_text(file.string(), error.source().begin), "",
                     "TOML syntax error: " + std::string(error.description()));
  }
  const auto applied = apply_overrides(root, overrides);
  const SceneReader reader(file.string(), root, applied);
  reader.reject_unknown_keys();
  return read_scene(reader, file, check_layout);
}

sph::Particles make_particles(Scene& scene) {
  const std::string file = scene.source.string();
  const Domain& domain = scene.sim.domain;
  const auto compile_shared = [&](std::string_view key, const std::string& text) {
    try {
      return std::make_shared<Expression>(text, domain.width, domain.height);
    } catch (const mu::Parser::exception_type& error) {
      throw SceneError(file, std::string(key),
                       "cannot parse expression \"" + text + "\": " + parser_message(error));
    }
  };
  const auto fill = compile_shared("particles.fill", scene.fill);
  const auto u = compile_shared("initial.u", scene.velocity_u);
  const auto v = compile_shared("initial.v", scene.velocity_v);
  const FillFunction in_region = region_function(
      scene.wall_region.empty() ? nullptr : compile_shared("walls.region", scene.wall_region));

  sph::Particles particles;
  std::vector<WallPoint> walls;
  try {
    walls = sph::wall_points(domain, scene.walls, in_region);
  } catch (const std::invalid_argument& error) {
    throw SceneError(file, "walls", error.what());
  }
  try {
    // The fluid leaves the wall region and the sites within r0 of a wall particle empty.
    particles = sph::build_lattice(
        scene.sim, scene.lattice,
        sph::clear_of_walls([fill](double x, double y) { return (*fill)(x, y) != 0.0; }, domain,
                            walls, scene.sim.walls.cutoff, in_region),
        [u, v](double x, double y) {
          return std::array<double, 2>{(*u)(x, y), (*v)(x, y)};
        });
  } catch (const std::invalid_argument& error) {
    throw SceneError(file, "", error.what());
  }
  if (!walls.empty()) {
    // A wall particle carries the fluid mass of its share of a wall-thick strip, m ds / dx
    // (it matters only with walls.in_density).
    const double dx = scene.sim.smoothing_length / scene.lattice.h_over_dx;
    sph::append_walls(particles, walls, particles.mass[0] * scene.walls.spacing / dx,
                      scene.sim.fluid.rest_density);
  }
  // Jitter moves particles off the sites load_scene checked: check again where they are.
  for (std::size_t i = 0; i < particles.size(); ++i) {
    for (const auto& [key, value] :
         {std::pair{"initial.u", particles.vx[i]}, std::pair{"initial.v", particles.vy[i]}}) {
      if (!std::isfinite(value)) {
        throw SceneError(file, key,
                         "evaluates to " + number_text(value) + " at (x, y) = (" +
                             number_text(particles.x[i]) + ", " + number_text(particles.y[i]) +
                             ")");
      }
    }
  }
  return particles;
}

std::string to_toml(const Scene& scene) {
  const SimulationParams& sim = scene.sim;
  const OutputParams& output = scene.output;
  std::ostringstream out;
  const auto line = [&](std::string_view key, const std::string& value) {
    out << key << " = " << value << '\n';
  };
  const auto text = [](std::string_view value) { return toml_string(value); };
  const auto boolean = [](bool value) { return std::string(value ? "true" : "false"); };
  const auto pair = [](double a, double b) {
    std::string array = "[";
    return array.append(toml_float(a)).append(", ").append(toml_float(b)).append("]");
  };

  out << "# Resolved scene: every key, defaults filled in and overrides applied.\n";
  line("name", text(scene.name));
  line("description", text(scene.description));

  out << "\n[domain]\n";
  line("size", pair(sim.domain.width, sim.domain.height));
  line("periodic_x", boolean(sim.domain.periodic_x));
  line("periodic_y", boolean(sim.domain.periodic_y));

  out << "\n[fluid]\n";
  line("rest_density", toml_float(sim.fluid.rest_density));
  line("eos", text(name_of(sim.fluid.eos, eos_choices)));
  line("sound_speed", toml_float(sim.fluid.sound_speed));
  line("gamma", toml_float(sim.fluid.gamma));
  line("density", text(name_of(sim.fluid.density, density_choices)));
  line("background_pressure", toml_float(sim.fluid.background_pressure));
  line("gravity", pair(sim.fluid.gravity_x, sim.fluid.gravity_y));
  line("initial_density", text(name_of(sim.fluid.initial_density, initial_density_choices)));

  out << "\n[fluid.viscosity]\n";
  line("alpha", toml_float(sim.fluid.viscosity.alpha));
  line("beta", toml_float(sim.fluid.viscosity.beta));
  line("eta2", toml_float(sim.fluid.viscosity.eta2));

  out << "\n[particles]\n";
  line("lattice", text(name_of(scene.lattice.lattice, lattice_choices)));
  line("spacing", toml_float(scene.lattice.spacing));
  line("h_over_dx", toml_float(scene.lattice.h_over_dx));
  line("fill", text(scene.fill));
  line("jitter", toml_float(scene.lattice.jitter));
  line("seed", std::to_string(scene.lattice.seed));

  out << "\n[initial]\n";
  line("u", text(scene.velocity_u));
  line("v", text(scene.velocity_v));

  out << "\n[walls]\n";
  {
    const WallLayout& walls = scene.walls;
    std::string sides;
    for (const auto& [name, on] :
         {std::pair{"left", walls.left}, std::pair{"right", walls.right},
          std::pair{"bottom", walls.bottom}, std::pair{"top", walls.top}}) {
      if (on) sides += std::string(sides.empty() ? "" : ", ") + toml_string(name);
    }
    line("sides", "[" + sides + "]");
    std::string segments;
    for (const WallSegment& g : walls.segments) {
      segments.append(segments.empty() ? "" : ", ")
          .append("[")
          .append(toml_float(g.x0))
          .append(", ")
          .append(toml_float(g.y0))
          .append(", ")
          .append(toml_float(g.x1))
          .append(", ")
          .append(toml_float(g.y1))
          .append("]");
    }
    line("segments", "[" + segments + "]");
    line("region", text(scene.wall_region));
    line("spacing", toml_float(walls.spacing));
    line("strength", toml_float(sim.walls.strength));
    line("cutoff", toml_float(sim.walls.cutoff));
    line("p1", toml_float(sim.walls.exponent_1));
    line("p2", toml_float(sim.walls.exponent_2));
    line("in_density", boolean(sim.walls.in_density));
  }

  out << "\n[shifting]\n";
  line("coefficient", toml_float(sim.shifting.coefficient));
  line("anti_clumping", toml_float(sim.shifting.anti_clumping));
  line("anti_clumping_exponent", toml_float(sim.shifting.anti_clumping_exponent));
  line("max_shift", toml_float(sim.shifting.max_shift));
  line("correct_velocity", boolean(sim.shifting.correct_velocity));

  out << "\n[time]\n";
  line("integrator", text(name_of(sim.time.integrator, integrator_choices)));
  line("cfl", toml_float(sim.time.cfl));
  line("adaptive", boolean(sim.time.adaptive));
  line("force_factor", toml_float(sim.time.force_factor));
  line("t_end", toml_float(sim.time.t_end));
  line("max_density_deviation", toml_float(sim.divergence.max_density_deviation));

  out << "\n[output]\n";
  line("csv_every", std::to_string(output.csv_every));
  line("dump_every", std::to_string(output.dump_every));
  line("fps", toml_float(output.fps));
  line("color", text(output.color));
  line("mode", text(output.mode));
  line("width", std::to_string(output.width));
  line("height", std::to_string(output.height));
  if (output.has_color_range) line("color_range", pair(output.color_min, output.color_max));
  line("colormap", text(output.colormap));
  line("video", boolean(output.video));
  line("video_name", text(output.video_name));
  return out.str();
}

}  // namespace sph::scene
