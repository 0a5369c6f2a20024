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
    void wrap(double &x, double &y) const
    {
      if (periodic_x)
        x -= lx * std::floor(x / lx);
      if (periodic_y)
        y -= ly * std::floor(y / ly);
    }
  };
} // namespace dem
