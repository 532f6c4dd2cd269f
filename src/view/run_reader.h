#pragma once
/// \file Private to src/view: a run folder read and checked for the page (summary.json,
/// trace.csv, the robot's URDF), through the readers of src/io.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/diagnostic.h"
#include "io/trace_reader.h"
#include "model/robot_description.h"

namespace tocsim::view {

/// A run folder whose files agree with each other; read-only once loaded.
struct RunFolderData {
  std::filesystem::path dir;
  nlohmann::json summary;  ///< summary.json as written, embedded in the page whole
  model::RobotDescription robot;
  io::CsvTable trace;
  int n_robots = 0;
  std::size_t ticks = 0;  ///< logged ticks (trace rows / n_robots)
  double tau_max_Nm = 0;
  /// the reference wheel speeds in force from each segment's start (t, wR, wL), first at t = 0
  std::vector<std::array<double, 3>> schedule;
  std::vector<std::array<int, 2>> edges;       ///< graph edges {i, j}, each linked pair once
  std::vector<int> pinned;                     ///< robots that hear the reference
  bool formation = false;                      ///< summary.json has a formation block
  double formation_tol_m = 0;                  ///< its settle band on F(t)
  std::vector<std::array<double, 2>> offsets;  ///< each robot's slot offset [forward, left] (m)
  /// each robot's r_i / r when the wheels differ (summary.json's wheel_radius_scale), else empty
  std::vector<double> speed_scale;

  /// Simulated time of logged tick k.
  double t(std::size_t k) const { return trace.column("t")[k * n_robots]; }
  /// The reference wheel speeds (right, left) in force at time t_s.
  std::array<double, 2> ReferenceAt(double t_s) const;
};

/// Reads `dir` (summary.json, trace.csv and the URDF the summary names). Bad input naming the
/// file, the line or key and what is wrong when a file is missing, malformed or truncated, or
/// when the files disagree (robot count, tick layout, formation columns, the run's length).
core::Result<RunFolderData> ReadRunFolder(const std::filesystem::path& dir);

}  // namespace tocsim::view
