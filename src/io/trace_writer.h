#pragma once
/// \file trace.csv: one row per robot per logged tick, written atomically (the rest of the run
/// folder: io/run_folder.h).

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/diagnostic.h"
#include "model/run_summary.h"
#include "model/tick_view.h"
#include "model/trace_column.h"
#include "model/world_spec.h"

namespace tocsim::io {

/// The trace columns, in order; slip columns only when the engine reports slip, formation columns
/// (sx, sy, syaw, wR_ref, wL_ref) only with a formation.
std::string TraceHeader(bool with_slip, bool with_formation = false);

/// Writes every `log_every`-th tick (and always the last) as CSV rows, shortest round-trip decimal
/// numbers, SI units. Nothing appears at `path` until Commit() succeeds.
class TraceWriter final : public model::TickObserver {
 public:
  TraceWriter(const std::filesystem::path& path, int log_every, std::int64_t last_tick,
              bool with_slip, bool with_formation);
  bool ok() const { return file_.ok(); }
  void OnTick(const model::TickView& view) override;
  /// Writes what is buffered (a run stopped early ends before its last tick) and publishes.
  core::Status Commit() {
    Flush();
    return file_.Commit();
  }

 private:
  core::AtomicFile file_;
  int log_every_;
  std::int64_t last_tick_;
  std::vector<const model::TraceColumnInfo*> columns_;  // the columns this trace has, in order
  // rows are formatted in place into buffer_[0, used_) and written out in chunks of about 1 MB
  void Flush();
  std::string buffer_;
  std::size_t used_ = 0;
};

/// Appends the shortest decimal that reads back as exactly `value` ("inf", "-inf", "nan" too).
void AppendNumber(std::string* out, double value);

}  // namespace tocsim::io
