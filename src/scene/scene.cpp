#include "scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <utility>

#include <muParser.h>
#include <toml++/toml.h>

#include "key_table.hpp"
#include "reader.hpp"
#include "sph/lattice.hpp"
#include "sph/walls.hpp"
#include "structure.hpp"
#include "text.hpp"

namespace sph::scene {

namespace {

using namespace detail;

/// The core numbers particles with 32-bit ids (2^32 - 1 is its "none").
constexpr double max_particles = 4294967295.0;
/// Wall particles in all, and sites of the lattice a wall region is outlined on: bounds
/// far above any scene's (a few thousand) that keep a hostile spacing from allocating or
/// looping without end.
constexpr double max_wall_particles = 1e8;
constexpr double max_region_sites = 1e9;

/// muParser's message, with the position where it lacks one.
std::string parser_message(const mu::Parser::exception_type& error) {
  std::string message = error.GetMsg();
  if (error.GetPos() >= 0 && message.find("position") == std::string::npos) {
    message += " at position " + std::to_string(error.GetPos());
  }
  // muParser quotes the token it stopped at, which may be most of the expression.
  return message.size() <= 2 * quoted_limit ? message : shown(message);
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

/// A --set value as a TOML node: a TOML value where the text is one, else the text as a
/// string. Keys that hold text take the raw text unless it is a quoted TOML string.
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
    const std::string where = "--set " + shown(text);
    const auto equals = text.find('=');
    if (equals == std::string::npos) throw SceneError(where, "", "expected group.key=value");
    const std::string key = trim(std::string_view(text).substr(0, equals));
    const std::string value = trim(std::string_view(text).substr(equals + 1));
    const Key* spec = find_key(key);
    if (const auto problem = structure_problem("value = " + value)) {
      throw SceneError(where, key, problem->message);
    }
    if (spec == nullptr) {
      std::string group = parent_of(key);
      while (!group.empty() && !is_group(group))
        group = parent_of(group);
      throw SceneError(where, key, "unknown key '" + shown(key) + "'; " + children_text(group));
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
        throw SceneError(where, key, "'" + shown(path) + "' in the scene file is not a table");
      }
    }
    insert_override_value(*table, std::string(rest), value, spec->kind);
    applied[key] = text;
  }
  return applied;
}

std::string too_big(std::uintmax_t bytes) {
  return "the scene is " + std::to_string(bytes) + " bytes, more than the " +
         std::to_string(max_scene_bytes) + " (1 MiB) a scene may hold";
}

std::string read_file(const std::filesystem::path& file) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    throw SceneError(file.string(), "", "cannot open scene file");
  }
  // Refused before it is read (the text is checked again once read: it may have grown).
  const std::uintmax_t size = std::filesystem::file_size(file, error);
  if (!error && size > max_scene_bytes) throw SceneError(file.string(), "", too_big(size));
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
    reader.fail(key, "cannot parse expression \"" + shown(text) + "\": " + parser_message(error));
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

bool has_any_side(const WallLayout& walls) {
  return walls.left || walls.right || walls.bottom || walls.top;
}

/// The wall particles of the scene's layout, for either model (repulsive: walls.hpp's
/// wall_points; generalised: the lattice continued beyond the walled edges).
std::vector<WallPoint> scene_wall_points(const Scene& scene, const FillFunction& in_region) {
  if (!scene.sim.walls.generalised())
    return sph::wall_points(scene.sim.domain, scene.walls, in_region);
  if (!has_any_side(scene.walls)) return {};
  return sph::generalised_wall_points(scene.sim.domain, scene.walls,
                                      sph::lattice_layout(scene.sim.domain, scene.lattice),
                                      scene.wall_layers);
}

/// initial.density and fluid.initial_density = "expression" come together.
void check_initial_density(const SceneReader& reader, const Scene& scene) {
  const bool given = scene.sim.fluid.initial_density == sph::InitialDensity::given;
  if (given && scene.density.empty()) {
    reader.fail("fluid.initial_density",
                "\"expression\" needs initial.density, the density rho(x, y) to start from");
  }
  if (!given && !scene.density.empty()) {
    reader.fail("initial.density",
                "is read only with fluid.initial_density = \"expression\" (continuity density)");
  }
}

/// Walks the lattice once: the fill must select a site, and the fill and velocity must be
/// finite at every filled site. Builds one particle only (the fill says yes once); the
/// smoothing length comes from the same call, so it is the one make_particles will set.
void check_lattice(const SceneReader& reader, Scene& scene) {
  const auto fill = compile(reader, "particles.fill", scene.fill, scene.sim.domain);
  const auto u = compile(reader, "initial.u", scene.velocity_u, scene.sim.domain);
  const auto v = compile(reader, "initial.v", scene.velocity_v, scene.sim.domain);
  const auto rho = scene.density.empty()
                       ? nullptr
                       : compile(reader, "initial.density", scene.density, scene.sim.domain);
  if (!scene.output.dye.empty())
    (void)compile(reader, "output.dye", scene.output.dye, scene.sim.domain);
  std::shared_ptr<Expression> region;
  if (!scene.wall_region.empty()) {
    region = compile(reader, "walls.region", scene.wall_region, scene.sim.domain);
  }
  const FillFunction in_region = region_function(region);
  std::vector<WallPoint> walls;
  try {
    walls = scene_wall_points(scene, in_region);
  } catch (const std::invalid_argument& error) {
    reader.fail(scene.walls.segments.empty() ? "walls" : "walls.segments", error.what());
  }
  // Lattice sites in the wall region or within r0 of a repulsive wall particle stay empty
  // (generalised walls lie outside the box).
  const FillFunction clear =
      scene.sim.walls.generalised()
          ? FillFunction([](double, double) { return true; })
          : sph::clear_of_walls([](double, double) { return true; }, scene.sim.domain, walls,
                                scene.sim.walls.cutoff, in_region);

  std::size_t selected = 0;
  std::optional<std::pair<std::string, std::string>> problem;  // key, message
  const auto note = [&](std::string_view key, double value, double x, double y) {
    if (std::isfinite(value) || problem) return;
    problem.emplace(std::string(key), "evaluates to " + number_text(value) + " at (x, y) = (" +
                                          number_text(x) + ", " + number_text(y) + ")");
  };
  const auto positive = [&](std::string_view key, double value, double x, double y) {
    if ((std::isfinite(value) && value > 0.0) || problem) return;
    problem.emplace(std::string(key), "evaluates to " + number_text(value) + " at (x, y) = (" +
                                          number_text(x) + ", " + number_text(y) +
                                          "): a density must be finite and > 0");
  };
  const FillFunction counting_fill = [&](double x, double y) {
    const double inside = (*fill)(x, y);
    note("particles.fill", inside, x, y);
    if (!std::isfinite(inside) || inside == 0.0) return false;
    if (!clear(x, y)) return false;
    note("initial.u", (*u)(x, y), x, y);
    note("initial.v", (*v)(x, y), x, y);
    if (rho) positive("initial.density", (*rho)(x, y), x, y);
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
                "\"" + shown(scene.fill) + "\" selects no lattice site (it is 0 at all " +
                    std::to_string(layout.columns) + " x " + std::to_string(layout.rows) +
                    " sites" + (walls.empty() ? "" : " clear of the walls") + ")");
  }
  if (scene.sim.shifting.active()) {
    // The shift moves particles down the concentration gradient, which a periodic axis or
    // generalised walls keep even (ParticleShifter::apply; the core refuses repulsive walls)
    // but a free surface does not: there it would push particles out. So every closed edge
    // must be a wall and the fluid must fill the box.
    const Domain& d = scene.sim.domain;
    const WallLayout& w = scene.walls;
    if ((!d.periodic_x && !(w.left && w.right)) || (!d.periodic_y && !(w.bottom && w.top))) {
      reader.fail("shifting.coefficient",
                  "needs every closed edge of the box to be a wall (walls.sides, generalised) "
                  "or the axis periodic: an open edge is a free surface, where the shift would "
                  "push particles out");
    }
    const LatticeLayout layout = sph::lattice_layout(d, scene.lattice);
    const auto sites = static_cast<std::size_t>(layout.columns) *
                       static_cast<std::size_t>(layout.rows);  // bounded by check_site_count
    if (selected < sites) {
      reader.fail("shifting.coefficient",
                  "needs the fluid to fill the box: particles.fill leaves " +
                      std::to_string(sites - selected) + " of its " + std::to_string(sites) +
                      " lattice sites empty, a free surface where the shift would push "
                      "particles out");
    }
  }
  scene.sim.smoothing_length = sim.smoothing_length;
}

/// A core refusal (sph::ParamError) as a scene error at the key that fills the field.
[[noreturn]] void fail_at_field(const SceneReader& reader, const sph::ParamError& error) {
  const std::string_view key = key_of_field(error.field());
  if (key.empty()) reader.fail("", error.what());
  reader.fail(key, error.reason());
}

/// More lattice sites than the core can number (it numbers particles with 32-bit ids),
/// counted in floating point before the layout's int counts could overflow.
void check_site_count(const SceneReader& reader, const Scene& scene) {
  const Domain& domain = scene.sim.domain;
  const LatticeParams& lattice = scene.lattice;
  const double row_step =
      lattice.lattice == Lattice::hex ? lattice.spacing * std::sqrt(3.0) / 2.0 : lattice.spacing;
  const double sites =
      std::round(domain.width / lattice.spacing) * std::round(domain.height / row_step);
  if (!(sites < max_particles)) {
    reader.fail("particles.spacing", "lays about " + approx_text(sites) +
                                         " lattice sites, more than the 4294967294 particles "
                                         "the core can number; increase the spacing");
  }
}

/// The wall particles the layout asks for, counted before they are laid (round(L / spacing)
/// per side and segment, the region's outline lattice): each count bounded.
void check_wall_counts(const SceneReader& reader, const Scene& scene) {
  const Domain& domain = scene.sim.domain;
  const WallLayout& walls = scene.walls;
  if (scene.sim.walls.generalised()) {
    // Layers of the lattice's columns (with the corners) and rows.
    const double dx = scene.lattice.spacing, layers = scene.wall_layers;
    const double along_x = std::round(domain.width / dx) + 2.0 * layers;
    const double along_y = std::round(domain.height / dx);
    const double count =
        layers * ((walls.bottom + walls.top) * along_x + (walls.left + walls.right) * along_y);
    if (!(count <= max_wall_particles)) {
      reader.fail("walls.layers",
                  "lays about " + approx_text(count) + " wall particles, more than " +
                      approx_text(max_wall_particles) + "; increase particles.spacing");
    }
    return;
  }
  const double ds = walls.spacing;
  const double along_x = std::round(domain.width / ds), along_y = std::round(domain.height / ds);
  double count = (walls.bottom + walls.top) * along_x + (walls.left + walls.right) * along_y;
  for (const WallSegment& g : walls.segments)
    count += std::round(std::hypot(g.x1 - g.x0, g.y1 - g.y0) / ds) + 1.0;
  // The region is outlined on a lattice of the wall spacing that covers the box.
  const double region_sites = scene.wall_region.empty() ? 0.0 : along_x * along_y;
  if (!(count <= max_wall_particles) || !(region_sites <= max_region_sites)) {
    const bool region = !(region_sites <= max_region_sites);
    reader.fail("walls.spacing",
                region ? "outlines walls.region on a lattice of about " +
                             approx_text(region_sites) + " sites, more than " +
                             approx_text(max_region_sites) + "; increase walls.spacing"
                       : "lays about " + approx_text(count) + " wall particles, more than " +
                             approx_text(max_wall_particles) + "; increase walls.spacing");
  }
}

/// The core's neighbour grid needs 3 cells of size >= 2h on each periodic axis, i.e. a box
/// >= 6h, with h from the spacing after the lattice has been fitted to the box. The test is
/// the grid's own (floor(width / 2h) >= 3), so a box the scene accepts the core accepts.
/// Only a periodic axis needs the 3 cells (a closed one has no wrap).
void check_box(const SceneReader& reader, const Scene& scene, const Layout& layout) {
  const Domain& domain = scene.sim.domain;
  const double support = 2.0 * layout.h;
  if ((domain.periodic_x && std::floor(domain.width / support) < 3.0) ||
      (domain.periodic_y && std::floor(domain.height / support) < 3.0)) {
    reader.fail(
        "domain.size",
        "box " + number_text(domain.width) + " x " + number_text(domain.height) +
            " is smaller than 6h = " + approx_text(6.0 * layout.h) + " along a periodic axis" +
            " (3 neighbour cells of size 2h, h = " + number_text(scene.lattice.h_over_dx) + " * " +
            approx_text(layout.dx) + "); enlarge the box or reduce particles.spacing");
  }
}

bool has_walls(const Scene& scene) {
  const WallLayout& walls = scene.walls;
  return has_any_side(walls) || !walls.segments.empty() || !scene.wall_region.empty();
}

/// The keys of one wall model set in a scene of the other, and what the generalised walls
/// cannot do (a hexagonal lattice, segments, a region): scene errors at the key.
void check_wall_model(const SceneReader& reader, const Scene& scene) {
  const bool generalised = scene.sim.walls.generalised();
  for (const std::string_view key :
       generalised ? detail::repulsive_wall_keys : detail::generalised_wall_keys) {
    if (reader.find(key) != nullptr) {
      reader.fail(key, std::string("applies to walls.model = \"") +
                           (generalised ? "repulsive" : "generalised") +
                           "\" only; this scene's is \"" +
                           (generalised ? "generalised" : "repulsive") + "\"");
    }
  }
  if (!generalised) return;
  if (!scene.walls.segments.empty()) {
    reader.fail("walls.segments", "generalised walls lie along the box's edges only (walls.sides)");
  }
  if (!scene.wall_region.empty()) {
    reader.fail("walls.region", "generalised walls lie along the box's edges only (walls.sides)");
  }
  if (has_walls(scene) && scene.lattice.lattice != Lattice::square) {
    reader.fail("particles.lattice",
                "generalised walls continue a square lattice beyond the box's edges; set "
                "particles.lattice = \"square\"");
  }
}

Scene read_scene(const SceneReader& reader, const std::filesystem::path& file,
                 const LayoutCheck& check_layout) {
  Scene scene;
  scene.source = file;
  read_keys(reader, scene, Layout{}, false);
  check_site_count(reader, scene);
  LatticeLayout lattice_layout;
  try {
    lattice_layout = sph::lattice_layout(scene.sim.domain, scene.lattice);
  } catch (const std::invalid_argument& error) {
    reader.fail("particles.spacing", error.what());
  }
  const Layout layout{lattice_layout.spacing, scene.lattice.h_over_dx * lattice_layout.spacing};
  read_keys(reader, scene, layout, true);
  // The core's checks, at the keys: the smoothing length is the one make_particles sets.
  scene.sim.smoothing_length = layout.h;
  try {
    sph::check_fields(scene.sim, has_walls(scene));
  } catch (const sph::ParamError& error) {
    fail_at_field(reader, error);
  }
  check_initial_density(reader, scene);
  check_wall_model(reader, scene);
  check_wall_counts(reader, scene);
  check_box(reader, scene, layout);
  if (check_layout) check_layout(scene, lattice_layout);
  check_lattice(reader, scene);
  return scene;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::string format_scene_error(std::string_view where, std::string_view key,
                               std::string_view message) {
  std::string text(where);
  text += ": ";
  if (!key.empty() && !where.starts_with("--set ")) text += "key '" + shown(key) + "': ";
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
  // Bounded before toml++ sees the text: it recurses once per level of nesting.
  if (content.size() > max_scene_bytes)
    throw SceneError(file.string(), "", too_big(content.size()));
  if (const auto problem = structure_problem(content)) {
    throw SceneError(
        file.string() + ":" + std::to_string(problem->line) + ":" + std::to_string(problem->column),
        problem->key, problem->message);
  }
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
  if (root.empty()) {
    throw SceneError(file.string(), "",
                     "the scene sets no key: a scene states at least what it simulates, e.g. "
                     "[initial] u and v, [particles] fill or [time] t_end (docs/SCENES.md)");
  }
  const toml::table file_root = root;
  const auto applied = apply_overrides(root, overrides);
  const SceneReader reader(file.string(), root, applied, &file_root);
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
                       "cannot parse expression \"" + shown(text) + "\": " + parser_message(error));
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
    walls = scene_wall_points(scene, in_region);
  } catch (const std::invalid_argument& error) {
    throw SceneError(file, "walls", error.what());
  }
  const FillFunction filled = [fill](double x, double y) { return (*fill)(x, y) != 0.0; };
  try {
    // The fluid leaves the wall region and the sites within r0 of a repulsive wall particle
    // empty (generalised walls lie outside the box).
    particles = sph::build_lattice(
        scene.sim, scene.lattice,
        scene.sim.walls.generalised()
            ? filled
            : sph::clear_of_walls(filled, domain, walls, scene.sim.walls.cutoff, in_region),
        [u, v](double x, double y) {
          return std::array<double, 2>{(*u)(x, y), (*v)(x, y)};
        });
  } catch (const std::invalid_argument& error) {
    throw SceneError(file, "", error.what());
  }
  if (!walls.empty()) {
    // A repulsive wall particle carries the fluid mass of its share of a wall-thick strip,
    // m ds / dx (it matters only with walls.in_density); a generalised one a lattice site's.
    const double dx = scene.sim.smoothing_length / scene.lattice.h_over_dx;
    const double mass = scene.sim.walls.generalised()
                            ? particles.mass[0]
                            : particles.mass[0] * scene.walls.spacing / dx;
    sph::append_walls(particles, walls, mass, scene.sim.fluid.rest_density);
  }
  if (!scene.output.dye.empty()) {
    // The dye at each particle's starting place; it moves with the particle from there.
    const auto dye = compile_shared("output.dye", scene.output.dye);
    for (std::size_t i = 0; i < particles.size(); ++i) {
      if (particles.kind[i] != sph::ParticleKind::fluid) continue;
      particles.dye[i] = (*dye)(particles.x[i], particles.y[i]);
      if (!std::isfinite(particles.dye[i])) {
        throw SceneError(file, "output.dye",
                         "evaluates to " + number_text(particles.dye[i]) + " at (x, y) = (" +
                             number_text(particles.x[i]) + ", " + number_text(particles.y[i]) +
                             ")");
      }
    }
  }
  if (!scene.density.empty()) {
    // The continuity density's start (fluid.initial_density = "expression") at each fluid
    // particle's place, jitter included; the Simulation keeps it.
    const auto rho = compile_shared("initial.density", scene.density);
    for (std::size_t i = 0; i < particles.size(); ++i) {
      if (particles.kind[i] != sph::ParticleKind::fluid) continue;
      const double value = (*rho)(particles.x[i], particles.y[i]);
      if (!(std::isfinite(value) && value > 0.0)) {
        throw SceneError(file, "initial.density",
                         "evaluates to " + number_text(value) + " at (x, y) = (" +
                             number_text(particles.x[i]) + ", " + number_text(particles.y[i]) +
                             "): a density must be finite and > 0");
      }
      particles.density[i] = value;
    }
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
  std::ostringstream out;
  out << "# Resolved scene: every key, defaults filled in and overrides applied.\n";
  std::string group;
  for (const detail::Key& key : detail::keys()) {
    const std::string key_group = detail::parent_of(key.path);
    if (key_group != group) {
      group = key_group;
      out << "\n[" << group << "]\n";
    }
    if (const auto value = key.write(scene)) {
      out << key.path.substr(group.empty() ? 0 : group.size() + 1) << " = " << *value << '\n';
    }
  }
  return out.str();
}

}  // namespace sph::scene
