// The samples of a nesting record (docs/OUTPUT.md, "Nesting record"): a run's free surface and
// velocity on an x-z grid at a series of times, written by io::NestingRecordWriter, read by
// io::read_nesting_record, followed by a finer wave window (sph::RecordedWindowTarget).
#pragma once

#include <vector>

namespace kelp {

struct WindowRecordSamples {
  std::vector<double> x;        // [m] world x of the columns, increasing (nx >= 2)
  std::vector<double> z;        // [m] heights above the bed, increasing, from 0 (nz >= 2)
  std::vector<double> t;        // [s] sample times, increasing (nt >= 2)
  std::vector<double> surface;  // [m] free surface above the bed, nt x nx
  std::vector<double> u, w;     // [m/s] nt x nx x nz (index (n nx + i) nz + j); NaN where dry
  double depth = 0;             // [m] still water depth of the recording run
};

}  // namespace kelp
