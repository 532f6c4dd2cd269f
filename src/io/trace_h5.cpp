#include "io/trace_h5.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <string_view>

#include <hdf5.h>
#include <unistd.h>

#include "model/trace_column.h"

namespace tocsim::io {
namespace {

// Debian's serial libhdf5 is not thread-safe, and the API runs runs on threads (RunMany): every
// call into it holds this lock
std::mutex& Hdf5Lock() {
  static std::mutex m;
  return m;
}

// HDF5 prints its error stack to stderr unless told not to; tocsim says what went wrong itself
void Quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// values per chunk (8 bytes each): 512 KB chunks, below HDF5's 1 MB default chunk cache
constexpr hsize_t kChunkValues = hsize_t{1} << 16;

// an HDF5 id closed by `close` when it goes out of scope
class Id {
 public:
  Id() = default;
  Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Id(Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Id& operator=(Id&& o) noexcept {
    std::swap(id_, o.id_);
    std::swap(close_, o.close_);
    return *this;
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  ~Id() { Close(); }
  herr_t Close() {
    const herr_t r = id_ >= 0 && close_ != nullptr ? close_(id_) : 0;
    id_ = -1;
    return r;
  }
  bool ok() const { return id_ >= 0; }
  hid_t get() const { return id_; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

Id StringType() {
  Id t(H5Tcopy(H5T_C_S1), H5Tclose);
  if (t.ok() &&
      (H5Tset_size(t.get(), H5T_VARIABLE) < 0 || H5Tset_cset(t.get(), H5T_CSET_UTF8) < 0)) {
    return Id();
  }
  return t;
}

// a scalar attribute of `type` on `on`
bool WriteAttribute(hid_t on, const char* name, hid_t type, const void* value) {
  const Id space(H5Screate(H5S_SCALAR), H5Sclose);
  if (!space.ok()) return false;
  const Id attr(H5Acreate2(on, name, type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  return attr.ok() && H5Awrite(attr.get(), type, value) >= 0;
}

bool WriteText(hid_t on, const char* name, const std::string& text) {
  const Id type = StringType();
  const char* p = text.c_str();
  return type.ok() && WriteAttribute(on, name, type.get(), &p);
}

// the string attribute `name` of `on`, or nullopt when it is missing or not a string
std::optional<std::string> ReadText(hid_t on, const char* name) {
  if (H5Aexists(on, name) <= 0) return std::nullopt;
  const Id attr(H5Aopen(on, name, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) return std::nullopt;
  const Id stored(H5Aget_type(attr.get()), H5Tclose);
  if (!stored.ok() || H5Tget_class(stored.get()) != H5T_STRING) return std::nullopt;
  if (H5Tis_variable_str(stored.get()) > 0) {
    const Id type = StringType();
    char* p = nullptr;
    if (!type.ok() || H5Aread(attr.get(), type.get(), &p) < 0 || p == nullptr) return std::nullopt;
    std::string out(p);
    H5free_memory(p);
    return out;
  }
  // a fixed-length string (as another writer may store it)
  const std::size_t size = H5Tget_size(stored.get());
  std::string out(size, '\0');
  if (H5Aread(attr.get(), stored.get(), out.data()) < 0) return std::nullopt;
  out.resize(std::strlen(out.c_str()));
  return out;
}

std::vector<std::string> SplitNames(const std::string& header) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= header.size()) {
    const std::size_t comma = std::min(header.find(',', start), header.size());
    out.push_back(header.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

}  // namespace

// ---- writing ----

struct Hdf5TraceWriter::File {
  struct Column {
    const model::TraceColumnInfo* info;
    Id dataset;
    std::vector<double> buffer;  // [sample * n + robot], or [sample] for t
  };
  std::filesystem::path path, tmp;
  int log_every = 1;
  std::int64_t last_tick = 0;
  hsize_t n = 0;
  hsize_t chunk_samples = 1;
  Id file;
  std::vector<Column> columns;  // t, then the per-robot columns (robot is written once)
  hsize_t written = 0, buffered = 0;
  std::string error;  // the first failure; once set nothing more is written

  bool Fail(const std::string& what) {
    if (error.empty()) error = what;
    return false;
  }
  bool Create(const model::World& world, bool with_slip, int deflate);
  bool CreateColumn(const model::TraceColumnInfo& c, int deflate);
  bool WriteIdentity(const model::World& world, bool with_slip);
  bool WriteRobot();
  bool Flush();
};

bool Hdf5TraceWriter::File::Create(const model::World& world, bool with_slip, int deflate) {
  file = Id(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) return Fail("cannot create " + tmp.string() + ": " + std::strerror(errno));
  const bool with_formation = world.spec.formation.enabled;
  for (const model::TraceColumnInfo& c : model::kTraceColumns) {
    if (!model::InTrace(c, with_slip, with_formation)) continue;
    if (c.column == model::TraceColumn::kRobot) continue;
    if (!CreateColumn(c, deflate)) return false;
  }
  return WriteRobot() && WriteIdentity(world, with_slip);
}

bool Hdf5TraceWriter::File::CreateColumn(const model::TraceColumnInfo& c, int deflate) {
  const bool per_robot = c.column != model::TraceColumn::kT;
  const int rank = per_robot ? 2 : 1;
  const hsize_t dims[2] = {0, n};
  const hsize_t max_dims[2] = {H5S_UNLIMITED, n};
  // a chunk is what one flush writes: chunk_samples samples of every robot (of t: the samples)
  const hsize_t chunk[2] = {chunk_samples, std::min<hsize_t>(n, kChunkValues)};
  const Id space(H5Screate_simple(rank, dims, max_dims), H5Sclose);
  const Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  // no creation or modification times: the same run writes the same bytes
  if (!space.ok() || !dcpl.ok() || H5Pset_chunk(dcpl.get(), rank, chunk) < 0 ||
      H5Pset_shuffle(dcpl.get()) < 0 || H5Pset_deflate(dcpl.get(), deflate) < 0 ||
      H5Pset_obj_track_times(dcpl.get(), 0) < 0) {
    return Fail("cannot set up dataset " + std::string(c.name));
  }
  const std::string name(c.name);
  Id dataset(H5Dcreate2(file.get(), name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                        dcpl.get(), H5P_DEFAULT),
             H5Dclose);
  if (!dataset.ok() || !WriteText(dataset.get(), "unit", std::string(c.unit))) {
    return Fail("cannot create dataset " + name + " in " + tmp.string());
  }
  Column column{&c, std::move(dataset), {}};
  column.buffer.reserve(static_cast<std::size_t>(chunk_samples * (per_robot ? n : 1)));
  columns.push_back(std::move(column));
  return true;
}

bool Hdf5TraceWriter::File::WriteRobot() {
  std::vector<std::int64_t> index(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = static_cast<std::int64_t>(i);
  const hsize_t dims[1] = {n};
  const Id space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  const Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!space.ok() || !dcpl.ok() || H5Pset_obj_track_times(dcpl.get(), 0) < 0) {
    return Fail("cannot set up dataset robot");
  }
  const Id dataset(H5Dcreate2(file.get(), "robot", H5T_STD_I64LE, space.get(), H5P_DEFAULT,
                              dcpl.get(), H5P_DEFAULT),
                   H5Dclose);
  if (!dataset.ok() ||
      H5Dwrite(dataset.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, index.data()) < 0 ||
      !WriteText(dataset.get(), "unit", "")) {
    return Fail("cannot write dataset robot in " + tmp.string());
  }
  return true;
}

bool Hdf5TraceWriter::File::WriteIdentity(const model::World& world, bool with_slip) {
  const model::WorldSpec& s = world.spec;
  std::string header = TraceHeader(with_slip, s.formation.enabled);
  header.pop_back();  // its newline
  const std::int64_t robots = static_cast<std::int64_t>(n);
  const std::int64_t log_every_value = log_every;
  const hid_t root = file.get();
  const bool ok = WriteText(root, "columns", header) && WriteText(root, "name", s.name) &&
                  WriteText(root, "engine", s.engine) &&
                  WriteText(root, "law", s.controller.label()) &&
                  WriteAttribute(root, "seed", H5T_NATIVE_UINT64, &s.noise.seed) &&
                  WriteAttribute(root, "robots", H5T_NATIVE_INT64, &robots) &&
                  WriteAttribute(root, "dt", H5T_NATIVE_DOUBLE, &s.dt_s) &&
                  WriteAttribute(root, "log_every", H5T_NATIVE_INT64, &log_every_value) &&
                  WriteAttribute(root, "duration", H5T_NATIVE_DOUBLE, &s.duration_s);
  return ok ? true : Fail("cannot write the run's attributes in " + tmp.string());
}

bool Hdf5TraceWriter::File::Flush() {
  if (!error.empty()) return false;
  if (buffered == 0) return true;
  for (Column& c : columns) {
    const bool per_robot = c.info->column != model::TraceColumn::kT;
    const int rank = per_robot ? 2 : 1;
    const hsize_t extent[2] = {written + buffered, n};
    const hsize_t start[2] = {written, 0};
    const hsize_t count[2] = {buffered, n};
    if (H5Dset_extent(c.dataset.get(), extent) < 0) {
      return Fail("cannot grow dataset " + std::string(c.info->name) + " in " + tmp.string());
    }
    const Id file_space(H5Dget_space(c.dataset.get()), H5Sclose);
    const Id memory(H5Screate_simple(rank, count, nullptr), H5Sclose);
    if (!file_space.ok() || !memory.ok() ||
        H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
        H5Dwrite(c.dataset.get(), H5T_NATIVE_DOUBLE, memory.get(), file_space.get(), H5P_DEFAULT,
                 c.buffer.data()) < 0) {
      return Fail("cannot write dataset " + std::string(c.info->name) + " in " + tmp.string() +
                  " (disk full?)");
    }
    c.buffer.clear();
  }
  written += buffered;
  buffered = 0;
  return true;
}

Hdf5TraceWriter::Hdf5TraceWriter(const std::filesystem::path& path, const model::World& world,
                                 bool with_slip, int deflate)
    : file_(std::make_unique<File>()) {
  const std::lock_guard<std::mutex> lock(Hdf5Lock());
  Quiet();
  File& f = *file_;
  f.path = path;
  f.tmp = path;
  f.tmp += ".tmp." + std::to_string(::getpid());
  f.log_every = world.spec.log_every;
  f.last_tick = world.spec.tick_count();
  f.n = static_cast<hsize_t>(world.n_robots());
  f.chunk_samples = std::max<hsize_t>(1, kChunkValues / std::min<hsize_t>(f.n, kChunkValues));
  f.Create(world, with_slip, deflate);
}

Hdf5TraceWriter::~Hdf5TraceWriter() {
  const std::lock_guard<std::mutex> lock(Hdf5Lock());
  file_->columns.clear();
  file_->file.Close();
  // not committed: the temporary goes (committed, it was renamed away)
  std::error_code ec;
  std::filesystem::remove(file_->tmp, ec);
}

bool Hdf5TraceWriter::ok() const { return file_->error.empty(); }

void Hdf5TraceWriter::OnTick(const model::TickView& view) {
  File& f = *file_;
  if (view.k % f.log_every != 0 && view.k != f.last_tick) return;
  if (!f.error.empty()) return;
  for (File::Column& c : f.columns) {
    if (c.info->column == model::TraceColumn::kT) {
      c.buffer.push_back(view.t_s);
      continue;
    }
    for (std::size_t i = 0; i < view.robots.size(); ++i) c.buffer.push_back(c.info->get(view, i));
  }
  if (++f.buffered == f.chunk_samples) {
    const std::lock_guard<std::mutex> lock(Hdf5Lock());
    f.Flush();
  }
}

core::Status Hdf5TraceWriter::Commit() {
  const std::lock_guard<std::mutex> lock(Hdf5Lock());
  File& f = *file_;
  f.Flush();
  f.columns.clear();
  if (f.file.ok() && f.file.Close() < 0) f.Fail("cannot close " + f.tmp.string() + " (disk full?)");
  if (!f.error.empty()) return core::Internal(f.error);
  std::error_code ec;
  std::filesystem::rename(f.tmp, f.path, ec);
  if (ec) return core::Internal("cannot rename " + f.tmp.string() + ": " + ec.message());
  return core::Ok{};
}

// ---- reading ----

namespace {

// the dataset `name` of `file` read whole as float64, with its dimensions
struct Read {
  std::vector<hsize_t> dims;
  std::vector<double> values;
};

core::Result<Read> ReadDataset(hid_t file, const std::string& name, const std::string& path) {
  const auto bad = [&](const std::string& what) {
    return core::BadInput(path, 0, "dataset " + name, what);
  };
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0) return bad("missing");
  const Id dataset(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.ok()) return bad("not a dataset");
  const Id type(H5Dget_type(dataset.get()), H5Tclose);
  if (!type.ok() ||
      (H5Tget_class(type.get()) != H5T_FLOAT && H5Tget_class(type.get()) != H5T_INTEGER)) {
    return bad("not numbers");
  }
  const Id space(H5Dget_space(dataset.get()), H5Sclose);
  const int rank = space.ok() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 1 || rank > 2) return bad("expected 1 or 2 dimensions");
  Read out;
  out.dims.resize(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), out.dims.data(), nullptr);
  hsize_t count = 1;
  for (hsize_t d : out.dims) count *= d;
  out.values.resize(static_cast<std::size_t>(count));
  if (count > 0 && H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                           out.values.data()) < 0) {
    return bad("cannot be read (a damaged file?)");
  }
  return out;
}

std::string Dims(const std::vector<hsize_t>& dims) {
  std::string out = "(";
  for (std::size_t i = 0; i < dims.size(); ++i) {
    out += (i > 0 ? ", " : "") + std::to_string(dims[i]);
  }
  return out + (dims.size() == 1 ? ",)" : ")");
}

}  // namespace

core::Result<CsvTable> ReadTraceH5(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::lock_guard<std::mutex> lock(Hdf5Lock());
  Quiet();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return core::BadInput(file, 0, "", "cannot open the file for reading");
  }
  if (H5Fis_hdf5(file.c_str()) <= 0) return core::BadInput(file, 0, "", "not an HDF5 file");
  const Id h5(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!h5.ok()) return core::BadInput(file, 0, "", "cannot open the HDF5 file");
  const std::optional<std::string> header = ReadText(h5.get(), "columns");
  if (!header) {
    return core::BadInput(file, 0, "", "no `columns` attribute: not a trace written by tocsim");
  }
  CsvTable table;
  table.file_ = file;
  table.from_hdf5_ = true;
  auto robot = ReadDataset(h5.get(), "robot", file);
  if (!robot) return robot.error();
  auto t = ReadDataset(h5.get(), "t", file);
  if (!t) return t.error();
  if (robot->dims.size() != 1 || t->dims.size() != 1) {
    return core::BadInput(file, 0, "", "datasets t and robot must have one dimension each");
  }
  const std::size_t n = static_cast<std::size_t>(robot->dims[0]);
  const std::size_t samples = static_cast<std::size_t>(t->dims[0]);
  for (const std::string& name : SplitNames(*header)) {
    if (name.empty() || table.Find(name) >= 0) {
      return core::BadInput(file, 0, "", "attribute columns names column '" + name + "' twice");
    }
    std::vector<double> column(samples * n);
    if (name == "t" || name == "robot") {
      for (std::size_t s = 0; s < samples; ++s) {
        for (std::size_t i = 0; i < n; ++i) {
          column[s * n + i] = name == "t" ? t->values[s] : robot->values[i];
        }
      }
    } else {
      auto data = ReadDataset(h5.get(), name, file);
      if (!data) return data.error();
      if (data->dims != std::vector<hsize_t>{samples, n}) {
        return core::BadInput(
            file, 0, "dataset " + name,
            "shaped " + Dims(data->dims) + ", expected (samples, robots) = " + Dims({samples, n}));
      }
      column = std::move(data->values);
    }
    table.names_.push_back(name);
    table.columns_.push_back(std::move(column));
  }
  table.rows_ = samples * n;
  for (const std::string& name : TraceRequiredColumns()) {
    if (!table.has(name)) return core::BadInput(file, 0, "", "no column " + name);
  }
  return table;
}

}  // namespace tocsim::io
