#include "io/trace_writer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

#include "io/run_folder.h"
#include "io/trace_h5.h"
#include "model/trace_column.h"

namespace tocsim::io {

std::string TraceHeader(bool with_slip, bool with_formation) {
  std::string h;
  for (const model::TraceColumnInfo& c : model::kTraceColumns) {
    if (!model::InTrace(c, with_slip, with_formation)) continue;
    if (!h.empty()) h += ',';
    h += c.name;
  }
  return h + "\n";
}

namespace {

// room for any number to_chars writes ("-2.2250738585072014e-308" is 24) or a robot index, and
// the comma after it
constexpr std::size_t kNumberRoom = 32;
constexpr std::size_t kChunkBytes = std::size_t{1} << 20;

// the shortest decimal that reads back as `value`, at `p`; returns the end
char* WriteNumber(char* p, double value) {
  // to_chars would write a NaN with its sign bit as "-nan"; the trace has one word for NaN
  if (std::isnan(value)) return std::copy_n("nan", 3, p);
  // infinities come out as "inf" and "-inf"
  return std::to_chars(p, p + kNumberRoom, value).ptr;
}

}  // namespace

void AppendNumber(std::string* out, double value) {
  char buf[kNumberRoom];
  out->append(buf, WriteNumber(buf, value));
}

TraceWriter::TraceWriter(const std::filesystem::path& path, int log_every, std::int64_t last_tick,
                         bool with_slip, bool with_formation)
    : file_(path), log_every_(log_every), last_tick_(last_tick) {
  file_.Write(TraceHeader(with_slip, with_formation));
  for (const model::TraceColumnInfo& c : model::kTraceColumns) {
    if (model::InTrace(c, with_slip, with_formation)) columns_.push_back(&c);
  }
  buffer_.resize(kChunkBytes + kNumberRoom * model::kTraceColumns.size());
}

void TraceWriter::Flush() {
  file_.Write(std::string_view(buffer_.data(), used_));
  used_ = 0;
}

void TraceWriter::OnTick(const model::TickView& view) {
  if (view.k % log_every_ != 0 && view.k != last_tick_) return;
  // the time is the same on every row of the tick: formatted once
  char t_text[kNumberRoom];
  const std::size_t t_size = static_cast<std::size_t>(WriteNumber(t_text, view.t_s) - t_text);
  for (std::size_t i = 0; i < view.robots.size(); ++i) {
    if (used_ > kChunkBytes) Flush();
    // the columns of model::kTraceColumns in place, each followed by a comma; the robot index as
    // an integer; the last comma becomes the end of the line
    char* p = buffer_.data() + used_;
    for (const model::TraceColumnInfo* column : columns_) {
      const model::TraceColumnInfo& col = *column;
      if (col.column == model::TraceColumn::kT) {
        p = std::copy_n(t_text, t_size, p);
      } else if (col.column == model::TraceColumn::kRobot) {
        p = std::to_chars(p, p + kNumberRoom, i).ptr;
      } else {
        p = WriteNumber(p, col.get(view, i));
      }
      *p++ = ',';
    }
    p[-1] = '\n';
    used_ = static_cast<std::size_t>(p - buffer_.data());
  }
  if (view.k == last_tick_) Flush();
}

std::unique_ptr<TraceOutput> MakeTraceOutput(const std::filesystem::path& dir,
                                             const model::World& world, bool with_slip) {
  const model::WorldSpec& s = world.spec;
  switch (s.trace_format) {
    case model::TraceFormat::kCsv:
      return std::make_unique<TraceWriter>(In(dir, kTraceFile), s.log_every, s.tick_count(),
                                           with_slip, s.formation.enabled);
    case model::TraceFormat::kHdf5:
      return std::make_unique<Hdf5TraceWriter>(In(dir, kTraceH5File), world, with_slip);
    case model::TraceFormat::kNone:
      break;
  }
  return nullptr;
}

}  // namespace tocsim::io
