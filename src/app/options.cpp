#include "app/options.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

namespace sph::app {

namespace {

const char* kUsageLines =
    R"(usage: sph-render SCENE.toml --out DIR [options]
       sph-render --resume DIR [--steps N] [--t-end T] [--threads N] [--fixed-threads]
                               [--checkpoint-every T] [--no-plot] [--quiet]
)";

const char* kDescription = R"(
Advances an SPH scene and writes, in DIR:
  diagnostics.csv         energy, momentum and density, one row per output step
  run.json                run summary (status, timings, drifts, the resolved scene)
  particles/              particle dumps (first and final state, and every --dump-every)
  frames/frame_NNNNNN.png frames at output.fps per unit of simulated time (unless --no-render)
  diagnostics.png         chart of the energy terms and the drifts (scripts/plot-diagnostics)
  NAME.mp4                with --video (scripts/make-video.sh, needs ffmpeg on PATH)
  checkpoint.bin          with --checkpoint-every, and when interrupted: the state to resume
  vtk/, particles.pvd     with --vtk-every: VTK PolyData for ParaView (docs/PARAVIEW.md)
  .sph-render.lock        held while a run uses DIR (a second run on DIR is refused)
)";

const char* kExitCodes =
    R"(exit codes: 0 completed, 2 bad input (or a checkpoint that cannot be resumed, or DIR in
            use by another run), 3 diverged, 4 output not writable (or disk full, or DIR not
            empty without --force), 130 interrupted (SIGINT), 143 terminated (SIGTERM);
            interrupted runs write DIR/checkpoint.bin first)";

/// The usage lines first, then what the run writes, the options and the exit codes.
class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_help(const CLI::App* app, std::string, CLI::AppFormatMode mode) const override {
    return std::string(kUsageLines) + kDescription + make_groups(app, mode) + "\n" +
           make_footer(app);
  }
};

/// The parser's table: one row per option, with its help. Values are kept as text and
/// converted below, so that every bad value gets the same kind of message.
struct Table {
  CLI::App app{"", "sph-render"};
  std::map<const CLI::Option*, std::string> fixed;  ///< options --resume refuses -> name
  std::vector<std::string> scenes;                  ///< the positional arguments
  std::map<std::string, std::string> values;        ///< "--out" -> "DIR": options with a value
};

/// "--out: expected DIR, got an empty value".
UsageError empty_value(const std::string& option, const std::string& type) {
  return UsageError(option + ": expected " + type + ", got an empty value (see --help)");
}

CLI::Option* value(Table& t, const std::string& names, const std::string& type,
                   const std::string& help, bool fixed) {
  CLI::Option* o = t.app.add_option(names, help)
                       ->type_name(type)
                       ->expected(1)
                       ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  if (fixed) t.fixed[o] = o->get_name(false, false);
  for (const std::string& name : o->get_lnames())
    t.values["--" + name] = type;
  return o;
}

CLI::Option* flag(Table& t, const std::string& names, const std::string& help, bool fixed) {
  CLI::Option* o = t.app.add_flag(names, help);
  if (fixed) t.fixed[o] = o->get_name(false, false);
  return o;
}

void declare_options(Table& t) {
  t.app.formatter(std::make_shared<HelpFormatter>());
  t.app.allow_extras();
  t.app.set_help_flag("-h,--help", "this text");
  t.app.get_formatter()->column_width(22);
  t.app.add_option("scene", t.scenes, "the scene file (TOML, see docs/SCENES.md)");
  value(t, "-o,--out", "DIR", "output folder (required); it must not exist or be empty", true);
  flag(t, "--force",
       "reuse a non-empty DIR, replacing the files a run writes there\n"
       "(refused, like any run, while another run holds DIR)",
       true);
  value(t, "--set", "KEY=VALUE",
        "override a scene key, e.g. --set time.integrator=euler\n"
        "--set fluid.viscosity.alpha=0.5 (repeatable; see docs/SCENES.md)",
        true);
  value(t, "--steps", "N", "stop after N steps (also stops at time.t_end)", false);
  value(t, "--t-end", "T", "simulated time to reach (same as --set time.t_end=T)", false);
  value(t, "--threads", "N",
        "OpenMP threads, 1 to 1024 (default: all cores, at most one per 1024\n"
        "particles; more than the machine's cores are capped to the cores);\n"
        "results are bit-identical for any N",
        false);
  flag(t, "--fixed-threads",
       "run every step on all the threads; by default a run on more than\n"
       "one tries one thread fewer now and then and keeps the faster count\n"
       "(another process busy on a core), bit-identical either way",
       false);
  value(t, "--dump-every", "K", "particle dump every K steps (same as --set output.dump_every=K)",
        true);
  flag(t, "--no-render", "write no frames (the CSV, dumps and run.json only)", true);
  value(t, "--color", "Q",
        "colour frames by density | speed | pressure | vorticity | dye | id\n(output.color)", true);
  value(t, "--color-range", "LO,HI",
        "colour range LO,HI or auto (output.color_range; default auto:\nfrom the first frame)",
        true);
  value(t, "--mode", "M", "field | particles (output.mode)", true);
  flag(t, "--video",
       "encode the frames to DIR/NAME.mp4 at the end (output.video; needs\n"
       "ffmpeg on PATH, checked before the run starts)",
       true);
  value(t, "--playback", "S",
        "seconds of video per unit of simulated time (output.playback;\n"
        "default max(1, 3 / t_end), so a video lasts at least 3 s)",
        true);
  flag(t, "--no-plot", "do not write diagnostics.png", false);
  flag(t, "-q,--quiet", "no progress line and no summary (nor the helpers' output)", false);
  value(t, "--checkpoint-every", "T",
        "write DIR/checkpoint.bin every T of simulated time (atomically)", false);
  value(t, "--resume", "DIR",
        "continue the run in DIR from DIR/checkpoint.bin: the CSV, dumps and\n"
        "frames go on where it left off and the result is bit-identical to a run\n"
        "never interrupted; only the options in the second usage line apply",
        false);
  value(t, "--vtk-every", "K",
        "write DIR/vtk/particles_NNNNNN.vtp every K steps (and the first and\n"
        "final state), listed with their times in DIR/particles.pvd",
        true);
  flag(t, "--version", "version", false);
  t.app.footer(kExitCodes);
}

long long parse_integer(const std::string& option, const std::string& text, long long min,
                        long long max) {
  char* end = nullptr;
  errno = 0;
  const long long number = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || number < min || number > max) {
    const std::string range = max == kMaxThreads
                                  ? "from " + std::to_string(min) + " to " + std::to_string(max)
                                  : ">= " + std::to_string(min);
    throw UsageError(option + ": expected an integer " + range + ", got '" + text + "'");
  }
  return number;
}

double parse_positive(const std::string& option, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double number = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !(number > 0.0) || !std::isfinite(number)) {
    throw UsageError(option + ": expected a positive number, got '" + text + "'");
  }
  return number;
}

constexpr long long kNoMax = 0x7fffffffffffffffLL;

/// The TOML value of --color-range: "auto" as it is, "LO,HI" as [LO, HI] (the scene's
/// checks then apply); anything else is a usage error.
std::string color_range_value(const std::string& text) {
  if (text == "auto") return "\"auto\"";
  const auto comma = text.find(',');
  auto number = [&](const std::string& part) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || errno != 0 || !std::isfinite(v)) {
      throw UsageError("--color-range: expected LO,HI (two numbers) or auto, got '" + text + "'");
    }
    return part;
  };
  if (comma == std::string::npos) number("");
  return "[" + number(text.substr(0, comma)) + ", " + number(text.substr(comma + 1)) + "]";
}

/// One option occurrence, in command-line order, applied to `o`.
void apply(Options& o, const std::string& name, const std::string& text) {
  if (name == "--out") {
    o.out = text;
  } else if (name == "--resume") {
    o.out = text;
    o.resume = true;
  } else if (name == "--checkpoint-every") {
    o.checkpoint_every = parse_positive(name, text);
  } else if (name == "--vtk-every") {
    o.vtk_every = parse_integer(name, text, 1, kNoMax);
  } else if (name == "--force") {
    o.force = true;
  } else if (name == "--set") {
    o.overrides.push_back(text);
  } else if (name == "--steps") {
    o.steps = parse_integer(name, text, 0, kNoMax);
  } else if (name == "--t-end") {
    o.overrides.push_back("time.t_end=" + text);
  } else if (name == "--threads") {
    o.threads = static_cast<int>(parse_integer(name, text, 1, kMaxThreads));
  } else if (name == "--fixed-threads") {
    o.fixed_threads = true;
  } else if (name == "--dump-every") {
    o.overrides.push_back("output.dump_every=" + text);
  } else if (name == "--no-render") {
    o.render = false;
  } else if (name == "--color") {
    o.overrides.push_back("output.color=" + text);
  } else if (name == "--color-range") {
    o.overrides.push_back("output.color_range=" + color_range_value(text));
  } else if (name == "--mode") {
    o.overrides.push_back("output.mode=" + text);
  } else if (name == "--video") {
    o.overrides.push_back("output.video=true");
  } else if (name == "--playback") {
    o.overrides.push_back("output.playback=" + text);
  } else if (name == "--no-plot") {
    o.plot = false;
  } else if (name == "--quiet") {
    o.quiet = true;
  } else if (name == "--version") {
    o.action = Options::Action::version;
  }
}

/// What CLI11 left over: an unknown option (with the nearest known one), or a scene file.
void check_extras(const std::vector<std::string>& extras) {
  for (const std::string& a : extras) {
    if (a.size() > 1 && a[0] == '-') {
      const std::string option = a.substr(0, a.find('='));
      const std::string nearest = nearest_option(option);
      throw UsageError("unknown option '" + option + "'" +
                       (nearest.empty() ? "" : " (did you mean " + nearest + "?)") +
                       " (see --help)");
    }
  }
}

void check_combination(Options& o, const Table& t, const std::vector<std::string>& scenes,
                       const std::vector<CLI::Option*>& order) {
  if (scenes.size() > 1) {
    throw UsageError("more than one scene file: '" + scenes[0] + "' and '" + scenes[1] + "'");
  }
  if (!scenes.empty()) o.scene_file = scenes[0];
  if (o.resume) {
    // The run goes on as it was: its scene and settings are the checkpoint's.
    std::string first = scenes.empty() ? "" : "a scene file";
    for (const CLI::Option* opt : order) {
      const auto fixed = t.fixed.find(opt);
      if (fixed != t.fixed.end()) {
        first = fixed->second;
        break;
      }
    }
    if (!first.empty()) {
      throw UsageError("--resume continues the run as it was set up: " + first +
                       " cannot be given with it (see --help)");
    }
    return;
  }
  if (o.scene_file.empty()) throw UsageError("no scene file given (see --help)");
  if (o.out.empty()) throw UsageError("--out DIR is required (see --help)");
}

}  // namespace

std::string help_text() {
  Table t;
  declare_options(t);
  return t.app.help();
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string nearest_option(const std::string& unknown) {
  Table t;
  declare_options(t);
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, unknown.size() / 3) + 1;
  for (const CLI::Option* opt : t.app.get_options()) {
    for (const std::string& name : opt->get_lnames()) {
      const std::size_t d = edit_distance(unknown, "--" + name);
      if (d < best_distance) {
        best_distance = d;
        best = "--" + name;
      }
    }
  }
  return best;
}

Options parse_options(const std::vector<std::string>& args) {
  Table t;
  declare_options(t);
  // An empty value is refused before CLI11 sees it: given "--out=", it takes the next
  // argument for the value (`--out= -q` made a run folder named "-q").
  for (const std::string& arg : args) {
    if (arg == "--") break;
    const auto equals = arg.find('=');
    if (!arg.starts_with("--") || equals == std::string::npos || equals + 1 != arg.size()) continue;
    const auto option = t.values.find(arg.substr(0, equals));
    if (option != t.values.end()) throw empty_value(option->first, option->second);
  }
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 pops from the back
  Options o;
  try {
    t.app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    o.action = Options::Action::help;
    return o;
  } catch (const CLI::ParseError& e) {
    throw UsageError(std::string(e.what()) + " (see --help)");
  }
  check_extras(t.app.remaining());
  // Each occurrence in command-line order, so that a later --set or --color wins.
  std::map<const CLI::Option*, std::size_t> taken;
  const std::vector<CLI::Option*>& order = t.app.parse_order();
  for (const CLI::Option* opt : order) {
    if (opt->get_positional()) continue;
    const std::size_t k = taken[opt]++;
    const auto& results = opt->results();
    const std::string name = "--" + opt->get_lnames().front();
    const std::string text = k < results.size() ? results[k] : std::string();
    // `--out ""`: a value that is no value.
    if (const auto value = t.values.find(name); value != t.values.end() && text.empty()) {
      throw empty_value(name, value->second);
    }
    apply(o, name, text);
  }
  const std::vector<std::string>& scenes = t.scenes;
  if (o.action == Options::Action::version) return o;
  check_combination(o, t, scenes, order);
  return o;
}

}  // namespace sph::app
