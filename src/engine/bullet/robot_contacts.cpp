#include "engine/bullet/robot_contacts.h"

#include <algorithm>
#include <string>

#include <btBulletDynamicsCommon.h>

#include "engine/bullet/bullet_math.h"

namespace tocsim::engine {

void ContactState::Reset(std::size_t robots, std::size_t links) {
  touches.assign(robots, 0);
  ground_N.resize(robots);
  for (std::vector<double>& g : ground_N) g.assign(links, 0.0);
  support_x_B.resize(robots);
  for (std::vector<double>& x : support_x_B) x.clear();
}

void PairContacts::Clear() {
  pairs.clear();
  impulse_Ns.clear();
  first.clear();
}

void ScanContacts(const btDispatcher& dispatcher, std::span<const int> robots,
                  std::span<const RobotHandles> handles, const Eigen::Isometry3d& X_PB,
                  std::size_t links, double h, double at, ContactState* state,
                  PairContacts* pairs) {
  for (const int i : robots) {
    state->ground_N[i].assign(links, 0.0);
    state->support_x_B[i].clear();
  }
  btDispatcher& d = const_cast<btDispatcher&>(dispatcher);
  // URDF link indices (Bullet's + 1) of the wheels: every robot is built from one URDF
  const int right = handles.empty() ? -1 : handles[0].right_link + 1;
  const int left = handles.empty() ? -1 : handles[0].left_link + 1;
  for (int m = 0; m < d.getNumManifolds(); ++m) {
    const btPersistentManifold* pm = d.getManifoldByIndexInternal(m);
    const int a = pm->getBody0()->getUserIndex(), b = pm->getBody1()->getUserIndex();
    double impulse = 0.0;  // over this step
    for (int c = 0; c < pm->getNumContacts(); ++c) {
      const double p = pm->getContactPoint(c).getAppliedImpulse();
      if (p > kContactImpulse_Ns) impulse += p;
    }
    if (impulse <= 0.0) continue;
    if (a >= 0) state->touches[a] = 1;
    if (b >= 0) state->touches[b] = 1;
    if (a >= 0 && b >= 0 && a != b) {
      const std::pair<int, int> pair(std::min(a, b), std::max(a, b));
      const auto it = std::find(pairs->pairs.begin(), pairs->pairs.end(), pair);
      if (it == pairs->pairs.end()) {
        pairs->pairs.push_back(pair);
        pairs->impulse_Ns.push_back(impulse);
        pairs->first.push_back(at);
      } else {
        pairs->impulse_Ns[it - pairs->pairs.begin()] += impulse;
      }
      continue;
    }
    // the ground against one robot's link: its load, and where a caster touches
    const bool robot_is_0 = a >= 0;
    const btCollisionObject* body = robot_is_0 ? pm->getBody0() : pm->getBody1();
    const int robot = robot_is_0 ? a : b;
    if (robot < 0) continue;
    const int link = body->getUserIndex2();
    state->ground_N[robot][link] += impulse / h;
    if (link == right || link == left) continue;
    const Eigen::Isometry3d X_WB = ToEigen(handles[robot].body->getBaseWorldTransform()) * X_PB;
    const Eigen::Isometry3d X_BW = X_WB.inverse();
    for (int c = 0; c < pm->getNumContacts(); ++c) {
      const btManifoldPoint& p = pm->getContactPoint(c);
      if (p.getAppliedImpulse() <= kContactImpulse_Ns) continue;
      const btVector3 p_W = robot_is_0 ? p.getPositionWorldOnA() : p.getPositionWorldOnB();
      state->support_x_B[robot].push_back((X_BW * ToEigen(p_W)).x());
    }
  }
}

void ContactRecord::Record(std::span<const PairContacts> islands, double t_s, double dt_s,
                           model::RigidReport* report) {
  struct Touch {
    double first;
    std::size_t island, index;
  };
  std::vector<Touch> order;
  for (std::size_t k = 0; k < islands.size(); ++k) {
    for (std::size_t j = 0; j < islands[k].pairs.size(); ++j) {
      order.push_back({islands[k].first[j], k, j});
    }
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const Touch& a, const Touch& b) { return a.first < b.first; });
  model::RobotContacts& rc = report->contacts;
  std::vector<std::pair<int, int>> now;
  for (const Touch& t : order) {
    const auto& pair = islands[t.island].pairs[t.index];
    const double impulse = islands[t.island].impulse_Ns[t.index];
    rc.max_impulse_Ns = std::max(rc.max_impulse_Ns, impulse);
    rc.max_force_N = std::max(rc.max_force_N, impulse / dt_s);
    if (std::find(now.begin(), now.end(), pair) != now.end()) continue;
    now.push_back(pair);
    // a new touch: a pair that was apart after the last tick
    if (std::find(touching_.begin(), touching_.end(), pair) != touching_.end()) continue;
    ++rc.count;
    if (std::find(rc.pairs.begin(), rc.pairs.end(), pair) == rc.pairs.end())
      rc.pairs.push_back(pair);
    if (!rc.first_t_s) {
      rc.first_t_s = t_s;
      report->warnings.push_back(
          {"robot_contact",
           "robots " + std::to_string(pair.first) + " and " + std::to_string(pair.second) +
               " touched at t = " + std::to_string(t_s) +
               " s: contact forces between robots are outside the paper's model (summary.json "
               "robot_contacts counts them)"});
    }
  }
  touching_ = std::move(now);
}

}  // namespace tocsim::engine
