#pragma once
// Worlds built in code for the tick-loop tests, and a recorder of every tick.

#include <random>
#include <vector>

#include "factory/factory.h"
#include "io/urdf_reader.h"
#include "model/tick_view.h"
#include "model/world_spec.h"
#include "sim/simulation.h"
#include "test_util.h"

namespace tocsim::sim {

/// A world of the simple test robot with the given graph and initial body velocities.
inline model::World MakeWorld(const std::vector<model::Edge>& edges, const std::vector<int>& pinned,
                              const std::vector<std::pair<double, double>>& v_omega,
                              const std::string& law, double tau_max = 0.2, double dt = 0.001,
                              double duration = 2.0) {
  model::World w;
  auto robot = io::ParseUrdf(testing::SimpleUrdf(), "simple.urdf");
  w.robot = *robot;
  w.params = *model::DeriveParams(w.robot);
  w.spec.name = "test";
  w.spec.tau_max_Nm = tau_max;
  w.spec.dt_s = dt;
  w.spec.duration_s = duration;
  w.spec.reference = {{0.0, 0.3, 0.5}};
  w.spec.controller.law = law;
  for (std::size_t i = 0; i < v_omega.size(); ++i) {
    model::InitialState s;
    s.x_m = static_cast<double>(i);
    s.v_mps = v_omega[i].first;
    s.omega_radps = v_omega[i].second;
    w.spec.robots.push_back(s);
  }
  w.spec.edges = edges;
  w.spec.pinned = pinned;
  w.graph = model::Graph::FromEdges(static_cast<int>(v_omega.size()), edges, pinned);
  return w;
}

inline std::vector<model::Edge> Complete(int n) {
  std::vector<model::Edge> e;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j) e.emplace_back(i, j);
  return e;
}

/// Records what the invariant tests need from every tick.
struct Recorder : model::TickObserver {
  std::vector<double> error, max_tau, alpha0;
  std::vector<std::vector<Eigen::Vector2d>> q;
  bool keep_q = false;
  void OnTick(const model::TickView& v) override {
    error.push_back(v.error);
    double m = 0.0;
    for (const auto& t : v.tau) m = std::max(m, t.cwiseAbs().maxCoeff());
    max_tau.push_back(m);
    alpha0.push_back(v.alpha[0]);
    if (keep_q) {
      std::vector<Eigen::Vector2d> qs;
      for (const auto& r : v.robots) qs.push_back(r.q);
      q.push_back(qs);
    }
  }
};

/// Runs the world on the ideal engine with a recorder attached.
inline model::RunSummary RunIdeal(const model::World& w, Recorder* rec) {
  auto engine = factory::MakeEngine(w, "ideal");
  auto controller = factory::MakeController(w);
  EXPECT_TRUE(engine.ok() && controller.ok());
  if (!engine || !controller) return {};
  SimOptions opt;
  if (rec) opt.observers.push_back(rec);
  auto s = Simulate(w, **engine, **controller, opt);
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().ToString());
  return s.ok() ? *s : model::RunSummary{};
}

}  // namespace tocsim::sim
