#include "render/frame_sink.h"

#include <algorithm>
#include <cctype>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "core/atomic_file.h"

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

namespace tocsim::render {
namespace {

std::filesystem::path TempSibling(const std::filesystem::path& path) {
  std::filesystem::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid());
  return tmp;
}

// single-quoted for /bin/sh
std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

core::Result<std::string> EncodePng(const Image& image) {
  std::string bytes;
  const auto append = [](void* ctx, void* data, int size) {
    static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), size);
  };
  if (stbi_write_png_to_func(append, &bytes, image.width, image.height, 3, image.rgb.data(),
                             image.width * 3) == 0) {
    return core::Internal("cannot encode a " + std::to_string(image.width) + "x" +
                          std::to_string(image.height) + " PNG");
  }
  return bytes;
}

class PngFrames final : public FrameSink {
 public:
  PngFrames(std::filesystem::path dir, std::filesystem::path tmp)
      : dir_(std::move(dir)), tmp_(std::move(tmp)) {}
  ~PngFrames() override {
    std::error_code ec;
    if (!finished_) std::filesystem::remove_all(tmp_, ec);
  }

  core::Status Write(const Image& frame) override {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05d.png", count_++);
    auto png = EncodePng(frame);
    if (!png) return png.error();
    std::FILE* f = std::fopen((tmp_ / name).c_str(), "wb");
    if (f == nullptr) return core::Internal("cannot write " + (tmp_ / name).string());
    const bool ok = std::fwrite(png->data(), 1, png->size(), f) == png->size();
    if (std::fclose(f) != 0 || !ok) return core::Internal("cannot write " + (tmp_ / name).string());
    return core::Ok{};
  }

  core::Status Finish() override {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec) return core::Internal("cannot create " + dir_.string() + ": " + ec.message());
    // stale frames of an earlier, longer render would join this one
    for (const auto& e : std::filesystem::directory_iterator(dir_, ec)) {
      const std::string n = e.path().filename().string();
      if (n.rfind("frame_", 0) == 0 && e.path().extension() == ".png") {
        std::filesystem::remove(e.path(), ec);
      }
    }
    for (const auto& e : std::filesystem::directory_iterator(tmp_, ec)) {
      std::filesystem::rename(e.path(), dir_ / e.path().filename(), ec);
      if (ec)
        return core::Internal("cannot move frames into " + dir_.string() + ": " + ec.message());
    }
    std::filesystem::remove_all(tmp_, ec);
    finished_ = true;
    return core::Ok{};
  }

 private:
  std::filesystem::path dir_, tmp_;
  int count_ = 0;
  bool finished_ = false;
};

// the frames ffprobe decodes from `file`'s video stream, or why it could not: ffmpeg exits 0
// after "Error writing trailer" on a full disk, so its exit status alone does not say the file is
// whole
core::Result<long long> DecodedFrames(const std::filesystem::path& file,
                                      const std::filesystem::path& shown) {
  const auto ffprobe = FindOnPath("ffprobe");
  if (!ffprobe) {
    return core::Internal("cannot check " + shown.string() +
                          ": ffprobe is not on PATH; install the Debian package ffmpeg");
  }
  const std::string cmd = Quote(ffprobe->string()) +
                          " -v error -count_frames -select_streams v:0 -show_entries "
                          "stream=nb_read_frames -of default=noprint_wrappers=1:nokey=1 " +
                          Quote(file.string()) + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return core::Internal("cannot start ffprobe: " + cmd);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof(buf), p) != nullptr) out += buf;
  const int status = pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r' || out.back() == ' '))
    out.pop_back();
  char* end = nullptr;
  const long long frames = std::strtoll(out.c_str(), &end, 10);
  if (status != 0 || out.empty() || *end != '\0') {
    if (out.size() > 300) out = out.substr(0, 300) + "...";
    return core::Internal("ffmpeg wrote an unreadable " + shown.string() +
                          " (ffprobe: " + (out.empty() ? std::string("no video stream") : out) +
                          "); is the disk full? Nothing was written");
  }
  return frames;
}

class FfmpegPipe final : public FrameSink {
 public:
  FfmpegPipe(std::FILE* pipe, std::filesystem::path path, std::filesystem::path tmp, int w, int h,
             VideoFormat format)
      : pipe_(pipe),
        path_(std::move(path)),
        tmp_(std::move(tmp)),
        width_(w),
        height_(h),
        format_(format) {
    // a dying ffmpeg must give us a write error, not kill the process
    old_sigpipe_ = std::signal(SIGPIPE, SIG_IGN);
  }
  ~FfmpegPipe() override {
    if (pipe_ != nullptr) pclose(pipe_);
    std::signal(SIGPIPE, old_sigpipe_);
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }

  core::Status Write(const Image& frame) override {
    if (frame.width != width_ || frame.height != height_) {
      return core::Internal("video frame size changed");
    }
    if (std::fwrite(frame.rgb.data(), 1, frame.rgb.size(), pipe_) != frame.rgb.size()) {
      return core::Internal("ffmpeg stopped reading frames for " + path_.string() +
                            " (see its message above)");
    }
    ++frames_;
    return core::Ok{};
  }

  core::Status Finish() override {
    const int status = pclose(pipe_);
    pipe_ = nullptr;
    if (status != 0) {
      return core::Internal("ffmpeg failed to encode " + path_.string() + " (exit status " +
                            std::to_string(WEXITSTATUS(status)) + ", see its message above)");
    }
    // what ffmpeg wrote decodes, to every frame it was given (a GIF merges repeated frames)
    auto decoded = DecodedFrames(tmp_, path_);
    if (!decoded) return decoded.error();
    const bool whole =
        format_ == VideoFormat::kGif ? (*decoded >= 1 || frames_ == 0) : *decoded == frames_;
    if (!whole) {
      return core::Internal("ffmpeg wrote " + std::to_string(*decoded) + " of the " +
                            std::to_string(frames_) + " frames of " + path_.string() +
                            " (is the disk full?); nothing was written");
    }
    std::error_code ec;
    std::filesystem::rename(tmp_, path_, ec);
    if (ec)
      return core::Internal("cannot move the video into " + path_.string() + ": " + ec.message());
    return core::Ok{};
  }

 private:
  std::FILE* pipe_;
  std::filesystem::path path_, tmp_;
  int width_, height_;
  VideoFormat format_;
  long long frames_ = 0;
  void (*old_sigpipe_)(int) = SIG_DFL;
};

// frames copied into a ring of `depth` images; a worker thread writes them to the inner sink
class AsyncSink final : public FrameSink {
 public:
  AsyncSink(std::unique_ptr<FrameSink> inner, int depth)
      : inner_(std::move(inner)), slots_(static_cast<std::size_t>(std::max(1, depth))) {
    worker_ = std::thread([this] { Run(); });
  }
  // the frames still queued are written, then the inner sink removes what it wrote
  ~AsyncSink() override { Stop(); }

  core::Status Write(const Image& frame) override {
    std::unique_lock lock(mu_);
    free_.wait(lock, [&] { return queued_ < slots_.size() || !status_; });
    if (!status_) return status_;
    // no queued slot: the worker does not touch it until it is counted
    Image& slot = slots_[(head_ + queued_) % slots_.size()];
    lock.unlock();
    slot.width = frame.width;
    slot.height = frame.height;
    slot.rgb.assign(frame.rgb.begin(), frame.rgb.end());
    lock.lock();
    ++queued_;
    ready_.notify_one();
    return core::Ok{};
  }

  core::Status Finish() override {
    Stop();
    if (!status_) return status_;
    return inner_->Finish();
  }

 private:
  void Run() {
    std::unique_lock lock(mu_);
    for (;;) {
      ready_.wait(lock, [&] { return queued_ > 0 || stop_; });
      if (queued_ == 0) return;
      const bool ok = static_cast<bool>(status_);
      lock.unlock();
      core::Status s = ok ? inner_->Write(slots_[head_]) : core::Status(core::Ok{});
      lock.lock();
      if (!s) status_ = std::move(s);
      head_ = (head_ + 1) % slots_.size();
      --queued_;
      free_.notify_all();
    }
  }

  void Stop() {
    {
      std::lock_guard lock(mu_);
      stop_ = true;
    }
    ready_.notify_one();
    if (worker_.joinable()) worker_.join();
  }

  std::unique_ptr<FrameSink> inner_;
  std::vector<Image> slots_;
  std::mutex mu_;
  std::condition_variable ready_, free_;
  std::size_t head_ = 0, queued_ = 0;
  bool stop_ = false;
  core::Status status_ = core::Ok{};
  std::thread worker_;
};

}  // namespace

std::unique_ptr<FrameSink> MakeAsync(std::unique_ptr<FrameSink> inner, int depth) {
  return std::make_unique<AsyncSink>(std::move(inner), depth);
}

VideoFormat FormatForPath(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".gif" ? VideoFormat::kGif : VideoFormat::kMp4;
}

std::optional<std::filesystem::path> FindOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::string all = path;
  std::size_t start = 0;
  while (start <= all.size()) {
    const std::size_t end = std::min(all.find(':', start), all.size());
    const std::string dir = all.substr(start, end - start);
    const std::filesystem::path candidate =
        std::filesystem::path(dir.empty() ? "." : dir) / program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return std::nullopt;
}

core::Status WritePng(const std::filesystem::path& path, const Image& image) {
  auto png = EncodePng(image);
  if (!png) return png.error();
  return core::WriteFileAtomically(path, *png);
}

core::Result<std::unique_ptr<FrameSink>> OpenPngFrames(const std::filesystem::path& dir) {
  const std::filesystem::path tmp = TempSibling(dir);
  std::error_code ec;
  std::filesystem::remove_all(tmp, ec);
  std::filesystem::create_directories(tmp, ec);
  if (ec) return core::Internal("cannot create " + tmp.string() + ": " + ec.message());
  return MakeAsync(std::make_unique<PngFrames>(dir, tmp));
}

core::Result<std::unique_ptr<FrameSink>> OpenVideo(const std::filesystem::path& path,
                                                   VideoFormat format, int width, int height,
                                                   double fps) {
  {
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const char* want = format == VideoFormat::kGif ? ".gif" : ".mp4";
    if (ext != want) {
      return core::BadInput("", 0, path.string(),
                            std::string("a ") + (format == VideoFormat::kGif ? "GIF" : "video") +
                                " file must end in " + want + " (the output is " +
                                (format == VideoFormat::kGif ? "a GIF" : "H.264 in MP4") + ")");
    }
  }
  if (format == VideoFormat::kMp4 && (width % 2 != 0 || height % 2 != 0)) {
    return core::BadInput("", 0, "--width/--height",
                          "H.264 in yuv420p needs an even width and height, got " +
                              std::to_string(width) + "x" + std::to_string(height));
  }
  const auto ffmpeg = FindOnPath("ffmpeg");
  if (!ffmpeg) {
    return core::Internal("cannot write " + path.string() +
                          ": ffmpeg is not on PATH; install the Debian package ffmpeg "
                          "(sudo apt-get install ffmpeg)");
  }
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
  }
  const std::filesystem::path tmp = TempSibling(path);
  char input[160];
  std::snprintf(input, sizeof(input),
                " -hide_banner -loglevel error -nostdin -y -f rawvideo -pix_fmt rgb24 "
                "-video_size %dx%d -framerate %.17g -i pipe:0",
                width, height, fps);
  std::string cmd = Quote(ffmpeg->string()) + input;
  if (format == VideoFormat::kMp4) {
    // superfast: 7.5 ms of CPU a 720p frame against veryfast's 13.6 (x264's default: more), and
    // at CRF 20 no worse a picture (six_robots, PSNR of the decoded frames against the rendered
    // ones 39.1 dB against 38.3) for a file twice the size (550 kB for 2 s); libx264 picks its
    // own thread count
    cmd += " -c:v libx264 -preset superfast -crf 20 -pix_fmt yuv420p -movflags +faststart -f mp4 ";
  } else {
    cmd +=
        " -vf \"split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=bayer:"
        "bayer_scale=3\" -loop 0 -f gif ";
  }
  cmd += Quote(tmp.string());
  std::FILE* pipe = popen(cmd.c_str(), "w");
  if (pipe == nullptr) return core::Internal("cannot start ffmpeg: " + cmd);
  return MakeAsync(std::make_unique<FfmpegPipe>(pipe, path, tmp, width, height, format));
}

}  // namespace tocsim::render
