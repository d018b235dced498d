#include "key_table.hpp"

#include <algorithm>
#include <cfloat>
#include <climits>
#include <cmath>
#include <limits>
#include <utility>

#include "names.hpp"

namespace sph::scene::detail {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// Enumerations: their names in scene files.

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
    Choice<InitialDensity>{"expression", InitialDensity::given},
};
constexpr std::array kernel_choices{
    Choice<KernelKind>{"cubic_spline", KernelKind::cubic_spline},
    Choice<KernelKind>{"wendland_c2", KernelKind::wendland_c2},
    Choice<KernelKind>{"wendland_c4", KernelKind::wendland_c4},
};
constexpr std::array diffusion_choices{
    Choice<DensityDiffusion>{"none", DensityDiffusion::none},
    Choice<DensityDiffusion>{"molteni", DensityDiffusion::molteni},
    Choice<DensityDiffusion>{"antuono", DensityDiffusion::antuono},
    Choice<DensityDiffusion>{"fourtakas", DensityDiffusion::fourtakas},
};
constexpr std::array wall_model_choices{
    Choice<WallModel>{"repulsive", WallModel::repulsive},
    Choice<WallModel>{"generalised", WallModel::generalised},
};
constexpr std::array<std::string_view, 4> side_names{"left", "right", "bottom", "top"};
constexpr std::array<std::string_view, 6> color_names{"density",   "speed", "pressure",
                                                      "vorticity", "dye",   "id"};
constexpr std::array<std::string_view, 2> unit_names{"none", "SI"};
constexpr std::array<std::string_view, 2> mode_names{"field", "particles"};

/// Frames per unit time and frames in all: the frame loop and its counter stay bounded.
constexpr double max_fps = 1e4;
constexpr double max_frames = 1e7;

// ---------------------------------------------------------------------------------------------
// Builders: one call declares one key.

/// The scene of an empty file: the defaults of every key that has a fixed one.
const Scene& defaults() {
  static const Scene scene{};
  return scene;
}

Key base(std::string_view path, KeyKind kind, std::string_view unit, std::string_view doc) {
  Key key;
  key.path = path;
  key.kind = kind;
  key.unit = unit;
  key.doc = doc;
  return key;
}

void check_bound(const SceneReader& reader, std::string_view path, const Bound& bound,
                 double value) {
  if (!bound.contains(value))
    reader.fail(path, bound.requirement() + ", got " + number_text(value));
}

/// A number with a fixed default (the member's initial value) and a range.
template <class Get>
Key number(std::string_view path, Get get, Bound bound, std::string_view unit,
           std::string_view doc) {
  Key key = base(path, KeyKind::number, unit, doc);
  key.default_text = toml_float(get(defaults()));
  key.rule = bound.text();
  key.read = [path, get, bound](const SceneReader& reader, Scene& scene, const Layout&) {
    double& value = get(scene);
    value = reader.number(path, value);
    check_bound(reader, path, bound, value);
  };
  key.write = [get](const Scene& scene) { return toml_float(get(scene)); };
  return key;
}

/// A number that fills the SimulationParams member `field`, whose range the core declares.
template <class Get>
Key core_number(std::string_view path, Get get, std::string_view field, std::string_view unit,
                std::string_view doc) {
  Key key = number(path, get, field_rule(field).bound, unit, doc);
  key.fields = {std::string(field)};
  return key;
}

/// A number whose default follows from other keys (`derive`, described by `words`). A
/// default outside the range is the fault of the key it comes from, `source`.
/// `field`: the SimulationParams member it fills, whose rule is the range; "" for a scene
/// member with a positive value.
template <class Get, class Derive>
Key derived_number(std::string_view path, Get get, std::string_view field, std::string_view unit,
                   std::string_view doc, std::string_view words, std::string_view source,
                   Derive derive) {
  const Bound bound = field.empty() ? Bound{0.0, inf, false, false} : field_rule(field).bound;
  Key key = number(path, get, bound, unit, doc);
  if (!field.empty()) key.fields = {std::string(field)};
  key.default_text = words;
  key.default_in_words = true;
  key.read = [=](const SceneReader& reader, Scene& scene, const Layout& layout) {
    double& value = get(scene);
    if (reader.find(path) != nullptr) {
      value = reader.number(path, value);
      check_bound(reader, path, bound, value);
      return;
    }
    value = derive(scene, layout);
    if (!bound.contains(value)) {
      reader.fail(source, "gives " + std::string(path) + " the default " + std::string(words) +
                              " = " + number_text(value) + ", which " + bound.requirement() +
                              "; set " + std::string(path) + " or change " + std::string(source));
    }
  };
  return key;
}

/// An integer that fits an int, in [low, high] (and even if `even`).
template <class Get>
Key integer(std::string_view path, Get get, int low, int high, bool even, std::string rule,
            std::string_view unit, std::string_view doc) {
  Key key = base(path, KeyKind::integer, unit, doc);
  key.default_text = std::to_string(get(defaults()));
  key.rule = rule;
  key.read = [=](const SceneReader& reader, Scene& scene, const Layout&) {
    int& value = get(scene);
    value = reader.small_integer(path, value);
    if (value < low || value > high || (even && value % 2 != 0)) {
      reader.fail(path, "must be " + rule + ", got " + std::to_string(value));
    }
  };
  key.write = [get](const Scene& scene) { return std::to_string(get(scene)); };
  return key;
}

template <class Get>
Key boolean(std::string_view path, Get get, std::string_view doc) {
  Key key = base(path, KeyKind::boolean, "-", doc);
  key.default_text = get(defaults()) ? "true" : "false";
  key.read = [path, get](const SceneReader& reader, Scene& scene, const Layout&) {
    bool& value = get(scene);
    value = reader.boolean(path, value);
  };
  key.write = [get](const Scene& scene) { return std::string(get(scene) ? "true" : "false"); };
  return key;
}

/// One name out of `choices`, stored as the enumeration value.
template <class T, std::size_t N, class Get>
Key choice(std::string_view path, Get get, const std::array<Choice<T>, N>& choices,
           std::string_view field, std::string_view doc) {
  Key key = base(path, KeyKind::text, "-", doc);
  key.default_text = toml_string(name_of(get(defaults()), choices));
  key.rule = alternatives(names_of(choices));
  if (!field.empty()) key.fields = {std::string(field)};
  key.read = [path, get, &choices](const SceneReader& reader, Scene& scene, const Layout&) {
    auto& value = get(scene);
    value = reader.choice(path, value, choices);
  };
  key.write = [get, &choices](const Scene& scene) {
    return toml_string(name_of(get(scene), choices));
  };
  return key;
}

/// One word out of `names`, stored as text.
template <std::size_t N, class Get>
Key word(std::string_view path, Get get, const std::array<std::string_view, N>& names,
         std::string_view doc) {
  Key key = base(path, KeyKind::text, "-", doc);
  key.default_text = toml_string(get(defaults()));
  key.rule = alternatives(names);
  key.read = [path, get, &names](const SceneReader& reader, Scene& scene, const Layout&) {
    std::string& value = get(scene);
    value = reader.word(path, value, names);
  };
  key.write = [get](const Scene& scene) { return toml_string(get(scene)); };
  return key;
}

/// A muParser expression in x, y (an assignment or a list is refused when it compiles).
template <class Get>
Key expression(std::string_view path, Get get, std::string_view rule, std::string_view unit,
               std::string_view doc) {
  Key key = base(path, KeyKind::expression, unit, doc);
  key.default_text = toml_string(get(defaults()));
  key.rule = rule;
  key.read = [path, get](const SceneReader& reader, Scene& scene, const Layout&) {
    std::string& value = get(scene);
    value = reader.expression(path, value);
    if (const auto problem = assignment_in(value)) reader.fail(path, *problem);
  };
  key.write = [get](const Scene& scene) { return toml_string(get(scene)); };
  return key;
}

// ---------------------------------------------------------------------------------------------
// Keys whose reading is their own.

Key name_key() {
  Key key = base("name", KeyKind::text, "-", "run name: output folder, video name");
  key.default_text = "the file's stem";
  key.default_in_words = true;
  key.rule = name_rule();
  key.read = [](const SceneReader& reader, Scene& scene, const Layout&) {
    scene.name = reader.text("name", scene.source.stem().string());
    if (const auto problem = name_problem(scene.name)) {
      reader.fail("name", reader.find("name") != nullptr
                              ? *problem
                              : "the default (the file's stem) " + *problem + "; set name");
    }
  };
  key.write = [](const Scene& scene) { return toml_string(scene.name); };
  return key;
}

Key video_name_key() {
  Key key =
      base("output.video_name", KeyKind::text, "-", "video file name, inside the run's folder");
  key.default_text = "name + \".mp4\"";
  key.default_in_words = true;
  key.rule = name_rule() + ", ending in " + std::string(video_suffix);
  key.read = [](const SceneReader& reader, Scene& scene, const Layout&) {
    std::string& name = scene.output.video_name;
    name = reader.text("output.video_name", scene.name + std::string(video_suffix));
    if (const auto problem = video_name_problem(name)) reader.fail("output.video_name", *problem);
  };
  key.write = [](const Scene& scene) { return toml_string(scene.output.video_name); };
  return key;
}

std::string pair_text(double a, double b) {
  std::string array = "[";
  return array.append(toml_float(a)).append(", ").append(toml_float(b)).append("]");
}

Key size_key() {
  Key key = base("domain.size", KeyKind::pair, "length", "the box [0, Lx) x [0, Ly)");
  key.default_text = pair_text(Domain{}.width, Domain{}.height);
  key.rule = "both > 0, and >= 6h along a periodic axis";
  key.fields = {"domain.width", "domain.height"};
  key.read = [](const SceneReader& reader, Scene& scene, const Layout&) {
    Domain& domain = scene.sim.domain;
    if (const auto size = reader.pair("domain.size")) {
      domain.width = (*size)[0];
      domain.height = (*size)[1];
    }
    reader.require(domain.width > 0.0, "domain.size", "width must be > 0", domain.width);
    reader.require(domain.height > 0.0, "domain.size", "height must be > 0", domain.height);
  };
  key.write = [](const Scene& scene) {
    return pair_text(scene.sim.domain.width, scene.sim.domain.height);
  };
  return key;
}

Key gravity_key() {
  Key key = base("fluid.gravity", KeyKind::pair, "length/time^2",
                 "body force per unit mass g, the \"+ g\" of the momentum equation");
  key.default_text = pair_text(0.0, 0.0);
  key.rule = "finite (along a periodic axis: a driving force, its work in dissipated_energy)";
  key.fields = {"fluid.gravity_x", "fluid.gravity_y"};
  key.read = [](const SceneReader& reader, Scene& scene, const Layout&) {
    if (const auto gravity = reader.pair("fluid.gravity")) {
      scene.sim.fluid.gravity_x = (*gravity)[0];
      scene.sim.fluid.gravity_y = (*gravity)[1];
    }
  };
  key.write = [](const Scene& scene) {
    return pair_text(scene.sim.fluid.gravity_x, scene.sim.fluid.gravity_y);
  };
  return key;
}

/// True when an override (--set output.color, --color) changed the coloured quantity and
/// left `key` alone: the file's range or map was chosen for the file's quantity (dam_break's
/// speed range [0, 3] painted its density frames solid), so it gives way to auto. An
/// override that names the file's own quantity changes nothing.
bool recoloured(const SceneReader& reader, std::string_view key) {
  const auto overridden = [&](std::string_view k) { return reader.where(k).starts_with("--set "); };
  if (!overridden("output.color") || overridden(key)) return false;
  const auto quantity = [](const toml::node* node) {
    const auto* text = node != nullptr ? node->as_string() : nullptr;
    return text != nullptr ? text->get() : OutputParams{}.color;
  };
  return quantity(reader.find("output.color")) != quantity(reader.find_in_file("output.color"));
}

/// `[min, max]` into the scene, refusing a width that vanishes against the values.
void read_fixed_range(const SceneReader& reader, OutputParams& output) {
  const auto range = reader.pair("output.color_range");
  output.has_color_range = true;
  output.color_min = (*range)[0];
  output.color_max = (*range)[1];
  // The colour bar's ticks step through the range: a width that vanishes against the
  // values (or is not a normal number) would make that step zero or denormal.
  const double width = output.color_max - output.color_min;
  const double scale = std::max(std::abs(output.color_min), std::abs(output.color_max));
  if (!(width >= DBL_MIN && std::isfinite(width) && width > 1e-9 * scale)) {
    reader.fail("output.color_range",
                "needs min < max with max - min > 1e-9 max(|min|, |max|), got [" +
                    number_text(output.color_min) + ", " + number_text(output.color_max) + "]");
  }
}

/// `{ centre = c }`: automatic, symmetric about c.
void read_symmetric_range(const SceneReader& reader, OutputParams& output,
                          const toml::table& table) {
  const toml::node* centre = table.get("centre");
  if (table.size() != 1 || centre == nullptr) {
    reader.fail("output.color_range", "a table must hold exactly one key, centre");
  }
  output.color_range_symmetric = true;
  output.color_centre = reader.number("output.color_range.centre", 0.0);
}

Key color_range_key() {
  Key key =
      base("output.color_range", KeyKind::pair, "unit of color",
           "colour range, fixed for the run (a --color or --set output.color naming another "
           "quantity than the file's, without it, makes it auto, as it does output.colormap): "
           "\"auto\" (1st..99th percentile of the first "
           "frame widened by 5 %, at least the flow's predicted variation: density rho0 "
           "M^2, M = U / c), [min, max], or { centre = c } (auto, symmetric about c; "
           "vorticity is always symmetric about 0)");
  key.default_text = "\"auto\"";
  key.rule = "\"auto\"; [min, max] with max - min > 1e-9 max(|min|, |max|); { centre = c }";
  key.read = [](const SceneReader& reader, Scene& scene, const Layout&) {
    const toml::node* node = reader.find("output.color_range");
    if (node == nullptr || recoloured(reader, "output.color_range")) return;
    OutputParams& output = scene.output;
    if (const auto* word = node->as_string()) {
      if (word->get() != "auto") {
        reader.fail(
            "output.color_range",
            "expected \"auto\", [min, max] or { centre = c }, got \"" + shown(word->get()) + "\"");
      }
      output.has_color_range = false;
      output.color_range_symmetric = false;
      return;
    }
    if (const auto* table = node->as_table()) return read_symmetric_range(reader, output, *table);
    read_fixed_range(reader, output);
  };
  key.write = [](const Scene& scene) -> std::optional<std::string> {
    const OutputParams& output = scene.output;
    if (output.has_color_range) return pair_text(output.color_min, output.color_max);
    if (output.color_range_symmetric) return "{ centre = " + toml_float(output.color_centre) + " }";
    return std::nullopt;  // auto
  };
  return key;
}

Key fps_key() {
  Key key = number(
      "output.fps", [](auto& s) -> auto& { return s.output.fps; }, Bound{0.0, max_fps, false, true},
      "1/time", "frames per unit of simulated time");
  key.rule += "; t_end * fps <= 1e7 frames";
  key.read = [](const SceneReader& reader, Scene& scene, const Layout&) {
    double& fps = scene.output.fps;
    fps = reader.number("output.fps", fps);
    check_bound(reader, "output.fps", Bound{0.0, max_fps, false, true}, fps);
    const double frames = scene.sim.time.t_end * fps;
    if (!(frames <= max_frames)) {
      // Blame the key the file sets: fps if it does, else t_end.
      const std::string_view blamed =
          reader.find("output.fps") != nullptr ? "output.fps" : "time.t_end";
      reader.fail(blamed, "t_end * fps = " + approx_text(frames) + " frames, more than the " +
                              approx_text(max_frames) + " a run may write");
    }
  };
  return key;
}

Key seed_key() {
  Key key = base("particles.seed", KeyKind::integer, "-",
                 "seed of the jitter; the same seed gives the same particles");
  key.default_text = std::to_string(LatticeParams{}.seed);
  key.rule = ">= 0";
  key.read = [](const SceneReader& reader, Scene& scene, const Layout&) {
    const std::int64_t seed =
        reader.integer("particles.seed", static_cast<std::int64_t>(scene.lattice.seed));
    if (seed < 0) reader.fail("particles.seed", "must be >= 0, got " + std::to_string(seed));
    scene.lattice.seed = static_cast<std::uint64_t>(seed);
  };
  key.write = [](const Scene& scene) { return std::to_string(scene.lattice.seed); };
  return key;
}

Key sides_key() {
  Key key = base("walls.sides", KeyKind::words, "-",
                 "walls along the box's edges x = 0, x = Lx, y = 0, y = Ly");
  key.default_text = "[]";
  key.rule = "each of " + alternatives(side_names) + " once, on a closed axis";
  key.after_layout = true;
  key.read = [](const SceneReader& reader, Scene& scene, const Layout&) {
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
  };
  key.write = [](const Scene& scene) {
    const WallLayout& walls = scene.walls;
    std::string sides;
    for (const auto& [name, on] :
         {std::pair{"left", walls.left}, std::pair{"right", walls.right},
          std::pair{"bottom", walls.bottom}, std::pair{"top", walls.top}}) {
      if (on) sides += std::string(sides.empty() ? "" : ", ") + toml_string(name);
    }
    return "[" + sides + "]";
  };
  return key;
}

Key segments_key() {
  Key key = base("walls.segments", KeyKind::segments, "length",
                 "straight walls [[x0, y0, x1, y1], ...], particles every ~spacing end to end");
  key.default_text = "[]";
  key.rule = "at most 1000; inside the box along closed axes";
  key.after_layout = true;
  key.read = [](const SceneReader& reader, Scene& scene, const Layout&) {
    scene.walls.segments = reader.segments("walls.segments");
  };
  key.write = [](const Scene& scene) {
    std::string segments;
    for (const WallSegment& g : scene.walls.segments) {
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
    return "[" + segments + "]";
  };
  return key;
}

/// The key of `path` in `keys`, to add to what a builder declared.
Key& at(std::vector<Key>& keys, std::string_view path) {
  return *std::find_if(keys.begin(), keys.end(), [&](const Key& key) { return key.path == path; });
}

/// p(rho0), the pressure of the fluid at rest: what the momentum equation subtracts by
/// default (docs/NUMERICS.md "Background pressure and the lattice": without it a resting
/// square lattice is unstable).
double pressure_at_rest(const Scene& scene, const Layout&) {
  const FluidParams& fluid = scene.sim.fluid;
  if (fluid.eos == EquationOfState::tait) return 0.0;  // (S-16): p(rho0) = 0
  return fluid.sound_speed * fluid.sound_speed * fluid.rest_density / fluid.gamma;  // (S-15)
}

// The keys of SimulationParams, in groups.

std::vector<Key> domain_and_fluid_keys() {
  std::vector<Key> keys{
      size_key(),
      boolean(
          "domain.periodic_x", [](auto& s) -> auto& { return s.sim.domain.periodic_x; },
          "minimum image and wrap-around along x; false: closed (walls keep the fluid in)"),
      boolean(
          "domain.periodic_y", [](auto& s) -> auto& { return s.sim.domain.periodic_y; },
          "the same along y"),
      core_number(
          "fluid.rest_density", [](auto& s) -> auto& { return s.sim.fluid.rest_density; },
          "fluid.rest_density", "mass/length^2", "rho0; the lattice mass gives it at every site"),
      choice(
          "fluid.eos", [](auto& s) -> auto& { return s.sim.fluid.eos; }, eos_choices, "fluid.eos",
          "(S-15) p = c^2 rho / gamma, or (S-16) p = p0 [(rho/rho0)^gamma - 1]"),
      core_number(
          "fluid.sound_speed", [](auto& s) -> auto& { return s.sim.fluid.sound_speed; },
          "fluid.sound_speed", "length/time", "c of (S-15), c0 of (S-16); also sets dt (S-25)"),
      core_number(
          "fluid.gamma", [](auto& s) -> auto& { return s.sim.fluid.gamma; }, "fluid.gamma", "-",
          "exponent gamma of (S-15)/(S-16); > 1 for tait"),
      choice(
          "fluid.density", [](auto& s) -> auto& { return s.sim.fluid.density; }, density_choices,
          "fluid.density", "(S-11) summation at every force evaluation, or (S-3) integrated"),
      derived_number(
          "fluid.background_pressure",
          [](auto& s) -> auto& { return s.sim.fluid.background_pressure; },
          "fluid.background_pressure", "mass/time^2",
          "pb, subtracted from p in the momentum equation only (docs/NUMERICS.md)",
          "p(rho0): c^2 rho0 / gamma (isothermal), 0 (tait)", "fluid.sound_speed",
          pressure_at_rest),
      gravity_key(),
      choice(
          "fluid.initial_density", [](auto& s) -> auto& { return s.sim.fluid.initial_density; },
          initial_density_choices, "fluid.initial_density",
          "where the continuity density starts (only with density = \"continuity\")"),
      choice(
          "fluid.density_diffusion", [](auto& s) -> auto& { return s.sim.fluid.diffusion.form; },
          diffusion_choices, "fluid.diffusion.form",
          "delta-SPH density diffusion in (S-3): Molteni & Colagrossi 2009, with Antuono et al. "
          "2010's gradient correction, or Fourtakas et al. 2019's hydrostatic form"),
      core_number(
          "fluid.diffusion_delta", [](auto& s) -> auto& { return s.sim.fluid.diffusion.delta; },
          "fluid.diffusion.delta", "-", "delta of the density diffusion (0.1 is usual)"),
      core_number(
          "fluid.viscosity.alpha", [](auto& s) -> auto& { return s.sim.fluid.viscosity.alpha; },
          "fluid.viscosity.alpha", "-", "(S-21) linear (bulk) coefficient; ~0.5 typical"),
      core_number(
          "fluid.viscosity.beta", [](auto& s) -> auto& { return s.sim.fluid.viscosity.beta; },
          "fluid.viscosity.beta", "-", "(S-21) quadratic coefficient; ~1.0 typical"),
      core_number(
          "fluid.viscosity.eta2", [](auto& s) -> auto& { return s.sim.fluid.viscosity.eta2; },
          "fluid.viscosity.eta2", "-", "eta^2 of mu_ij (S-21), in units of h^2"),
      core_number(
          "fluid.viscosity.nu", [](auto& s) -> auto& { return s.sim.fluid.viscosity.kinematic; },
          "fluid.viscosity.kinematic", "length^2/time",
          "kinematic viscosity nu of the laminar term (Morris, Fox & Zhu 1997), mu = rho nu; "
          "0 = off; also against no-slip generalised walls (free slip at (S-22) walls)"),
      core_number(
          "fluid.viscosity.nu_eta2",
          [](auto& s) -> auto& { return s.sim.fluid.viscosity.laminar_eta2; },
          "fluid.viscosity.laminar_eta2", "-",
          "singularity guard of the laminar term, r^2 + nu_eta2 h^2 (Morris et al. 1997: 0.01); "
          "it lowers the viscosity by ~1.6 % with 0.01, 0.17 % with 0.001 (Wendland C2)"),
  };
  // The core's rules that tie these to other keys (check_fields).
  at(keys, "fluid.gamma").rule += "; > 1 with tait";
  at(keys, "fluid.initial_density").rule +=
      "; not summation: only with continuity; expression: needs initial.density";
  at(keys, "fluid.density_diffusion").rule += "; not none: only with continuity";
  // (sph::kMaxSteps) the time step these bound must reach t_end in at most 1e12 steps.
  at(keys, "fluid.sound_speed").rule += "; t_end / (cfl h / c) <= 1e12";
  at(keys, "fluid.viscosity.nu").rule += "; t_end / (0.125 h^2 / nu) <= 1e12";
  return keys;
}

/// initial.density: the continuity density's start, an expression; written only where set.
Key initial_density_key() {
  Key key = expression(
      "initial.density", [](auto& s) -> auto& { return s.density; },
      "finite and > 0 at every particle; only with fluid.initial_density = \"expression\"",
      "mass/length^2",
      "rho(x, y) at t = 0 at each particle's position (continuity density), e.g. the density "
      "of a known pressure field; \"\" = none");
  key.write = [](const Scene& scene) -> std::optional<std::string> {
    if (scene.density.empty()) return std::nullopt;
    return toml_string(scene.density);
  };
  return key;
}

std::vector<Key> particle_keys() {
  Key h_over_dx = number(
      "particles.h_over_dx", [](auto& s) -> auto& { return s.lattice.h_over_dx; },
      Bound{0.5, 3.0, true, true}, "-", "smoothing length h = h_over_dx x fitted dx");
  h_over_dx.fields = {"smoothing_length"};
  return {
      choice(
          "particles.lattice", [](auto& s) -> auto& { return s.lattice.lattice; }, lattice_choices,
          "", "lattice type"),
      choice(
          "particles.kernel", [](auto& s) -> auto& { return s.sim.kernel; }, kernel_choices, "",
          "W: the cubic spline (METHOD.md), or Wendland C2 / C4 (no pairing at large h/dx)"),
      number(
          "particles.spacing", [](auto& s) -> auto& { return s.lattice.spacing; },
          Bound{0.0, inf, false, false}, "length",
          "nominal particle spacing dx, fitted to the box"),
      h_over_dx,
      expression(
          "particles.fill", [](auto& s) -> auto& { return s.fill; }, "selects >= 1 site", "-",
          "fluid where fill(x, y) != 0, tested at each unjittered site"),
      number(
          "particles.jitter", [](auto& s) -> auto& { return s.lattice.jitter; },
          Bound{0.0, 0.5, true, false}, "fraction of dx",
          "uniform random displacement of each coordinate, up to jitter dx"),
      seed_key(),
      expression(
          "initial.u", [](auto& s) -> auto& { return s.velocity_u; }, "finite at every site",
          "length/time", "x-velocity u(x, y) at each particle's position"),
      expression(
          "initial.v", [](auto& s) -> auto& { return s.velocity_v; }, "finite at every site",
          "length/time", "y-velocity v(x, y)"),
      initial_density_key(),
  };
}

/// walls.layers: an integer whose default follows from h/dx, filling walls.thickness.
Key layers_key() {
  Key key = base("walls.layers", KeyKind::integer, "-",
                 "generalised walls: layers of wall particles beyond each walled edge");
  key.default_text = "ceil(2h / step), the kernel support";
  key.default_in_words = true;
  key.rule = "1 .. 16, layers * step >= 2h";
  key.fields = {"walls.thickness"};
  key.after_layout = true;
  key.read = [](const SceneReader& reader, Scene& scene, const Layout& layout) {
    // The lattice's steps (the rows' may differ a little from the columns'): the layers
    // must cover the support 2h along both axes, and reach at most `thickness`.
    double step = layout.dx, reach = layout.dx;
    try {
      const LatticeLayout lattice = sph::lattice_layout(scene.sim.domain, scene.lattice);
      step = std::min(lattice.step_x, lattice.step_y);
      reach = std::max(lattice.step_x, lattice.step_y);
    } catch (const std::invalid_argument&) {
      // a bad spacing is reported at particles.spacing
    }
    const double needed = std::ceil(2.0 * layout.h / step * (1.0 - 1e-9));
    int layers = static_cast<int>(std::clamp(needed, 1.0, 16.0));
    if (reader.find("walls.layers") != nullptr) {
      layers = reader.small_integer("walls.layers", layers);
      if (layers < 1 || layers > 16) {
        reader.fail("walls.layers", "must lie in 1 .. 16, got " + std::to_string(layers));
      }
      if (layers < needed) {
        reader.fail("walls.layers",
                    std::to_string(layers) + " layers of dx = " + approx_text(step) +
                        " are too thin for the kernel: they reach " + approx_text(layers * step) +
                        " beyond the edge, less than its support 2h = " +
                        approx_text(2.0 * layout.h) + "; at least " + number_text(needed));
      }
    }
    scene.wall_layers = layers;
    scene.sim.walls.thickness = layers * reach;
  };
  key.write = [](const Scene& scene) { return std::to_string(scene.wall_layers); };
  return key;
}

Key free_slip_key() {
  Key key = base("walls.free_slip", KeyKind::words, "-",
                 "generalised walls: the sides without friction (the others are no-slip)");
  key.default_text = "[]";
  key.rule = "each of " + alternatives(side_names) + " once";
  key.read = [](const SceneReader& reader, Scene& scene, const Layout&) {
    for (const std::string& side : reader.words("walls.free_slip", side_names)) {
      const auto k = static_cast<std::size_t>(
          std::find(side_names.begin(), side_names.end(), side) - side_names.begin());
      scene.sim.walls.no_slip[k] = false;
    }
  };
  key.write = [](const Scene& scene) {
    std::string sides;
    for (std::size_t k = 0; k < side_names.size(); ++k) {
      if (scene.sim.walls.no_slip[k]) continue;
      sides += std::string(sides.empty() ? "" : ", ") + toml_string(side_names[k]);
    }
    return "[" + sides + "]";
  };
  return key;
}

std::vector<Key> wall_and_shifting_keys() {
  std::vector<Key> keys{
      choice(
          "walls.model", [](auto& s) -> auto& { return s.sim.walls.model; }, wall_model_choices, "",
          "(S-22) repulsive walls, or generalised ones (Adami, Hu & Adams 2012)"),
      sides_key(),
      segments_key(),
      layers_key(),
      free_slip_key(),
      number(
          "walls.left_speed", [](auto& s) -> auto& { return s.sim.walls.side_speed[0]; },
          Bound{-inf, inf, false, false}, "length/time",
          "generalised walls: the left wall's velocity along +y (it slides; its particles stay)"),
      number(
          "walls.right_speed", [](auto& s) -> auto& { return s.sim.walls.side_speed[1]; },
          Bound{-inf, inf, false, false}, "length/time",
          "generalised walls: the right wall's velocity along +y"),
      number(
          "walls.bottom_speed", [](auto& s) -> auto& { return s.sim.walls.side_speed[2]; },
          Bound{-inf, inf, false, false}, "length/time",
          "generalised walls: the bottom wall's velocity along +x"),
      number(
          "walls.top_speed", [](auto& s) -> auto& { return s.sim.walls.side_speed[3]; },
          Bound{-inf, inf, false, false}, "length/time",
          "generalised walls: the top wall's velocity along +x (a cavity's lid)"),
      expression(
          "walls.region", [](auto& s) -> auto& { return s.wall_region; }, "compiles like fill", "-",
          "a solid: wall particles on the outline of where it is != 0, no fluid inside"),
      derived_number(
          "walls.spacing", [](auto& s) -> auto& { return s.walls.spacing; }, "", "length",
          "distance between neighbouring wall particles", "dx / 2", "particles.spacing",
          [](const Scene&, const Layout& layout) { return 0.5 * layout.dx; }),
      derived_number(
          "walls.strength", [](auto& s) -> auto& { return s.sim.walls.strength; }, "walls.strength",
          "length^2/time^2", "D of (S-22), of the order of the largest speed^2",
          "0.05 sound_speed^2", "fluid.sound_speed",
          [](const Scene& scene, const Layout&) {
            const double c0 = scene.sim.fluid.sound_speed;
            return 0.05 * c0 * c0;
          }),
      derived_number(
          "walls.cutoff", [](auto& s) -> auto& { return s.sim.walls.cutoff; }, "walls.cutoff",
          "length", "r0 of (S-22); at most the kernel support 2h", "dx", "particles.spacing",
          [](const Scene&, const Layout& layout) { return layout.dx; }),
      number(
          "walls.p1", [](auto& s) -> auto& { return s.sim.walls.exponent_1; },
          Bound{-inf, inf, false, false}, "-", "the repulsive exponent p1 (Monaghan 1994: 12)"),
      core_number(
          "walls.p2", [](auto& s) -> auto& { return s.sim.walls.exponent_2; }, "walls.exponent_2",
          "-", "the attractive exponent p2 (Monaghan 1994: 4), < p1"),
      boolean(
          "walls.in_density", [](auto& s) -> auto& { return s.sim.walls.in_density; },
          "wall particles also join the fluid's density and pressure term"),
  };
  // The core ties these to others (check_fields): r0 <= 2h, p1 > p2, with walls.
  at(keys, "walls.cutoff").rule = "(0, 2h]";
  at(keys, "walls.p1").fields = {"walls.exponent_1"};
  at(keys, "walls.p1").rule = "> p2";
  // Each model's own keys are written (to_toml) only in a scene of that model: the other's
  // are refused when set (scene.cpp, check_wall_model).
  const auto only_for = [&](const auto& paths, bool generalised) {
    for (const std::string_view path : paths) {
      Key& key = at(keys, path);
      key.write = [write = key.write,
                   generalised](const Scene& scene) -> std::optional<std::string> {
        if (scene.sim.walls.generalised() != generalised) return std::nullopt;
        return write(scene);
      };
    }
  };
  only_for(repulsive_wall_keys, false);
  only_for(generalised_wall_keys, true);
  for (Key& key : keys)
    key.after_layout = true;
  return keys;
}

std::vector<Key> shifting_keys() {
  std::vector<Key> keys{
      core_number(
          "shifting.coefficient", [](auto& s) -> auto& { return s.sim.shifting.coefficient; },
          "shifting.coefficient", "-", "A; 0 = off (Sun et al. 2017: 4)"),
      core_number(
          "shifting.anti_clumping", [](auto& s) -> auto& { return s.sim.shifting.anti_clumping; },
          "shifting.anti_clumping", "-", "R, weight of the anti-clumping term (Sun et al.: 0.2)"),
      core_number(
          "shifting.anti_clumping_exponent",
          [](auto& s) -> auto& { return s.sim.shifting.anti_clumping_exponent; },
          "shifting.anti_clumping_exponent", "-", "n (Sun et al. 2017: 4)"),
      core_number(
          "shifting.max_shift", [](auto& s) -> auto& { return s.sim.shifting.max_shift; },
          "shifting.max_shift", "-", "cap on each particle's shift per step, in units of h"),
      boolean(
          "shifting.correct_velocity",
          [](auto& s) -> auto& { return s.sim.shifting.correct_velocity; },
          "add the Taylor correction (dr . grad) v (Lind et al. 2012)"),
  };
  for (Key& key : keys)
    key.after_layout = true;
  // The rule of check_combinations and check_lattice: shifting > 0 beside a repulsive wall
  // or a free surface is refused.
  at(keys, "shifting.coefficient").rule +=
      "; > 0 needs the fluid to fill the box, each closed edge a generalised wall";
  return keys;
}

std::vector<Key> time_keys() {
  std::vector<Key> keys{
      choice(
          "time.integrator", [](auto& s) -> auto& { return s.sim.time.integrator; },
          integrator_choices, "time.integrator",
          "(S-23a,b), (S-23c,d), (S-24a-f), or kick-drift-kick"),
      core_number(
          "time.cfl", [](auto& s) -> auto& { return s.sim.time.cfl; }, "time.cfl", "-",
          "Courant number C in dt = C h / c (S-25); the assignment: <= 0.25"),
      boolean(
          "time.adaptive", [](auto& s) -> auto& { return s.sim.time.adaptive; },
          "also bound every step by the force criterion (S-25)"),
      core_number(
          "time.force_factor", [](auto& s) -> auto& { return s.sim.time.force_factor; },
          "time.force_factor", "-", "the 0.25 of dt <= 0.25 min sqrt(h / |a|) (S-25)"),
      core_number(
          "time.t_end", [](auto& s) -> auto& { return s.sim.time.t_end; }, "time.t_end", "time",
          "simulated time to reach"),
      core_number(
          "time.max_density_deviation",
          [](auto& s) -> auto& { return s.sim.divergence.max_density_deviation; },
          "divergence.max_density_deviation", "-",
          "the run stops as diverged when a density leaves rho0 [1 - d, 1 + d]"),
  };
  // (sph::kMaxSteps, check_combinations) its step at the acceleration c^2 / h.
  at(keys, "time.force_factor").rule += "; with adaptive: t_end / (force_factor h / c) <= 1e12";
  return keys;
}

std::vector<Key> output_keys() {
  Key colormap = base("output.colormap", KeyKind::text, "-",
                      "colour map: auto (coolwarm about rho0 for density and about 0 for "
                      "vorticity, else viridis), viridis, cividis, inferno, magma, plasma, "
                      "coolwarm or RdBu");
  colormap.default_text = toml_string(OutputParams{}.colormap);
  colormap.rule = "non-empty";
  colormap.read = [](const SceneReader& reader, Scene& scene, const Layout&) {
    if (recoloured(reader, "output.colormap")) return;  // "auto"
    scene.output.colormap = reader.text("output.colormap", scene.output.colormap);
    if (scene.output.colormap.empty()) reader.fail("output.colormap", "must not be empty");
  };
  colormap.write = [](const Scene& scene) { return toml_string(scene.output.colormap); };
  // Written only where set, so that a scene without them reads back to the same text.
  Key units = word(
      "output.units", [](auto& s) -> auto& { return s.output.units; }, unit_names,
      "units on the time label and the colour bar: SI gives s, m/s, kg/m^3, Pa, 1/s");
  units.write = [](const Scene& scene) -> std::optional<std::string> {
    if (scene.output.units == "none") return std::nullopt;
    return toml_string(scene.output.units);
  };
  Key dye = expression(
      "output.dye", [](auto& s) -> auto& { return s.output.dye; }, "compiles; finite", "-",
      "dye(x, y) at t = 0, carried by each particle (--color dye), e.g. "
      "\"sin(8 * pi * y) > 0\" for stripes; \"\" = none");
  dye.write = [](const Scene& scene) -> std::optional<std::string> {
    if (scene.output.dye.empty()) return std::nullopt;
    return toml_string(scene.output.dye);
  };
  Key arrows = boolean(
      "output.arrows", [](auto& s) -> auto& { return s.output.arrows; },
      "velocity arrows over the frames, on a grid of about 24 cells across");
  arrows.write = [](const Scene& scene) -> std::optional<std::string> {
    if (!scene.output.arrows) return std::nullopt;
    return std::string("true");
  };
  return {
      integer(
          "output.csv_every", [](auto& s) -> auto& { return s.output.csv_every; }, 1, INT_MAX,
          false, ">= 1", "steps", "steps between rows of diagnostics.csv"),
      integer(
          "output.dump_every", [](auto& s) -> auto& { return s.output.dump_every; }, 0, INT_MAX,
          false, ">= 0", "steps", "steps between particle CSV dumps; 0 = first and final only"),
      fps_key(),
      derived_number(
          "output.playback", [](auto& s) -> auto& { return s.output.playback; }, "", "s/time",
          "seconds of video per unit of simulated time (the video plays at fps / playback)",
          "max(1, 3 / t_end)", "time.t_end",
          [](const Scene& s, const Layout&) { return std::max(1.0, 3.0 / s.sim.time.t_end); }),
      word(
          "output.color", [](auto& s) -> auto& { return s.output.color; }, color_names,
          "quantity mapped to colour"),
      word(
          "output.mode", [](auto& s) -> auto& { return s.output.mode; }, mode_names,
          "kernel-interpolated field image, or particle splats"),
      // Even sizes: H.264 with yuv420p needs them; 64 leaves room for the colour bar.
      integer(
          "output.width", [](auto& s) -> auto& { return s.output.width; }, 64, 8192, true,
          "even and in [64, 8192]", "pixels", "frame width"),
      integer(
          "output.height", [](auto& s) -> auto& { return s.output.height; }, 64, 8192, true,
          "even and in [64, 8192]", "pixels", "frame height"),
      color_range_key(),
      colormap,
      units,
      arrows,
      dye,
      boolean(
          "output.video", [](auto& s) -> auto& { return s.output.video; },
          "also encode the frames as a video"),
      video_name_key(),
  };
}

std::vector<Key> all_keys() {
  Key description = base("description", KeyKind::text, "-", "free text for run.json");
  description.default_text = "\"\"";
  description.rule = "at most 16384 bytes of UTF-8";
  description.read = [](const SceneReader& reader, Scene& scene, const Layout&) {
    scene.description = reader.text("description", "");
  };
  description.write = [](const Scene& scene) { return toml_string(scene.description); };
  std::vector<Key> keys{name_key(), description};
  for (auto&& group : {domain_and_fluid_keys(), particle_keys(), wall_and_shifting_keys(),
                       shifting_keys(), time_keys(), output_keys()}) {
    keys.insert(keys.end(), group.begin(), group.end());
  }
  return keys;
}

}  // namespace

const std::vector<Key>& keys() {
  static const std::vector<Key> table = all_keys();
  return table;
}

const Key* find_key(std::string_view path) {
  for (const Key& key : keys()) {
    if (key.path == path) return &key;
  }
  return nullptr;
}

bool is_group(std::string_view path) {
  return std::any_of(keys().begin(), keys().end(), [&](const Key& key) {
    return key.path.size() > path.size() && key.path.starts_with(path) &&
           key.path[path.size()] == '.';
  });
}

std::string children_text(std::string_view group) {
  std::vector<std::string> children;
  for (const Key& key : keys()) {
    std::string_view rest = key.path;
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

std::string_view key_of_field(std::string_view field) {
  for (const Key& key : keys()) {
    if (std::find(key.fields.begin(), key.fields.end(), field) != key.fields.end()) {
      return key.path;
    }
  }
  return {};
}

void read_keys(const SceneReader& reader, Scene& scene, const Layout& layout, bool after_layout) {
  for (const Key& key : keys()) {
    if (key.after_layout == after_layout) key.read(reader, scene, layout);
  }
}

void SceneReader::reject_unknown_keys() const {
  struct Problem {
    std::string key;
    toml::source_region region;
    std::string message;
  };
  std::vector<Problem> problems;
  const auto visit = [&](const auto& self, const toml::table& table,
                         const std::string& prefix) -> void {
    for (auto&& [name, node] : table) {
      // A segment that is not a bare key ("time.t_end", "", "a b") is shown quoted, as TOML
      // writes it: no key of the table is quoted, so it is unknown (find() reads segments
      // split at dots, and would never see it).
      const std::string segment = key_segment(name.str());
      const std::string path = prefix.empty() ? segment : prefix + "." + segment;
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
      const std::string what =
          node.is_table() ? "unknown group [" + shown(path) + "]" : "unknown key";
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

}  // namespace sph::scene::detail
