// Tests for kelp::io::RunOutput: HDF5/CSV/XDMF round trip of an analytic motion, crash safety
// (destroyed without close, on-disk state after each flush) and rejection of bad inputs.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "io/h5_handle.hpp"
#include "io/run_output.hpp"

namespace {

namespace fs = std::filesystem;
using kelp::io::OutputError;
using kelp::io::RunOutput;
using kelp::io::StemFrame;
using kelp::io::StemOutputInfo;
namespace h5 = kelp::io::h5;

// A unique, empty directory under the system temp dir, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "kelp_io_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
    if (info != nullptr)
      name += std::string("_") + info->name();
    path_ = fs::temp_directory_path() / name;
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  std::string str(const std::string& sub = "") const { return (path_ / sub).string(); }

 private:
  fs::path path_;
};

// Analytic motion: a stem of N segments along z that sways in x; every quantity is a closed-form
// function of (stem id, segment, time) so the values read back can be compared exactly.
StemFrame analytic_frame(int n, double length, double t, double phase) {
  StemFrame f;
  const double h = length / n;
  const double a = 0.1 * std::sin(2.0 * t + phase);
  const double da = 0.2 * std::cos(2.0 * t + phase);
  for (int k = 0; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    f.nodes.emplace_back(a * s * s, 0.01 * k, k * h);
  }
  for (int k = 0; k < n; ++k) {
    const double s = (k + 0.5) / n;
    f.position.emplace_back(a * s * s, 0.01 * (k + 0.5), (k + 0.5) * h);
    const double half = 0.5 * std::atan(2.0 * a * s / length);
    f.quaternion.emplace_back(std::cos(half), 0.0, std::sin(half), 0.0);
    f.velocity.emplace_back(da * s * s, 0.0, -0.001 * k);
    f.angular_velocity.emplace_back(0.0, da * s, 0.003 * k);
    f.force.emplace_back(-5.0 * a * s, 0.25 * k, -9.81 * (1.0 + t));
    f.torque.emplace_back(0.0, 1e-3 * k * t, -1e-4 * phase);
  }
  return f;
}

struct Read {
  std::vector<hsize_t> dims;
  std::vector<double> values;
};

Read read_dataset(hid_t file, const std::string& path) {
  h5::Dataset ds(h5::check_id(H5Dopen2(file, path.c_str(), H5P_DEFAULT), "open " + path));
  h5::Space space(h5::check_id(H5Dget_space(ds.get()), "space " + path));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  Read r;
  r.dims.resize(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), r.dims.data(), nullptr);
  std::size_t total = 1;
  for (const hsize_t d : r.dims)
    total *= static_cast<std::size_t>(d);
  r.values.resize(total);
  if (total > 0)
    h5::check(H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r.values.data()),
              "read " + path);
  return r;
}

std::string read_string_attr(hid_t file, const std::string& obj, const char* name) {
  h5::Attribute attr(
      h5::check_id(H5Aopen_by_name(file, obj.c_str(), name, H5P_DEFAULT, H5P_DEFAULT),
                   std::string("open attribute ") + name));
  h5::Type ftype(H5Aget_type(attr.get()));
  EXPECT_EQ(H5Tget_class(ftype.get()), H5T_STRING);
  EXPECT_TRUE(H5Tis_variable_str(ftype.get()) > 0) << name;
  h5::Type mtype(H5Tcopy(H5T_C_S1));
  H5Tset_size(mtype.get(), H5T_VARIABLE);
  H5Tset_cset(mtype.get(), H5T_CSET_UTF8);
  char* text = nullptr;
  h5::check(H5Aread(attr.get(), mtype.get(), &text), std::string("read attribute ") + name);
  std::string out = text != nullptr ? text : "";
  h5::Space space(H5Aget_space(attr.get()));
  H5Dvlen_reclaim(mtype.get(), space.get(), H5P_DEFAULT, &text);
  return out;
}

template <typename T>
T read_scalar_attr(hid_t file, const std::string& obj, const char* name, hid_t mem_type) {
  h5::Attribute attr(
      h5::check_id(H5Aopen_by_name(file, obj.c_str(), name, H5P_DEFAULT, H5P_DEFAULT),
                   std::string("open attribute ") + name));
  T value{};
  h5::check(H5Aread(attr.get(), mem_type, &value), std::string("read attribute ") + name);
  return value;
}

h5::File open_ro(const std::string& path) {
  h5::ErrorSilencer silence;
  return h5::File(h5::check_id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open " + path));
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  return lines;
}

std::vector<double> parse_csv_row(const std::string& row) {
  std::vector<double> out;
  std::stringstream ss(row);
  for (std::string cell; std::getline(ss, cell, ',');)
    out.push_back(std::strtod(cell.c_str(), nullptr));
  return out;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t pos = text.find(needle); pos != std::string::npos;
       pos = text.find(needle, pos + needle.size()))
    ++n;
  return n;
}

// Minimal XML well-formedness check: every element closes in order, one root element.
bool xml_well_formed(const std::string& x) {
  std::vector<std::string> stack;
  int roots = 0;
  std::size_t pos = 0;
  while ((pos = x.find('<', pos)) != std::string::npos) {
    const std::size_t end = x.find('>', pos);
    if (end == std::string::npos)
      return false;
    const std::string tag = x.substr(pos + 1, end - pos - 1);
    pos = end + 1;
    if (tag.empty())
      return false;
    if (tag[0] == '?' || tag[0] == '!')
      continue;
    if (tag[0] == '/') {
      if (stack.empty() || stack.back() != tag.substr(1))
        return false;
      stack.pop_back();
      continue;
    }
    const std::string name = tag.substr(0, tag.find_first_of(" \t\n/"));
    if (stack.empty())
      ++roots;
    if (tag.back() != '/')
      stack.push_back(name);
  }
  return stack.empty() && roots == 1;
}

const std::vector<StemOutputInfo> kStems = {
    {"alpha", 3, 1.5, 0.01, 2.0e7, 1050.0},
    {"beta", 5, 0.8, 0.004, 9.0e6, 980.0},
};

std::vector<StemFrame> frames_at(const std::vector<StemOutputInfo>& stems, double t) {
  std::vector<StemFrame> frames;
  for (std::size_t i = 0; i < stems.size(); ++i)
    frames.push_back(
        analytic_frame(stems[i].segments, stems[i].length, t, 0.7 * static_cast<double>(i)));
  return frames;
}

// Checks every dataset of every stem against the analytic motion at the given times.
void expect_h5_frames(hid_t file, const std::vector<StemOutputInfo>& stems,
                      const std::vector<double>& times) {
  const auto T = static_cast<hsize_t>(times.size());
  for (std::size_t i = 0; i < stems.size(); ++i) {
    const StemOutputInfo& info = stems[i];
    const auto n = static_cast<hsize_t>(info.segments);
    const std::string g = "/stems/" + info.name;
    const Read time = read_dataset(file, g + "/time");
    ASSERT_EQ(time.dims, (std::vector<hsize_t>{T}));
    for (std::size_t t = 0; t < times.size(); ++t)
      EXPECT_EQ(time.values[t], times[t]);

    const char* names[] = {"nodes", "position", "quaternion", "velocity", "angular_velocity",
                           "force", "torque"};
    for (const char* name : names) {
      SCOPED_TRACE(g + "/" + name);
      const Read r = read_dataset(file, g + "/" + name);
      const hsize_t rows = std::string(name) == "nodes" ? n + 1 : n;
      const hsize_t cols = std::string(name) == "quaternion" ? 4 : 3;
      ASSERT_EQ(r.dims, (std::vector<hsize_t>{T, rows, cols}));
      for (std::size_t t = 0; t < times.size(); ++t) {
        const StemFrame f =
            analytic_frame(info.segments, info.length, times[t], 0.7 * static_cast<double>(i));
        for (std::size_t k = 0; k < rows; ++k) {
          for (std::size_t c = 0; c < cols; ++c) {
            const std::string s(name);
            double expected = 0.0;
            if (s == "nodes")
              expected = f.nodes[k][static_cast<Eigen::Index>(c)];
            if (s == "position")
              expected = f.position[k][static_cast<Eigen::Index>(c)];
            if (s == "quaternion")
              expected = f.quaternion[k][static_cast<Eigen::Index>(c)];
            if (s == "velocity")
              expected = f.velocity[k][static_cast<Eigen::Index>(c)];
            if (s == "angular_velocity")
              expected = f.angular_velocity[k][static_cast<Eigen::Index>(c)];
            if (s == "force")
              expected = f.force[k][static_cast<Eigen::Index>(c)];
            if (s == "torque")
              expected = f.torque[k][static_cast<Eigen::Index>(c)];
            EXPECT_EQ(r.values[(t * rows + k) * cols + c], expected) << "t=" << t << " k=" << k;
          }
        }
      }
    }
  }
}

TEST(RunOutput, RoundTripHdf5CsvAndXdmf) {
  TempDir tmp;
  const std::string dir = tmp.str("out/nested");  // created by RunOutput
  const std::vector<double> times = {0.0, 0.1, 0.25, 1.0 / 3.0};
  {
    RunOutput out(dir, "round trip case", kStems);
    EXPECT_EQ(out.directory(), dir);
    for (const double t : times)
      out.write_frame(t, frames_at(kStems, t));
    out.close();
    out.close();  // idempotent
  }

  h5::File file = open_ro(dir + "/results.h5");
  EXPECT_EQ(read_string_attr(file.get(), "/", "case_name"), "round trip case");
  EXPECT_EQ(read_string_attr(file.get(), "/", "kelp_version"), "0.1.0");
  EXPECT_EQ(read_string_attr(file.get(), "/", "status"), "completed");
  for (const StemOutputInfo& info : kStems) {
    const std::string g = "/stems/" + info.name;
    EXPECT_EQ(read_scalar_attr<int>(file.get(), g, "segments", H5T_NATIVE_INT), info.segments);
    EXPECT_EQ(read_scalar_attr<double>(file.get(), g, "length", H5T_NATIVE_DOUBLE), info.length);
    EXPECT_EQ(read_scalar_attr<double>(file.get(), g, "diameter", H5T_NATIVE_DOUBLE),
              info.diameter);
    EXPECT_EQ(read_scalar_attr<double>(file.get(), g, "youngs_modulus", H5T_NATIVE_DOUBLE),
              info.youngs_modulus);
    EXPECT_EQ(read_scalar_attr<double>(file.get(), g, "density", H5T_NATIVE_DOUBLE), info.density);
    const std::pair<const char*, const char*> units[] = {
        {"time", "s"},       {"nodes", "m"},      {"position", "m"},
        {"quaternion", "1"}, {"velocity", "m/s"}, {"angular_velocity", "rad/s"},
        {"force", "N"},      {"torque", "N m"}};
    for (const auto& [name, unit] : units) {
      EXPECT_EQ(read_string_attr(file.get(), g + "/" + name, "units"), unit) << name;
      EXPECT_FALSE(read_string_attr(file.get(), g + "/" + name, "description").empty()) << name;
    }
    // Extendible along time, chunked.
    h5::Dataset ds(H5Dopen2(file.get(), (g + "/nodes").c_str(), H5P_DEFAULT));
    h5::Plist dcpl(H5Dget_create_plist(ds.get()));
    EXPECT_EQ(H5Pget_layout(dcpl.get()), H5D_CHUNKED);
    hsize_t chunk[3] = {0, 0, 0};
    ASSERT_EQ(H5Pget_chunk(dcpl.get(), 3, chunk), 3);
    EXPECT_EQ(chunk[0], 64u);
    h5::Space space(H5Dget_space(ds.get()));
    hsize_t maxdims[3] = {0, 0, 0};
    H5Sget_simple_extent_dims(space.get(), nullptr, maxdims);
    EXPECT_EQ(maxdims[0], H5S_UNLIMITED);
  }
  expect_h5_frames(file.get(), kStems, times);

  // CSV: header, one row per frame; tip = last node, tip velocity = v + w x (tip - x).
  for (std::size_t i = 0; i < kStems.size(); ++i) {
    const auto lines = read_lines(dir + "/" + kStems[i].name + "_tip.csv");
    ASSERT_EQ(lines.size(), times.size() + 1);
    EXPECT_EQ(lines[0], "time_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s");
    for (std::size_t t = 0; t < times.size(); ++t) {
      const StemFrame f = analytic_frame(kStems[i].segments, kStems[i].length, times[t],
                                         0.7 * static_cast<double>(i));
      const auto n = static_cast<std::size_t>(kStems[i].segments);
      const Eigen::Vector3d tip = f.nodes[n];
      const Eigen::Vector3d v =
          f.velocity[n - 1] + f.angular_velocity[n - 1].cross(tip - f.position[n - 1]);
      const std::vector<double> row = parse_csv_row(lines[t + 1]);
      ASSERT_EQ(row.size(), 7u);
      EXPECT_EQ(row[0], times[t]);  // full precision: parses back exactly
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(row[static_cast<std::size_t>(1 + c)], tip[c]);
        EXPECT_EQ(row[static_cast<std::size_t>(4 + c)], v[c]);
      }
    }
  }

  // XDMF: well formed, one grid per frame per stem, hyperslabs into results.h5.
  const std::string xmf = slurp(dir + "/results.xmf");
  EXPECT_TRUE(xml_well_formed(xmf));
  EXPECT_EQ(count(xmf, "CollectionType=\"Temporal\""), 1u);
  EXPECT_EQ(count(xmf, "<Time Value="), times.size());
  EXPECT_EQ(count(xmf, "<Grid Name=\"alpha\" GridType=\"Uniform\""), times.size());
  EXPECT_EQ(count(xmf, "<Grid Name=\"beta\" GridType=\"Uniform\""), times.size());
  EXPECT_NE(xmf.find("TopologyType=\"Polyline\" NumberOfElements=\"5\" NodesPerElement=\"2\""),
            std::string::npos);
  EXPECT_NE(xmf.find("results.h5:/stems/beta/nodes"), std::string::npos);
  EXPECT_NE(
      xmf.find("<DataItem Dimensions=\"3 3\" NumberType=\"UInt\" Format=\"XML\">3 0 0 1 1 1 1 6 3"),
      std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/results.xmf.tmp"));
}

TEST(RunOutput, TipVelocityMatchesHandComputedValue) {
  TempDir tmp;
  {
    RunOutput out(tmp.str(), "tip", {{"s", 1, 2.0, 0.01, 1e7, 1000.0}});
    StemFrame f;
    f.nodes = {{0, 0, 0}, {0, 0, 2}};
    f.position = {{0, 0, 1}};
    f.quaternion = {{1, 0, 0, 0}};
    f.velocity = {{1, 0, 0.25}};
    f.angular_velocity = {{0.5, 2, 0}};
    f.force = {{0, 0, 0}};
    f.torque = {{0, 0, 0}};
    out.write_frame(0.5, {f});
  }
  // w x r = (0.5, 2, 0) x (0, 0, 1) = (2, -0.5, 0); v_tip = (1, 0, 0.25) + (2, -0.5, 0).
  const auto lines = read_lines(tmp.str("s_tip.csv"));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1], "0.5,0,0,2,3,-0.5,0.25");
}

TEST(RunOutput, DestroyedWithoutCloseKeepsFramesAndMarksInterrupted) {
  TempDir tmp;
  const std::vector<double> times = {0.0, 0.5, 1.0};
  try {
    RunOutput out(tmp.str(), "crash", kStems);
    for (const double t : times)
      out.write_frame(t, frames_at(kStems, t));
    throw std::runtime_error("solver failed");  // unwinds through ~RunOutput, no close()
  } catch (const std::runtime_error&) {
  }
  h5::File file = open_ro(tmp.str("results.h5"));
  EXPECT_EQ(read_string_attr(file.get(), "/", "status"), "interrupted");
  expect_h5_frames(file.get(), kStems, times);
  for (const auto& s : kStems)
    EXPECT_EQ(read_lines(tmp.str(s.name + "_tip.csv")).size(), 4u);
  const std::string xmf = slurp(tmp.str("results.xmf"));
  EXPECT_TRUE(xml_well_formed(xmf));
  EXPECT_EQ(count(xmf, "<Grid Name=\"alpha\" GridType=\"Uniform\""), 3u);
  EXPECT_EQ(count(xmf, "<Grid Name=\"beta\" GridType=\"Uniform\""), 3u);
}

TEST(RunOutput, OnDiskStateIsCompleteAfterEveryFrame) {
  // As if the process were killed right after a frame: copy the files while still open.
  TempDir tmp;
  RunOutput out(tmp.str("run"), "snapshot", kStems);
  std::vector<double> times;
  for (int k = 0; k < 3; ++k) {
    times.push_back(0.2 * k);
    out.write_frame(times.back(), frames_at(kStems, times.back()));
    const std::string snap = tmp.str("snap" + std::to_string(k));
    fs::copy(tmp.str("run"), snap);
    h5::File file = open_ro(snap + "/results.h5");
    EXPECT_EQ(read_string_attr(file.get(), "/", "status"), "running");
    expect_h5_frames(file.get(), kStems, times);
    EXPECT_EQ(read_lines(snap + "/alpha_tip.csv").size(), times.size() + 1);
    const std::string xmf = slurp(snap + "/results.xmf");
    EXPECT_TRUE(xml_well_formed(xmf));
    EXPECT_EQ(count(xmf, "<Grid Name=\"beta\" GridType=\"Uniform\""), times.size());
  }
  out.set_status("failed: NaN in stem beta at t=0.4");
  out.close();
  h5::File file = open_ro(tmp.str("run/results.h5"));
  EXPECT_EQ(read_string_attr(file.get(), "/", "status"), "failed: NaN in stem beta at t=0.4");
}

TEST(RunOutput, SetStatusSurvivesDestructor) {
  TempDir tmp;
  {
    RunOutput out(tmp.str(), "status", kStems);
    out.write_frame(0.0, frames_at(kStems, 0.0));
    out.set_status("diverged");
  }
  h5::File file = open_ro(tmp.str("results.h5"));
  EXPECT_EQ(read_string_attr(file.get(), "/", "status"), "diverged");
}

TEST(RunOutput, UnwritableDirectoryNamesPath) {
  TempDir tmp;
  std::ofstream(tmp.str("plain_file")) << "not a directory\n";
  const std::string bad = tmp.str("plain_file/out");
  try {
    RunOutput out(bad, "bad", kStems);
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

TEST(RunOutput, UnopenableResultsFileNamesPathAndReason) {
  TempDir tmp;
  fs::create_directories(tmp.path() / "results.h5");  // a directory where the file should go
  try {
    RunOutput out(tmp.str(), "bad", kStems);
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(tmp.str("results.h5")), std::string::npos) << msg;
    EXPECT_NE(msg.find("unable to"), std::string::npos) << msg;  // HDF5's reason is included
  }
}

TEST(RunOutput, WrongNodeCountIsRejectedAndLeavesDatasetsAligned) {
  TempDir tmp;
  {
    RunOutput out(tmp.str(), "bad frame", kStems);
    out.write_frame(0.0, frames_at(kStems, 0.0));

    auto frames = frames_at(kStems, 0.1);
    frames[1].nodes.pop_back();  // beta: 5 nodes instead of 6
    try {
      out.write_frame(0.1, frames);
      FAIL() << "expected OutputError";
    } catch (const OutputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("beta"), std::string::npos) << msg;
      EXPECT_NE(msg.find('5'), std::string::npos) << msg;
      EXPECT_NE(msg.find('6'), std::string::npos) << msg;
    }
    frames = frames_at(kStems, 0.1);
    frames[1].velocity.pop_back();
    EXPECT_THROW(out.write_frame(0.1, frames), OutputError);
    EXPECT_THROW(out.write_frame(0.1, {frames[0]}), OutputError);  // one frame per stem

    out.write_frame(0.2, frames_at(kStems, 0.2));  // still usable
    out.close();
    EXPECT_THROW(out.write_frame(0.3, frames_at(kStems, 0.3)), OutputError);
  }
  h5::File file = open_ro(tmp.str("results.h5"));
  expect_h5_frames(file.get(), kStems, {0.0, 0.2});
  EXPECT_EQ(read_lines(tmp.str("alpha_tip.csv")).size(), 3u);
  EXPECT_EQ(count(slurp(tmp.str("results.xmf")), "<Grid Name=\"alpha\" GridType=\"Uniform\""), 2u);
}

TEST(RunOutput, ExistingOutputIsOverwritten) {
  TempDir tmp;
  {
    RunOutput out(tmp.str(), "first", kStems);
    for (int k = 0; k < 5; ++k)
      out.write_frame(k, frames_at(kStems, k));
  }
  {
    RunOutput out(tmp.str(), "second", kStems);
    for (int k = 0; k < 2; ++k)
      out.write_frame(10.0 + k, frames_at(kStems, 10.0 + k));
    out.close();
  }
  h5::File file = open_ro(tmp.str("results.h5"));
  EXPECT_EQ(read_string_attr(file.get(), "/", "case_name"), "second");
  EXPECT_EQ(read_string_attr(file.get(), "/", "status"), "completed");
  expect_h5_frames(file.get(), kStems, {10.0, 11.0});
  EXPECT_EQ(read_lines(tmp.str("beta_tip.csv")).size(), 3u);
  EXPECT_EQ(count(slurp(tmp.str("results.xmf")), "<Grid Name=\"beta\" GridType=\"Uniform\""), 2u);
}

TEST(RunOutput, NanIsWrittenAsIs) {
  TempDir tmp;
  {
    RunOutput out(tmp.str(), "nan", kStems);
    auto frames = frames_at(kStems, 0.0);
    frames[0].nodes.back().x() = std::nan("");
    frames[0].velocity[0].z() = std::nan("");
    out.write_frame(0.0, frames);
    out.close();
  }
  h5::File file = open_ro(tmp.str("results.h5"));
  const Read nodes = read_dataset(file.get(), "/stems/alpha/nodes");
  EXPECT_TRUE(std::isnan(nodes.values[3 * 3 + 0]));
  const Read vel = read_dataset(file.get(), "/stems/alpha/velocity");
  EXPECT_TRUE(std::isnan(vel.values[2]));
  const auto lines = read_lines(tmp.str("alpha_tip.csv"));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1].substr(0, 6), "0,nan,");
}

TEST(RunOutput, LongRunIndexNeverListsMissingFramesAndCatchesUpOnClose) {
  // Long stems make the index pass its always-rewrite size after ~240 frames.
  TempDir tmp;
  const std::vector<StemOutputInfo> stems = {{"long", 400, 3.0, 0.01, 1e7, 1000.0}};
  const std::string grid = "<Grid Name=\"long\" GridType=\"Uniform\"";
  const auto frame = frames_at(stems, 0.0);
  std::size_t lagging = 0;
  {
    RunOutput out(tmp.str(), "long", stems);
    for (std::size_t k = 1; k <= 400; ++k) {
      out.write_frame(static_cast<double>(k), frame);
      const std::size_t listed = count(slurp(tmp.str("results.xmf")), grid);
      ASSERT_LE(listed, k);
      ASSERT_GE(listed, k - k / 8 - 1);  // rewritten at least every 1/8 more frames
      if (listed < k)
        ++lagging;
    }
    out.close();
  }
  EXPECT_GT(lagging, 0u);  // the throttling did kick in
  const std::string xmf = slurp(tmp.str("results.xmf"));
  EXPECT_TRUE(xml_well_formed(xmf));
  EXPECT_EQ(count(xmf, grid), 400u);
}

TEST(RunOutput, InvalidStemNamesAreRejected) {
  TempDir tmp;
  EXPECT_THROW(RunOutput(tmp.str("a"), "x", {{"a/b", 2, 1, 1, 1, 1}}), OutputError);
  EXPECT_THROW(RunOutput(tmp.str("b"), "x", {{"", 2, 1, 1, 1, 1}}), OutputError);
  EXPECT_THROW(RunOutput(tmp.str("c"), "x", {{"s", 0, 1, 1, 1, 1}}), OutputError);
  EXPECT_THROW(RunOutput(tmp.str("d"), "x", {{"s", 2, 1, 1, 1, 1}, {"s", 3, 1, 1, 1, 1}}),
               OutputError);
}

}  // namespace
