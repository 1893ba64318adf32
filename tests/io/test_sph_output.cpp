// Tests for kelp::io::SphOutput: a round trip of analytic particle frames (float32 fields,
// float64 time), complete-or-absent frames (the time axis is written last and the XDMF index
// lists exactly the committed frames), the diagnostic snapshot, the status attribute, the
// destructor's "interrupted" status and rejected frames.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "io/h5_handle.hpp"
#include "io/sph_output.hpp"

namespace {

namespace fs = std::filesystem;
namespace h5 = kelp::io::h5;
using kelp::io::OutputError;
using kelp::io::SphFrame;
using kelp::io::SphOutput;
using kelp::io::SphOutputInfo;

fs::path temp_dir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("kelp_sph_io_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

SphOutputInfo info_of(std::size_t n) {
  SphOutputInfo info;
  info.dimension = 2;
  for (std::size_t i = 0; i < n; ++i) {
    info.id.push_back(static_cast<std::int64_t>(i));
    info.kind.push_back(i % 3 == 0 ? 1 : 0);
  }
  info.attributes = {{"dp", 0.01}, {"h", 0.0141}};
  info.text_attributes = {{"kernel", "Wendland"}};
  return info;
}

// Particle i at time t: x = (i dp + t, 0, sin(t) i), values exact in float32 up to rounding.
SphFrame frame_at(std::size_t n, double t) {
  SphFrame f;
  for (std::size_t i = 0; i < n; ++i) {
    const double k = static_cast<double>(i);
    f.position.insert(f.position.end(), {0.01 * k + t, 0.0, std::sin(t) * k});
    f.velocity.insert(f.velocity.end(), {1.0, 0.0, std::cos(t) * k});
    f.density.push_back(1000.0 + k + t);
    f.pressure.push_back(100.0 * k * t);
  }
  return f;
}

std::vector<double> read_all(hid_t file, const char* path) {
  h5::Dataset ds(H5Dopen2(file, path, H5P_DEFAULT));
  EXPECT_TRUE(ds.valid()) << path;
  h5::Space space(H5Dget_space(ds.get()));
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  std::vector<double> out(static_cast<std::size_t>(count));
  if (count > 0)
    H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  return out;
}

std::string read_string_attr(hid_t obj, const char* name) {
  h5::Attribute a(H5Aopen(obj, name, H5P_DEFAULT));
  h5::Type t(H5Aget_type(a.get()));
  char* value = nullptr;
  H5Aread(a.get(), t.get(), &value);
  std::string s = value ? value : "";
  H5free_memory(value);
  return s;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int xdmf_frames(const fs::path& p) {
  const std::string x = slurp(p);
  const std::regex grid("<Grid Name=\"frame_[0-9]+\"");
  return static_cast<int>(
      std::distance(std::sregex_iterator(x.begin(), x.end(), grid), std::sregex_iterator()));
}

TEST(SphOutput, RoundTripOfFramesAndIndex) {
  const fs::path dir = temp_dir("roundtrip");
  const std::size_t n = 7;
  const std::vector<double> times = {0.0, 0.05, 0.1};
  {
    SphOutput out(dir.string(), "case", info_of(n));
    EXPECT_EQ(xdmf_frames(dir / "fluid.xmf"), 0);
    for (double t : times) {
      out.write_frame(t, frame_at(n, t));
      // After each frame: the index lists the frames the file holds, no temporary left.
      EXPECT_EQ(xdmf_frames(dir / "fluid.xmf"), out.frames());
      EXPECT_FALSE(fs::exists(dir / "fluid.xmf.tmp"));
    }
    out.set_status("completed");
    out.close();
  }
  h5::File f(H5Fopen((dir / "fluid.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  ASSERT_TRUE(f.valid());
  EXPECT_EQ(read_string_attr(f.get(), "status"), "completed");
  EXPECT_EQ(read_string_attr(f.get(), "kernel"), "Wendland");
  EXPECT_EQ(read_all(f.get(), "/fluid/time"), times);
  const std::vector<double> pos = read_all(f.get(), "/fluid/position");
  const std::vector<double> p = read_all(f.get(), "/fluid/pressure");
  const std::vector<double> kind = read_all(f.get(), "/fluid/kind");
  ASSERT_EQ(pos.size(), times.size() * n * 3);
  ASSERT_EQ(p.size(), times.size() * n);
  for (std::size_t t = 0; t < times.size(); ++t) {
    const SphFrame ref = frame_at(n, times[t]);
    for (std::size_t i = 0; i < 3 * n; ++i)
      EXPECT_NEAR(pos[t * 3 * n + i], ref.position[i], 1e-7 * (1 + std::abs(ref.position[i])));
    for (std::size_t i = 0; i < n; ++i)
      EXPECT_NEAR(p[t * n + i], ref.pressure[i], 1e-6 * (1 + std::abs(ref.pressure[i])));
  }
  EXPECT_EQ(kind[0], 1.0);
  EXPECT_EQ(kind[1], 0.0);
  fs::remove_all(dir);
}

TEST(SphOutput, DiagnosticSnapshotAndStatusOfAFailedRun) {
  const fs::path dir = temp_dir("diagnostic");
  const std::size_t n = 4;
  {
    SphOutput out(dir.string(), "case", info_of(n));
    out.write_frame(0.0, frame_at(n, 0.0));
    out.write_diagnostic(0.0123, frame_at(n, 0.0123), "particle left the domain");
    out.set_status("failed: particle left the domain");
    out.close();
  }
  h5::File f(H5Fopen((dir / "fluid.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  EXPECT_EQ(read_string_attr(f.get(), "status"), "failed: particle left the domain");
  EXPECT_EQ(read_all(f.get(), "/fluid/time").size(), 1u);  // the series is untouched
  h5::Group g(H5Gopen2(f.get(), "diagnostic", H5P_DEFAULT));
  ASSERT_TRUE(g.valid());
  EXPECT_EQ(read_string_attr(g.get(), "diagnosis"), "particle left the domain");
  EXPECT_EQ(read_all(f.get(), "/diagnostic/density").size(), n);
  const std::string x = slurp(dir / "fluid_diagnostic.xmf");
  EXPECT_NE(x.find("fluid.h5:/diagnostic/position"), std::string::npos);
  EXPECT_NE(x.find("particle left the domain"), std::string::npos);
  fs::remove_all(dir);
}

TEST(SphOutput, DestroyedWithoutCloseIsInterruptedAndKeepsItsFrames) {
  const fs::path dir = temp_dir("interrupted");
  {
    SphOutput out(dir.string(), "case", info_of(3));
    out.write_frame(0.0, frame_at(3, 0.0));
    out.write_frame(0.5, frame_at(3, 0.5));
  }
  h5::File f(H5Fopen((dir / "fluid.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  EXPECT_EQ(read_string_attr(f.get(), "status"), "interrupted");
  EXPECT_EQ(read_all(f.get(), "/fluid/time").size(), 2u);
  EXPECT_EQ(xdmf_frames(dir / "fluid.xmf"), 2);
  fs::remove_all(dir);
}

TEST(SphOutput, RejectsAFrameOfTheWrongSizeWithoutWritingIt) {
  const fs::path dir = temp_dir("reject");
  SphOutput out(dir.string(), "case", info_of(3));
  SphFrame bad = frame_at(3, 0.0);
  bad.density.pop_back();
  try {
    out.write_frame(0.0, bad);
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("'density' has 2 values, expected 3"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(out.frames(), 0);
  out.close();
  EXPECT_THROW(SphOutput("", "case", info_of(1)), OutputError);
  fs::remove_all(dir);
}

}  // namespace
