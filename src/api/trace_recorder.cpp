#include "api/trace_recorder.h"

#include <iterator>
#include <sstream>
#include <string>

#include "core/check.h"
#include "model/trace_column.h"

namespace tocsim::api {

TraceRecorder::TraceRecorder(int n_robots, int log_every, std::int64_t last_tick, bool with_slip,
                             bool with_formation)
    : log_every_(log_every), last_tick_(last_tick) {
  // the names and order of model::kTraceColumns, as trace.csv's header
  for (const model::TraceColumnInfo& c : model::kTraceColumns) {
    if (!model::InTrace(c, with_slip, with_formation)) continue;
    trace_.names.emplace_back(c.name);
    columns_.push_back(&c);
  }
  trace_.columns.resize(trace_.names.size());
  trace_.n_robots = n_robots;
  const std::size_t samples = static_cast<std::size_t>(last_tick / log_every + 2);
  for (auto& c : trace_.columns) c.reserve(samples * static_cast<std::size_t>(n_robots));
}

void TraceRecorder::OnTick(const model::TickView& view) {
  if (view.k % log_every_ != 0 && view.k != last_tick_) return;
  TOCSIM_CHECK(static_cast<int>(view.robots.size()) == trace_.n_robots);
  for (std::size_t i = 0; i < view.robots.size(); ++i) {
    for (std::size_t c = 0; c < trace_.columns.size(); ++c) {
      trace_.columns[c].push_back(columns_[c]->get(view, i));
    }
  }
  ++trace_.rows;
}

}  // namespace tocsim::api
