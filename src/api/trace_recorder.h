#pragma once
/// \file The trace in memory: the observer twin of io::TraceWriter (private to src/api).

#include <cstdint>
#include <vector>

#include "model/tick_view.h"
#include "model/trace_column.h"
#include "tocsim/tocsim.h"

namespace tocsim::api {

/// Keeps every `log_every`-th tick (and always the last) in trace.csv's columns and order.
class TraceRecorder final : public model::TickObserver {
 public:
  TraceRecorder(int n_robots, int log_every, std::int64_t last_tick, bool with_slip,
                bool with_formation);
  void OnTick(const model::TickView& view) override;
  const Trace& trace() const { return trace_; }
  Trace Take() { return std::move(trace_); }

 private:
  int log_every_;
  std::int64_t last_tick_;
  Trace trace_;
  std::vector<const model::TraceColumnInfo*> columns_;  // the columns kept, in order
};

}  // namespace tocsim::api
