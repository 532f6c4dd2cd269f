// Values drawn at random in a world file: the draws are reproducible from the seed, follow their
// distributions (Kolmogorov-Smirnov against the exact CDFs), and bad distributions are refused
// with the file and line.
#include "io/world_random.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "io/world_reader.h"

namespace tocsim::io {
namespace {

// a three-robot world whose robots block is `robots` (line 7 on)
std::string World(const std::string& robots, const std::string& extra = "") {
  return "name: t\n"                          // line 1
         "robot: robot.urdf\n"                // line 2
         "tau_max: 0.5\n"                     // line 3
         "duration: 1.0\n"                    // line 4
         "dt: 0.001\n"                        // line 5
         "reference: {v: 0.3, omega: 0.2}\n"  // line 6
         "robots:\n" +                        // line 7
         robots +
         extra;
}

const std::string kList =
    "  - {x: 0, y: 0, v: {uniform: [0, 0.2]}}\n"                              // line 8
    "  - {x: {normal: {mean: 1, std: 0.1}}, y: 0, v: {uniform: [0, 0.2]}}\n"  // line 9
    "  - {x: 2, y: 0, yaw: {normal: {mean: 0, std: 1, lo: -0.5, hi: 0.5}}}\n";

// the largest distance between the empirical CDF of `x` and `cdf`
template <typename Cdf>
double KsStatistic(std::vector<double> x, Cdf cdf) {
  std::sort(x.begin(), x.end());
  double d = 0.0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = cdf(x[i]);
    d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  return d;
}

// the KS critical value at the 0.1 % level for n samples (asymptotic: 1.95 / sqrt(n))
double KsCritical(std::size_t n) { return 1.95 / std::sqrt(static_cast<double>(n)); }

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

TEST(Draws, TheSameSeedDrawsTheSameValuesAndAnotherSeedOthers) {
  Draws a(7), b(7), c(8);
  int differ = 0;
  for (int k = 0; k < 1000; ++k) {
    const double x = a.Unit();
    EXPECT_EQ(x, b.Unit());
    differ += x != c.Unit();
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
  }
  EXPECT_EQ(differ, 1000);
}

TEST(Draws, UniformDrawsPassAKolmogorovSmirnovTest) {
  Draws draws(1);
  Distribution d;
  d.lo = -0.3;
  d.hi = 0.9;
  std::vector<double> x;
  bool failed = false;
  for (int k = 0; k < 20000; ++k) x.push_back(draws.Draw(d, &failed));
  EXPECT_FALSE(failed);
  EXPECT_GE(*std::min_element(x.begin(), x.end()), d.lo);
  EXPECT_LT(*std::max_element(x.begin(), x.end()), d.hi);
  const double ks = KsStatistic(x, [&](double v) { return (v - d.lo) / (d.hi - d.lo); });
  EXPECT_LT(ks, KsCritical(x.size())) << ks;
  // and a wrong CDF is told apart: the test can fail
  EXPECT_GT(KsStatistic(x, [&](double v) { return std::pow((v - d.lo) / (d.hi - d.lo), 1.1); }),
            KsCritical(x.size()));
}

TEST(Draws, BoundedNormalDrawsFollowTheTruncatedNormal) {
  Draws draws(3);
  Distribution d;
  d.kind = Distribution::Kind::kNormal;
  d.mean = 0.1;
  d.std = 0.05;
  d.lo = 0.05;
  d.hi = 0.2;
  std::vector<double> x;
  bool failed = false;
  for (int k = 0; k < 20000; ++k) x.push_back(draws.Draw(d, &failed));
  EXPECT_FALSE(failed);
  EXPECT_GE(*std::min_element(x.begin(), x.end()), d.lo);
  EXPECT_LE(*std::max_element(x.begin(), x.end()), d.hi);
  const double a = NormalCdf((d.lo - d.mean) / d.std), b = NormalCdf((d.hi - d.mean) / d.std);
  const auto truncated = [&](double v) { return (NormalCdf((v - d.mean) / d.std) - a) / (b - a); };
  EXPECT_LT(KsStatistic(x, truncated), KsCritical(x.size()));
  // an unbounded normal: the plain CDF, and the sample mean within 4 standard errors
  d.lo = -INFINITY;
  d.hi = INFINITY;
  x.clear();
  for (int k = 0; k < 20000; ++k) x.push_back(draws.Draw(d, &failed));
  EXPECT_LT(KsStatistic(x, [&](double v) { return NormalCdf((v - d.mean) / d.std); }),
            KsCritical(x.size()));
  double mean = 0.0;
  for (double v : x) mean += v / static_cast<double>(x.size());
  EXPECT_NEAR(mean, d.mean, 4.0 * d.std / std::sqrt(20000.0));
}

TEST(Draws, BoundsThatHoldNothingFail) {
  Draws draws(1);
  Distribution d;
  d.kind = Distribution::Kind::kNormal;
  d.std = 1.0;
  d.lo = 40.0;
  d.hi = 41.0;
  bool failed = false;
  draws.Draw(d, &failed);
  EXPECT_TRUE(failed);
}

TEST(WorldRandom, TheReaderDrawsReproduciblyFromTheSeedInReadingOrder) {
  const auto drawn = [](const std::string& seed) {
    auto spec = ParseWorldSpec(World(kList, "noise: {seed: " + seed + "}\n"), "w.yaml");
    EXPECT_TRUE(spec) << spec.error().ToString();
    return spec ? spec->drawn : std::vector<model::DrawnValue>{};
  };
  const std::vector<model::DrawnValue> a = drawn("5"), b = drawn("5"), c = drawn("6");
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a[0].key, "robots[0].v");
  EXPECT_EQ(a[1].key, "robots[1].x");
  EXPECT_EQ(a[2].key, "robots[1].v");
  EXPECT_EQ(a[3].key, "robots[2].yaw");
  EXPECT_EQ(a[0].distribution, "uniform [0, 0.2]");
  EXPECT_EQ(a[3].distribution, "normal(0, 1) in [-0.5, 0.5]");
  ASSERT_EQ(c.size(), 4u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].value, b[k].value);
    EXPECT_NE(a[k].value, c[k].value);
  }
  EXPECT_GE(a[3].value, -0.5);
  EXPECT_LE(a[3].value, 0.5);
  // the spec holds the drawn values where the numbers would be
  auto spec = ParseWorldSpec(World(kList, "noise: {seed: 5}\n"), "w.yaml");
  ASSERT_TRUE(spec);
  EXPECT_EQ(spec->robots[0].v_mps, a[0].value);
  EXPECT_EQ(spec->robots[1].x_m, a[1].value);
  EXPECT_EQ(spec->robots[2].yaw_rad, a[3].value);
  EXPECT_EQ(spec->robots[2].x_m, 2.0);
}

TEST(WorldRandom, AGridDrawsEachRobotsValue) {
  auto spec = ParseWorldSpec(
      World("  {count: 50, v: {uniform: [0.1, 0.3]}, yaw: {normal: {mean: 0, std: 0.2}}}\n"),
      "w.yaml");
  ASSERT_TRUE(spec) << spec.error().ToString();
  ASSERT_EQ(spec->robots.size(), 50u);
  ASSERT_EQ(spec->drawn.size(), 100u);
  EXPECT_EQ(spec->drawn[0].key, "robots[0].yaw");
  EXPECT_EQ(spec->drawn[1].key, "robots[0].v");
  double lo = 1, hi = 0;
  for (const model::InitialState& r : spec->robots) {
    lo = std::min(lo, r.v_mps);
    hi = std::max(hi, r.v_mps);
  }
  EXPECT_GE(lo, 0.1);
  EXPECT_LT(hi, 0.3);
  EXPECT_LT(lo, hi);
  EXPECT_EQ(spec->robots[7].omega_radps, 0.0);  // not drawn: the default
}

// the bad input the issue names, each with the file and line
void ExpectError(const std::string& text, const std::string& where_and_what) {
  auto spec = ParseWorldSpec(text, "w.yaml");
  ASSERT_FALSE(spec) << text;
  EXPECT_EQ(spec.error().kind, core::ErrorKind::kBadInput);
  EXPECT_NE(spec.error().ToString().find(where_and_what), std::string::npos)
      << spec.error().ToString();
}

// a heterogeneous team (README, "Heterogeneous teams"): each robot's variation keys, written or
// drawn after its initial state, in reading order
TEST(WorldRandom, EachRobotsParametersAreReadOrDrawnAfterItsState) {
  auto spec = ParseWorldSpec(
      World("  - {x: 0, y: 0, mass_scale: 1.2, tau_max: 0.4}\n"
            "  - {x: 1, y: 0, v: {uniform: [0, 0.2]}, wheel_radius_scale: {uniform: [0.9, 1.1]},\n"
            "     friction: {normal: {mean: 0.8, std: 0.1, lo: 0.5, hi: 1.1}}}\n"
            "  - {x: 2, y: 0, tau_max: 0.5, friction: 1.0}\n"),
      "w.yaml");
  ASSERT_TRUE(spec) << spec.error().ToString();
  ASSERT_EQ(spec->variations.size(), 3u);
  EXPECT_EQ(spec->variations[0].mass_scale, 1.2);
  EXPECT_EQ(spec->variations[0].tau_max_Nm, 0.4);
  EXPECT_FALSE(spec->variations[0].friction);
  ASSERT_EQ(spec->drawn.size(), 3u);
  EXPECT_EQ(spec->drawn[0].key, "robots[1].v");
  EXPECT_EQ(spec->drawn[1].key, "robots[1].wheel_radius_scale");
  EXPECT_EQ(spec->drawn[2].key, "robots[1].friction");
  EXPECT_EQ(spec->variations[1].wheel_radius_scale, spec->drawn[1].value);
  EXPECT_EQ(spec->variations[1].friction, spec->drawn[2].value);
  // the world's own tau_max and ground.friction are no variation
  EXPECT_EQ(spec->variations[2], model::RobotVariation{});
  // a team that only repeats the world's values is identical robots
  auto same = ParseWorldSpec(World("  - {x: 0, y: 0, mass_scale: 1, tau_max: 0.5}\n"), "w.yaml");
  ASSERT_TRUE(same) << same.error().ToString();
  EXPECT_TRUE(same->variations.empty());
}

TEST(WorldRandom, AGridGivesEveryRobotItsParametersOrDrawsEachOnes) {
  auto spec = ParseWorldSpec(
      World("  {count: 200, mass_scale: {normal: {mean: 1, std: 0.1, lo: 0.7, hi: 1.3}},\n"
            "   tau_max: 0.3}\n"),
      "w.yaml");
  ASSERT_TRUE(spec) << spec.error().ToString();
  ASSERT_EQ(spec->variations.size(), 200u);
  ASSERT_EQ(spec->drawn.size(), 200u);
  EXPECT_EQ(spec->drawn[5].key, "robots[5].mass_scale");
  double sum = 0.0, sq = 0.0;
  for (const model::RobotVariation& v : spec->variations) {
    EXPECT_EQ(v.tau_max_Nm, 0.3);
    EXPECT_GE(v.mass_scale, 0.7);
    EXPECT_LE(v.mass_scale, 1.3);
    sum += v.mass_scale;
    sq += v.mass_scale * v.mass_scale;
  }
  // mean 1 and std 0.1 (cut at 3 sigma: 0.986 of it): 5 standard errors
  const double mean = sum / 200.0, var = sq / 200.0 - mean * mean;
  EXPECT_NEAR(mean, 1.0, 5 * 0.1 / std::sqrt(200.0));
  EXPECT_NEAR(std::sqrt(var), 0.0986, 0.02);
}

TEST(WorldRandom, ABadRobotParameterIsBadInputWithFileAndLine) {
  ExpectError(World("  - {x: 0, y: 0, mass_scale: 0}\n"),
              "w.yaml:8: error: robots[0].mass_scale: must be positive, got 0");
  ExpectError(World("  {count: 3, wheel_radius_scale: -1}\n"),
              "w.yaml:8: error: robots.wheel_radius_scale: must be positive, got -1");
  ExpectError(World("  - {x: 0, y: 0, frition: 0.5}\n"),
              "w.yaml:8: error: robots[0].frition: unknown key (did you mean 'friction'?)");
  // a drawn value out of range says where it was drawn from
  std::string error;
  for (int seed = 1; seed < 50 && error.empty(); ++seed) {
    auto spec = ParseWorldSpec(World("  {count: 20, tau_max: {normal: {mean: 0.01, std: 0.02}}}\n",
                                     "noise: {seed: " + std::to_string(seed) + "}\n"),
                               "w.yaml");
    if (!spec) error = spec.error().ToString();
  }
  EXPECT_NE(error.find("w.yaml:8: error: robots.tau_max: must be positive, got -"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("(drawn from normal(0.01, 0.02))"), std::string::npos) << error;
}

TEST(WorldRandom, BadDistributionsAreBadInputWithFileAndLine) {
  ExpectError(World("  - {x: 0, y: 0}\n  - {x: 1, y: {uniform: [0.5, 0.1]}}\n"),
              "w.yaml:9: error: robots[1].y.uniform: lo 0.5 is above hi 0.1");
  ExpectError(World("  - {x: 0, y: 0, v:\n      {normal: {mean: 0, std: 1, lo: 2, hi: 1}}}\n"),
              "w.yaml:9: error: robots[0].v.normal: lo 2 is above hi 1");
  ExpectError(World("  - {x: 0, y: 0, v: {normal: {mean: 0, std: -1}}}\n"),
              "w.yaml:8: error: robots[0].v.normal.std: must not be negative");
  ExpectError(World("  - {x: 0, y: 0, v: {gauss: {mean: 0, std: 1}}}\n"),
              "w.yaml:8: error: robots[0].v: unknown distribution 'gauss'");
  ExpectError(World("  - {x: 0, y: 0, v: {normal: {mean: 0, sd: 1}}}\n"),
              "w.yaml:8: error: robots[0].v.normal.sd: unknown key");
  ExpectError(World("  - {x: 0, y: 0}\n", "convergence: {tol: {uniform: [0.01, 0.02]}}\n"),
              "w.yaml:9: error: convergence.tol: expected a finite number, got a map (only these "
              "keys may be drawn at random: tau_max");
  ExpectError(World("  - {x: 0, y: 0}\n",
                    "ground: {friction: {normal: {mean: 1, std: 1, lo: 2, "
                    "hi: 3}, uniform: [1, 2]}}\n"),
              "w.yaml:9: error: ground.friction: expected a number or one distribution");
}

TEST(WorldRandom, ADrawnValueOutOfTheKeysRangeIsBadInput) {
  // tau_max must be positive: a normal around 0 draws a negative one for some seed
  std::string error;
  for (int seed = 1; seed < 50 && error.empty(); ++seed) {
    std::string text = World("  - {x: 0, y: 0}\n", "noise: {seed: " + std::to_string(seed) + "}\n");
    text.replace(text.find("tau_max: 0.5"), 12, "tau_max: {normal: {mean: 0.01, std: 0.02}}");
    auto spec = ParseWorldSpec(text, "w.yaml");
    if (!spec) error = spec.error().ToString();
  }
  EXPECT_NE(error.find("w.yaml:3: error: tau_max: must be positive, got -"), std::string::npos)
      << error;
  EXPECT_NE(error.find("(drawn from normal(0.01, 0.02))"), std::string::npos) << error;
}

}  // namespace
}  // namespace tocsim::io
