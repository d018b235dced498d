#pragma once
/// \file vtk.hpp
/// VTK XML output for ParaView and friends (docs/PARAVIEW.md): one PolyData file per output
/// step, DIR/vtk/particles_NNNNNN.vtp (NNNNNN = step), and the collection DIR/particles.pvd
/// that lists them with their simulated times.
///
/// Each .vtp holds every particle (fluid and wall) in the order of its permanent id: the
/// points (x, y, 0), one vertex cell per point (so ParaView draws them as they are), and the
/// point data velocity (vx, vy, 0), density, pressure, kind (0 fluid, 1 wall) and id (as
/// sph::kParticleFields says, in its order). The
/// arrays are binary appended data, raw encoding, each block preceded by its byte count as
/// a UInt64 (header_type="UInt64"), in the machine's byte order as byte_order says.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sph/particles.hpp"

namespace sph::io {

/// One file of the collection.
struct VtkStep {
  std::int64_t step = 0;
  double time = 0.0;  ///< [time]
};

/// The .vtp of `step` under the run folder `dir`, and its name relative to `dir`.
std::filesystem::path vtk_path(const std::filesystem::path& dir, std::int64_t step);
std::string vtk_relative_name(std::int64_t step);

/// The .vtp text (XML header and appended binary block) of the particles at `time`.
std::string encode_vtp(const Particles& particles, double time);

/// The .pvd collection text listing `steps`.
std::string encode_pvd(const std::vector<VtkStep>& steps);

/// The run's VTK series: write() adds a .vtp and rewrites particles.pvd (both atomically,
/// so ParaView never reads a half-written file). Throws IoError.
class VtkSeries {
 public:
  explicit VtkSeries(std::filesystem::path dir, std::vector<VtkStep> steps = {});
  void write(const Particles& particles, std::int64_t step, double time);
  /// Rewrites particles.pvd from steps() (after a resume dropped later steps).
  void write_collection() const;
  const std::vector<VtkStep>& steps() const { return steps_; }

 private:
  std::filesystem::path dir_;
  std::vector<VtkStep> steps_;
};

}  // namespace sph::io
