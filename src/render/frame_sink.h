#pragma once
/// \file Where frames go: numbered PNG files, or an H.264 MP4 / GIF encoded by ffmpeg through a
/// pipe. Every output appears whole on Finish() or not at all.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "core/diagnostic.h"
#include "render/image.h"

namespace tocsim::render {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  /// Appends one frame; all frames must have the size the sink was opened with.
  virtual core::Status Write(const Image& frame) = 0;
  /// Completes the output and moves it into place. Without it, the destructor removes everything.
  virtual core::Status Finish() = 0;
};

enum class VideoFormat { kMp4, kGif };

/// MP4 unless the file name ends in .gif.
VideoFormat FormatForPath(const std::filesystem::path& path);

/// PNG frames DIR/frame_00000.png, ... Written into a temporary sibling folder; Finish() replaces
/// the frame_*.png files already in DIR (created if missing) with the new ones. Encoded on a
/// worker thread (MakeAsync).
core::Result<std::unique_ptr<FrameSink>> OpenPngFrames(const std::filesystem::path& dir);

/// An ffmpeg process fed raw RGB frames on its standard input from a worker thread (MakeAsync):
/// H.264 (libx264 preset superfast, CRF 20, yuv420p, +faststart) for MP4, a palette-optimised
/// looping GIF otherwise. Fails (internal) when ffmpeg is not on PATH, naming the Debian package to
/// install; fails (bad input) for an odd width or height in an MP4.
core::Result<std::unique_ptr<FrameSink>> OpenVideo(const std::filesystem::path& path,
                                                   VideoFormat format, int width, int height,
                                                   double fps);

/// Wraps `inner` so that Write() only copies the frame into one of `depth` buffers and returns;
/// a worker thread hands the frames to `inner` in order, so the next frame renders while the last
/// one is encoded. A failure of `inner` is returned by the next Write() or by Finish().
std::unique_ptr<FrameSink> MakeAsync(std::unique_ptr<FrameSink> inner, int depth = 3);

/// Writes one PNG atomically.
core::Status WritePng(const std::filesystem::path& path, const Image& image);

/// The first executable called `program` on PATH.
std::optional<std::filesystem::path> FindOnPath(const std::string& program);

}  // namespace tocsim::render
