// Row-by-row CSV tables (io/csv_table.hpp).
#include "io/csv_table.hpp"

#include <cerrno>
#include <cstring>

#include "io/run_output.hpp"

namespace kelp::io {

CsvTable::CsvTable(std::string path, const std::vector<std::string>& columns, int precision)
    : path_(std::move(path)), columns_(columns.size()), precision_(precision) {
  file_.reset(std::fopen(path_.c_str(), "w"));
  if (!file_)
    throw OutputError("cannot open '" + path_ + "': " + std::strerror(errno));
  std::string header;
  for (std::size_t k = 0; k < columns.size(); ++k)
    header += (k ? "," : "") + columns[k];
  header += "\n";
  if (std::fputs(header.c_str(), file_.get()) < 0)
    throw OutputError("cannot write '" + path_ + "': " + std::strerror(errno));
  flush();
}

void CsvTable::row(const std::vector<double>& values) {
  if (values.size() != columns_) {
    throw OutputError("'" + path_ + "': a row of " + std::to_string(values.size()) +
                      " values for " + std::to_string(columns_) + " columns");
  }
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (std::fprintf(file_.get(), "%s%.*g", k ? "," : "", precision_, values[k]) < 0)
      throw OutputError("cannot write '" + path_ + "': " + std::strerror(errno));
  }
  if (std::fputc('\n', file_.get()) == EOF)
    throw OutputError("cannot write '" + path_ + "': " + std::strerror(errno));
}

void CsvTable::flush() {
  if (std::fflush(file_.get()) != 0)
    throw OutputError("cannot write '" + path_ + "': " + std::strerror(errno));
}

}  // namespace kelp::io
