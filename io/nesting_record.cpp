// The nesting record's HDF5 file (see nesting_record.hpp).
#include "io/nesting_record.hpp"

#include <array>
#include <filesystem>

#include "io/h5_handle.hpp"
#include "io/h5_series.hpp"

namespace kelp::io {

namespace fs = std::filesystem;
using h5::create_series;
using h5::set_length;
using h5::write_row;
using h5::write_scalar_attr;
using h5::write_string_attr;

namespace {
constexpr const char* kGroup = "record";
// zlib level of the record's fields: most of a column's levels above the water are NaN.
constexpr unsigned kRecordDeflate = 1;

void write_axis(hid_t group, const char* name, const std::vector<double>& v,
                const std::string& where) {
  const std::string what = "writing " + where + "/" + name;
  const hsize_t n = v.size();
  h5::Space space(h5::check_id(H5Screate_simple(1, &n, nullptr), what));
  h5::Dataset ds(h5::check_id(
      H5Dcreate2(group, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      what));
  h5::check(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), what);
}

// A whole dataset as doubles, with its dimensions.
std::vector<double> read_all(hid_t group, const char* name, std::vector<hsize_t>& dims,
                             const std::string& where) {
  const std::string what = "reading " + where + "/" + name;
  h5::Dataset ds(h5::check_id(H5Dopen2(group, name, H5P_DEFAULT), what));
  h5::Space space(h5::check_id(H5Dget_space(ds.get()), what));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  h5::check(rank, what);
  dims.assign(static_cast<std::size_t>(rank), 0);
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  hsize_t count = 1;
  for (const hsize_t d : dims)
    count *= d;
  std::vector<double> out(static_cast<std::size_t>(count));
  if (count > 0)
    h5::check(H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
              what);
  return out;
}

double read_double_attr(hid_t obj, const char* name, const std::string& where) {
  const std::string what = "reading attribute '" + std::string(name) + "' of " + where;
  h5::Attribute attr(h5::check_id(H5Aopen(obj, name, H5P_DEFAULT), what));
  double v = 0;
  h5::check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v), what);
  return v;
}
}  // namespace

struct NestingRecordWriter::Impl {
  std::string path, where;
  NestingRecordInfo info;
  h5::File file;
  h5::Group group;
  h5::Dataset time, surface, u, w;
  hsize_t samples = 0;
  bool closed = false, status_set = false;

  std::vector<hsize_t> column_row() const { return {info.x.size()}; }
  std::vector<hsize_t> grid_row() const { return {info.x.size(), info.z.size()}; }
  void flush() { h5::check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "flushing " + where); }

  void open() {
    const std::string what = "cannot create " + where;
    file = h5::File(
        h5::check_id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), what));
    write_string_attr(file.get(), "status", "running", where);
    write_string_attr(file.get(), "case_file", info.case_file, where);
    write_scalar_attr(file.get(), "dimension", H5T_STD_I32LE, H5T_NATIVE_INT, info.dimension,
                      where);
    const std::array<std::pair<const char*, double>, 4> attrs = {
        {{"depth", info.depth}, {"bed", info.bed}, {"y", info.y}, {"dp", info.dp}}};
    for (const auto& [name, value] : attrs)
      write_scalar_attr(file.get(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, value, where);
    group = h5::Group(
        h5::check_id(H5Gcreate2(file.get(), kGroup, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), what));
    write_axis(group.get(), "x", info.x, where);
    write_axis(group.get(), "z", info.z, where);
    time = create_series(group.get(), "time", {}, where + "/time");
    surface = create_series(group.get(), "surface", column_row(), where + "/surface");
    u = create_series(group.get(), "u", grid_row(), where + "/u", kRecordDeflate);
    w = create_series(group.get(), "w", grid_row(), where + "/w", kRecordDeflate);
    flush();
  }

  void reopen(long frames) {
    const std::string what = "cannot resume " + where;
    file = h5::File(h5::check_id(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), what));
    group = h5::Group(h5::check_id(H5Gopen2(file.get(), kGroup, H5P_DEFAULT), what));
    time = h5::Dataset(h5::check_id(H5Dopen2(group.get(), "time", H5P_DEFAULT), what));
    surface = h5::Dataset(h5::check_id(H5Dopen2(group.get(), "surface", H5P_DEFAULT), what));
    u = h5::Dataset(h5::check_id(H5Dopen2(group.get(), "u", H5P_DEFAULT), what));
    w = h5::Dataset(h5::check_id(H5Dopen2(group.get(), "w", H5P_DEFAULT), what));
    samples = static_cast<hsize_t>(frames);
    h5::check(set_length(time.get(), samples, {}), what);
    h5::check(set_length(surface.get(), samples, column_row()), what);
    h5::check(set_length(u.get(), samples, grid_row()), what);
    h5::check(set_length(w.get(), samples, grid_row()), what);
    write_string_attr(file.get(), "status", "running", where);
    flush();
  }

  void finish(const char* status) {
    if (closed)
      return;
    closed = true;
    std::string error;
    try {
      if (file.valid() && !status_set)
        write_string_attr(file.get(), "status", status, where);
    } catch (const std::exception& e) {
      error = e.what();
    }
    time.reset();
    surface.reset();
    u.reset();
    w.reset();
    group.reset();
    if (file.valid() && file.reset() < 0 && error.empty())
      error = "closing " + where + ": " + h5::error_reason();
    if (!error.empty())
      throw OutputError(error);
  }

  void start(const std::string& dir, const std::string& name, const NestingRecordInfo& i,
             const ResumePoint* at) {
    h5::ErrorSilencer silence;
    info = i;
    std::error_code ec;
    fs::create_directories(dir, ec);
    path = (fs::path(dir) / (name + ".h5")).string();
    where = "'" + path + "'";
    try {
      if (at)
        reopen(at->frames);
      else
        open();
    } catch (...) {
      closed = true;
      time.reset();
      surface.reset();
      u.reset();
      w.reset();
      group.reset();
      file.reset();
      H5Eclear2(H5E_DEFAULT);
      throw;
    }
  }
};

NestingRecordWriter::NestingRecordWriter(const std::string& dir, const std::string& name,
                                         const NestingRecordInfo& info)
    : impl_(std::make_unique<Impl>()) {
  impl_->start(dir, name, info, nullptr);
}

NestingRecordWriter::NestingRecordWriter(const std::string& dir, const std::string& name,
                                         const NestingRecordInfo& info, const ResumePoint& at)
    : impl_(std::make_unique<Impl>()) {
  impl_->start(dir, name, info, &at);
}

NestingRecordWriter::~NestingRecordWriter() {
  if (!impl_)
    return;
  h5::ErrorSilencer silence;
  try {
    impl_->finish("interrupted");
  } catch (...) {
    // Every complete sample is already flushed.
  }
  H5Eclear2(H5E_DEFAULT);
}

void NestingRecordWriter::write_sample(double t, const std::vector<double>& surface,
                                       const std::vector<double>& u, const std::vector<double>& w) {
  h5::ErrorSilencer silence;
  Impl& m = *impl_;
  const std::size_t nx = m.info.x.size(), nz = m.info.z.size();
  if (surface.size() != nx || u.size() != nx * nz || w.size() != nx * nz)
    throw OutputError("writing " + m.where + ": a sample does not match the record's grid");
  const hsize_t k = m.samples;
  h5::check(set_length(m.surface.get(), k + 1, m.column_row()), "extending " + m.where);
  write_row(m.surface.get(), k, m.column_row(), surface.data(), m.where + "/surface");
  h5::check(set_length(m.u.get(), k + 1, m.grid_row()), "extending " + m.where);
  write_row(m.u.get(), k, m.grid_row(), u.data(), m.where + "/u");
  h5::check(set_length(m.w.get(), k + 1, m.grid_row()), "extending " + m.where);
  write_row(m.w.get(), k, m.grid_row(), w.data(), m.where + "/w");
  m.flush();
  // The time axis grows last: a reader sees only complete samples.
  h5::check(set_length(m.time.get(), k + 1, {}), "extending " + m.where);
  write_row(m.time.get(), k, {}, &t, m.where + "/time");
  m.flush();
  m.samples = k + 1;
}

void NestingRecordWriter::set_status(const std::string& status) {
  h5::ErrorSilencer silence;
  if (impl_->closed || !impl_->file.valid())
    return;
  write_string_attr(impl_->file.get(), "status", status, impl_->where);
  impl_->status_set = true;
  impl_->flush();
}

void NestingRecordWriter::close() {
  h5::ErrorSilencer silence;
  impl_->finish("completed");
}

int NestingRecordWriter::samples() const {
  return static_cast<int>(impl_->samples);
}

const std::string& NestingRecordWriter::path() const {
  return impl_->path;
}

WindowRecordSamples read_nesting_record(const std::string& path) {
  h5::ErrorSilencer silence;
  const std::string where = "'" + path + "'";
  if (!fs::is_regular_file(path))
    throw OutputError("cannot read the nesting record " + where + ": no such file");
  h5::File file(h5::check_id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT),
                             "cannot open the nesting record " + where));
  h5::Group group(h5::check_id(H5Gopen2(file.get(), kGroup, H5P_DEFAULT),
                               where + " is not a nesting record (no /record)"));
  WindowRecordSamples r;
  r.depth = read_double_attr(file.get(), "depth", where);
  std::vector<hsize_t> dims;
  r.x = read_all(group.get(), "x", dims, where);
  r.z = read_all(group.get(), "z", dims, where);
  r.t = read_all(group.get(), "time", dims, where);
  // The time axis grows last, so a sample it lists is complete in every field.
  const std::size_t nt = r.t.size(), nx = r.x.size(), nz = r.z.size();
  r.surface = read_all(group.get(), "surface", dims, where);
  if (dims.size() != 2 || dims[1] != nx || dims[0] < nt)
    throw OutputError(where + ": /record/surface does not match its axes");
  r.surface.resize(nt * nx);
  r.u = read_all(group.get(), "u", dims, where);
  if (dims.size() != 3 || dims[1] != nx || dims[2] != nz || dims[0] < nt)
    throw OutputError(where + ": /record/u does not match its axes");
  r.u.resize(nt * nx * nz);
  r.w = read_all(group.get(), "w", dims, where);
  if (dims.size() != 3 || dims[1] != nx || dims[2] != nz || dims[0] < nt)
    throw OutputError(where + ": /record/w does not match its axes");
  r.w.resize(nt * nx * nz);
  return r;
}

}  // namespace kelp::io
