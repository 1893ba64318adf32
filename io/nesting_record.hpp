// A nesting record: DIR/<name>.h5, a run's free surface and velocity on an x-z grid at a
// series of times (common/window_record.hpp), for a finer wave window to follow
// (docs/WAVES.md, "Nested windows"; layout in docs/OUTPUT.md, "Nesting record"). A sample is
// complete or absent: its fields are written and flushed before the time axis grows.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/window_record.hpp"
#include "io/run_output.hpp"  // OutputError, ResumePoint

namespace kelp::io {

// Fixed for a record: its grid and what it was recorded from.
struct NestingRecordInfo {
  std::vector<double> x, z;  // [m] columns (world x) and levels (height above the bed)
  double depth = 0;          // [m] still water depth
  double bed = 0;            // [m] world z of the recording run's bed
  double y = 0;              // [m] world y of the recorded plane (3D runs; 0 in 2D)
  double dp = 0;             // [m] particle spacing of the recording run
  int dimension = 2;
  std::string case_file;
};

class NestingRecordWriter {
 public:
  // Creates DIR/<name>.h5 (status "running"). Throws OutputError.
  NestingRecordWriter(const std::string& dir, const std::string& name,
                      const NestingRecordInfo& info);
  // Continues the record of a resumed run, cut to at.frames samples.
  NestingRecordWriter(const std::string& dir, const std::string& name,
                      const NestingRecordInfo& info, const ResumePoint& at);
  ~NestingRecordWriter();  // closes (status "interrupted" unless set)
  NestingRecordWriter(const NestingRecordWriter&) = delete;
  NestingRecordWriter& operator=(const NestingRecordWriter&) = delete;

  // One sample: surface [nx] (height above the bed, NaN where no water), u and w [nx nz]
  // (index i nz + j; NaN where dry). Flushed on return.
  void write_sample(double time, const std::vector<double>& surface, const std::vector<double>& u,
                    const std::vector<double>& w);
  void set_status(const std::string& status);  // "completed" or "failed: ..."
  void close();                                // idempotent

  int samples() const;
  const std::string& path() const;
  ResumePoint resume_point() const { return {samples(), {}}; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reads a whole record (its samples so far, whatever its status). Throws OutputError naming
// the file and what is wrong with it.
WindowRecordSamples read_nesting_record(const std::string& path);

}  // namespace kelp::io
