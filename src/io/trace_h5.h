#pragma once
/// \file trace.h5 (`output.trace: hdf5`): the trace's columns as HDF5 datasets, written with
/// libhdf5 and read back into the same table trace.csv reads into.
///
/// Layout (README, "trace.h5"): one float64 dataset per trace column, named as trace.csv's header
/// names it, shaped (samples, robots); `t` is (samples,) and `robot` is (robots,) (int64). Each
/// dataset has a `unit` attribute (SI; "" for alpha and robot). The root group has the run's
/// identity (`name`, `engine`, `law`, `seed`, `robots`, `dt`, `log_every`, `duration`) and
/// `columns`, trace.csv's header line without its newline. Datasets are chunked (samples along
/// the first axis, every robot in a chunk), shuffled and deflated, and carry no times, so the same
/// run writes the same bytes.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/diagnostic.h"
#include "io/trace_reader.h"
#include "io/trace_writer.h"
#include "model/world_spec.h"

namespace tocsim::io {

/// The deflate level of trace.h5's datasets (README: sizes at each level).
inline constexpr int kTraceH5Deflate = 1;

/// Writes trace.h5 at `path`: the file is built at `<path>.tmp.<pid>` and renamed on Commit(), so
/// nothing appears at `path` before then.
class Hdf5TraceWriter final : public TraceOutput {
 public:
  Hdf5TraceWriter(const std::filesystem::path& path, const model::World& world, bool with_slip,
                  int deflate = kTraceH5Deflate);
  ~Hdf5TraceWriter() override;
  Hdf5TraceWriter(const Hdf5TraceWriter&) = delete;
  Hdf5TraceWriter& operator=(const Hdf5TraceWriter&) = delete;

  bool ok() const override;
  void OnTick(const model::TickView& view) override;
  core::Status Commit() override;

 private:
  struct File;
  std::unique_ptr<File> file_;
};

/// Reads trace.h5 into the table trace.csv reads into: one row per robot per sample, in
/// trace.csv's column order. Bad input naming the file and the dataset when it is not a trace.
core::Result<CsvTable> ReadTraceH5(const std::filesystem::path& path);

}  // namespace tocsim::io
