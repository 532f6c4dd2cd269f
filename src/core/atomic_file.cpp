#include "core/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <system_error>

#include <unistd.h>

#include "core/staged_folder.h"

namespace tocsim::core {

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  tmp_path_ = path_;
  tmp_path_ += ".tmp." + std::to_string(::getpid());
  file_ = std::fopen(tmp_path_.c_str(), "wb");
  if (file_ != nullptr) {
    std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
    OutputsInProgress().fetch_add(1);
  }
}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::error_code ec;
    std::filesystem::remove(tmp_path_, ec);
    OutputsInProgress().fetch_sub(1);
  }
}

void AtomicFile::Write(std::string_view bytes) {
  if (file_ == nullptr) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size() && !failed_) {
    failed_ = true;
    write_errno_ = errno;
  }
}

Status AtomicFile::Commit() {
  if (file_ == nullptr) return Internal("cannot open " + tmp_path_.string() + " for writing");
  const bool close_failed = std::fclose(file_) != 0;
  if (close_failed && !failed_) write_errno_ = errno;
  file_ = nullptr;
  OutputsInProgress().fetch_sub(1);
  std::error_code ec;
  if (failed_ || close_failed) {
    std::filesystem::remove(tmp_path_, ec);
    std::string message = "write to " + path_.string() + " failed: ";
    message += write_errno_ != 0 ? std::strerror(write_errno_) : "unknown error";
    return Internal(message);
  }
  std::filesystem::rename(tmp_path_, path_, ec);
  if (ec) {
    std::filesystem::remove(tmp_path_, ec);
    return Internal("cannot rename into " + path_.string() + ": " + ec.message());
  }
  return Ok{};
}

Status WriteFileAtomically(const std::filesystem::path& path, const std::string& bytes) {
  AtomicFile file(path);
  if (!file.ok()) return Internal("cannot open " + path.string() + " for writing");
  file.Write(bytes);
  return file.Commit();
}

}  // namespace tocsim::core
