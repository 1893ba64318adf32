// A generated canopy's table DIR/<canopy>.csv (io/canopy_output.hpp).
#include "io/canopy_output.hpp"

#include <filesystem>

namespace kelp::io {

namespace {

std::string table_path(const std::string& dir, const CanopyOutputInfo& canopy) {
  return (std::filesystem::path(dir) / (canopy.name + ".csv")).string();
}

}  // namespace

const std::vector<std::string>& CanopyOutput::columns() {
  static const std::vector<std::string> names = {
      "time_s", "stem", "base_x_m", "base_y_m", "base_z_m", "tip_x_m", "tip_y_m", "tip_z_m",
  };
  return names;
}

CanopyOutput::CanopyOutput(const std::string& dir, const std::vector<CanopyOutputInfo>& canopies)
    : canopies_(canopies) {
  for (const CanopyOutputInfo& c : canopies_)
    tables_.push_back(std::make_unique<CsvTable>(table_path(dir, c), columns()));
}

CanopyOutput::CanopyOutput(const std::string& dir, const std::vector<CanopyOutputInfo>& canopies,
                           const ResumePoint& at)
    : canopies_(canopies) {
  if (at.csv_bytes.size() != canopies_.size()) {
    throw OutputError("cannot resume the canopy tables in '" + dir + "': the checkpoint has " +
                      std::to_string(at.csv_bytes.size()) + " of them, the case " +
                      std::to_string(canopies_.size()));
  }
  for (std::size_t i = 0; i < canopies_.size(); ++i) {
    tables_.push_back(std::make_unique<CsvTable>(table_path(dir, canopies_[i]), columns(), 0,
                                                 AppendAt{at.csv_bytes[i]}));
  }
}

void CanopyOutput::write_frame(double time, const std::vector<StemFrame>& frames) {
  if (tables_.size() != canopies_.size())
    throw OutputError("write_frame on closed canopy tables");
  for (std::size_t i = 0; i < canopies_.size(); ++i) {
    const CanopyOutputInfo& c = canopies_[i];
    CsvTable& table = *tables_.at(i);
    if (c.first_stem + c.stems > frames.size()) {
      throw OutputError("'" + table.path() + "': " + std::to_string(frames.size()) +
                        " stem frames, the canopy's stems end at " +
                        std::to_string(c.first_stem + c.stems));
    }
    for (std::size_t k = 0; k < c.stems; ++k) {
      const std::vector<Eigen::Vector3d>& nodes = frames[c.first_stem + k].nodes;
      if (nodes.empty())
        throw OutputError("'" + table.path() + "': a stem frame without nodes");
      const Eigen::Vector3d& base = nodes.front();
      const Eigen::Vector3d& tip = nodes.back();
      table.row(
          {time, static_cast<double>(k), base.x(), base.y(), base.z(), tip.x(), tip.y(), tip.z()});
    }
    table.flush();
  }
}

ResumePoint CanopyOutput::resume_point() const {
  ResumePoint at;
  for (const auto& table : tables_)
    at.csv_bytes.push_back(table->bytes());
  return at;
}

void CanopyOutput::close() {
  for (auto& table : tables_) {
    if (table)
      table->flush();
  }
  tables_.clear();
}

}  // namespace kelp::io
