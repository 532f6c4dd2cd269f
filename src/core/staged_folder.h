#pragma once
/// \file An output folder that appears whole or not at all: written as a staging folder beside it,
/// then swapped into place. A lock keeps two processes from writing the same folder at once.

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/diagnostic.h"

namespace tocsim::core {

/// Output files and folders being written by this process that a signal must not leave behind
/// (AtomicFile, StagedFolder). main's signal handler exits at once when it is zero.
std::atomic<int>& OutputsInProgress();

/// One output folder being written. Open() locks `<parent>/.<name>.lock`, removes the staging
/// folders of dead processes, and creates `<parent>/.<name>.staging.<pid>`; everything goes into
/// path(). Commit() puts the staging folder at the final path in one rename (the folder it
/// replaces keeps any files that are not `owned` ones, such as a rendered video or plots: they
/// move into the new folder). Destruction without Commit() removes the staging folder, so the
/// final folder stays as it was.
class StagedFolder {
 public:
  /// `owned`: the names the folder's writer owns (io::RunOwnedFiles() for a run); an older
  /// folder's copies of them are dropped on Commit() even when the new folder lacks them.
  /// Fails with a bad-input diagnostic naming `flag` when the final path is empty, exists and is
  /// not a folder, is a dangling symlink, cannot be created (with the reason), or is locked by
  /// another live process (naming its pid).
  static Result<std::unique_ptr<StagedFolder>> Open(const std::filesystem::path& final_dir,
                                                    std::vector<std::string> owned,
                                                    const std::string& flag = "--out");
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// Where the files go until Commit().
  const std::filesystem::path& path() const { return staging_; }
  /// The folder as it will be named after Commit().
  const std::filesystem::path& final_path() const { return final_; }
  /// Swaps the staging folder into place; an internal diagnostic (with the reason) on failure.
  Status Commit();

 private:
  StagedFolder(std::filesystem::path final_dir, std::filesystem::path staging, int lock_fd,
               std::filesystem::path lock_path, std::vector<std::string> owned);
  std::filesystem::path final_, staging_;
  std::vector<std::string> owned_;
  int lock_fd_;
  std::filesystem::path lock_path_;
  bool committed_ = false;
};

}  // namespace tocsim::core
