// Simulation box: periodic in X (always possible) and optionally in Y
// (lattice tests). Minimum-image convention for pair vectors.
#pragma once

#include <cmath>

namespace dem
{
  struct Box
  {
    double lx = 0.0, ly = 0.0;
    bool periodic_x = false, periodic_y = false;

    void minimum_image(double &dx, double &dy) const
    {
      if (periodic_x)
        dx -= lx * std::nearbyint(dx / lx);
      if (periodic_y)
        dy -= ly * std::nearbyint(dy / ly);
    }
    /// Minimum image for vectors shorter than 1.5 periods (pairs of a step):
    /// branches instead of a division.
    void nearest_image(double &dx, double &dy) const
    {
      if (periodic_x)
        dx += dx > 0.5 * lx ? -lx : (dx < -0.5 * lx ? lx : 0.0);
      if (periodic_y)
        dy += dy > 0.5 * ly ? -ly : (dy < -0.5 * ly ? ly : 0.0);
    }
    /// Into [0, lx) x [0, ly) along the periodic directions. A coordinate in (0, L) is
    /// left as it is (2026-12-21: the division and floor for every element and step
    /// were 39 of the 2,319 instructions of a lattice element-step, cachegrind).
    /// Zeros still take the floor form, which turns -0 into +0 as it always did; the
    /// one change: a point within an ulp below L stays, where the floor form sent it
    /// to -ulp, outside the box.
    void wrap(double &x, double &y) const
    {
      if (periodic_x && !(x > 0.0 && x < lx))
        x -= lx * std::floor(x / lx);
      if (periodic_y && !(y > 0.0 && y < ly))
        y -= ly * std::floor(y / ly);
    }
  };
} // namespace dem
