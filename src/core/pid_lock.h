#pragma once
/// \file A lock file held with flock that names its holder: the pid is written into it, so a
/// second process is refused with the first one's pid. Used by run folders and sweep folders.

#include <filesystem>
#include <functional>
#include <string>

#include "core/diagnostic.h"

namespace tocsim::core {

/// Locks `path` (created if missing) and writes this process's pid into it; returns the open file
/// descriptor, which holds the lock until closed. Bad input naming `flag` when the file cannot be
/// created or written, when its filesystem refuses file locks (NFS without lockd, some FUSE
/// mounts: two writers could not be kept apart there), or when another live process holds it:
/// then the message is `busy(pid)` (the pid as the holder wrote it, "unknown" if unreadable).
Result<int> AcquirePidLock(const std::filesystem::path& path, const std::string& flag,
                           const std::function<std::string(const std::string& pid)>& busy);

}  // namespace tocsim::core
