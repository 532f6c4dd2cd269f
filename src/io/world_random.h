#pragma once
/// \file Values drawn at random in a world file (README, "Values drawn at random"): a randomisable
/// key may be given as `{uniform: [lo, hi]}` or `{normal: {mean: m, std: s, lo: a, hi: b}}` (lo,
/// hi optional: a normal cut to [lo, hi] by rejection) instead of a number. The draws come from a
/// stream of the run's seed (noise.seed) separate from the noise's, in reading order, once per
/// run; the run folder's world.yaml holds the drawn values.

#include <cstdint>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

#include "core/diagnostic.h"

namespace tocsim::io {

struct Distribution {
  enum class Kind { kUniform, kNormal };
  Kind kind = Kind::kUniform;
  double lo = 0.0, hi = 0.0;     ///< uniform: the range; normal: the bounds (+-inf when absent)
  double mean = 0.0, std = 0.0;  ///< normal only
  /// As sweep.md and summary.json say it: "uniform [0, 0.2]", "normal(0, 0.1) in [-1, 1]".
  std::string Text() const;
};

/// Whether `node` is written as a distribution (a map with one key, a distribution's name), not as
/// a plain value.
bool IsDistribution(const YAML::Node& node);

/// Reads a distribution at `key` (`file`:line in errors): an unknown distribution, lo > hi, a
/// negative std, a missing or non-finite number are bad input.
core::Result<Distribution> ReadDistribution(const YAML::Node& node, const std::string& key,
                                            const std::string& file);

/// The world's stream of draws: SplitMix64 from the seed (a generator of its own: the noise's
/// std::mt19937_64 is not touched, so a world without random keys runs as before), portable
/// arithmetic for the uniform and Box-Muller for the normal.
class Draws {
 public:
  explicit Draws(std::uint64_t seed);
  /// One value of `d`; a normal whose bounds hold too little of it (no value inside in 10^6
  /// tries) sets *failed.
  double Draw(const Distribution& d, bool* failed);
  /// A uniform number in [0, 1) with 53 random bits.
  double Unit();

 private:
  std::uint64_t state_;
};

}  // namespace tocsim::io
