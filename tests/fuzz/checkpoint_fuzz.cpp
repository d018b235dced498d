// libFuzzer target for checkpoint loading (scripts/fuzz.sh), the path of sph-render --resume.
//
// The input is a checkpoint file's bytes, whose header's payload size and checksum the harness
// recomputes (as a crafted file would have them), so that mutations reach the validation of
// the fields rather than the checksum. What must hold for any input:
//   - decode_checkpoint either returns a checkpoint or throws InputError: nothing else
//     escapes, nothing crashes, leaks or reads out of bounds (AddressSanitizer, UBSan);
//   - an accepted checkpoint whose scene parses (SceneError otherwise) either builds a
//     Simulation or is refused with std::invalid_argument, and a Simulation built from it
//     takes two steps without a crash (diverging is allowed).
// States of more than 4096 particles, or grids of more than 2^20 cells, are not stepped, so
// that every input is quick.
//
// Built with -fsanitize=fuzzer by SPH_BUILD_FUZZ; without it,
// checkpoint_fuzz_regressions_test calls LLVMFuzzerTestOneInput on the inputs in
// tests/fuzz-regressions/checkpoint/.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "io/checkpoint.hpp"
#include "io/io_error.hpp"
#include "scene/scene.hpp"
#include "sph/simulation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1 << 20)) return -1;  // keep inputs short; -1: not added to the corpus
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= sph::io::kCheckpointHeaderSize) {
    const std::string_view payload = std::string_view(bytes).substr(sph::io::kCheckpointHeaderSize);
    const std::uint64_t payload_size = payload.size(), checksum = sph::io::fnv1a64(payload);
    std::memcpy(bytes.data() + 16, &payload_size, sizeof payload_size);
    std::memcpy(bytes.data() + 24, &checksum, sizeof checksum);
  }
  sph::io::Checkpoint checkpoint;
  try {
    checkpoint = sph::io::decode_checkpoint(bytes, "fuzz.bin");
  } catch (const sph::io::InputError&) {
    return 0;  // refused with a message: the expected outcome for most inputs
  }
  if (checkpoint.state.particles.size() > 4096) return 0;
  sph::scene::Scene scene;
  try {
    scene = sph::scene::parse_scene(checkpoint.scene_toml, "fuzz.bin");
  } catch (const sph::scene::SceneError&) {
    return 0;
  }
  scene.sim.smoothing_length = checkpoint.smoothing_length;  // as a resume does
  // Grids of cells of about h: more than 2^20 cells would only test the allocator.
  const double h = scene.sim.smoothing_length;
  if (!(scene.sim.domain.width / h * (scene.sim.domain.height / h) <= double(1 << 20))) return 0;
  scene.sim.threads = 1;
  try {
    sph::Simulation simulation(scene.sim, std::move(checkpoint.state));
    for (int k = 0; k < 2 && simulation.step() == sph::StepStatus::ok; ++k) {
    }
  } catch (const std::invalid_argument&) {
    return 0;
  }
  return 0;
}
