// The asynchronous frame sink: frames reach the inner sink whole and in order although the caller
// reuses its image at once, and a failure of the inner sink reaches the caller.
#include "render/frame_sink.h"

#include <memory>
#include <vector>

#include <gtest/gtest.h>

namespace tocsim::render {
namespace {

// records the first byte of each frame; fails from frame `fail_at` on
class Recorder final : public FrameSink {
 public:
  Recorder(std::vector<int>* seen, bool* finished, int fail_at)
      : seen_(seen), finished_(finished), fail_at_(fail_at) {}
  core::Status Write(const Image& frame) override {
    if (static_cast<int>(seen_->size()) >= fail_at_) return core::Internal("disk full");
    // every byte of a frame is its number: a frame overwritten while queued shows here
    for (std::uint8_t b : frame.rgb) {
      if (b != frame.rgb[0]) return core::Internal("torn frame");
    }
    seen_->push_back(frame.rgb[0]);
    return core::Ok{};
  }
  core::Status Finish() override {
    *finished_ = true;
    return core::Ok{};
  }

 private:
  std::vector<int>* seen_;
  bool* finished_;
  int fail_at_;
};

Image Filled(int value) {
  Image im;
  im.width = 64;
  im.height = 64;
  im.rgb.assign(64 * 64 * 3, static_cast<std::uint8_t>(value));
  return im;
}

TEST(AsyncSink, DeliversEveryFrameInOrder) {
  std::vector<int> seen;
  bool finished = false;
  auto sink = MakeAsync(std::make_unique<Recorder>(&seen, &finished, 1000), 2);
  Image frame = Filled(0);
  for (int k = 0; k < 200; ++k) {
    frame.rgb.assign(frame.rgb.size(), static_cast<std::uint8_t>(k));
    ASSERT_TRUE(sink->Write(frame).ok());
  }
  ASSERT_TRUE(sink->Finish().ok());
  EXPECT_TRUE(finished);
  ASSERT_EQ(seen.size(), 200u);
  for (int k = 0; k < 200; ++k) EXPECT_EQ(seen[k], k);
}

TEST(AsyncSink, AFailureOfTheInnerSinkIsReported) {
  std::vector<int> seen;
  bool finished = false;
  auto sink = MakeAsync(std::make_unique<Recorder>(&seen, &finished, 5), 3);
  bool failed = false;
  for (int k = 0; k < 50 && !failed; ++k) failed = !sink->Write(Filled(k)).ok();
  const core::Status done = sink->Finish();
  ASSERT_FALSE(done.ok());
  EXPECT_NE(done.error().ToString().find("disk full"), std::string::npos);
  // the output is not completed after a failure
  EXPECT_FALSE(finished);
  EXPECT_EQ(seen.size(), 5u);
}

}  // namespace
}  // namespace tocsim::render
