#include "io/world_random.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "core/text.h"

namespace tocsim::io {
namespace {

constexpr std::string_view kNames[] = {"uniform", "normal"};
// the stream's seed is the run's seed mixed with this, so it is not the noise generator's seed
constexpr std::uint64_t kStreamSalt = 0x9d2c5680a7b3e1f5ULL;
constexpr int kMaxTries = 1000000;

int Line(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// a finite number at `node`, or bad input
core::Result<double> Finite(const YAML::Node& node, const std::string& key,
                            const std::string& file) {
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
    return core::BadInput(file, Line(node), key,
                          "expected a finite number, got '" +
                              (node.IsScalar() ? node.Scalar() : std::string("a list or map")) +
                              "'");
  }
  return v;
}

core::Result<Distribution> ReadUniform(const YAML::Node& node, const std::string& key,
                                       const std::string& file) {
  if (!node.IsSequence() || node.size() != 2) {
    return core::BadInput(file, Line(node), key, "expected [lo, hi]");
  }
  auto lo = Finite(node[0], key + "[0]", file);
  if (!lo) return lo.error();
  auto hi = Finite(node[1], key + "[1]", file);
  if (!hi) return hi.error();
  if (*lo > *hi) {
    return core::BadInput(file, Line(node), key,
                          "lo " + Number(*lo) + " is above hi " + Number(*hi));
  }
  Distribution d;
  d.lo = *lo;
  d.hi = *hi;
  return d;
}

core::Result<Distribution> ReadNormal(const YAML::Node& node, const std::string& key,
                                      const std::string& file) {
  if (!node.IsMap()) return core::BadInput(file, Line(node), key, "expected {mean, std, lo, hi}");
  const std::vector<std::string> allowed = {"mean", "std", "lo", "hi"};
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string name = it->first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      return core::BadInput(
          file, Line(it->first), key + "." + name,
          "unknown key" + core::DidYouMean(name, allowed) + "; a normal has mean, std, lo, hi");
    }
  }
  Distribution d;
  d.kind = Distribution::Kind::kNormal;
  d.lo = -std::numeric_limits<double>::infinity();
  d.hi = std::numeric_limits<double>::infinity();
  for (const auto& [name, out] : {std::pair<const char*, double*>{"mean", &d.mean},
                                  {"std", &d.std},
                                  {"lo", &d.lo},
                                  {"hi", &d.hi}}) {
    const YAML::Node v = node[name];
    if (!v) {
      if (std::string_view(name) == "mean" || std::string_view(name) == "std") {
        return core::BadInput(file, Line(node), key + "." + name, "missing required key");
      }
      continue;
    }
    auto x = Finite(v, key + "." + name, file);
    if (!x) return x.error();
    *out = *x;
  }
  if (d.std < 0.0) {
    return core::BadInput(file, Line(node["std"]), key + ".std",
                          "must not be negative, got " + Number(d.std));
  }
  if (d.lo > d.hi) {
    return core::BadInput(file, Line(node["lo"]), key,
                          "lo " + Number(d.lo) + " is above hi " + Number(d.hi));
  }
  if (d.std == 0.0 && !(d.mean >= d.lo && d.mean <= d.hi)) {
    return core::BadInput(file, Line(node), key, "std 0 and the mean is outside [lo, hi]");
  }
  return d;
}

}  // namespace

std::string Distribution::Text() const {
  if (kind == Kind::kUniform) return "uniform [" + Number(lo) + ", " + Number(hi) + "]";
  std::string out = "normal(" + Number(mean) + ", " + Number(std) + ")";
  if (std::isfinite(lo) || std::isfinite(hi)) {
    out += " in [" + Number(lo) + ", " + Number(hi) + "]";
  }
  return out;
}

bool IsDistribution(const YAML::Node& node) { return node.IsMap() && node.size() == 1; }

core::Result<Distribution> ReadDistribution(const YAML::Node& node, const std::string& key,
                                            const std::string& file) {
  if (!IsDistribution(node)) {
    return core::BadInput(file, Line(node), key,
                          "expected a number or one distribution: {uniform: [lo, hi]} or "
                          "{normal: {mean, std, lo, hi}}");
  }
  const std::string name = node.begin()->first.Scalar();
  const YAML::Node body = node.begin()->second;
  if (name == kNames[0]) return ReadUniform(body, key + ".uniform", file);
  if (name == kNames[1]) return ReadNormal(body, key + ".normal", file);
  const std::vector<std::string> names(std::begin(kNames), std::end(kNames));
  return core::BadInput(file, Line(node.begin()->first), key,
                        "unknown distribution '" + name + "'" + core::DidYouMean(name, names) +
                            "; distributions: uniform, normal");
}

Draws::Draws(std::uint64_t seed) : state_(seed ^ kStreamSalt) {}

double Draws::Unit() {
  // SplitMix64 (Steele, Lea, Flood 2014)
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

double Draws::Draw(const Distribution& d, bool* failed) {
  if (d.kind == Distribution::Kind::kUniform) return d.lo + (d.hi - d.lo) * Unit();
  if (d.std == 0.0) return d.mean;
  for (int k = 0; k < kMaxTries; ++k) {
    // Box-Muller, one of the pair: u1 in (0, 1] keeps the log finite
    const double u1 = 1.0 - Unit(), u2 = Unit();
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    const double x = d.mean + d.std * z;
    if (x >= d.lo && x <= d.hi) return x;
  }
  *failed = true;
  return d.mean;
}

}  // namespace tocsim::io
