#pragma once
/// \file Output files that appear whole or not at all: written to a temporary sibling, then
/// renamed.

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/diagnostic.h"

namespace tocsim::core {

/// A file being written. Commit() renames it into place; destruction without Commit() removes the
/// temporary, so a failed run never leaves a half-written output.
class AtomicFile {
 public:
  /// Opens `<path>.tmp.<pid>` for writing (binary). Check ok() before use.
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  bool ok() const { return file_ != nullptr; }
  std::FILE* get() { return file_; }
  /// Appends bytes.
  void Write(std::string_view bytes);
  /// Flushes, closes and renames into place; an internal diagnostic on any I/O failure.
  Status Commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_path_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
  int write_errno_ = 0;  ///< errno of the first failed write or close (ENOSPC, EFBIG, EIO, ...)
};

/// Writes `bytes` to `path` atomically.
Status WriteFileAtomically(const std::filesystem::path& path, const std::string& bytes);

}  // namespace tocsim::core
