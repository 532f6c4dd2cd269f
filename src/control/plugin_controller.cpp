// Plugin controllers: a law in a shared library, reached through the C ABI of tocsim_plugin.h
// (dlopen / dlsym), wrapped as a Controller.
#include "control/plugin_controller.h"

#include <algorithm>
#include <atomic>
#include <csetjmp>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>

#include <dlfcn.h>
#include <signal.h>
#include <unistd.h>

#include "control/plugin_checks.h"
#include "control/tocsim_plugin.h"
#include "core/check.h"

#ifndef TOCSIM_PLUGIN_DIR
#define TOCSIM_PLUGIN_DIR ""
#endif
#ifndef TOCSIM_INSTALL_BINDIR
#define TOCSIM_INSTALL_BINDIR "bin"
#endif
#ifndef TOCSIM_INSTALL_LIBDIR
#define TOCSIM_INSTALL_LIBDIR "lib"
#endif

namespace tocsim::control {
namespace {

namespace fs = std::filesystem;

// the graph's CSR arrays go to the plugin without a copy
static_assert(std::is_same_v<int, std::int32_t>, "the plugin ABI passes the graph's int arrays");
static_assert(sizeof(unsigned char) == sizeof(std::uint8_t));
static_assert(TOCSIM_PLUGIN_MAX_MESSAGE == kMaxMessageSize);
// the wheel speeds of robot i sit at q[2i], q[2i+1]
static_assert(sizeof(Eigen::Vector2d) == 2 * sizeof(double));
// the pose of robot i sits at pose[3i] .. pose[3i+2] (revision 2)
static_assert(sizeof(model::Pose2) == 3 * sizeof(double) &&
              std::is_standard_layout_v<model::Pose2>);

// --- a fault inside an in-process plugin's code ---------------------------------------------
// A crash in a plugin would kill tocsim with no word about it. While tocsim is inside a plugin's
// compute, SIGSEGV, SIGBUS, SIGFPE, SIGILL and SIGABRT jump back out of it: the tick fails naming
// the plugin, the tick and the signal, and the run stops as for any plugin failure (its folder
// written up to the tick before). Inside the plugin's other functions (name, create), they print
// the same and exit 1: nothing has been written yet. The isolated child keeps the default, so
// that its parent sees the signal; outside a plugin they keep their default action.
constexpr int kFaultSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
std::atomic<bool> g_in_plugin{false};
std::atomic<bool> g_can_jump{false};
std::atomic<bool> g_fault_messages{true};
char g_fault_text[1024] = {};  // written before each call, read only by the handler
sigjmp_buf g_fault_jump;

extern "C" void OnPluginFault(int sig) {
  if (!g_in_plugin.load()) {
    ::signal(sig, SIG_DFL);
    ::raise(sig);
    return;
  }
  if (g_can_jump.load()) {
    g_in_plugin.store(false);
    g_can_jump.store(false);
    siglongjmp(g_fault_jump, sig);
  }
  // async-signal-safe: write(2) of prepared text and the signal's number
  char number[16];
  int len = 0;
  for (int v = sig; v > 0 && len < 15; v /= 10) number[len++] = static_cast<char>('0' + v % 10);
  const char* head = "tocsim: error: ";
  (void)!::write(2, head, std::strlen(head));
  (void)!::write(2, g_fault_text, std::strlen(g_fault_text));
  const char* mid = " (signal ";
  (void)!::write(2, mid, std::strlen(mid));
  while (len > 0) (void)!::write(2, &number[--len], 1);
  const char* tail =
      "); run it with `isolate: true` to stop cleanly with the run folder written up to that "
      "tick\n";
  (void)!::write(2, tail, std::strlen(tail));
  ::_exit(1);
}

void InstallFaultHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    // an alternate stack, so that a plugin's stack overflow still gets its message
    static std::vector<char> alt(std::max<std::size_t>(SIGSTKSZ, 64 * 1024));
    stack_t ss{};
    ss.ss_sp = alt.data();
    ss.ss_size = alt.size();
    ::sigaltstack(&ss, nullptr);
    struct sigaction sa {};
    sa.sa_handler = OnPluginFault;
    sa.sa_flags = SA_ONSTACK | SA_NODEFER;
    sigemptyset(&sa.sa_mask);
    for (const int sig : kFaultSignals) ::sigaction(sig, &sa, nullptr);
  });
}

// marks the calls into a plugin: a fault inside says `what` (plugin, function, tick)
class InPlugin {
 public:
  explicit InPlugin(const std::string& what) {
    if (!g_fault_messages.load()) return;
    const std::size_t n = std::min(what.size(), sizeof(g_fault_text) - 1);
    std::memcpy(g_fault_text, what.data(), n);
    g_fault_text[n] = '\0';
    g_in_plugin.store(true);
  }
  ~InPlugin() { g_in_plugin.store(false); }
  InPlugin(const InPlugin&) = delete;
  InPlugin& operator=(const InPlugin&) = delete;
};

// true when `text` is valid UTF-8 (RFC 3629: no overlong forms, no surrogates) without control
// characters: a name that goes into JSON and messages
bool IsPrintableUtf8(const std::string& text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t extra = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the second byte's range
    if (c < 0x80) {
      if (c < 0x20 || c == 0x7F) return false;
    } else if (c >= 0xC2 && c <= 0xDF) {
      extra = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      extra = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      extra = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return false;
    }
    if (i + extra >= text.size()) return false;
    for (std::size_t k = 1; k <= extra; ++k) {
      const auto b = static_cast<unsigned char>(text[i + k]);
      if (k == 1 ? (b < lo || b > hi) : (b < 0x80 || b > 0xBF)) return false;
    }
    i += 1 + extra;
  }
  return true;
}

core::Diagnostic PluginError(const std::string& path, const std::string& what) {
  return core::BadInput("", 0, "controller.plugin", "'" + path + "': " + what);
}

/// dlclose on destruction.
struct LibraryCloser {
  void operator()(void* lib) const { dlclose(lib); }
};
using Library = std::unique_ptr<void, LibraryCloser>;

/// The entry points of one loaded plugin: five required, later revisions optional.
struct PluginApi {
  tocsim_plugin_abi_version_fn abi_version = nullptr;
  tocsim_plugin_name_fn name = nullptr;
  tocsim_plugin_create_fn create = nullptr;
  tocsim_plugin_compute_fn compute = nullptr;
  tocsim_plugin_destroy_fn destroy = nullptr;
  tocsim_plugin_message_size_fn message_size = nullptr;  ///< optional (revision 1)
};

// the plugin's own name (its file's stem when it gives none)
core::Result<std::string> PluginName(const PluginApi& api, const std::string& path) {
  const char* raw_name = nullptr;
  {
    const InPlugin inside("the plugin '" + path + "' crashed in tocsim_plugin_name");
    raw_name = api.name();
  }
  const std::string name = raw_name && *raw_name ? raw_name : fs::path(path).stem().string();
  if (name.size() > 200 || !IsPrintableUtf8(name)) {
    // the name goes into summary.json and every message: refused before the run, not after it
    return PluginError(path,
                       "tocsim_plugin_name returned a name that is not printable UTF-8 "
                       "text of at most 200 bytes");
  }
  return name;
}

// m of revision 1 (0 without tocsim_plugin_message_size)
int MessageSize(const PluginApi& api, void* handle, const std::string& name,
                const std::string& path) {
  if (!api.message_size) return 0;
  const InPlugin inside("the plugin '" + name + "' (" + path +
                        ") crashed in tocsim_plugin_message_size");
  return api.message_size(handle);
}

template <typename Fn>
bool Resolve(void* lib, const char* symbol, Fn* fn) {
  *fn = reinterpret_cast<Fn>(dlsym(lib, symbol));
  return *fn != nullptr;
}

class PluginController final : public Controller {
 public:
  PluginController(Library lib, const PluginApi& api, void* handle, std::string name,
                   std::string path, int n, int message_size, double dt_s,
                   std::vector<std::vector<double>> setup_arrays)
      : lib_(std::move(lib)),
        api_(api),
        handle_(handle),
        name_(std::move(name)),
        path_(std::move(path)),
        tau_flat_(2 * static_cast<std::size_t>(n)),
        message_size_(message_size),
        dt_s_(dt_s),
        setup_arrays_(std::move(setup_arrays)) {}
  // before lib_ closes the library; a plugin that crashed is not called again
  ~PluginController() override {
    if (!faulted_) api_.destroy(handle_);
  }
  PluginController(const PluginController&) = delete;
  PluginController& operator=(const PluginController&) = delete;

  std::string name() const override { return name_; }
  int message_size() const override { return message_size_; }

  void Compute(const TickInput& in, std::span<Eigen::Vector2d> tau,
               std::span<double> alpha) override {
    TOCSIM_DCHECK(2 * tau.size() == tau_flat_.size() && alpha.size() == tau.size());
    TOCSIM_DCHECK(in.q.size() == tau.size());
    // the tick in the ABI's layout: Eigen::Vector2d is two packed doubles, so q is already flat
    tocsim_plugin_tick tick{};
    tick.struct_size = sizeof(tocsim_plugin_tick);
    tick.t = in.t_s;
    tick.q = in.q.empty() ? nullptr : in.q.data()->data();
    tick.q_r[0] = in.q_r[0];
    tick.q_r[1] = in.q_r[1];
    tick.qdot_r[0] = in.qdot_r[0];
    tick.qdot_r[1] = in.qdot_r[1];
    tick.message_size = message_size_;
    tick.inbox = message_size_ > 0 ? in.inbox.data() : nullptr;
    tick.outbox = message_size_ > 0 ? in.outbox.data() : nullptr;
    // revision 2: poses always, the plan and the leader with a formation (NULL / NaN without)
    tick.pose = in.pose.empty() ? nullptr : &in.pose.data()->x_m;
    tick.q_ref = in.q_ref.empty() ? nullptr : in.q_ref.data()->data();
    tick.qdot_ref = in.qdot_ref.empty() ? nullptr : in.qdot_ref.data()->data();
    std::fill(std::begin(tick.leader), std::end(tick.leader),
              std::numeric_limits<double>::quiet_NaN());
    if (in.leader != nullptr) {
      const model::LeaderState& l = *in.leader;
      tick.leader[0] = l.pose.x_m;
      tick.leader[1] = l.pose.y_m;
      tick.leader[2] = l.pose.yaw_rad;
      tick.leader[3] = l.v_mps;
      tick.leader[4] = l.omega_radps;
    }
    // revision 3: the gyros (NULL when the caller has none)
    tick.pitch_rate = in.pitch_rate.empty() ? nullptr : in.pitch_rate.data();
    // the plugin writes into a flat buffer; NaN marks anything it leaves unwritten
    std::fill(tau_flat_.begin(), tau_flat_.end(), std::numeric_limits<double>::quiet_NaN());
    int status = 0;
    if (faulted_) return;  // its state is gone; the tick loop has stopped the run already
    if (g_fault_messages.load()) {
      // the mask is not saved (a syscall per tick); SA_NODEFER leaves the signal unblocked
      const int sig = sigsetjmp(g_fault_jump, 0);
      if (sig != 0) {
        faulted_ = true;
        failure_ = "the plugin '" + name_ + "' (" + path_ +
                   ") crashed in tocsim_plugin_compute at " + TickText(in.t_s, dt_s_) +
                   " (signal " + std::to_string(sig) + ", " + strsignal(sig) +
                   "); run it with isolate: true to keep tocsim out of its reach";
        return;
      }
      g_can_jump.store(true);
      g_in_plugin.store(true);
      status = api_.compute(handle_, &tick, tau_flat_.data(), alpha.data());
      g_in_plugin.store(false);
      g_can_jump.store(false);
    } else {
      status = api_.compute(handle_, &tick, tau_flat_.data(), alpha.data());
    }
    if (status != 0 && !failure_) {
      failure_ = "the plugin '" + path_ + "' returned status " + std::to_string(status) +
                 " from tocsim_plugin_compute at t = " + std::to_string(in.t_s) + " s";
    }
    // what the plugin returned is checked before the clamp or the trace sees it
    if (!failure_) {
      if (auto bad = CheckPluginOutput(tau_flat_, alpha, in.t_s, dt_s_)) {
        failure_ = "the plugin '" + path_ + "' " + bad->text;
        failure_robot_ = bad->robot;
      }
    }
    for (std::size_t i = 0; i < tau.size(); ++i) {
      tau[i] = Eigen::Vector2d(tau_flat_[2 * i], tau_flat_[2 * i + 1]);
    }
  }

  std::optional<std::string> failure() const override { return failure_; }
  int failure_robot() const override { return failure_robot_; }

 private:
  Library lib_;
  PluginApi api_;
  void* handle_;
  std::string name_;
  std::string path_;
  std::vector<double> tau_flat_;
  int message_size_;
  double dt_s_;
  /// what the setup's arrays (offsets, robot_c1, ...) point to, until destroy
  std::vector<std::vector<double>> setup_arrays_;
  std::optional<std::string> failure_;
  int failure_robot_ = -1;
  bool faulted_ = false;  ///< a signal jumped out of its compute
};

// the setup's revision-4 fields: each robot's c1, c2 and tau_max in a heterogeneous team (in the
// speeds the plugin sees), NULL for identical robots; `team` receives the 3n doubles they point to
void FillTeam(const ControlSetup& setup, tocsim_plugin_setup* s, std::vector<double>* team) {
  s->robot_c1 = s->robot_c2 = s->robot_tau_max = nullptr;
  if (setup.robots.empty()) return;
  const std::size_t n = setup.robots.size();
  const model::PerRobot<Eigen::Matrix2d> C = setup.LawC();
  team->resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    (*team)[i] = C[i](0, 0);
    (*team)[n + i] = C[i](0, 1);
    (*team)[2 * n + i] = setup.robots[i].tau_max_Nm;
  }
  s->robot_c1 = team->data();
  s->robot_c2 = team->data() + n;
  s->robot_tau_max = team->data() + 2 * n;
}

// the setup's revision-2 fields: the resolved formation, or 0 / NULL / NaN without one;
// `offsets` receives the 2n flat offsets that s->offsets points to
void FillFormation(const ControlSetup& setup, tocsim_plugin_setup* s,
                   std::vector<double>* offsets) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s->has_formation = 0;
  s->offsets = nullptr;
  s->r = s->b = s->bandwidth = s->damping = s->v_min = s->v_bound = s->w_bound = nan;
  if (!setup.formation) return;
  const Formation& f = *setup.formation;
  offsets->clear();
  for (const Eigen::Vector2d& d : f.offsets) {
    offsets->push_back(d[0]);
    offsets->push_back(d[1]);
  }
  s->has_formation = 1;
  s->offsets = offsets->data();
  s->r = f.r_m;
  s->b = f.b_m;
  s->bandwidth = f.bandwidth_radps;
  s->damping = f.damping;
  s->v_min = f.v_min_mps;
  s->v_bound = f.v_bound_mps;
  s->w_bound = f.w_bound_radps;
}

// the setup's arrays (revisions 2 and 4), which the plugin may keep pointers into until destroy:
// the buffers are moved into the result, never copied
std::vector<std::vector<double>> FillArrays(const ControlSetup& setup, tocsim_plugin_setup* s) {
  std::vector<std::vector<double>> arrays(2);
  FillFormation(setup, s, &arrays[0]);
  FillTeam(setup, s, &arrays[1]);
  return arrays;
}

}  // namespace

std::string BuiltPluginDir() { return TOCSIM_PLUGIN_DIR; }

std::string InstalledPluginDir() {
  // the file this function was loaded from: libtocsim, or the program (dladdr names it "")
  Dl_info info{};
  fs::path self;
  if (dladdr(reinterpret_cast<void*>(&InstalledPluginDir), &info) != 0 &&
      info.dli_fname != nullptr && info.dli_fname[0] == '/') {
    self = info.dli_fname;
  } else {
    std::error_code ec;
    self = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return "";
  }
  std::error_code ec;
  const fs::path dir = fs::weakly_canonical(self, ec).parent_path();
  if (ec) return "";
  // PREFIX/BINDIR or PREFIX/LIBDIR: strip that suffix to find PREFIX
  for (const char* suffix_text : {TOCSIM_INSTALL_BINDIR, TOCSIM_INSTALL_LIBDIR}) {
    const fs::path suffix(suffix_text);
    fs::path prefix = dir;
    bool match = true;
    for (auto part = std::distance(suffix.begin(), suffix.end()); part > 0; --part) {
      auto it = suffix.begin();
      std::advance(it, part - 1);
      if (prefix.filename() != *it) match = false;
      prefix = prefix.parent_path();
    }
    if (!match) continue;
    const fs::path plugins = prefix / TOCSIM_INSTALL_LIBDIR / "tocsim" / "plugins";
    if (fs::is_directory(plugins, ec)) return plugins.string();
  }
  return "";
}

std::vector<std::string> PluginCandidates(const std::string& path_or_name,
                                          const std::string& world_dir) {
  if (path_or_name.find('/') != std::string::npos) return {path_or_name};
  const fs::path dir = world_dir.empty() ? fs::path(".") : fs::path(world_dir);
  const std::string lib_name = "lib" + path_or_name + ".so";
  std::vector<std::string> out = {(dir / path_or_name).lexically_normal().string(),
                                  (dir / lib_name).lexically_normal().string()};
  // $TOCSIM_PLUGIN_PATH: folders, colon-separated (empty entries skipped)
  if (const char* env = std::getenv("TOCSIM_PLUGIN_PATH"); env != nullptr) {
    std::string_view rest(env);
    while (!rest.empty()) {
      const std::size_t colon = rest.find(':');
      const std::string_view entry = rest.substr(0, colon);
      if (!entry.empty()) out.push_back((fs::path(entry) / lib_name).string());
      rest = colon == std::string_view::npos ? std::string_view() : rest.substr(colon + 1);
    }
  }
  if (const std::string installed = InstalledPluginDir(); !installed.empty()) {
    out.push_back((fs::path(installed) / lib_name).string());
  }
  if (!BuiltPluginDir().empty()) out.push_back((fs::path(BuiltPluginDir()) / lib_name).string());
  return out;
}

core::Result<std::unique_ptr<Controller>> LoadPluginController(const std::string& path_or_name,
                                                               const std::string& world_dir,
                                                               const ControlSetup& setup) {
  TOCSIM_CHECK(setup.graph != nullptr);
  // find the library
  const std::vector<std::string> candidates = PluginCandidates(path_or_name, world_dir);
  std::string path;
  for (const std::string& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) {
      path = c;
      break;
    }
  }
  if (path.empty()) {
    std::string searched;
    for (const std::string& c : candidates) searched += (searched.empty() ? "" : ", ") + c;
    return PluginError(path_or_name, candidates.size() == 1
                                         ? "no such file"
                                         : "no such plugin (looked for " + searched + ")");
  }

  // load it; RTLD_LOCAL keeps two plugins' symbols apart
  dlerror();
  Library lib(dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL));
  if (!lib) {
    const char* why = dlerror();
    return PluginError(
        path, std::string("not a loadable shared library (") + (why ? why : "dlopen failed") + ")");
  }
  PluginApi api;
  const std::pair<const char*, bool> symbols[] = {
      {"tocsim_plugin_abi_version",
       Resolve(lib.get(), "tocsim_plugin_abi_version", &api.abi_version)},
      {"tocsim_plugin_name", Resolve(lib.get(), "tocsim_plugin_name", &api.name)},
      {"tocsim_plugin_create", Resolve(lib.get(), "tocsim_plugin_create", &api.create)},
      {"tocsim_plugin_compute", Resolve(lib.get(), "tocsim_plugin_compute", &api.compute)},
      {"tocsim_plugin_destroy", Resolve(lib.get(), "tocsim_plugin_destroy", &api.destroy)},
  };
  for (const auto& [symbol, found] : symbols) {
    if (!found) {
      return PluginError(path, std::string("missing symbol ") + symbol +
                                   " (a plugin exports the five functions of tocsim_plugin.h "
                                   "with C linkage)");
    }
  }

  // the ABI version must match exactly: it changes only when a field changes meaning
  const int version = api.abi_version();
  if (version != TOCSIM_PLUGIN_ABI_VERSION) {
    return PluginError(path, "built for plugin ABI version " + std::to_string(version) +
                                 ", but this tocsim speaks version " +
                                 std::to_string(TOCSIM_PLUGIN_ABI_VERSION) +
                                 " (rebuild it against this tocsim_plugin.h)");
  }
  // optional entry points of later revisions
  Resolve(lib.get(), "tocsim_plugin_message_size", &api.message_size);
  InstallFaultHandlers();
  auto name_or = PluginName(api, path);
  if (!name_or) return name_or.error();
  const std::string& name = *name_or;

  // the setup in the ABI's layout; the graph's arrays outlive the controller
  const model::Graph& g = *setup.graph;
  tocsim_plugin_setup s{};
  s.struct_size = sizeof(tocsim_plugin_setup);
  s.abi_version = TOCSIM_PLUGIN_ABI_VERSION;
  s.n = g.size();
  s.in_ptr = g.in_ptr().data();
  s.in_idx = g.in_idx().data();
  s.pinned = g.pinned_flags().data();
  s.c1 = setup.params.c1(setup.wheel_inertia);
  s.c2 = setup.params.c2();
  s.tau_max = setup.tau_max_Nm;
  s.dt = setup.dt_s;
  s.gain = setup.gain;
  s.alpha_max = setup.alpha_max;
  std::vector<std::vector<double>> arrays = FillArrays(setup, &s);
  void* handle = nullptr;
  {
    const InPlugin inside("the plugin '" + name + "' (" + path +
                          ") crashed in tocsim_plugin_create");
    handle = api.create(&s);
  }
  if (handle == nullptr) {
    return PluginError(path, "tocsim_plugin_create returned NULL: the plugin '" + name +
                                 "' refused this world (" + std::to_string(s.n) + " robots)");
  }
  // messages (revision 1): a size out of range rejects the library
  const int message_size = MessageSize(api, handle, name, path);
  if (message_size < 0 || message_size > TOCSIM_PLUGIN_MAX_MESSAGE) {
    api.destroy(handle);
    return PluginError(path, "tocsim_plugin_message_size returned " + std::to_string(message_size) +
                                 " (allowed: 0 to " + std::to_string(TOCSIM_PLUGIN_MAX_MESSAGE) +
                                 " doubles)");
  }
  return std::unique_ptr<Controller>(std::make_unique<PluginController>(
      std::move(lib), api, handle, name, path, s.n, message_size, s.dt, std::move(arrays)));
}

void KeepDefaultFaultSignals() { g_fault_messages.store(false); }

}  // namespace tocsim::control
