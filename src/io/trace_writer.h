#pragma once
/// \file trace.csv: one row per robot per logged tick, written atomically, and the choice of
/// trace writer by `output.trace` (trace.h5: io/trace_h5.h; the rest of the run folder:
/// io/run_folder.h).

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

/// A trace being written, in one of the formats of `output.trace`: an observer of the tick loop
/// that keeps every `log_every`-th tick (and always the last). Nothing appears at its path until
/// Commit() succeeds.
class TraceOutput : public model::TickObserver {
 public:
  virtual bool ok() const = 0;
  /// Writes what is buffered (a run stopped early ends before its last tick) and publishes.
  virtual core::Status Commit() = 0;
};

/// Writes every `log_every`-th tick (and always the last) as CSV rows, shortest round-trip decimal
/// numbers, SI units.
class TraceWriter final : public TraceOutput {
 public:
  TraceWriter(const std::filesystem::path& path, int log_every, std::int64_t last_tick,
              bool with_slip, bool with_formation);
  bool ok() const override { return file_.ok(); }
  void OnTick(const model::TickView& view) override;
  core::Status Commit() override {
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

/// The trace writer of the world's `output.trace` (csv or hdf5; null for none) into folder `dir`,
/// under the run folder's name for that format (io/run_folder.h).
std::unique_ptr<TraceOutput> MakeTraceOutput(const std::filesystem::path& dir,
                                             const model::World& world, bool with_slip);

/// Appends the shortest decimal that reads back as exactly `value` ("inf", "-inf", "nan" too).
void AppendNumber(std::string* out, double value);

}  // namespace tocsim::io
