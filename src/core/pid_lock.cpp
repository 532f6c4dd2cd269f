#include "core/pid_lock.h"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace tocsim::core {
namespace {

std::string Errno(int err) { return std::strerror(err); }

}  // namespace

Result<int> AcquirePidLock(const std::filesystem::path& path, const std::string& flag,
                           const std::function<std::string(const std::string& pid)>& busy) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      // the file named too: "cannot write into /proc: No such file or directory" alone puzzles
      return BadInput("", 0, flag,
                      "cannot write into " + path.parent_path().string() + " (creating " +
                          path.filename().string() + "): " + Errno(errno));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      char buf[32] = {};
      const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
      ::close(fd);
      if (err != EWOULDBLOCK) {
        ::unlink(path.c_str());
        return BadInput("", 0, flag,
                        "cannot lock " + path.string() + " (" + Errno(err) +
                            "): its filesystem does not support file locks, so a second writer "
                            "could not be refused; choose a folder on a local or lock-capable "
                            "filesystem");
      }
      return BadInput("", 0, flag,
                      busy(n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "unknown"));
    }
    // the previous holder may have removed the file between our open and our lock: retry then
    struct stat by_fd {
    }, by_path{};
    if (::fstat(fd, &by_fd) == 0 && ::stat(path.c_str(), &by_path) == 0 &&
        by_fd.st_ino == by_path.st_ino && by_fd.st_dev == by_path.st_dev) {
      const std::string pid = std::to_string(::getpid());
      if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
        const int err = errno;
        ::close(fd);
        return BadInput("", 0, flag,
                        "cannot write into " + path.parent_path().string() + ": " + Errno(err));
      }
      return fd;
    }
    ::close(fd);
  }
  return Internal("cannot lock " + path.string() + ": it keeps being replaced");
}

}  // namespace tocsim::core
