// Metrics of `kelp sweep` (tools/sweep.hpp): named extractors over one run's output files
// (`<stem>_tip.csv`, results.h5, `<stem>_coupling.csv`, gauge CSVs; docs/OUTPUT.md), the
// analytical references a case has, and the reference series that RMSE/MAE are taken against.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "casefile/case_spec.hpp"

namespace kelp::app {

// The fields of one line separated by `sep` (a trailing separator gives an empty last field).
std::vector<std::string> split_fields(const std::string& s, char sep);

// A CSV file with a header line of column names and numeric rows (`nan` allowed).
struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;  // columns[c][row]
  // The column named `name`, or nullptr.
  const std::vector<double>* find(const std::string& name) const;
};
// Reads a CSV table; throws std::runtime_error naming the file and line on any problem.
CsvTable read_csv_table(const std::string& path);

// Which metrics a sweep records, and the case figures they need. Extractor names (--metric):
//   tip           final tip displacement: tip_dx_m, tip_dz_m, tip_deflection_m (along the load)
//   static_error  tip_deflection_ref_m (analytical), tip_error_rel = |d - d_ref| / |d_ref|
//   period        period_s (zero up-crossings of the tip), period_ref_s, period_error_rel
//   sway          tip_xmax_m, tip_xmin_m, tip_dx_range_m over the last K periods
//   force         fx_max_N, fx_min_N (fluid force on the stem, x) over the last K periods
//   waves         wave_height_m, wave_period_s at an elevation gauge over the last K periods
//   rmse[:COL]    rmse_COL, mae_COL against the reference series (static runs: the final value)
struct MetricPlan {
  std::vector<std::string> extractors;  // in column order
  std::string stem;                     // the stem whose outputs are read ("": fluid only)
  std::string gauge;                    // elevation gauge of `waves` ("": none)
  std::string rmse_column;              // column of `rmse` (tip CSV, else a gauge CSV)
  bool static_run = false;
  double window_period = 0.0;  // T of "the last K periods" [s]; 0: the measured tip period
  int periods = 5;             // K
  Eigen::Vector3d load_direction = Eigen::Vector3d::Zero();  // unit, or zero (norm is used)
  std::optional<double> static_reference;                    // analytical tip deflection [m]
  std::optional<double> period_reference;                    // analytical first-mode period [s]

  // Column names with their units (name_unit), in the order compute_metrics returns them.
  std::vector<std::string> columns() const;
  bool uses_reference() const;
};

// The extractors a case gets without --metric: static: tip, static_error (where the case has an
// analytical reference), rmse; dynamic stems: tip, period, sway, force (in a flow or a fluid),
// waves (with an elevation gauge), rmse; a fluid scene without stems: waves, rmse.
// `requested` (names as above) replaces the defaults. Throws std::invalid_argument for an
// unknown name or one the case cannot have (static_error without an analytical reference).
// `gauge` names the elevation gauge of `waves` and of the fluid's rmse (default: the first).
MetricPlan plan_metrics(const casefile::CaseSpec& spec, const std::vector<std::string>& requested,
                        int periods, const std::string& gauge = "");

// The series RMSE/MAE are taken against: the plan's rmse column of a run directory (its tip CSV
// or the gauge CSV holding the column) or of a CSV file with time_s and that column.
struct ReferenceSeries {
  std::string path;
  std::vector<double> t, y;
};
// Throws std::runtime_error when the file or column is missing.
ReferenceSeries load_reference(const MetricPlan& plan, const std::string& run_dir_or_csv);

// RMSE and MAE of y(t) against the reference, linearly interpolated onto the run's samples
// inside the overlap of the two records; {NaN, NaN} without overlap.
std::pair<double, double> rmse_mae(const std::vector<double>& t, const std::vector<double>& y,
                                   const ReferenceSeries& ref);

// The metric values of one run, in the order of plan.columns(); NaN where a value cannot be
// computed (a missing file, too short a record, no reference: `ref` null).
std::vector<double> compute_metrics(const MetricPlan& plan, const std::string& run_dir,
                                    const ReferenceSeries* ref);

}  // namespace kelp::app
