#pragma once
/// \file diagnostics_csv.hpp
/// DIR/diagnostics.csv: one row per output step, written through to the file as it comes
/// (no user-space buffer), so a run that stops early keeps every row up to its last good
/// step, and a write that fails (disk full) leaves only complete rows.

#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "sph/diagnostics.hpp"

namespace sph::io {

class DiagnosticsCsv {
 public:
  /// The exact leading columns, in order.
  static constexpr const char* kHeader =
      "step,time,dt,kinetic_energy,internal_energy,dissipated_energy,total_energy,momentum_x,"
      "momentum_y,density_min,density_max,density_mean,max_speed,dt_force_violations";
  /// The columns after them: the potentials of the wall force (S-22) and of gravity, both
  /// part of total_energy (0 in a scene without walls or gravity).
  static constexpr const char* kTrailingColumns = "wall_energy,gravity_energy";
  /// The longest row write() makes [bytes], newline included.
  static constexpr std::size_t kMaxRowBytes = 512;

  /// Creates the file (it must not exist) and writes the header. Throws IoError.
  explicit DiagnosticsCsv(const std::filesystem::path& path);
  /// Continues the CSV of an interrupted run: keeps the header and the first `keep_rows`
  /// rows, the last of which must be step `last_step`, and drops any rows after them.
  /// Throws InputError (nothing changed) when the file does not match, IoError when it
  /// cannot be read or truncated.
  DiagnosticsCsv(const std::filesystem::path& path, std::int64_t keep_rows, std::int64_t last_step);
  ~DiagnosticsCsv();
  DiagnosticsCsv(const DiagnosticsCsv&) = delete;
  DiagnosticsCsv& operator=(const DiagnosticsCsv&) = delete;

  /// Appends one row (17 significant digits, so values read back exactly). Throws IoError
  /// (the reason from errno) after cutting a partially written row.
  void write(const Diagnostics& row);
  /// Data rows in the file (the header not counted).
  std::int64_t rows() const { return rows_; }

 private:
  void append(const std::string& text);

  std::filesystem::path path_;
  int fd_ = -1;
  off_t bytes_ = 0;  ///< length of the complete rows
  std::int64_t rows_ = 0;
};

}  // namespace sph::io
