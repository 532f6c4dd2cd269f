#pragma once
/// \file Private to src/view: the JSON a page embeds. A run's columns are sampled every `stride`
/// logged ticks (and the last tick), each column the base64 of a little-endian array: Float64 for
/// time, pose (x, y, yaw) and the team's errors, so a pose drawn at a sample is the trace's to
/// the last bit; Float32 for the rest (display only).

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "view/run_reader.h"

namespace tocsim::view {

/// Which logged ticks a page keeps.
struct Sampling {
  std::size_t stride = 1;  ///< every stride-th logged tick, and the last
  std::size_t samples = 0;
  double sample_dt_s = 0;  ///< simulated time between two kept samples
};

/// The sampling for `fps` samples per simulated second (none: 60, raised so that a run keeps at
/// least 1000 samples when its trace has them), never finer than the trace.
Sampling ChooseSampling(const RunFolderData& run, std::optional<double> fps);

/// Bytes the run's columns take in the page at `sampling` (base64 included).
std::size_t EstimateRunBytes(const RunFolderData& run, const Sampling& sampling);

/// The run as the page reads it (see src/view/web/src/data.js): summary, robot, graph, formation
/// and the sampled columns. `label` names the run on a compare page.
nlohmann::json RunJson(const RunFolderData& run, const Sampling& sampling,
                       const std::string& label);

/// RFC 4648 base64 of `bytes`.
std::string Base64(std::string_view bytes);

}  // namespace tocsim::view
