#pragma once
// Small helpers shared by the test suites: temporary folders and inline robot files.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

namespace tocsim::testing {

/// A fresh folder under the system temp dir, removed on destruction.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("tocsim_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  /// Writes `text` to path()/name and returns the full path as a string.
  std::string Write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

 private:
  std::filesystem::path path_;
};

inline std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The repository's root folder.
inline std::filesystem::path SourceDir() { return TOCSIM_SOURCE_DIR; }

/// Runs `command` through /bin/sh with stderr joined to stdout: its exit code (-1 when it did not
/// exit normally), and everything it printed in *output.
inline int RunCommand(const std::string& command, std::string* output = nullptr) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  char buf[4096];
  std::string out;
  while (std::fgets(buf, sizeof(buf), pipe) != nullptr) out += buf;
  const int status = pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

#ifdef TOCSIM_BINARY
/// Runs the tocsim binary under test with `args` (RunCommand).
inline int RunTocsim(const std::string& args, std::string* output = nullptr) {
  return RunCommand(std::string(TOCSIM_BINARY) + " " + args, output);
}
#endif

/// True for the YAML files under worlds/ that are not worlds: the paper job's manifest and sweep
/// files (worlds/paper/paper.yaml, worlds/paper/*.sweep.yaml).
inline bool IsSweepOrManifest(const std::filesystem::path& p) {
  const std::string name = p.filename().string();
  return name == "paper.yaml" || name.ends_with(".sweep.yaml");
}

/// A minimal diff-drive URDF: a box base (mass m_base, COM at x = com_x) and two cylinder wheels
/// (radius r, mass m_wheel) at y = +-b, with wheel frames rotated -90 deg about x.
inline std::string SimpleUrdf(double m_base = 2.0, double com_x = 0.0, double r = 0.05,
                              double b = 0.1, double m_wheel = 0.1) {
  std::ostringstream u;
  const double izz_base = m_base * (0.2 * 0.2 + 0.15 * 0.15) / 12.0;
  const double iw_axis = m_wheel * r * r / 2.0;
  const double iw_other = m_wheel * (3 * r * r + 0.02 * 0.02) / 12.0;
  u << "<?xml version=\"1.0\"?>\n<robot name=\"simple\">\n"
    << "  <link name=\"base_link\">\n"
    << "    <inertial><origin xyz=\"" << com_x << " 0 0.03\"/><mass value=\"" << m_base << "\"/>"
    << "<inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"" << izz_base
    << "\"/></inertial>\n"
    << "    <collision><origin xyz=\"0 0 0.03\"/><geometry><box size=\"0.2 0.15 0.05\"/>"
    << "</geometry></collision>\n  </link>\n";
  for (const char* side : {"left", "right"}) {
    const double y = std::string(side) == "left" ? b : -b;
    u << "  <joint name=\"" << side << "_wheel_joint\" type=\"continuous\">\n"
      << "    <parent link=\"base_link\"/><child link=\"" << side << "_wheel\"/>\n"
      << "    <origin xyz=\"0 " << y << " 0\" rpy=\"-1.5707963267948966 0 0\"/>"
      << "<axis xyz=\"0 0 1\"/>\n  </joint>\n"
      << "  <link name=\"" << side << "_wheel\">\n"
      << "    <inertial><mass value=\"" << m_wheel << "\"/><inertia ixx=\"" << iw_other
      << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << iw_other << "\" iyz=\"0\" izz=\"" << iw_axis
      << "\"/></inertial>\n"
      << "    <collision><geometry><cylinder radius=\"" << r << "\" length=\"0.02\"/>"
      << "</geometry></collision>\n  </link>\n";
  }
  u << "</robot>\n";
  return u.str();
}

// `cmd` through /bin/sh in a child process, its output discarded; the child's pid
inline pid_t Spawn(const std::string& cmd) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + cmd + " > /dev/null 2>&1").c_str(), nullptr);
    ::_exit(127);
  }
  return pid;
}

// polls `ready` every 10 ms; false after 60 s
inline bool WaitFor(const std::function<bool()>& ready) {
  for (int k = 0; k < 6000; ++k) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// whether a run has started writing beside `parent`'s run folders (a .NAME.staging.PID folder)
inline bool HasStaging(const std::filesystem::path& parent) {
  for (const auto& e : std::filesystem::directory_iterator(parent)) {
    if (e.path().filename().string().find(".staging.") != std::string::npos) return true;
  }
  return false;
}

}  // namespace tocsim::testing
