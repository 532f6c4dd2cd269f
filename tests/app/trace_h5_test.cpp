// trace.h5 (`output.trace: hdf5`): the same numbers as trace.csv bit for bit, the same bytes for
// the same run, refused formats, and the readers (plot, read through io) on an HDF5 run folder.
#include <cstring>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "io/run_folder.h"
#include "io/trace_reader.h"
#include "test_util.h"

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunTocsim;
using testing::TempDir;

// a noisy ring of 7 robots with a formation-free Bullet-free run: every column moves
std::string World(const TempDir& dir, const std::string& name, const std::string& output) {
  return dir.Write(name + ".yaml",
                   "name: " + name +
                       "\nrobot: " + (testing::SourceDir() / "models/burger/burger.urdf").string() +
                       "\ntau_max: 0.02\nduration: 0.5\ndt: 0.001\nlog_every: 3\n"
                       "reference: {v: 0.2, omega: 0.5}\ngraph: {topology: ring}\n"
                       "robots: {count: 7, v: [0, 0.2]}\n"
                       "noise: {seed: 4, speed_std: 0.01, torque_std: 0.001}\n" +
                       output);
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(TraceH5, HoldsTheSameNumbersAsTheCsvBitForBit) {
  TempDir dir;
  std::string out;
  ASSERT_EQ(
      RunTocsim("run -q " + World(dir, "w", "") + " --out " + (dir.path() / "csv").string(), &out),
      0)
      << out;
  ASSERT_EQ(RunTocsim("run -q " + World(dir, "w", "output: {trace: hdf5}\n") + " --out " +
                          (dir.path() / "h5").string(),
                      &out),
            0)
      << out;
  EXPECT_FALSE(fs::exists(dir.path() / "h5" / "trace.csv"));
  EXPECT_EQ(io::TraceIn(dir.path() / "h5"), dir.path() / "h5" / "trace.h5");
  auto csv = io::ReadTrace(io::TraceIn(dir.path() / "csv"));
  auto h5 = io::ReadTrace(io::TraceIn(dir.path() / "h5"));
  ASSERT_TRUE(csv) << csv.error().message;
  ASSERT_TRUE(h5) << h5.error().message;
  EXPECT_EQ(h5->names(), csv->names());
  ASSERT_EQ(h5->rows(), csv->rows());
  EXPECT_EQ(h5->rows(), 7u * (500 / 3 + 2));  // ticks 0, 3, ..., 498 and the last, 500
  for (const std::string& name : csv->names()) {
    EXPECT_TRUE(SameBits(h5->column(name), csv->column(name))) << name;
  }
  // the summaries agree too: the trace format changes nothing else
  EXPECT_EQ(ReadFile(dir.path() / "h5" / "summary.json"),
            ReadFile(dir.path() / "csv" / "summary.json"));
}

TEST(TraceH5, TheSameRunWritesTheSameBytes) {
  TempDir dir;
  const std::string world = World(dir, "w", "output: {trace: hdf5}\n");
  std::string out;
  for (const char* name : {"a", "b"}) {
    ASSERT_EQ(RunTocsim("run -q " + world + " --out " + (dir.path() / name).string(), &out), 0)
        << out;
  }
  const std::string a = ReadFile(dir.path() / "a" / "trace.h5");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, ReadFile(dir.path() / "b" / "trace.h5"));
}

TEST(TraceH5, NoneWritesNoTraceAndALaterRunReplacesTheOtherFormat) {
  TempDir dir;
  const std::string run = (dir.path() / "r").string();
  std::string out;
  ASSERT_EQ(
      RunTocsim("run -q " + World(dir, "w", "output: {trace: hdf5}\n") + " --out " + run, &out), 0)
      << out;
  ASSERT_TRUE(fs::exists(fs::path(run) / "trace.h5"));
  // the csv run into the same folder: no stale trace.h5 beside its trace.csv
  ASSERT_EQ(RunTocsim("run -q " + World(dir, "w", "") + " --out " + run, &out), 0) << out;
  EXPECT_TRUE(fs::exists(fs::path(run) / "trace.csv"));
  EXPECT_FALSE(fs::exists(fs::path(run) / "trace.h5"));
  ASSERT_EQ(
      RunTocsim("run -q " + World(dir, "w", "output: {trace: none}\n") + " --out " + run, &out), 0)
      << out;
  EXPECT_TRUE(fs::exists(fs::path(run) / "summary.json"));
  EXPECT_FALSE(io::HasTrace(run));
}

TEST(TraceH5, AnUnknownFormatIsBadInputWithFileAndLine) {
  TempDir dir;
  const std::string world = World(dir, "w", "output:\n  trace: parquet\n");
  std::string out;
  EXPECT_EQ(RunTocsim("run -q " + world + " --out " + (dir.path() / "r").string(), &out), 2);
  EXPECT_NE(out.find(world + ":12: error: output.trace: unknown trace format 'parquet'"),
            std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(dir.path() / "r"));
  const std::string key = World(dir, "k", "output: {traces: csv}\n");
  EXPECT_EQ(RunTocsim("run -q " + key + " --out " + (dir.path() / "r").string(), &out), 2);
  EXPECT_NE(out.find(key + ":11: error: output.traces: unknown key"), std::string::npos) << out;
}

TEST(TraceH5, ABrokenTraceH5IsBadInputNamingTheFile) {
  TempDir dir;
  const std::string path = dir.Write("trace.h5", "not hdf5 at all\n");
  auto t = io::ReadTrace(path);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("not an HDF5 file"), std::string::npos) << t.error().message;
  EXPECT_NE(t.error().ToString().find(path), std::string::npos);
}

TEST(TraceH5, PlotReadsAnHdf5Run) {
  TempDir dir;
  const std::string run = (dir.path() / "r").string();
  std::string out;
  ASSERT_EQ(
      RunTocsim("run -q " + World(dir, "w", "output: {trace: hdf5}\n") + " --out " + run, &out), 0)
      << out;
  ASSERT_EQ(RunTocsim("plot " + run + " --out " + (dir.path() / "plots").string(), &out), 0) << out;
  std::size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(dir.path() / "plots")) {
    pngs += e.path().extension() == ".png" && fs::file_size(e.path()) > 1000;
  }
  EXPECT_GE(pngs, 3u) << out;
}

TEST(TraceH5, RenderDrawsTheSameFramesFromEitherFormat) {
  TempDir dir;
  std::string out;
  for (const auto& [name, output] :
       {std::pair<std::string, std::string>{"csv", ""}, {"h5", "output: {trace: hdf5}\n"}}) {
    const std::string run = (dir.path() / name).string();
    ASSERT_EQ(RunTocsim("run -q " + World(dir, "w", output) + " --out " + run, &out), 0) << out;
    ASSERT_EQ(RunTocsim("render -q " + run + " --frames " + run + "_frames" +
                            " --width 160 --height 90 --fps 8 --camera top",
                        &out),
              0)
        << out;
  }
  std::size_t frames = 0;
  for (const auto& e : fs::directory_iterator(dir.path() / "csv_frames")) {
    ++frames;
    EXPECT_EQ(ReadFile(e.path()), ReadFile(dir.path() / "h5_frames" / e.path().filename()))
        << e.path().filename();
  }
  EXPECT_GE(frames, 4u);
}

TEST(TraceH5, ViewWritesTheSamePageFromEitherFormat) {
  TempDir dir;
  std::string out;
  std::string pages[2];
  int k = 0;
  // the same folder name in two places (the page shows it)
  for (const auto& [name, output] :
       {std::pair<std::string, std::string>{"a", ""}, {"b", "output: {trace: hdf5}\n"}}) {
    const std::string run = (dir.path() / name / "r").string();
    ASSERT_EQ(RunTocsim("run -q " + World(dir, "w", output) + " --out " + run, &out), 0) << out;
    ASSERT_EQ(RunTocsim("view -q " + run + " --out " + run + ".html", &out), 0) << out;
    pages[k] = ReadFile(run + ".html");
    // the page names its folder; everything else comes from the trace and the summary
    const std::string named = "\"dir\":\"" + run + "\"";
    const std::size_t at = pages[k].find(named);
    ASSERT_NE(at, std::string::npos) << name;
    pages[k].replace(at, named.size(), "\"dir\":\"\"");
    ++k;
  }
  EXPECT_GT(pages[0].size(), 10000u);
  EXPECT_TRUE(pages[0] == pages[1]);
}

}  // namespace
}  // namespace tocsim::app
