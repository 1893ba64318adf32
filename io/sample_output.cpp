// write_plane_samples: /sample/{time, points, <fields>} as float64, fixed-size datasets, and the
// XDMF index with one 2DSMesh grid per frame (HyperSlab DataItems into the .h5).
#include "io/sample_output.hpp"

#include <charconv>
#include <filesystem>

#include "io/h5_handle.hpp"
#include "io/xdmf_text.hpp"

namespace kelp::io {
namespace {

std::string number(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

void write_dataset(hid_t group, const std::string& name, const std::vector<hsize_t>& dims,
                   const std::vector<double>& data, const std::string& units,
                   const std::string& description, const std::string& where) {
  const std::string what = "writing dataset " + where;
  h5::Space space(
      h5::check_id(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), what));
  h5::Dataset ds(h5::check_id(H5Dcreate2(group, name.c_str(), H5T_IEEE_F64LE, space.get(),
                                         H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                              what));
  if (!data.empty())
    h5::check(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
              what);
  h5::write_string_attr(ds.get(), "units", units, where);
  h5::write_string_attr(ds.get(), "description", description, where);
}

}  // namespace

void write_plane_samples(const std::string& h5_path, const std::string& xmf_path,
                         const PlaneSamples& s) {
  const std::size_t nodes = s.nu * s.nv, frames = s.times.size();
  if (s.points.size() != 3 * nodes)
    throw OutputError("plane samples: " + std::to_string(s.points.size()) +
                      " point coordinates for " + std::to_string(nodes) + " nodes");
  for (const auto& f : s.fields) {
    const std::size_t want = frames * nodes * static_cast<std::size_t>(f.columns);
    if (f.values.size() != want)
      throw OutputError("plane samples: field '" + f.name + "' has " +
                        std::to_string(f.values.size()) + " values, expected " +
                        std::to_string(want));
  }
  const h5::ErrorSilencer quiet;
  const std::string root = "'" + h5_path + "'";
  h5::File file(h5::check_id(H5Fcreate(h5_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                             "cannot create " + root));
  for (const auto& [key, value] : s.attributes)
    h5::write_scalar_attr<double>(file.get(), key.c_str(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, value,
                                  root);
  for (const auto& [key, value] : s.text_attributes)
    h5::write_string_attr(file.get(), key.c_str(), value, root);
  h5::Group g(h5::check_id(H5Gcreate2(file.get(), "sample", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                           "creating group /sample in " + root));
  const auto nu = static_cast<hsize_t>(s.nu), nv = static_cast<hsize_t>(s.nv);
  const auto nf = static_cast<hsize_t>(frames);
  write_dataset(g.get(), "time", {nf}, s.times, "s", "time of each sampled frame",
                root + ":/sample/time");
  write_dataset(g.get(), "points", {nv, nu, 3}, s.points, "m",
                "sample points (x, y, z), node (j, i) = corner + i/(NU-1) edge_u + j/(NV-1) edge_v",
                root + ":/sample/points");
  for (const auto& f : s.fields) {
    std::vector<hsize_t> dims{nf, nv, nu};
    if (f.columns > 1)
      dims.push_back(static_cast<hsize_t>(f.columns));
    write_dataset(g.get(), f.name, dims, f.values, f.units, f.description,
                  root + ":/sample/" + f.name);
  }
  h5::check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "flushing " + root);
  file.reset();

  const std::string h5_name = std::filesystem::path(h5_path).filename().string();
  const std::string grid = std::to_string(s.nv) + " " + std::to_string(s.nu);
  std::string x = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<Xdmf Version=\"3.0\">\n";
  x += "  <Domain Name=\"kelp\">\n";
  x += "    <Grid Name=\"sample\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t t = 0; t < frames; ++t) {
    x += "      <Grid Name=\"frame_" + std::to_string(t) + "\" GridType=\"Uniform\">\n";
    x += "        <Time Value=\"" + number(s.times[t]) + "\"/>\n";
    x += "        <Topology TopologyType=\"2DSMesh\" Dimensions=\"" + grid + "\"/>\n";
    x += "        <Geometry GeometryType=\"XYZ\">\n";
    x += "          <DataItem Dimensions=\"" + grid +
         " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + xml_escape(h5_name) +
         ":/sample/points</DataItem>\n";
    x += "        </Geometry>\n";
    for (const auto& f : s.fields) {
      const bool vec = f.columns > 1;
      const std::string shape = grid + (vec ? " 3" : "");
      x += "        <Attribute Name=\"" + xml_escape(f.name) + "\" AttributeType=\"" +
           (vec ? "Vector" : "Scalar") + "\" Center=\"Node\">\n";
      x += "          <DataItem ItemType=\"HyperSlab\" Dimensions=\"1 " + shape +
           "\" Type=\"HyperSlab\">\n";
      const std::string rank = vec ? "4" : "3";
      x += "            <DataItem Dimensions=\"3 " + rank + "\" Format=\"XML\">" +
           std::to_string(t) + (vec ? " 0 0 0 1 1 1 1 1 " : " 0 0 1 1 1 1 ") + shape +
           "</DataItem>\n";
      x += "            <DataItem Dimensions=\"" + std::to_string(frames) + " " + shape +
           "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + xml_escape(h5_name) +
           ":/sample/" + xml_escape(f.name) + "</DataItem>\n";
      x += "          </DataItem>\n";
      x += "        </Attribute>\n";
    }
    x += "      </Grid>\n";
  }
  x += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  write_file_atomically(xmf_path, xmf_path + ".tmp", x);
}

}  // namespace kelp::io
