#include "app/sph_render.hpp"

#include <cstdio>
#include <exception>

#include "app/options.hpp"
#include "app/run.hpp"
#include "io/io_error.hpp"
#include "scene/scene.hpp"

namespace sph::app {

namespace {

int fail(int exit_code, const char* prefix, const char* what) {
  std::fprintf(stderr, "sph-render: %s%s\n", prefix, what);
  return exit_code;
}

int parse_and_run(const std::vector<std::string>& args) {
  const Options options = parse_options(args);
  if (options.action == Options::Action::help) {
    std::fputs(help_text().c_str(), stdout);
    return kExitOk;
  }
  if (options.action == Options::Action::version) {
    std::printf("sph-render %s\n", SPH_VERSION);
    return kExitOk;
  }
  Run run(options);
  return run.execute();
}

}  // namespace

int sph_render(const std::vector<std::string>& args) {
  try {
    return parse_and_run(args);
  } catch (const UsageError& e) {
    return fail(kExitBadInput, "", e.what());
  } catch (const sph::scene::SceneError& e) {
    return fail(kExitBadInput, "", e.what());
  } catch (const sph::io::InputError& e) {
    return fail(kExitBadInput, "", e.what());
  } catch (const sph::io::IoError& e) {
    return fail(kExitOutput, "", e.what());
  } catch (const std::exception& e) {
    return fail(kExitOutput, "error: ", e.what());
  }
}

int sph_render(int argc, char** argv) {
  return sph_render(std::vector<std::string>(argv + (argc > 0 ? 1 : 0), argv + argc));
}

}  // namespace sph::app
