#include "view/page_data.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <set>
#include <type_traits>

namespace tocsim::view {
namespace {

using nlohmann::json;

constexpr double kDefaultFps = 60.0;           // samples per simulated second by default
constexpr std::size_t kMinAutoSamples = 1000;  // a short run keeps this many by default

// the logged ticks a sampling keeps: 0, stride, 2 stride, ... and the last
std::vector<std::size_t> KeptTicks(const RunFolderData& run, const Sampling& s) {
  std::vector<std::size_t> kept;
  for (std::size_t k = 0; k < run.ticks; k += s.stride) kept.push_back(k);
  if (kept.back() != run.ticks - 1) kept.push_back(run.ticks - 1);
  return kept;
}

// a typed column: the base64 of its little-endian values
template <typename T>
json Column(const std::vector<T>& values) {
  static_assert(std::endian::native == std::endian::little, "the page reads little-endian arrays");
  static_assert(std::is_same_v<T, double> || std::is_same_v<T, float> ||
                std::is_same_v<T, std::uint32_t>);
  const std::string_view bytes(reinterpret_cast<const char*>(values.data()),
                               values.size() * sizeof(T));
  const char* dtype = std::is_same_v<T, double> ? "f64" : std::is_same_v<T, float> ? "f32" : "u32";
  return {{"dtype", dtype}, {"b64", Base64(bytes)}};
}

// robot-major trace column `name` at the kept ticks, sample-major (k * n + i), as T
template <typename T>
std::vector<T> Sampled(const RunFolderData& run, const std::vector<std::size_t>& kept,
                       const std::string& name) {
  const std::vector<double>& c = run.trace.column(name);
  const std::size_t n = static_cast<std::size_t>(run.n_robots);
  std::vector<T> out;
  out.reserve(kept.size() * n);
  for (std::size_t k : kept) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(static_cast<T>(c[k * n + i]));
  }
  return out;
}

// the wheel joint angles at the kept ticks (rad, wrapped to [0, 2 pi)): the trapezoidal integral
// of each joint's rate (its sign times the wheel speed) over every logged tick
void WheelAngles(const RunFolderData& run, const std::vector<std::size_t>& kept,
                 std::vector<float>* right, std::vector<float>* left) {
  const std::size_t n = static_cast<std::size_t>(run.n_robots);
  const auto& wR = run.trace.column("wR");
  const auto& wL = run.trace.column("wL");
  std::vector<double> aR(n, 0.0), aL(n, 0.0);
  std::size_t next = 0;
  for (std::size_t k = 0; k < run.ticks && next < kept.size(); ++k) {
    if (k > 0) {
      const double dt = run.t(k) - run.t(k - 1);
      for (std::size_t i = 0; i < n; ++i) {
        aR[i] += 0.5 * dt * run.robot.right_sign * (wR[(k - 1) * n + i] + wR[k * n + i]);
        aL[i] += 0.5 * dt * run.robot.left_sign * (wL[(k - 1) * n + i] + wL[k * n + i]);
      }
    }
    if (kept[next] != k) continue;
    ++next;
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    for (std::size_t i = 0; i < n; ++i) {
      right->push_back(static_cast<float>(aR[i] - kTwoPi * std::floor(aR[i] / kTwoPi)));
      left->push_back(static_cast<float>(aL[i] - kTwoPi * std::floor(aL[i] / kTwoPi)));
    }
  }
}

// the widest pair of slot offsets, from which the leader's heading is recovered
std::array<std::size_t, 2> WidestPair(const std::vector<std::array<double, 2>>& d) {
  std::array<std::size_t, 2> best{0, 0};
  double widest = 0;
  for (std::size_t a = 0; a < d.size(); ++a) {
    for (std::size_t b = a + 1; b < d.size(); ++b) {
      const double w = std::hypot(d[a][0] - d[b][0], d[a][1] - d[b][1]);
      if (w > widest) widest = w, best = {a, b};
    }
  }
  return best;
}

// per-sample team values: E(t) (ALGORITHM.md section 5; against each robot's own reference in a
// formation run), the reference, and with a formation F(t) and the virtual leader behind the
// slots (s_i = p_L + R(yaw_L) d_i inverted: the heading from the widest pair of offsets, the
// position as the mean of s_i - R(yaw_L) d_i; ALGORITHM.md section 9)
void TeamColumns(const RunFolderData& run, const std::vector<std::size_t>& kept, json* cols) {
  const std::size_t n = static_cast<std::size_t>(run.n_robots);
  const auto& x = run.trace.column("x");
  const auto& y = run.trace.column("y");
  const auto& wR = run.trace.column("wR");
  const auto& wL = run.trace.column("wL");
  std::vector<double> t, E, F;
  std::vector<float> qR, qL, Lx, Ly;
  const auto pair = WidestPair(run.offsets);
  const bool baseline = run.formation && pair[0] != pair[1];
  for (std::size_t k : kept) {
    t.push_back(run.t(k));
    const std::array<double, 2> q = run.ReferenceAt(run.t(k));
    qR.push_back(static_cast<float>(q[0]));
    qL.push_back(static_cast<float>(q[1]));
    double e = 0, f = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t row = k * n + i;
      // the robot's own reference; E on the normalised speeds when the wheels differ
      const double rho = run.speed_scale.empty() ? 1.0 : run.speed_scale[i];
      std::array<double, 2> qi = {q[0] / rho, q[1] / rho};
      if (run.formation) {
        qi = {run.trace.column("wR_ref")[row], run.trace.column("wL_ref")[row]};
        f = std::max(f, std::hypot(x[row] - run.trace.column("sx")[row],
                                   y[row] - run.trace.column("sy")[row]));
      }
      e = std::max({e, rho * std::abs(wR[row] - qi[0]), rho * std::abs(wL[row] - qi[1])});
    }
    E.push_back(e);
    if (!run.formation) continue;
    F.push_back(f);
    const auto& sx = run.trace.column("sx");
    const auto& sy = run.trace.column("sy");
    double yaw = run.trace.column("syaw")[k * n];
    if (baseline) {
      const auto [a, b] = pair;
      const auto& d = run.offsets;
      yaw = std::atan2(sy[k * n + a] - sy[k * n + b], sx[k * n + a] - sx[k * n + b]) -
            std::atan2(d[a][1] - d[b][1], d[a][0] - d[b][0]);
    }
    double px = 0, py = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto& d = run.offsets[i];
      px += sx[k * n + i] - (std::cos(yaw) * d[0] - std::sin(yaw) * d[1]);
      py += sy[k * n + i] - (std::sin(yaw) * d[0] + std::cos(yaw) * d[1]);
    }
    Lx.push_back(static_cast<float>(px / n));
    Ly.push_back(static_cast<float>(py / n));
  }
  (*cols)["t"] = Column(t);
  (*cols)["E"] = Column(E);
  (*cols)["qR"] = Column(qR);
  (*cols)["qL"] = Column(qL);
  if (run.formation) {
    (*cols)["F"] = Column(F);
    (*cols)["Lx"] = Column(Lx);
    (*cols)["Ly"] = Column(Ly);
  }
}

// the robot's tree for the page: each link's parent, joint frame and axis, wheel role and visuals
// (4x4 matrices column-major, as three.js reads them)
json RobotJson(const model::RobotDescription& robot) {
  const auto matrix = [](const Eigen::Isometry3d& X) {
    const Eigen::Matrix4d m = X.matrix();
    return std::vector<double>(m.data(), m.data() + 16);
  };
  static const char* kType[] = {"box", "cylinder", "sphere", "mesh"};
  json links = json::array();
  // each visual mesh once: positions (f32, file units) and triangle indices (u32)
  json meshes = json::array();
  std::map<const model::TriangleMesh*, std::size_t> mesh_index;
  const auto mesh_of = [&](const model::TriangleMesh& m) {
    auto [it, added] = mesh_index.try_emplace(&m, meshes.size());
    if (added) {
      meshes.push_back({{"positions", Column(m.positions)}, {"indices", Column(m.indices)}});
    }
    return it->second;
  };
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    const model::Link& link = robot.links[l];
    json j;
    j["name"] = link.name;
    const int pj = link.parent_joint;
    j["parent"] = pj < 0 ? -1 : robot.joints[pj].parent_link;
    j["X_PJ"] = matrix(pj < 0 ? robot.X_BL_zero[l] : robot.joints[pj].X_PJ);
    const Eigen::Vector3d axis = pj < 0 ? Eigen::Vector3d::UnitX() : robot.joints[pj].axis_J;
    j["axis"] = {axis.x(), axis.y(), axis.z()};
    j["wheel"] = pj == robot.left_wheel_joint    ? "left"
                 : pj == robot.right_wheel_joint ? "right"
                                                 : "";
    json visuals = json::array();
    for (const model::Visual& v : link.visuals) {
      const model::Geometry& g = v.geometry;
      visuals.push_back({{"X_LG", matrix(v.X_LG)},
                         {"type", kType[static_cast<int>(g.type)]},
                         {"size", {g.box_size_m.x(), g.box_size_m.y(), g.box_size_m.z()}},
                         {"radius", g.radius_m},
                         {"length", g.length_m},
                         {"rgba", {v.rgba[0], v.rgba[1], v.rgba[2], v.rgba[3]}}});
      if (g.type == model::GeometryType::kMesh) {
        visuals.back()["mesh"] = mesh_of(*g.mesh);
        visuals.back()["scale"] = {g.mesh_scale.x(), g.mesh_scale.y(), g.mesh_scale.z()};
      }
    }
    j["visuals"] = std::move(visuals);
    links.push_back(std::move(j));
  }
  return {{"name", robot.name}, {"links", std::move(links)}, {"meshes", std::move(meshes)}};
}

// the per-robot columns the page has, with their element sizes
struct ColumnSet {
  std::vector<std::string> f64{"x", "y", "yaw"};
  std::vector<std::string> f32{"wR", "wL", "tauR", "tauL", "alpha"};
  explicit ColumnSet(const RunFolderData& run) {
    const io::CsvTable& T = run.trace;
    if (T.has("z") && T.has("roll") && T.has("pitch"))
      f32.insert(f32.end(), {"z", "roll", "pitch"});
    if (T.has("slipR") && T.has("slipL")) f32.insert(f32.end(), {"slipR", "slipL"});
    if (run.formation) f32.insert(f32.end(), {"sx", "sy", "wR_ref", "wL_ref"});
  }
};

std::size_t Base64Size(std::size_t bytes) { return 4 * ((bytes + 2) / 3); }

}  // namespace

Sampling ChooseSampling(const RunFolderData& run, std::optional<double> fps) {
  Sampling s;
  const std::size_t K = run.ticks;
  const double span = K > 1 ? run.t(K - 1) - run.t(0) : 0.0;
  const double log_dt = K > 1 ? span / static_cast<double>(K - 1) : 0.0;
  if (log_dt > 0) {
    const double want = fps ? *fps : kDefaultFps;
    s.stride = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::floor(1.0 / (want * log_dt) + 1e-9)));
    if (!fps) s.stride = std::max<std::size_t>(1, std::min(s.stride, (K - 1) / kMinAutoSamples));
  }
  s.samples = (K + s.stride - 1) / s.stride + ((K - 1) % s.stride != 0 ? 1 : 0);
  s.sample_dt_s = log_dt * static_cast<double>(s.stride);
  return s;
}

std::size_t EstimateRunBytes(const RunFolderData& run, const Sampling& sampling) {
  const ColumnSet cs(run);
  const std::size_t per_robot = 8 * cs.f64.size() + 4 * (cs.f32.size() + 2);  // + wheel angles
  const std::size_t per_tick = 8 * (run.formation ? 3 : 2) + 4 * (run.formation ? 4 : 2);
  const std::size_t n = static_cast<std::size_t>(run.n_robots);
  // the robot's meshes, each once
  std::size_t mesh_bytes = 0;
  std::set<const model::TriangleMesh*> meshes;
  for (const model::Link& link : run.robot.links) {
    for (const model::Visual& v : link.visuals) {
      const model::TriangleMesh* m = v.geometry.mesh.get();
      if (m != nullptr && meshes.insert(m).second) {
        mesh_bytes += Base64Size(4 * m->positions.size()) + Base64Size(4 * m->indices.size());
      }
    }
  }
  // the columns as base64, and around them the summary embedded whole and the robot's tree
  return Base64Size(sampling.samples * (n * per_robot + per_tick)) + run.summary.dump().size() +
         mesh_bytes + 8192;
}

json RunJson(const RunFolderData& run, const Sampling& sampling, const std::string& label) {
  const std::vector<std::size_t> kept = KeptTicks(run, sampling);
  const ColumnSet cs(run);
  json cols = json::object();
  for (const std::string& c : cs.f64) cols[c] = Column(Sampled<double>(run, kept, c));
  for (const std::string& c : cs.f32) cols[c] = Column(Sampled<float>(run, kept, c));
  std::vector<float> right, left;
  WheelAngles(run, kept, &right, &left);
  cols["wheelR"] = Column(right);
  cols["wheelL"] = Column(left);
  TeamColumns(run, kept, &cols);
  json j;
  j["label"] = label;
  j["dir"] = run.dir.string();
  j["summary"] = run.summary;
  j["n"] = run.n_robots;
  j["stride"] = sampling.stride;
  j["sample_dt"] = sampling.sample_dt_s;
  j["robot"] = RobotJson(run.robot);
  j["edges"] = run.edges;
  j["pinned"] = run.pinned;
  j["formation"] =
      run.formation ? json{{"tol", run.formation_tol_m}, {"offsets", run.offsets}} : json(nullptr);
  j["columns"] = std::move(cols);
  return j;
}

std::string Base64(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve(Base64Size(bytes.size()));
  std::size_t i = 0;
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(bytes[k]); };
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (byte(i) << 16) | (byte(i + 1) << 8) | byte(i + 2);
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63],
            kAlphabet[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = byte(i) << 16;
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (byte(i) << 16) | (byte(i + 1) << 8);
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63], '='};
  }
  return out;
}

}  // namespace tocsim::view
