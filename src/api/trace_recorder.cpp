#include "api/trace_recorder.h"

#include <iterator>
#include <sstream>
#include <string>

#include "core/check.h"
#include "io/trace_writer.h"

namespace tocsim::api {

TraceRecorder::TraceRecorder(int n_robots, int log_every, std::int64_t last_tick, bool with_slip)
    : log_every_(log_every), last_tick_(last_tick) {
  // the names come from the writer's header, so both spell the columns the same way
  std::string header = io::TraceHeader(with_slip);
  if (!header.empty() && header.back() == '\n') header.pop_back();
  std::stringstream in(header);
  for (std::string name; std::getline(in, name, ',');) trace_.names.push_back(name);
  trace_.columns.resize(trace_.names.size());
  trace_.n_robots = n_robots;
  const std::size_t samples = static_cast<std::size_t>(last_tick / log_every + 2);
  for (auto& c : trace_.columns) c.reserve(samples * static_cast<std::size_t>(n_robots));
}

void TraceRecorder::OnTick(const model::TickView& view) {
  if (view.k % log_every_ != 0 && view.k != last_tick_) return;
  TOCSIM_CHECK(static_cast<int>(view.robots.size()) == trace_.n_robots);
  for (std::size_t i = 0; i < view.robots.size(); ++i) {
    const model::RobotSample& r = view.robots[i];
    // the order of io::TraceHeader: t,robot,x,y,yaw,v,omega,wR,wL,tauR,tauL,alpha,aR,aL,z,roll,pitch[,slipR,slipL]
    const double values[] = {view.t_s,       static_cast<double>(i), r.x_m,          r.y_m,
                             r.yaw_rad,      r.v_mps,                r.omega_radps,  r.q[0],
                             r.q[1],         view.tau[i][0],         view.tau[i][1], view.alpha[i],
                             view.accel[i][0], view.accel[i][1],     r.z_m,          r.roll_rad,
                             r.pitch_rad,    r.slip_mps[0],          r.slip_mps[1]};
    TOCSIM_CHECK(trace_.columns.size() <= std::size(values));
    for (std::size_t c = 0; c < trace_.columns.size(); ++c) trace_.columns[c].push_back(values[c]);
  }
  ++trace_.rows;
}

}  // namespace tocsim::api
