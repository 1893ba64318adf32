// Run output implementation: writes DIR/results.h5 (HDF5, one group per stem, extendible
// time-series datasets), DIR/<stem>_tip.csv and the XDMF index DIR/results.xmf, flushing every
// frame so that an interrupted run keeps all completed frames. Layout: docs/OUTPUT.md.
#include "io/run_output.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <utility>

#include <Eigen/Geometry>

#include "io/csv_table.hpp"
#include "io/h5_handle.hpp"
#include "io/h5_series.hpp"
#include "io/xdmf_text.hpp"

#ifndef KELP_VERSION
#define KELP_VERSION "0.1.0"
#endif

namespace kelp::io {
namespace {

namespace fs = std::filesystem;
using h5::create_series;
using h5::set_length;
using h5::write_row;
using h5::write_scalar_attr;
using h5::write_string_attr;

constexpr std::size_t kXdmfAlwaysRewriteBytes = 1u << 20;  // see maybe_write_xdmf()
constexpr double kXdmfMaxLagSeconds = 10.0;                // see maybe_write_xdmf()

constexpr const char* kStatusRunning = "running";
constexpr const char* kTipHeader = "time_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s\n";
constexpr const char* kStatusCompleted = "completed";
constexpr const char* kStatusInterrupted = "interrupted";

// One per-segment or per-node time series of a stem; `time` is handled separately.
struct FieldSpec {
  const char* name;
  int columns;
  bool per_node;  // N+1 rows (nodes) instead of N (segments)
  bool in_xdmf;   // exported as a cell attribute in results.xmf
  const char* units;
  const char* description;
};

constexpr std::size_t kNumFields = 7;
constexpr std::array<FieldSpec, kNumFields> kFields = {{
    {"nodes", 3, true, false, "m", "centreline node positions, base (0) to tip (N), world frame"},
    {"position", 3, false, false, "m", "segment centre-of-mass positions, world frame"},
    {"quaternion", 4, false, false, "1",
     "segment orientations as unit quaternions (w, x, y, z), body to world"},
    {"velocity", 3, false, true, "m/s", "segment centre-of-mass velocities, world frame"},
    {"angular_velocity", 3, false, false, "rad/s", "segment angular velocities, world frame"},
    {"force", 3, false, true, "N", "applied external force on each segment, world frame"},
    {"torque", 3, false, false, "N m",
     "applied external torque on each segment about its centre of mass, world frame"},
}};

// Shortest decimal text that reads back to exactly the same double; NaN is written as "nan".
std::string format_double(double v) {
  if (std::isnan(v))
    return "nan";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

// Stem names become HDF5 group names, file names and XDMF paths, so they must be plain.
void validate_stem_name(const std::string& name) {
  const bool bad_chars = std::any_of(name.begin(), name.end(), [](char c) {
    return c == '/' || c == '\\' || c == ':' || static_cast<unsigned char>(c) < 0x20;
  });
  if (name.empty() || name == "." || name == ".." || bad_chars)
    throw OutputError("invalid stem name '" + name +
                      "': must be non-empty and contain no '/', '\\', ':' or control characters");
}

// XDMF segment connectivity "0 1 1 2 ..." of a stem of `segments` segments.
std::string connectivity_text(int segments) {
  std::string out;
  for (int k = 0; k < segments; ++k) {
    if (k > 0)
      out += ' ';
    out += std::to_string(k) + ' ' + std::to_string(k + 1);
  }
  return out;
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using CFile = std::unique_ptr<std::FILE, FileCloser>;

}  // namespace

struct RunOutput::Impl {
  struct Stem {
    StemOutputInfo info;
    std::string where;  // "'DIR/results.h5':/stems/<name>" for messages
    h5::Group group;
    h5::Dataset time;
    std::array<h5::Dataset, kNumFields> fields;
    std::array<std::vector<hsize_t>, kNumFields> rows;  // dataset shape after the time axis
    std::string csv_path;
    CFile csv;
    std::string connectivity;  // XDMF segment connectivity text "0 1 1 2 ..."
  };

  std::string dir, case_name, h5_path, xmf_path, xmf_tmp_path;
  h5::File file;
  std::vector<Stem> stems;
  std::vector<double> times;   // committed frame times, for the XDMF index
  hsize_t frames = 0;          // committed frames (all datasets have this length)
  std::size_t xmf_frames = 0;  // frames listed in the current results.xmf
  std::size_t xmf_bytes = 0;   // its size
  std::chrono::steady_clock::time_point xmf_written_at;  // when results.xmf was last written
  bool closed = false, status_set = false;
  std::string broken;  // non-empty: a failed frame could not be rolled back; writes refused

  // open() new files, or reopen() those of a resumed run (at), every handle released on
  // failure.
  void start(const std::string& dir, const std::string& case_name,
             const std::vector<StemOutputInfo>& infos, const ResumePoint* at);
  void open(const std::vector<StemOutputInfo>& infos);
  void reopen(const std::vector<StemOutputInfo>& infos, const ResumePoint& at);
  void release() {
    closed = true;
    stems.clear();
    file.reset();
    H5Eclear2(H5E_DEFAULT);
  }
  void write_frame(double time, const std::vector<StemFrame>& frames_in);
  void write_status(const std::string& status);
  void rollback(hsize_t length);
  void write_xdmf();
  void maybe_write_xdmf();
  void finish(const char* default_status);
  void flush();
};

void RunOutput::Impl::flush() {
  h5::check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "flushing '" + h5_path + "'");
}

void RunOutput::Impl::write_status(const std::string& status) {
  write_string_attr(file.get(), "status", status, "'" + h5_path + "'");
  flush();
}

void RunOutput::Impl::open(const std::vector<StemOutputInfo>& infos) {
  if (dir.empty())
    throw OutputError("output directory path is empty");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw OutputError("cannot create output directory '" + dir + "': " + ec.message());
  if (!fs::is_directory(dir, ec))
    throw OutputError("output path '" + dir + "' exists but is not a directory");

  for (std::size_t i = 0; i < infos.size(); ++i) {
    validate_stem_name(infos[i].name);
    if (infos[i].segments < 1)
      throw OutputError("stem '" + infos[i].name + "': segments must be >= 1, got " +
                        std::to_string(infos[i].segments));
    for (std::size_t j = 0; j < i; ++j)
      if (infos[j].name == infos[i].name)
        throw OutputError("duplicate stem name '" + infos[i].name + "'");
  }

  const fs::path base(dir);
  h5_path = (base / "results.h5").string();
  xmf_path = (base / "results.xmf").string();
  xmf_tmp_path = (base / "results.xmf.tmp").string();

  {
    h5::Plist fapl(h5::check_id(H5Pcreate(H5P_FILE_ACCESS), "creating '" + h5_path + "'"));
    h5::check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), "creating '" + h5_path + "'");
    file = h5::File(h5::check_id(H5Fcreate(h5_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()),
                                 "cannot create '" + h5_path + "'"));
  }
  const std::string root_where = "'" + h5_path + "'";
  write_string_attr(file.get(), "case_name", case_name, root_where);
  write_string_attr(file.get(), "kelp_version", KELP_VERSION, root_where);
  write_string_attr(file.get(), "status", kStatusRunning, root_where);
  h5::Group stems_group(
      h5::check_id(H5Gcreate2(file.get(), "stems", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                   "creating group /stems in '" + h5_path + "'"));

  stems.reserve(infos.size());
  for (const StemOutputInfo& info : infos) {
    Stem s;
    s.info = info;
    s.where = "'" + h5_path + "':/stems/" + info.name;
    s.group = h5::Group(h5::check_id(
        H5Gcreate2(stems_group.get(), info.name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        "creating group " + s.where));
    const hid_t g = s.group.get();
    write_scalar_attr<int>(g, "segments", H5T_STD_I32LE, H5T_NATIVE_INT, info.segments, s.where);
    write_scalar_attr<double>(g, "length", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, info.length, s.where);
    write_scalar_attr<double>(g, "diameter", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, info.diameter,
                              s.where);
    write_scalar_attr<double>(g, "youngs_modulus", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                              info.youngs_modulus, s.where);
    write_scalar_attr<double>(g, "density", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, info.density,
                              s.where);

    s.time = create_series(g, "time", {}, s.where + "/time");
    write_string_attr(s.time.get(), "units", "s", s.where + "/time");
    write_string_attr(s.time.get(), "description", "simulation time of each output frame",
                      s.where + "/time");
    const auto n = static_cast<hsize_t>(info.segments);
    for (std::size_t f = 0; f < kNumFields; ++f) {
      const FieldSpec& spec = kFields[f];
      const std::string where = s.where + "/" + spec.name;
      s.rows[f] = {spec.per_node ? n + 1 : n, static_cast<hsize_t>(spec.columns)};
      s.fields[f] = create_series(g, spec.name, s.rows[f], where);
      write_string_attr(s.fields[f].get(), "units", spec.units, where);
      write_string_attr(s.fields[f].get(), "description", spec.description, where);
    }

    s.csv_path = (base / (info.name + "_tip.csv")).string();
    s.csv.reset(std::fopen(s.csv_path.c_str(), "w"));
    if (!s.csv)
      throw OutputError("cannot open '" + s.csv_path + "': " + std::strerror(errno));
    if (std::fputs(kTipHeader, s.csv.get()) < 0 || std::fflush(s.csv.get()) != 0)
      throw OutputError("cannot write '" + s.csv_path + "': " + std::strerror(errno));

    s.connectivity = connectivity_text(info.segments);
    stems.push_back(std::move(s));
  }
  flush();
  write_xdmf();
}

// A resumed run: results.h5 of the same stems, every series cut to at.frames, the tip CSVs to
// their lengths at the checkpoint.
void RunOutput::Impl::reopen(const std::vector<StemOutputInfo>& infos, const ResumePoint& at) {
  const fs::path base(dir);
  h5_path = (base / "results.h5").string();
  xmf_path = (base / "results.xmf").string();
  xmf_tmp_path = (base / "results.xmf.tmp").string();
  const std::string what = "cannot resume '" + h5_path + "'";
  if (at.csv_bytes.size() != infos.size())
    throw OutputError(what + ": the checkpoint has " + std::to_string(at.csv_bytes.size()) +
                      " tip CSV lengths for " + std::to_string(infos.size()) + " stems");
  {
    h5::Plist fapl(h5::check_id(H5Pcreate(H5P_FILE_ACCESS), what));
    h5::check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), what);
    file = h5::File(h5::check_id(H5Fopen(h5_path.c_str(), H5F_ACC_RDWR, fapl.get()), what));
  }
  frames = static_cast<hsize_t>(at.frames);
  for (std::size_t i = 0; i < infos.size(); ++i) {
    const StemOutputInfo& info = infos[i];
    Stem s;
    s.info = info;
    s.where = "'" + h5_path + "':/stems/" + info.name;
    const std::string path = "stems/" + info.name;
    s.group = h5::Group(
        h5::check_id(H5Gopen2(file.get(), path.c_str(), H5P_DEFAULT), what + ": no /" + path));
    s.time = h5::Dataset(
        h5::check_id(H5Dopen2(s.group.get(), "time", H5P_DEFAULT), what + ": /" + path + "/time"));
    hsize_t in_file = 0;
    {
      h5::Space space(h5::check_id(H5Dget_space(s.time.get()), what));
      H5Sget_simple_extent_dims(space.get(), &in_file, nullptr);
    }
    if (in_file < frames)
      throw OutputError(what + ": /" + path + " has " + std::to_string(in_file) +
                        " frames, fewer than the " + std::to_string(frames) +
                        " of the checkpoint (the file was changed since)");
    if (i == 0) {
      std::vector<double> all(static_cast<std::size_t>(in_file));
      if (in_file > 0)
        h5::check(
            H5Dread(s.time.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, all.data()),
            what + ": /" + path + "/time");
      times.assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(frames));
    }
    h5::check(set_length(s.time.get(), frames, {}), what + ": /" + path + "/time");
    const auto n = static_cast<hsize_t>(info.segments);
    for (std::size_t f = 0; f < kNumFields; ++f) {
      const FieldSpec& spec = kFields[f];
      s.rows[f] = {spec.per_node ? n + 1 : n, static_cast<hsize_t>(spec.columns)};
      s.fields[f] = h5::Dataset(h5::check_id(H5Dopen2(s.group.get(), spec.name, H5P_DEFAULT),
                                             what + ": /" + path + "/" + spec.name));
      h5::check(set_length(s.fields[f].get(), frames, s.rows[f]),
                what + ": /" + path + "/" + spec.name);
    }
    s.csv_path = (base / (info.name + "_tip.csv")).string();
    s.csv.reset(open_to_append(s.csv_path, at.csv_bytes[i], kTipHeader));
    s.connectivity = connectivity_text(info.segments);
    stems.push_back(std::move(s));
  }
  write_status(kStatusRunning);
  write_xdmf();
}

void RunOutput::Impl::write_frame(double time, const std::vector<StemFrame>& in) {
  if (closed)
    throw OutputError("write_frame on closed output '" + dir + "'");
  if (!broken.empty())
    throw OutputError("output '" + h5_path + "' is unusable: " + broken);
  if (in.size() != stems.size())
    throw OutputError("write_frame: got " + std::to_string(in.size()) + " stem frames, expected " +
                      std::to_string(stems.size()) + " (one per stem)");

  // 1. Validate and pack everything before touching any file.
  std::vector<std::array<std::vector<double>, kNumFields>> packed(stems.size());
  std::vector<std::string> csv_rows(stems.size());
  for (std::size_t i = 0; i < stems.size(); ++i) {
    const Stem& s = stems[i];
    const StemFrame& fr = in[i];
    const auto n = static_cast<std::size_t>(s.info.segments);
    if (fr.nodes.size() != n + 1)
      throw OutputError("stem '" + s.info.name + "': frame has " + std::to_string(fr.nodes.size()) +
                        " nodes, expected segments+1 = " + std::to_string(n + 1));
    const std::array<std::pair<const char*, std::size_t>, 6> seg_sizes = {{
        {"position", fr.position.size()},
        {"quaternion", fr.quaternion.size()},
        {"velocity", fr.velocity.size()},
        {"angular_velocity", fr.angular_velocity.size()},
        {"force", fr.force.size()},
        {"torque", fr.torque.size()},
    }};
    for (const auto& [name, size] : seg_sizes)
      if (size != n)
        throw OutputError("stem '" + s.info.name + "': frame has " + std::to_string(size) + " " +
                          name + " entries, expected segments = " + std::to_string(n));

    auto pack3 = [](const std::vector<Eigen::Vector3d>& v) {
      std::vector<double> out;
      out.reserve(3 * v.size());
      for (const auto& x : v)
        out.insert(out.end(), {x[0], x[1], x[2]});
      return out;
    };
    std::vector<double> quat;
    quat.reserve(4 * n);
    for (const auto& q : fr.quaternion)
      quat.insert(quat.end(), {q[0], q[1], q[2], q[3]});
    packed[i] = {pack3(fr.nodes),    pack3(fr.position),         std::move(quat),
                 pack3(fr.velocity), pack3(fr.angular_velocity), pack3(fr.force),
                 pack3(fr.torque)};

    const Eigen::Vector3d tip = fr.nodes[n];
    const Eigen::Vector3d tip_v =
        fr.velocity[n - 1] + fr.angular_velocity[n - 1].cross(tip - fr.position[n - 1]);
    std::string& row = csv_rows[i];
    row = format_double(time);
    for (int k = 0; k < 3; ++k)
      row += "," + format_double(tip[k]);
    for (int k = 0; k < 3; ++k)
      row += "," + format_double(tip_v[k]);
    row += '\n';
  }

  // 2. Extend and write every dataset; on any failure shrink all back to `frames`.
  const hsize_t t = frames;
  try {
    for (std::size_t i = 0; i < stems.size(); ++i) {
      Stem& s = stems[i];
      h5::check(set_length(s.time.get(), t + 1, {}), "extending " + s.where + "/time");
      write_row(s.time.get(), t, {}, &time, s.where + "/time");
      for (std::size_t f = 0; f < kNumFields; ++f) {
        const std::string where = s.where + "/" + kFields[f].name;
        h5::check(set_length(s.fields[f].get(), t + 1, s.rows[f]), "extending " + where);
        write_row(s.fields[f].get(), t, s.rows[f], packed[i][f].data(), where);
      }
    }
    flush();
  } catch (const OutputError& e) {
    rollback(t);
    std::string msg = std::string(e.what()) + " (frame at t=" + format_double(time) + " ";
    msg += broken.empty() ? "discarded; all datasets keep " + std::to_string(t) + " frames)"
                          : "could not be rolled back: " + broken + ")";
    throw OutputError(msg);
  }
  frames = t + 1;
  times.push_back(time);

  // 3. CSV rows, only for frames the HDF5 file holds.
  for (std::size_t i = 0; i < stems.size(); ++i) {
    Stem& s = stems[i];
    if (std::fputs(csv_rows[i].c_str(), s.csv.get()) < 0 || std::fflush(s.csv.get()) != 0)
      throw OutputError("cannot write '" + s.csv_path + "': " + std::strerror(errno));
  }

  // 4. Index.
  maybe_write_xdmf();
}

void RunOutput::Impl::rollback(hsize_t length) {
  bool ok = true;
  for (Stem& s : stems) {
    ok = set_length(s.time.get(), length, {}) >= 0 && ok;
    for (std::size_t f = 0; f < kNumFields; ++f)
      ok = set_length(s.fields[f].get(), length, s.rows[f]) >= 0 && ok;
  }
  ok = H5Fflush(file.get(), H5F_SCOPE_GLOBAL) >= 0 && ok;
  H5Eclear2(H5E_DEFAULT);
  if (!ok)
    broken = "datasets of '" + h5_path + "' may have different lengths after frame " +
             std::to_string(length) + "; trust only the first " + std::to_string(length) +
             " frames";
}

// The index is rewritten after every frame while it is small (up to kXdmfAlwaysRewriteBytes,
// a few hundred frames). Beyond that, rewriting the whole file every frame would cost O(T^2)
// I/O, so it is rewritten once 1/8 more frames have accumulated or kXdmfMaxLagSeconds have
// passed since the last rewrite, whichever comes first. close() and the destructor always bring
// it up to date, and it never lists a frame that results.h5 does not hold.
void RunOutput::Impl::maybe_write_xdmf() {
  const std::size_t pending = times.size() - xmf_frames;
  const double since =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - xmf_written_at).count();
  if (xmf_bytes <= kXdmfAlwaysRewriteBytes || since >= kXdmfMaxLagSeconds ||
      pending >= std::max<std::size_t>(1, xmf_frames / 8))
    write_xdmf();
}

void RunOutput::Impl::write_xdmf() {
  std::string x;
  x += "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
  x += "<Xdmf Version=\"3.0\">\n";
  x += "  <Domain Name=\"kelp\">\n";
  x += "    <Information Name=\"case_name\" Value=\"" + xml_escape(case_name) + "\"/>\n";
  x += "    <Grid Name=\"stems\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  const std::string total = std::to_string(times.size());
  for (std::size_t t = 0; t < times.size(); ++t) {
    const std::string ts = std::to_string(t);
    x += "      <Grid Name=\"frame_" + ts +
         "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n";
    x += "        <Time Value=\"" + format_double(times[t]) + "\"/>\n";
    for (const Stem& s : stems) {
      const std::string name = xml_escape(s.info.name);
      const std::string n = std::to_string(s.info.segments);
      const std::string n1 = std::to_string(s.info.segments + 1);
      auto slab = [&](const std::string& indent, const std::string& rows, const char* dataset) {
        std::string d;
        d += indent + "<DataItem ItemType=\"HyperSlab\" Type=\"HyperSlab\" Dimensions=\"1 " + rows +
             " 3\">\n";
        d += indent + "  <DataItem Dimensions=\"3 3\" NumberType=\"UInt\" Format=\"XML\">" + ts +
             " 0 0 1 1 1 1 " + rows + " 3</DataItem>\n";
        d += indent + "  <DataItem Dimensions=\"" + total + " " + rows +
             " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">results.h5:/stems/" + name +
             "/" + dataset + "</DataItem>\n";
        d += indent + "</DataItem>\n";
        return d;
      };
      x += "        <Grid Name=\"" + name + "\" GridType=\"Uniform\">\n";
      x += "          <Topology TopologyType=\"Polyline\" NumberOfElements=\"" + n +
           "\" NodesPerElement=\"2\">\n";
      x += "            <DataItem Dimensions=\"" + n + " 2\" NumberType=\"Int\" Format=\"XML\">" +
           s.connectivity + "</DataItem>\n";
      x += "          </Topology>\n";
      x += "          <Geometry GeometryType=\"XYZ\">\n";
      x += slab("            ", n1, "nodes");
      x += "          </Geometry>\n";
      for (const FieldSpec& spec : kFields) {
        if (!spec.in_xdmf)
          continue;
        x += "          <Attribute Name=\"" + std::string(spec.name) +
             "\" AttributeType=\"Vector\" Center=\"Cell\">\n";
        x += slab("            ", n, spec.name);
        x += "          </Attribute>\n";
      }
      x += "        </Grid>\n";
    }
    x += "      </Grid>\n";
  }
  x += "    </Grid>\n";
  x += "  </Domain>\n";
  x += "</Xdmf>\n";

  write_file_atomically(xmf_path, xmf_tmp_path, x);
  xmf_frames = times.size();
  xmf_bytes = x.size();
  xmf_written_at = std::chrono::steady_clock::now();
}

// Brings the index up to date, records the final status and closes every file. Tries every
// step even if an earlier one fails and reports the first failure.
void RunOutput::Impl::finish(const char* default_status) {
  if (closed)
    return;
  closed = true;
  std::string first_error;
  auto attempt = [&](auto&& step) {
    try {
      step();
    } catch (const std::exception& e) {
      if (first_error.empty())
        first_error = e.what();
    }
  };
  if (file.valid()) {
    attempt([&] { write_xdmf(); });
    if (!status_set)
      attempt([&] { write_status(default_status); });
  }
  for (Stem& s : stems) {
    s.time.reset();
    for (auto& d : s.fields)
      d.reset();
    s.group.reset();
    if (s.csv && std::fclose(s.csv.release()) != 0 && first_error.empty())
      first_error = "cannot close '" + s.csv_path + "': " + std::strerror(errno);
  }
  if (file.valid() && file.reset() < 0 && first_error.empty())
    first_error = "closing '" + h5_path + "': " + h5::error_reason();
  if (!first_error.empty())
    throw OutputError(first_error);
}

void RunOutput::Impl::start(const std::string& d, const std::string& name,
                            const std::vector<StemOutputInfo>& infos, const ResumePoint* at) {
  h5::ErrorSilencer silence;
  dir = d;
  case_name = name;
  try {
    if (at)
      reopen(infos, *at);
    else
      open(infos);
  } catch (...) {
    // Release whatever was opened; the half-written results.h5 stays "running".
    release();
    throw;
  }
}

RunOutput::RunOutput(const std::string& dir, const std::string& case_name,
                     const std::vector<StemOutputInfo>& stems)
    : impl_(std::make_unique<Impl>()) {
  impl_->start(dir, case_name, stems, nullptr);
}

RunOutput::RunOutput(const std::string& dir, const std::string& case_name,
                     const std::vector<StemOutputInfo>& stems, const ResumePoint& at)
    : impl_(std::make_unique<Impl>()) {
  impl_->start(dir, case_name, stems, &at);
}

ResumePoint RunOutput::resume_point() const {
  ResumePoint at;
  at.frames = static_cast<long>(impl_->frames);
  for (const Impl::Stem& s : impl_->stems) {
    const long bytes = s.csv ? std::ftell(s.csv.get()) : -1;
    if (bytes < 0)
      throw OutputError("cannot tell the length of '" + s.csv_path + "'");
    at.csv_bytes.push_back(static_cast<std::uintmax_t>(bytes));
  }
  return at;
}

RunOutput::~RunOutput() {
  if (!impl_)
    return;
  h5::ErrorSilencer silence;
  try {
    impl_->finish(kStatusInterrupted);
  } catch (...) {
    // A destructor must not throw; every completed frame is already flushed.
  }
  impl_->stems.clear();
  impl_->file.reset();
  H5Eclear2(H5E_DEFAULT);
}

void RunOutput::write_frame(double time, const std::vector<StemFrame>& frames) {
  h5::ErrorSilencer silence;
  impl_->write_frame(time, frames);
}

void RunOutput::set_status(const std::string& status) {
  h5::ErrorSilencer silence;
  if (impl_->closed)
    throw OutputError("set_status on closed output '" + impl_->dir + "'");
  impl_->write_status(status);
  impl_->status_set = true;
}

void RunOutput::close() {
  h5::ErrorSilencer silence;
  impl_->finish(kStatusCompleted);
}

const std::string& RunOutput::directory() const {
  return impl_->dir;
}

}  // namespace kelp::io
