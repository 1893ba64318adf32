// A CSV table written row by row: a header line of column names with units, then one line of
// numbers per row, each row flushed so that a run stopped at any point leaves complete lines.
// The writer of every per-step CSV of a run: gauge_<name>.csv, paddle.csv, <stem>_coupling.csv.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace kelp::io {

class CsvTable {
 public:
  // Creates (truncates) `path` and writes the header. Throws OutputError.
  // precision: significant digits (printf %.Ng); 0, the default: the shortest text that reads
  // back to the same double (round trip). NaN prints as "nan".
  CsvTable(std::string path, const std::vector<std::string>& columns, int precision = 0);
  // One row of as many values as columns (integers print exactly). Throws OutputError.
  void row(const std::vector<double>& values);
  void flush();  // Throws OutputError.
  const std::string& path() const { return path_; }

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::string path_;
  std::size_t columns_;
  int precision_;
  std::unique_ptr<std::FILE, Closer> file_;
};

}  // namespace kelp::io
