// The plugin in a child process: shared memory for the numbers, pipes for the handshake, poll()
// for the per-tick deadline.
#include "control/isolated_plugin.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <new>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "control/plugin_checks.h"
#include "control/plugin_controller.h"
#include "core/check.h"

namespace tocsim::control {
namespace {

// one byte messages: parent -> child
constexpr char kTick = 'T';
// child -> parent
constexpr char kLoaded = 'L', kLoadFailed = 'E', kDone = 'D', kFailed = 'F';
// the child may take longer to load than to compute one tick
constexpr double kMinLoadDeadline_s = 10.0;
constexpr std::size_t kTextBytes = 4096;

/// The shared page(s): a header, then q, tau (2n doubles each), alpha (n doubles), the poses (3n
/// doubles: x, y, yaw), with a formation q_ref and qdot_ref (2n doubles each), and the gyros' pitch
/// rates (n doubles).
// 16-byte aligned, and so is what follows it: the torques are read as Eigen::Vector2d, whose
// stores are aligned
struct alignas(16) Header {
  double t = 0.0;
  double q_r[2] = {0, 0}, qdot_r[2] = {0, 0};
  double leader[5] = {0, 0, 0, 0, 0};  ///< x, y, yaw, v, omega of the virtual leader
  int poses = 0;                       ///< 1: the poses are this tick's
  int formation = 0;                   ///< 1: q_ref, qdot_ref and leader are this tick's
  int gyros = 0;                       ///< 1: the pitch rates are this tick's
  int kind = 0;                        ///< ErrorKind of a load failure
  int robot = -1;        ///< the robot a failed tick is about (Controller::failure_robot)
  int message_size = 0;  ///< m of the loaded plugin; > 0: the message pages hold inbox, outbox
  char key[128] = {};
  char text[kTextBytes] = {};  ///< the plugin's name, or what went wrong
};

void CopyText(char* dst, std::size_t cap, const std::string& s) {
  const std::size_t n = std::min(cap - 1, s.size());
  std::memcpy(dst, s.data(), n);
  dst[n] = '\0';
}

std::string SignalText(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return "crashed: killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  return "stopped";
}

class IsolatedPlugin final : public Controller {
 public:
  IsolatedPlugin(int n, double dt_s, double deadline_s)
      : n_(n), dt_s_(dt_s), deadline_s_(deadline_s) {}
  ~IsolatedPlugin() override { Stop(); }
  IsolatedPlugin(const IsolatedPlugin&) = delete;
  IsolatedPlugin& operator=(const IsolatedPlugin&) = delete;

  /// Maps the shared memory, forks, and waits for the child to load the plugin.
  core::Status Start(const std::string& path_or_name, const std::string& world_dir,
                     const ControlSetup& setup);

  std::string name() const override { return name_; }
  int message_size() const override { return message_size_; }
  void Compute(const TickInput& in, std::span<Eigen::Vector2d> tau,
               std::span<double> alpha) override;
  std::optional<std::string> failure() const override { return failure_; }
  int failure_robot() const override { return failure_robot_; }

 private:
  std::size_t Bytes() const {
    return sizeof(Header) + 13 * static_cast<std::size_t>(n_) * sizeof(double);
  }
  Header* header() { return static_cast<Header*>(shm_); }
  double* q() { return reinterpret_cast<double*>(static_cast<char*>(shm_) + sizeof(Header)); }
  double* tau() { return q() + 2 * n_; }
  double* alpha() { return tau() + 2 * n_; }
  double* pose() { return alpha() + n_; }
  double* q_ref() { return pose() + 3 * n_; }
  double* qdot_ref() { return q_ref() + 2 * n_; }
  double* pitch_rate() { return qdot_ref() + 2 * n_; }
  // the message pages (a memfd both processes map once the child knows m): the inbox (one
  // message per edge), then the outbox (one per robot)
  std::size_t InboxDoubles() const { return edges_ * static_cast<std::size_t>(message_size_); }
  std::size_t MessageBytes() const {
    return (InboxDoubles() + static_cast<std::size_t>(n_ * message_size_)) * sizeof(double);
  }
  double* inbox() { return static_cast<double*>(messages_); }
  double* outbox() { return inbox() + InboxDoubles(); }
  bool MapMessages();
  [[noreturn]] void ChildMain(const std::string& path_or_name, const std::string& world_dir,
                              const ControlSetup& setup);
  /// The child's answer within `seconds`, or 0 with failure_ set (crash, hang, interrupt).
  char Await(double seconds, const std::string& when);
  void Stop();

  int n_;
  std::size_t edges_ = 0;
  double dt_s_, deadline_s_;
  void* shm_ = MAP_FAILED;
  int messages_fd_ = -1;
  int message_size_ = 0;
  void* messages_ = MAP_FAILED;
  pid_t child_ = -1;
  int to_child_ = -1, from_child_ = -1;
  std::string name_;
  std::optional<std::string> failure_;
  int failure_robot_ = -1;
};

core::Status IsolatedPlugin::Start(const std::string& path_or_name, const std::string& world_dir,
                                   const ControlSetup& setup) {
  static_assert(sizeof(Header) % 16 == 0);
  shm_ = ::mmap(nullptr, Bytes(), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  int down[2], up[2];
  if (shm_ == MAP_FAILED || ::pipe2(down, O_CLOEXEC) != 0) {
    return core::Internal(std::string("cannot set up the plugin process: ") + std::strerror(errno));
  }
  if (::pipe2(up, O_CLOEXEC) != 0) {
    ::close(down[0]);
    ::close(down[1]);
    return core::Internal(std::string("cannot set up the plugin process: ") + std::strerror(errno));
  }
  new (shm_) Header();
  edges_ = static_cast<std::size_t>(setup.graph->edge_count());
  messages_fd_ = ::memfd_create("tocsim-plugin-messages", MFD_CLOEXEC);
  if (messages_fd_ < 0) {
    return core::Internal(std::string("cannot set up the plugin process: ") + std::strerror(errno));
  }
  const pid_t parent = ::getpid();
  child_ = ::fork();
  if (child_ < 0)
    return core::Internal(std::string("cannot fork the plugin process: ") + std::strerror(errno));
  if (child_ == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(1);
    to_child_ = down[0];
    from_child_ = up[1];
    // everything else the parent had open (its output files, its lock) is not the child's
    for (int fd = 3; fd < 4096; ++fd) {
      if (fd != to_child_ && fd != from_child_ && fd != messages_fd_) ::close(fd);
    }
    ChildMain(path_or_name, world_dir, setup);
  }
  ::close(down[0]);
  ::close(up[1]);
  to_child_ = down[1];
  from_child_ = up[0];
  const char answer = Await(std::max(kMinLoadDeadline_s, deadline_s_), "while loading");
  if (answer == kLoaded) {
    name_ = header()->text;
    message_size_ = header()->message_size;
    if (message_size_ > 0 && !MapMessages()) {
      return core::Internal(std::string("cannot map the plugin's messages: ") +
                            std::strerror(errno));
    }
    return core::Ok{};
  }
  if (answer == kLoadFailed) {
    core::Diagnostic d = core::BadInput("", 0, header()->key, header()->text);
    d.kind = static_cast<core::ErrorKind>(header()->kind);
    return d;
  }
  return core::BadInput("", 0, "controller.plugin",
                        "'" + path_or_name + "' " + failure_.value_or("did not load"));
}

void IsolatedPlugin::ChildMain(const std::string& path_or_name, const std::string& world_dir,
                               const ControlSetup& setup) {
  // tocsim decides what a Ctrl-C means; the child goes when tocsim goes
  ::signal(SIGINT, SIG_IGN);
  ::signal(SIGTERM, SIG_IGN);
  KeepDefaultFaultSignals();  // a crash here is the parent's to report, as a signal
  const auto send = [&](char c) {
    if (::write(from_child_, &c, 1) != 1) ::_exit(1);
  };
  auto controller = LoadPluginController(path_or_name, world_dir, setup);
  if (!controller) {
    header()->kind = static_cast<int>(controller.error().kind);
    CopyText(header()->key, sizeof(header()->key), controller.error().key);
    CopyText(header()->text, kTextBytes, controller.error().message);
    send(kLoadFailed);
    ::_exit(0);
  }
  // messages between robots (ALGORITHM.md section 8) go through pages sized now that m is known
  message_size_ = (*controller)->message_size();
  if (message_size_ > 0 &&
      (::ftruncate(messages_fd_, static_cast<off_t>(MessageBytes())) != 0 || !MapMessages())) {
    header()->kind = static_cast<int>(core::ErrorKind::kInternal);
    CopyText(header()->key, sizeof(header()->key), "controller.isolate");
    CopyText(header()->text, kTextBytes,
             std::string("cannot share the plugin's messages: ") + std::strerror(errno));
    send(kLoadFailed);
    ::_exit(0);
  }
  header()->message_size = message_size_;
  CopyText(header()->text, kTextBytes, (*controller)->name());
  send(kLoaded);
  static_assert(sizeof(Eigen::Vector2d) == 2 * sizeof(double));
  static_assert(sizeof(model::Pose2) == 3 * sizeof(double));
  const auto* q = reinterpret_cast<const Eigen::Vector2d*>(this->q());
  auto* tau = reinterpret_cast<Eigen::Vector2d*>(this->tau());
  const auto* pose = reinterpret_cast<const model::Pose2*>(this->pose());
  const auto* q_ref = reinterpret_cast<const Eigen::Vector2d*>(this->q_ref());
  const auto* qdot_ref = reinterpret_cast<const Eigen::Vector2d*>(this->qdot_ref());
  model::LeaderState leader;
  char c = 0;
  while (::read(to_child_, &c, 1) == 1 && c == kTick) {
    const Header& h = *header();
    TickInput in{h.t,
                 std::span<const Eigen::Vector2d>(q, n_),
                 Eigen::Vector2d(h.q_r[0], h.q_r[1]),
                 Eigen::Vector2d(h.qdot_r[0], h.qdot_r[1]),
                 {},
                 {}};
    if (h.poses) in.pose = std::span<const model::Pose2>(pose, n_);
    if (h.gyros) in.pitch_rate = std::span<const double>(pitch_rate(), n_);
    if (message_size_ > 0) {
      in.inbox = std::span<const double>(inbox(), InboxDoubles());
      in.outbox = std::span<double>(outbox(), static_cast<std::size_t>(n_ * message_size_));
    }
    if (h.formation) {
      in.q_ref = std::span<const Eigen::Vector2d>(q_ref, n_);
      in.qdot_ref = std::span<const Eigen::Vector2d>(qdot_ref, n_);
      leader = {{h.leader[0], h.leader[1], h.leader[2]}, h.leader[3], h.leader[4]};
      in.leader = &leader;
    }
    (*controller)->Compute(in, std::span<Eigen::Vector2d>(tau, n_), std::span<double>(alpha(), n_));
    if (auto f = (*controller)->failure()) {
      CopyText(header()->text, kTextBytes, *f);
      header()->robot = (*controller)->failure_robot();
      send(kFailed);
    } else {
      send(kDone);
    }
  }
  controller->reset();  // the plugin's destroy
  ::_exit(0);
}

char IsolatedPlugin::Await(double seconds, const std::string& when) {
  pollfd p{from_child_, POLLIN, 0};
  const int ms = static_cast<int>(std::ceil(seconds * 1000.0));
  const int r = ::poll(&p, 1, ms);
  char c = 0;
  if (r > 0 && ::read(from_child_, &c, 1) == 1) return c;
  // no answer: a hang (timeout), a crash (EOF) or our own interrupt (EINTR)
  std::string what;
  if (r == 0) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "did not answer within the %.3g s deadline", seconds);
    what = buf;
    ::kill(child_, SIGKILL);
  } else if (r < 0 && errno == EINTR) {
    what = "was interrupted";
    ::kill(child_, SIGKILL);
  }
  int status = 0;
  if (::waitpid(child_, &status, 0) == child_) {
    if (what.empty()) what = SignalText(status);
    child_ = -1;
  }
  failure_ = what + " " + when;
  return 0;
}

void IsolatedPlugin::Compute(const TickInput& in, std::span<Eigen::Vector2d> tau,
                             std::span<double> alpha) {
  TOCSIM_DCHECK(static_cast<int>(tau.size()) == n_ && in.q.size() == tau.size());
  std::fill(tau.begin(), tau.end(),
            Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()));
  if (failure_ || child_ < 0) return;
  Header& h = *header();
  h.t = in.t_s;
  h.q_r[0] = in.q_r[0];
  h.q_r[1] = in.q_r[1];
  h.qdot_r[0] = in.qdot_r[0];
  h.qdot_r[1] = in.qdot_r[1];
  std::memcpy(q(), in.q.data(), 2 * n_ * sizeof(double));
  // revision 2: the poses, and the formation's plan and leader
  TOCSIM_DCHECK(in.pose.empty() || in.pose.size() == in.q.size());
  h.poses = in.pose.empty() ? 0 : 1;
  if (h.poses) std::memcpy(pose(), in.pose.data(), 3 * n_ * sizeof(double));
  // revision 3: the gyros
  TOCSIM_DCHECK(in.pitch_rate.empty() || in.pitch_rate.size() == in.q.size());
  h.gyros = in.pitch_rate.empty() ? 0 : 1;
  if (h.gyros) std::memcpy(pitch_rate(), in.pitch_rate.data(), n_ * sizeof(double));
  h.formation = in.leader != nullptr && !in.q_ref.empty() ? 1 : 0;
  if (h.formation) {
    std::memcpy(q_ref(), in.q_ref.data(), 2 * n_ * sizeof(double));
    std::memcpy(qdot_ref(), in.qdot_ref.data(), 2 * n_ * sizeof(double));
    const model::LeaderState& l = *in.leader;
    const double leader[5] = {l.pose.x_m, l.pose.y_m, l.pose.yaw_rad, l.v_mps, l.omega_radps};
    std::copy(std::begin(leader), std::end(leader), std::begin(h.leader));
  }
  if (message_size_ > 0) {
    TOCSIM_DCHECK(in.inbox.size() == InboxDoubles() &&
                  in.outbox.size() == static_cast<std::size_t>(n_ * message_size_));
    std::copy(in.inbox.begin(), in.inbox.end(), inbox());
    std::copy(in.outbox.begin(), in.outbox.end(), outbox());
  }
  const std::string when = "at " + TickText(in.t_s, dt_s_);
  const char go = kTick;
  if (::write(to_child_, &go, 1) != 1) {
    Await(0.0, when);
    return;
  }
  const char answer = Await(deadline_s_, when);
  if (answer == kFailed) {
    failure_ = h.text;
    failure_robot_ = h.robot;
    return;
  }
  if (answer != kDone) {
    if (!failure_) failure_ = "sent an unexpected answer " + when;
    failure_ = "the plugin '" + name_ + "' (isolated) " + *failure_;
    return;
  }
  const auto* shared_tau = reinterpret_cast<const Eigen::Vector2d*>(this->tau());
  std::copy(shared_tau, shared_tau + n_, tau.begin());
  std::memcpy(alpha.data(), this->alpha(), n_ * sizeof(double));
  if (message_size_ > 0) std::copy(outbox(), outbox() + in.outbox.size(), in.outbox.begin());
}

bool IsolatedPlugin::MapMessages() {
  messages_ = ::mmap(nullptr, MessageBytes(), PROT_READ | PROT_WRITE, MAP_SHARED, messages_fd_, 0);
  return messages_ != MAP_FAILED;
}

void IsolatedPlugin::Stop() {
  if (to_child_ >= 0) ::close(to_child_);  // EOF: the child destroys the plugin and exits
  if (child_ > 0) {
    pollfd p{from_child_, POLLIN, 0};
    ::poll(&p, 1, 1000);  // the pipe closes when the child exits
    ::kill(child_, SIGKILL);
    ::waitpid(child_, nullptr, 0);
  }
  if (from_child_ >= 0) ::close(from_child_);
  if (shm_ != MAP_FAILED) ::munmap(shm_, Bytes());
  if (messages_ != MAP_FAILED) ::munmap(messages_, MessageBytes());
  if (messages_fd_ >= 0) ::close(messages_fd_);
}

}  // namespace

core::Result<std::unique_ptr<Controller>> LoadIsolatedPluginController(
    const std::string& path_or_name, const std::string& world_dir, const ControlSetup& setup,
    double deadline_s) {
  TOCSIM_CHECK(setup.graph != nullptr && deadline_s > 0.0);
  auto plugin = std::make_unique<IsolatedPlugin>(setup.graph->size(), setup.dt_s, deadline_s);
  if (auto s = plugin->Start(path_or_name, world_dir, setup); !s) return s.error();
  return std::unique_ptr<Controller>(std::move(plugin));
}

}  // namespace tocsim::control
