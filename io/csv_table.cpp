// Row-by-row CSV tables (io/csv_table.hpp).
#include "io/csv_table.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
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
  std::string line;
  char buf[64];
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (k > 0)
      line += ',';
    if (std::isnan(values[k])) {
      line += "nan";
    } else if (precision_ > 0) {
      std::snprintf(buf, sizeof buf, "%.*g", precision_, values[k]);
      line += buf;
    } else {
      line.append(buf, std::to_chars(buf, buf + sizeof buf, values[k]).ptr);
    }
  }
  line += '\n';
  if (std::fputs(line.c_str(), file_.get()) < 0)
    throw OutputError("cannot write '" + path_ + "': " + std::strerror(errno));
}

void CsvTable::flush() {
  if (std::fflush(file_.get()) != 0)
    throw OutputError("cannot write '" + path_ + "': " + std::strerror(errno));
}

}  // namespace kelp::io
