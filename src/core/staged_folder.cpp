#include "core/staged_folder.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/pid_lock.h"

namespace tocsim::core {
namespace {

// The two helpers build strings by appending to a named string: GCC 12 reports a false -Wrestrict
// (bug 105329) for "literal" + std::string&& once operator+ is inlined.
std::string Quoted(const std::filesystem::path& path) {
  std::string quoted(1, '\'');
  quoted += path.string();
  quoted += '\'';
  return quoted;
}

// ".<name><suffix>": a hidden sibling of the run folder (its lock, staging and old folders)
std::string Hidden(const std::string& name, const std::string& suffix) {
  std::string hidden(1, '.');
  hidden += name;
  hidden += suffix;
  return hidden;
}

namespace fs = std::filesystem;

std::string Errno() { return std::strerror(errno); }

// the pid after the last '.' of a staging, old-folder or temporary name; 0 when there is none
pid_t PidSuffix(const std::string& name) {
  const std::size_t dot = name.rfind('.');
  if (dot == std::string::npos || dot + 1 == name.size()) return 0;
  char* end = nullptr;
  const long pid = std::strtol(name.c_str() + dot + 1, &end, 10);
  return *end == '\0' && pid > 0 ? static_cast<pid_t>(pid) : 0;
}

bool IsDead(pid_t pid) { return pid > 0 && ::kill(pid, 0) != 0 && errno == ESRCH; }

bool IsOwned(const std::vector<std::string>& owned, const std::string& name) {
  return std::find(owned.begin(), owned.end(), name) != owned.end();
}

// entries of `from` that are not owned outputs move into `to` (a video, plots); the rest go
void CarryOver(const fs::path& from, const fs::path& to, const std::vector<std::string>& owned) {
  std::error_code ec;
  if (fs::is_directory(to, ec)) {
    for (const auto& entry : fs::directory_iterator(from, ec)) {
      const std::string name = entry.path().filename().string();
      const bool stale_tmp = name.find(".tmp.") != std::string::npos && IsDead(PidSuffix(name));
      if (IsOwned(owned, name) || stale_tmp || fs::exists(to / name, ec)) continue;
      fs::rename(entry.path(), to / name, ec);
    }
  }
  fs::remove_all(from, ec);
}

// removes what dead processes left beside the folder and inside it
void RemoveStale(const fs::path& parent, const std::string& name, const fs::path& final_dir,
                 const std::vector<std::string>& owned) {
  const std::string staging = "." + name + ".staging.", old = "." + name + ".old.";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(parent, ec)) {
    const std::string n = entry.path().filename().string();
    const bool is_staging = n.rfind(staging, 0) == 0, is_old = n.rfind(old, 0) == 0;
    if ((!is_staging && !is_old) || !IsDead(PidSuffix(n))) continue;
    if (is_staging) {
      fs::remove_all(entry.path(), ec);
    } else {
      CarryOver(entry.path(), final_dir,
                owned);  // a swap that was cut short: keep the user's files
    }
  }
  // temporary files of an older tocsim that wrote file by file
  for (const auto& entry : fs::directory_iterator(final_dir, ec)) {
    const std::string n = entry.path().filename().string();
    if (n.find(".tmp.") != std::string::npos && IsDead(PidSuffix(n))) fs::remove(entry.path(), ec);
  }
}

// locks `path` and writes our pid into it (core/pid_lock.h), with the run folder's message
Result<int> Lock(const fs::path& path, const fs::path& folder, const std::string& flag) {
  return AcquirePidLock(path, flag, [&](const std::string& pid) {
    return "another tocsim (pid " + pid + ") is writing into " + folder.string() +
           "; wait for it to finish or choose another folder";
  });
}

}  // namespace

std::atomic<int>& OutputsInProgress() {
  static std::atomic<int> count{0};
  return count;
}

Result<std::unique_ptr<StagedFolder>> StagedFolder::Open(const fs::path& final_dir,
                                                         std::vector<std::string> owned,
                                                         const std::string& flag) {
  if (final_dir.empty()) return BadInput("", 0, flag, "the output folder must not be empty");
  std::error_code ec;
  fs::path dir = fs::absolute(final_dir, ec).lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();  // a trailing '/'
  if (dir.filename().empty() || dir == dir.root_path()) {
    return BadInput("", 0, flag, Quoted(final_dir) + " cannot be a run folder");
  }
  const fs::file_status link = fs::symlink_status(dir, ec);
  if (fs::is_symlink(link)) {
    if (!fs::exists(dir, ec)) {
      return BadInput("", 0, flag,
                      Quoted(final_dir) + " is a symbolic link to " +
                          Quoted(fs::read_symlink(dir, ec)) + ", which does not exist");
    }
    dir = fs::canonical(dir, ec);  // write where the link points
  }
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    return BadInput("", 0, flag, Quoted(final_dir) + " exists and is not a folder");
  }
  const fs::path parent = dir.parent_path();
  const std::string name = dir.filename().string();
  fs::create_directories(parent, ec);
  if (ec) {
    return BadInput("", 0, flag,
                    "cannot create the folder " + parent.string() + ": " + ec.message());
  }
  // from the lock file on, a signal must let the run clean up (main's handler exits at once only
  // while nothing is in progress); the StagedFolder made below takes this count over
  OutputsInProgress().fetch_add(1);
  auto fd = Lock(parent / Hidden(name, ".lock"), dir, flag);
  if (!fd) {
    OutputsInProgress().fetch_sub(1);
    return fd.error();
  }
  RemoveStale(parent, name, dir, owned);
  const fs::path staging = parent / Hidden(name, ".staging." + std::to_string(::getpid()));
  fs::remove_all(staging, ec);
  if (!fs::create_directory(staging, ec)) {
    const std::string why = ec ? ec.message() : "it exists";
    ::unlink((parent / Hidden(name, ".lock")).c_str());
    ::close(*fd);
    OutputsInProgress().fetch_sub(1);
    return BadInput("", 0, flag, "cannot write into " + parent.string() + ": " + why);
  }
  return std::unique_ptr<StagedFolder>(
      new StagedFolder(dir, staging, *fd, parent / Hidden(name, ".lock"), std::move(owned)));
}

StagedFolder::StagedFolder(fs::path final_dir, fs::path staging, int lock_fd, fs::path lock_path,
                           std::vector<std::string> owned)
    : final_(std::move(final_dir)),
      staging_(std::move(staging)),
      owned_(std::move(owned)),
      lock_fd_(lock_fd),
      lock_path_(std::move(lock_path)) {}  // Open counted this output in progress already

StagedFolder::~StagedFolder() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
  // unlink while still holding the lock; a waiter that opened the old file sees it replaced
  ::unlink(lock_path_.c_str());
  ::close(lock_fd_);
  OutputsInProgress().fetch_sub(1);
}

Status StagedFolder::Commit() {
  std::error_code ec;
  if (!fs::exists(final_, ec)) {
    if (::rename(staging_.c_str(), final_.c_str()) != 0) {
      return Internal("cannot move the run into " + final_.string() + ": " + Errno());
    }
    committed_ = true;
    return Ok{};
  }
  // swap the two folders in one step, then move the user's other files into the new one
  const fs::path old = final_.parent_path() /
                       Hidden(final_.filename().string(), ".old." + std::to_string(::getpid()));
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) == 0) {
    if (::rename(staging_.c_str(), old.c_str()) != 0) {
      committed_ = true;  // the new folder is in place; the old one stays under the staging name
      return Ok{};
    }
  } else {
    // a filesystem without RENAME_EXCHANGE: two renames, the old folder first
    if (::rename(final_.c_str(), old.c_str()) != 0) {
      return Internal("cannot replace " + final_.string() + ": " + Errno());
    }
    if (::rename(staging_.c_str(), final_.c_str()) != 0) {
      const std::string why = Errno();
      ::rename(old.c_str(), final_.c_str());
      return Internal("cannot move the run into " + final_.string() + ": " + why);
    }
  }
  committed_ = true;
  CarryOver(old, final_, owned_);
  return Ok{};
}

}  // namespace tocsim::core
