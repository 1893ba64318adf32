// SphReader: fluid.h5 opened read-only; attributes and datasets read through the RAII handles
// of io/h5_handle.hpp, each shape checked against the particle count.
#include "io/sph_reader.hpp"

#include <array>
#include <filesystem>

#include "io/h5_handle.hpp"

namespace kelp::io {

struct SphReader::Impl {
  std::string path;
  h5::File file;
  SphRunInfo info;
  std::size_t n = 0;

  std::string where(const std::string& item) const { return "'" + path + "':" + item; }

  double number_attr(const char* name) const {
    const std::string what = "reading attribute '" + std::string(name) + "' of '" + path + "'";
    if (H5Aexists(file.get(), name) <= 0)
      throw OutputError("'" + path + "' has no root attribute '" + name +
                        "' (not a kelp fluid.h5?)");
    h5::Attribute a(h5::check_id(H5Aopen(file.get(), name, H5P_DEFAULT), what));
    double v = 0;
    h5::check(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v), what);
    return v;
  }

  std::string text_attr(const char* name) const {
    const std::string what = "reading attribute '" + std::string(name) + "' of '" + path + "'";
    if (H5Aexists(file.get(), name) <= 0)
      throw OutputError("'" + path + "' has no root attribute '" + name +
                        "' (not a kelp fluid.h5?)");
    h5::Attribute a(h5::check_id(H5Aopen(file.get(), name, H5P_DEFAULT), what));
    h5::Type type(h5::check_id(H5Tcopy(H5T_C_S1), what));
    h5::check(H5Tset_size(type.get(), H5T_VARIABLE), what);
    h5::check(H5Tset_cset(type.get(), H5T_CSET_UTF8), what);
    char* text = nullptr;
    h5::check(H5Aread(a.get(), type.get(), &text), what);
    std::string out = text != nullptr ? text : "";
    H5free_memory(text);
    return out;
  }

  h5::Dataset open(const std::string& name) const {
    const std::string item = "/fluid/" + name;
    if (H5Lexists(file.get(), "fluid", H5P_DEFAULT) <= 0 ||
        H5Lexists(file.get(), item.c_str(), H5P_DEFAULT) <= 0)
      throw OutputError(where(item) + " is missing (not a kelp fluid.h5?)");
    return h5::Dataset(
        h5::check_id(H5Dopen2(file.get(), item.c_str(), H5P_DEFAULT), "opening " + where(item)));
  }

  std::vector<hsize_t> dims(hid_t ds, const std::string& item) const {
    h5::Space space(h5::check_id(H5Dget_space(ds), "reading " + where(item)));
    std::array<hsize_t, 4> d{};
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 1 || rank > 4)
      throw OutputError(where(item) + " has rank " + std::to_string(rank));
    H5Sget_simple_extent_dims(space.get(), d.data(), nullptr);
    return {d.begin(), d.begin() + rank};
  }

  template <typename T>
  std::vector<T> read_all(const std::string& name, hid_t mem_type) const {
    h5::Dataset ds = open(name);
    const auto d = dims(ds.get(), "/fluid/" + name);
    std::vector<T> out(d[0]);
    if (d.size() != 1)
      throw OutputError(where("/fluid/" + name) + " is not one-dimensional");
    if (!out.empty())
      h5::check(H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
                "reading " + where("/fluid/" + name));
    return out;
  }

  std::vector<double> read_row(const std::string& name, std::size_t frame, int columns) const {
    const std::string item = "/fluid/" + name;
    h5::Dataset ds = open(name);
    const auto d = dims(ds.get(), item);
    const std::size_t rank = columns > 1 ? 3 : 2;
    if (d.size() != rank || d[1] != n || (columns > 1 && d[2] != static_cast<hsize_t>(columns)))
      throw OutputError(where(item) + " does not have the shape (frames, " + std::to_string(n) +
                        (columns > 1 ? ", 3)" : ")"));
    if (frame >= d[0])
      throw OutputError(where(item) + " holds " + std::to_string(d[0]) + " frames, frame " +
                        std::to_string(frame) + " asked for");
    const std::string what = "reading frame " + std::to_string(frame) + " of " + where(item);
    h5::Space file_space(h5::check_id(H5Dget_space(ds.get()), what));
    std::array<hsize_t, 3> start{frame, 0, 0};
    std::array<hsize_t, 3> count{1, n, static_cast<hsize_t>(columns)};
    h5::check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr,
                                  count.data(), nullptr),
              what);
    h5::Space mem(
        h5::check_id(H5Screate_simple(static_cast<int>(rank), count.data(), nullptr), what));
    std::vector<double> out(n * static_cast<std::size_t>(columns));
    if (n > 0)
      h5::check(H5Dread(ds.get(), H5T_NATIVE_DOUBLE, mem.get(), file_space.get(), H5P_DEFAULT,
                        out.data()),
                what);
    return out;
  }
};

SphReader::SphReader(const std::string& h5_path) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = h5_path;
  const h5::ErrorSilencer quiet;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(h5_path, ec))
    throw OutputError("'" + h5_path + "' does not exist or is not a file");
  m.file = h5::File(h5::check_id(H5Fopen(h5_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT),
                                 "cannot open '" + h5_path + "' as HDF5"));
  m.info.dimension = static_cast<int>(m.number_attr("dimension"));
  if (m.info.dimension != 2 && m.info.dimension != 3)
    throw OutputError("'" + h5_path + "': attribute 'dimension' is " +
                      std::to_string(m.info.dimension) + "; allowed: 2 or 3");
  m.info.dp = m.number_attr("dp");
  m.info.h = m.number_attr("h");
  m.info.rho0 = m.number_attr("rho0");
  for (const auto& [name, v] :
       {std::pair<const char*, double>{"dp", m.info.dp}, {"h", m.info.h}, {"rho0", m.info.rho0}}) {
    if (!(v > 0))
      throw OutputError("'" + h5_path + "': attribute '" + name + "' must be > 0, is " +
                        std::to_string(v));
  }
  m.info.kernel = m.text_attr("kernel");
  m.info.status = H5Aexists(m.file.get(), "status") > 0 ? m.text_attr("status") : "";
  m.info.times = m.read_all<double>("time", H5T_NATIVE_DOUBLE);
  m.info.kind = m.read_all<std::uint8_t>("kind", H5T_NATIVE_UINT8);
  m.n = m.info.kind.size();
}

SphReader::~SphReader() = default;

const SphRunInfo& SphReader::info() const {
  return impl_->info;
}

const std::string& SphReader::path() const {
  return impl_->path;
}

SphFrame SphReader::frame(std::size_t k) const {
  const h5::ErrorSilencer quiet;
  if (k >= impl_->info.times.size())
    throw OutputError("'" + impl_->path + "' has " + std::to_string(impl_->info.times.size()) +
                      " frames, frame " + std::to_string(k) + " asked for");
  SphFrame f;
  f.position = impl_->read_row("position", k, 3);
  f.velocity = impl_->read_row("velocity", k, 3);
  f.density = impl_->read_row("density", k, 1);
  f.pressure = impl_->read_row("pressure", k, 1);
  return f;
}

}  // namespace kelp::io
