// A generated canopy's table (io/canopy_output.hpp): the header, one row per stem of the
// canopy per frame from each stem's first and last node, only that canopy's stems, and a
// resumed table cut to its checkpoint length.
#include "io/canopy_output.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/common/temp_path.hpp"

namespace kio = kelp::io;
namespace fs = std::filesystem;

namespace {

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A stem frame of two segments whose nodes run from `base` up by 0.1 m, bent by `bend` in x.
kio::StemFrame frame(const Eigen::Vector3d& base, double bend) {
  kio::StemFrame f;
  f.nodes = {base, base + Eigen::Vector3d(0.5 * bend, 0, 0.05),
             base + Eigen::Vector3d(bend, 0, 0.1)};
  return f;
}

class CanopyOutput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = kelp::test::temp_path("kelp_canopy_output");
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(CanopyOutput, OneRowPerStemOfTheCanopyPerFrame) {
  // Stems 0 (explicit), 1..2 (canopy "a"), 3 (canopy "b").
  const std::vector<kio::CanopyOutputInfo> canopies = {{"a", 1, 2}, {"b", 3, 1}};
  fs::create_directories(dir_);
  kio::CanopyOutput out(dir_.string(), canopies);
  std::vector<kio::StemFrame> frames = {frame({9, 9, 9}, 0), frame({0.05, 0.05, 0}, 0.01),
                                        frame({0.15, 0.05, 0}, 0.02), frame({2, 0, 0.5}, 0.03)};
  out.write_frame(0.0, frames);
  frames[1] = frame({0.05, 0.05, 0}, 0.25);
  out.write_frame(0.5, frames);
  out.close();
  EXPECT_EQ(read_all(dir_ / "a.csv"),
            "time_s,stem,base_x_m,base_y_m,base_z_m,tip_x_m,tip_y_m,tip_z_m\n"
            "0,0,0.05,0.05,0,0.060000000000000005,0.05,0.1\n"
            "0,1,0.15,0.05,0,0.16999999999999998,0.05,0.1\n"
            "0.5,0,0.05,0.05,0,0.3,0.05,0.1\n"
            "0.5,1,0.15,0.05,0,0.16999999999999998,0.05,0.1\n");
  EXPECT_EQ(read_all(dir_ / "b.csv"),
            "time_s,stem,base_x_m,base_y_m,base_z_m,tip_x_m,tip_y_m,tip_z_m\n"
            "0,0,2,0,0.5,2.03,0,0.6\n"
            "0.5,0,2,0,0.5,2.03,0,0.6\n");
  EXPECT_THROW(out.write_frame(1.0, frames), kio::OutputError);
  // Fewer frames than the canopy's stems: refused, naming the file.
  kio::CanopyOutput again(dir_.string(), canopies);
  frames.pop_back();
  try {
    again.write_frame(0.0, frames);
    FAIL() << "no error";
  } catch (const kio::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.csv"), std::string::npos) << e.what();
  }
}

TEST_F(CanopyOutput, ResumedTableIsCutToItsCheckpointLength) {
  const std::vector<kio::CanopyOutputInfo> canopies = {{"c0", 0, 1}};
  fs::create_directories(dir_);
  const std::vector<kio::StemFrame> frames = {frame({0, 0, 0}, 0.01)};
  kio::ResumePoint at;
  {
    kio::CanopyOutput out(dir_.string(), canopies);
    out.write_frame(0.0, frames);
    at = out.resume_point();
    out.write_frame(0.5, frames);  // after the checkpoint: cut off on resume
    out.close();
  }
  ASSERT_EQ(at.csv_bytes.size(), 1u);
  kio::CanopyOutput resumed(dir_.string(), canopies, at);
  resumed.write_frame(0.25, frames);
  resumed.close();
  EXPECT_EQ(read_all(dir_ / "c0.csv"),
            "time_s,stem,base_x_m,base_y_m,base_z_m,tip_x_m,tip_y_m,tip_z_m\n"
            "0,0,0,0,0,0.01,0,0.1\n"
            "0.25,0,0,0,0,0.01,0,0.1\n");
  // A checkpoint of another number of canopies is refused.
  EXPECT_THROW(kio::CanopyOutput(dir_.string(), canopies, kio::ResumePoint{}), kio::OutputError);
}

}  // namespace
