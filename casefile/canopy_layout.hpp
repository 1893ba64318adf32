// Where a generated canopy's stems stand on the bed (<canopy>, docs/CANOPY.md "Generated
// canopies"): a pure function from a region, a spacing or density and an arrangement word to
// the stems' base points (x, y). The parser checks the case's figures and calls it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "common/option_words.hpp"

namespace kelp::casefile {

// How the stems of a canopy are arranged on the bed.
enum class CanopyArrangement {
  Aligned,    // a square lattice of the spacing, centred in the region
  Staggered,  // the square lattice with every other row shifted by half a spacing
  Random,     // sequential random placement, surfaces at least min_gap apart
};
constexpr std::array<OptionWord<CanopyArrangement>, 3> option_words(CanopyArrangement) {
  return {{{CanopyArrangement::Aligned, "aligned"},
           {CanopyArrangement::Staggered, "staggered"},
           {CanopyArrangement::Random, "random"}}};
}

// Most stems one canopy may generate (each a chain with its own integrator and output file).
constexpr double kMaxCanopyStems = 10000;
// Random placement: tries for one stem before the placement gives up.
constexpr int kRandomAttemptsPerStem = 1000;
// Random sequential placement of equal discs jams at this fraction of the densest (hexagonal)
// packing (area fraction 0.547 of 0.9069; Feder 1980).
constexpr double kRandomJammingFraction = 0.547 / 0.9069;

struct CanopyLayoutSpec {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();  // region on the bed, lower x, y [m]
  Eigen::Vector2d hi = Eigen::Vector2d::Zero();  // upper x, y [m]
  CanopyArrangement arrangement = CanopyArrangement::Aligned;
  // The lattice spacing s [m] (random: the density 1/s^2); a density n [1/m^2] gives s = 1/sqrt(n).
  double spacing = 0.0;
  double diameter = 0.0;   // stem diameter D [m]
  double min_gap = 0.0;    // random: least distance between two stems' surfaces [m]
  std::uint64_t seed = 0;  // random: the seed of the placement (std::mt19937_64)
};

// The stems a layout asks for, computed without allocating (to bound it first): the lattice's
// columns times rows (at least one of each; a region narrower than a spacing holds one at its
// middle), or random: round(area / s^2).
double canopy_stem_count(const CanopyLayoutSpec& spec);

// The most stems per square metre that fit (stems of diameter D, random: of D + min_gap as
// the least centre distance): a lattice's spacing must exceed D, 1/D^2; random: the densest
// packing of discs, 2 / (sqrt(3) (D + min_gap)^2).
double canopy_max_density(const CanopyLayoutSpec& spec);

// The base points (x, y), row by row from lo (random: in the order placed). Random placement
// stops at the first stem that finds no room in kRandomAttemptsPerStem tries, so the result
// may hold fewer than canopy_stem_count(spec) points (the caller reports it). Throws
// std::invalid_argument for a region of zero area, a spacing or diameter <= 0, a negative
// min_gap or more than kMaxCanopyStems stems.
std::vector<Eigen::Vector2d> canopy_positions(const CanopyLayoutSpec& spec);

}  // namespace kelp::casefile
