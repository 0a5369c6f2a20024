// Rough surface profiles for the sliding scene (DESIGN.md 4): a periodic random
// profile with a requested mean asperity spacing Sm and maximum height Rmax, from a
// seed. Each asperity is one arch h_i sin^2(pi (x - x_i) / w_i) between consecutive
// valleys; the widths w_i are drawn uniformly in [0.5, 1.5] Sm and scaled to fill the
// length exactly, the heights uniformly in [0.3, 1] Rmax with the tallest set to Rmax.
// measure_profile() reports what the profile actually has (Sm from upward crossings
// of the mean line, Rmax as peak-to-valley).
#pragma once

#include <cstdint>
#include <vector>

namespace dem
{
  struct SurfaceProfile
  {
    double length = 0.0;          ///< periodic length, m
    std::vector<double> x0, w, h; ///< asperity start, width, height, m
    /// Height above the lowest valley at x (periodic), m.
    double operator()(double x) const;
  };

  struct ProfileStats
  {
    double sm = 0.0;   ///< mean spacing of upward mean-line crossings, m
    double rmax = 0.0; ///< peak-to-valley height, m
    double ra = 0.0;   ///< mean absolute deviation from the mean line, m
    std::size_t asperities = 0;
  };

  /// Throws std::invalid_argument if sm or rmax are not > 0 or sm > length.
  SurfaceProfile make_profile(double length, double sm, double rmax, std::uint64_t seed);
  /// Samples the profile at `samples` points over its length.
  ProfileStats measure_profile(const SurfaceProfile &p, std::size_t samples = 20000);
} // namespace dem
