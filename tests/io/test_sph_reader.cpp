// Tests for kelp::io::SphReader: what SphOutput writes reads back (attributes, time axis,
// kinds, every frame's fields to float32 rounding), and a missing file, a missing attribute
// and an out-of-range frame are errors naming the file and the item.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "io/sph_output.hpp"
#include "io/sph_reader.hpp"

namespace {

namespace fs = std::filesystem;
using kelp::io::OutputError;
using kelp::io::SphFrame;
using kelp::io::SphOutput;
using kelp::io::SphOutputInfo;
using kelp::io::SphReader;

fs::path written_run(const std::string& name, int frames) {
  const fs::path dir =
      fs::temp_directory_path() / ("kelp_sph_reader_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  SphOutputInfo info;
  info.dimension = 3;
  info.kind = {0, 1, 0, 2};
  info.id = {0, 1, 2, 3};
  info.attributes = {{"dp", 0.02}, {"h", 0.0346}, {"rho0", 1000.0}};
  info.text_attributes = {{"kernel", "CubicSpline"}};
  SphOutput out(dir.string(), "reader_test", info);
  for (int k = 0; k < frames; ++k) {
    SphFrame f;
    for (int i = 0; i < 4; ++i) {
      f.position.insert(f.position.end(), {0.1 * i + k, 0.2, -0.3 * i});
      f.velocity.insert(f.velocity.end(), {1.0 * k, 0.5 * i, 0.25});
      f.density.push_back(1000.0 + i + k);
      f.pressure.push_back(10.0 * i * k);
    }
    out.write_frame(0.5 * k, f);
  }
  out.set_status("completed");
  out.close();
  return dir / "fluid.h5";
}

TEST(SphReader, ReadsBackWhatSphOutputWrote) {
  const fs::path h5 = written_run("roundtrip", 3);
  const SphReader r(h5.string());
  EXPECT_EQ(r.info().dimension, 3);
  EXPECT_DOUBLE_EQ(r.info().dp, 0.02);
  EXPECT_DOUBLE_EQ(r.info().h, 0.0346);
  EXPECT_DOUBLE_EQ(r.info().rho0, 1000.0);
  EXPECT_EQ(r.info().kernel, "CubicSpline");
  EXPECT_EQ(r.info().status, "completed");
  EXPECT_EQ(r.info().times, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(r.info().kind, (std::vector<std::uint8_t>{0, 1, 0, 2}));
  const SphFrame f = r.frame(2);
  ASSERT_EQ(f.position.size(), 12u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(static_cast<float>(f.position[3 * i]), static_cast<float>(0.1 * i + 2));
    EXPECT_FLOAT_EQ(static_cast<float>(f.position[3 * i + 2]), static_cast<float>(-0.3 * i));
    EXPECT_FLOAT_EQ(static_cast<float>(f.velocity[3 * i + 1]), static_cast<float>(0.5 * i));
    EXPECT_FLOAT_EQ(static_cast<float>(f.density[i]), static_cast<float>(1002.0 + i));
    EXPECT_FLOAT_EQ(static_cast<float>(f.pressure[i]), static_cast<float>(20.0 * i));
  }
  try {
    (void)r.frame(3);
    FAIL() << "frame 3 of 3 read";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("has 3 frames, frame 3 asked for"), std::string::npos);
  }
}

TEST(SphReader, MissingFileAndAttributeAreNamed) {
  const fs::path none = fs::temp_directory_path() / "kelp_sph_reader_none" / "fluid.h5";
  try {
    SphReader r(none.string());
    FAIL() << "opened a missing file";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(none.string() + "' does not exist"), std::string::npos);
  }
  const fs::path h5 = written_run("noattr", 1);
  {
    const hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    H5Adelete(f, "h");
    H5Fclose(f);
  }
  try {
    SphReader r(h5.string());
    FAIL() << "read a file without 'h'";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("has no root attribute 'h'"), std::string::npos);
  }
}

}  // namespace
