// The page's data: base64 against RFC 4648's vectors, the sampling of a trace, and the size
// estimate the budget check relies on against the page actually written.
#include "view/page_data.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "view/bundle.h"
#include "view/run_reader.h"
#include "view/view.h"

namespace tocsim::view {
namespace {

namespace fs = std::filesystem;

// the estimate counts base64 of the columns exactly; the JSON around them (names, summary,
// robot) is a few kB, so 2 % of a 1 MB page
constexpr double kEstimateTol = 0.02;

TEST(Base64, MatchesRfc4648Vectors) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\xfe\x00", 3)), "//4A");
}

// a run folder from `tocsim run` (the binary beside the tests' build tree)
class ViewPage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("tocsim_view_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    const std::string cmd = std::string(TOCSIM_BINARY) + " run " + TOCSIM_SOURCE_DIR +
                            "/worlds/six_robots.yaml --duration 3 --out " +
                            (dir_ / "run").string() + " -q > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path ViewPage::dir_;

TEST_F(ViewPage, SamplingKeepsEveryStrideAndTheLastTick) {
  auto run = ReadRunFolder(dir_ / "run");
  ASSERT_TRUE(run) << run.error().ToString();
  ASSERT_EQ(run->ticks, 3001u);  // 3 s at 1 ms, and the final state
  // auto: 60 per second would be 180 samples; a short run keeps at least 1000
  const Sampling a = ChooseSampling(*run, std::nullopt);
  EXPECT_EQ(a.stride, 3u);
  EXPECT_EQ(a.samples, 1001u);
  EXPECT_NEAR(a.sample_dt_s, 0.003, 1e-12);
  // 7 per second: a sample every 142 ticks, 0 .. 2982, then the last (3000)
  const Sampling b = ChooseSampling(*run, 7.0);
  EXPECT_EQ(b.stride, 142u);
  EXPECT_EQ(b.samples, 3000u / 142u + 2u);
  // faster than the log: every tick
  EXPECT_EQ(ChooseSampling(*run, 1e6).stride, 1u);
}

TEST_F(ViewPage, SizeEstimateMatchesTheWrittenPage) {
  if (!HasBundle()) GTEST_SKIP() << "built without node and npm";
  auto run = ReadRunFolder(dir_ / "run");
  ASSERT_TRUE(run) << run.error().ToString();
  for (double fps : {50.0, 1000.0}) {
    PageOptions options;
    options.fps = fps;
    auto r = WritePage(dir_ / "run", dir_ / "page.html", options);
    ASSERT_TRUE(r) << r.error().ToString();
    const double data = static_cast<double>(r->bytes) - static_cast<double>(Bundle().size());
    const double estimate = static_cast<double>(EstimateRunBytes(*run, ChooseSampling(*run, fps)));
    EXPECT_NEAR(estimate / data, 1.0, kEstimateTol + 8000.0 / data) << "fps " << fps;
  }
}

}  // namespace
}  // namespace tocsim::view
