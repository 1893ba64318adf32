// A generated canopy's table, DIR/<canopy>.csv (docs/OUTPUT.md, "Canopy table"): at every
// output time one row per stem of the canopy with its base and tip position, written from the
// same stem frames as results.h5 and <stem>_tip.csv, and cut back to a checkpoint's length on
// resume.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "io/csv_table.hpp"
#include "io/run_output.hpp"

namespace kelp::io {

// One canopy: its name (the file's) and its stems, the frames [first_stem, first_stem + stems)
// of the run's stem frames.
struct CanopyOutputInfo {
  std::string name;
  std::size_t first_stem = 0;
  std::size_t stems = 0;
};

class CanopyOutput {
 public:
  // Creates (truncates) DIR/<name>.csv for every canopy. Throws OutputError.
  CanopyOutput(const std::string& dir, const std::vector<CanopyOutputInfo>& canopies);
  // A resumed run's tables, each cut to its length at the checkpoint (at.csv_bytes, canopy
  // order). Throws OutputError.
  CanopyOutput(const std::string& dir, const std::vector<CanopyOutputInfo>& canopies,
               const ResumePoint& at);

  // Appends the rows of one output time; `frames` are every stem's of the run. Flushed on
  // return. Throws OutputError.
  void write_frame(double time, const std::vector<StemFrame>& frames);
  // Each table's length (what a checkpoint records); frames unused.
  ResumePoint resume_point() const;
  // Flushes and closes every table. Idempotent. Throws OutputError.
  void close();

  // The columns of every table.
  static const std::vector<std::string>& columns();

 private:
  std::vector<CanopyOutputInfo> canopies_;
  std::vector<std::unique_ptr<CsvTable>> tables_;
};

}  // namespace kelp::io
