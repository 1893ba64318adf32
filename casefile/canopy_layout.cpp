// The base points of a generated canopy (casefile/canopy_layout.hpp).
#include "casefile/canopy_layout.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace kelp::casefile {

namespace {

// Lattice points along one side of length `side` at spacing `s`: as many as fit, at least one.
// (The tolerance keeps a side of exactly k spacings at k points.)
double lattice_points(double side, double s) {
  return std::max(1.0, std::floor(side / s * (1.0 + 1e-12)));
}

void check_spec(const CanopyLayoutSpec& spec) {
  const Eigen::Vector2d size = spec.hi - spec.lo;
  if (!(size.x() > 0.0) || !(size.y() > 0.0))
    throw std::invalid_argument("canopy_positions: the region has zero area");
  if (!(spec.spacing > 0.0) || !(spec.diameter > 0.0) || !(spec.min_gap >= 0.0))
    throw std::invalid_argument("canopy_positions: spacing and diameter must be > 0, min_gap >= 0");
  if (!(canopy_stem_count(spec) <= kMaxCanopyStems))
    throw std::invalid_argument("canopy_positions: more than kMaxCanopyStems stems");
}

std::vector<Eigen::Vector2d> lattice(const CanopyLayoutSpec& spec) {
  const double s = spec.spacing;
  const Eigen::Vector2d size = spec.hi - spec.lo;
  const auto columns = static_cast<long>(lattice_points(size.x(), s));
  const auto rows = static_cast<long>(lattice_points(size.y(), s));
  // Every other row shifted by s/2 when the two rows' combined width fits the region; the
  // pattern (one or both kinds of row) centred in the region.
  const bool shifted = spec.arrangement == CanopyArrangement::Staggered && rows > 1 &&
                       (static_cast<double>(columns) - 0.5) * s <= size.x() * (1.0 + 1e-12);
  const double width = (static_cast<double>(columns) - (shifted ? 0.5 : 1.0)) * s;
  const double x0 = spec.lo.x() + 0.5 * (size.x() - width);
  const double y0 = spec.lo.y() + 0.5 * (size.y() - static_cast<double>(rows - 1) * s);
  std::vector<Eigen::Vector2d> out;
  out.reserve(static_cast<std::size_t>(columns * rows));
  for (long j = 0; j < rows; ++j) {
    const double shift = shifted && j % 2 == 1 ? 0.5 * s : 0.0;
    for (long i = 0; i < columns; ++i)
      out.emplace_back(x0 + shift + static_cast<double>(i) * s, y0 + static_cast<double>(j) * s);
  }
  return out;
}

// Sequential random placement: uniform candidates in the region, kept when no placed stem's
// centre is nearer than D + min_gap; neighbours looked up in a hash of cells at least that
// wide, so each try costs O(1).
std::vector<Eigen::Vector2d> random_placement(const CanopyLayoutSpec& spec) {
  const auto wanted = static_cast<std::size_t>(canopy_stem_count(spec));
  if (wanted == 0)
    return {};
  const Eigen::Vector2d size = spec.hi - spec.lo;
  const double least = spec.diameter + spec.min_gap;
  const double cell = std::max(least, std::sqrt(size.x() * size.y() / static_cast<double>(wanted)));
  constexpr double kCellIndexLimit = 1e15;  // far beyond any region a cell of this size tiles
  const auto cell_of = [&](double v, double origin) {
    return static_cast<long long>(
        std::clamp(std::floor((v - origin) / cell), -kCellIndexLimit, kCellIndexLimit));
  };
  std::map<std::pair<long long, long long>, std::vector<std::size_t>> cells;
  std::mt19937_64 engine(spec.seed);
  // A uniform number in [0, 1) from the top 53 bits: the same on every platform (the standard
  // distributions' algorithms are not specified).
  const auto uniform = [&engine] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };
  std::vector<Eigen::Vector2d> out;
  out.reserve(wanted);
  while (out.size() < wanted) {
    bool placed = false;
    for (int attempt = 0; attempt < kRandomAttemptsPerStem && !placed; ++attempt) {
      const Eigen::Vector2d p(spec.lo.x() + uniform() * size.x(),
                              spec.lo.y() + uniform() * size.y());
      const long long cx = cell_of(p.x(), spec.lo.x()), cy = cell_of(p.y(), spec.lo.y());
      bool clear = true;
      for (long long dx = -1; dx <= 1 && clear; ++dx) {
        for (long long dy = -1; dy <= 1 && clear; ++dy) {
          const auto it = cells.find({cx + dx, cy + dy});
          if (it == cells.end())
            continue;
          for (const std::size_t k : it->second) {
            if ((out[k] - p).norm() < least) {
              clear = false;
              break;
            }
          }
        }
      }
      if (!clear)
        continue;
      cells[{cx, cy}].push_back(out.size());
      out.push_back(p);
      placed = true;
    }
    if (!placed)
      break;
  }
  return out;
}

}  // namespace

double canopy_stem_count(const CanopyLayoutSpec& spec) {
  const Eigen::Vector2d size = spec.hi - spec.lo;
  if (spec.arrangement == CanopyArrangement::Random)
    return std::round(size.x() * size.y() / (spec.spacing * spec.spacing));
  return lattice_points(size.x(), spec.spacing) * lattice_points(size.y(), spec.spacing);
}

double canopy_max_density(const CanopyLayoutSpec& spec) {
  if (spec.arrangement == CanopyArrangement::Random) {
    const double least = spec.diameter + spec.min_gap;
    return 2.0 / (std::sqrt(3.0) * least * least);
  }
  return 1.0 / (spec.diameter * spec.diameter);
}

std::vector<Eigen::Vector2d> canopy_positions(const CanopyLayoutSpec& spec) {
  check_spec(spec);
  if (spec.arrangement == CanopyArrangement::Random)
    return random_placement(spec);
  return lattice(spec);
}

}  // namespace kelp::casefile
