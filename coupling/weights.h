// Handshake weights of the overlap band (DESIGN.md 6, issue 6): the FE weight
// w(y) goes from 1 at the FE end of the band to 0 at its DEM end; the DEM
// weight is 1 - w. Shapes: linear (the design's default) or cosine (smooth ends).
// An element's DEM weight is the mean of 1 - w over its cell (the Y extent of
// its row), exact for both shapes; a pair's is 1 - w at the pair midpoint.
// No deal.II here.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace coupling
{
  enum class WeightShape
  {
    linear,
    cosine
  };

  class OverlapWeights
  {
  public:
    /// y_fe: where the FE weight is 1 (the FE end of the band); y_dem: where it
    /// is 0 (the DEM end). Either may be the larger (FE below or above the DEM).
    OverlapWeights(double y_fe, double y_dem, WeightShape shape = WeightShape::linear)
        : y_fe_(y_fe)
        , y_dem_(y_dem)
        , shape_(shape)
    {
      if (!(std::abs(y_dem - y_fe) > 0))
        throw std::invalid_argument("Coupling/Overlap height must be > 0");
    }

    /// Position across the band: 0 at the FE end, 1 at the DEM end, clamped.
    double s(double y) const
    {
      const double t = (y - y_fe_) / (y_dem_ - y_fe_);
      return t < 0 ? 0.0 : (t > 1 ? 1.0 : t);
    }
    double fe_weight(double y) const { return profile(s(y)); }
    double dem_weight(double y) const { return 1.0 - fe_weight(y); }

    /// Mean DEM weight over [y - h/2, y + h/2] (an element's cell), exact.
    double dem_cell_weight(double y, double h) const
    {
      if (!(h > 0))
        return dem_weight(y);
      const double L = y_dem_ - y_fe_; // signed
      const double s0 = (y - 0.5 * h - y_fe_) / L, s1 = (y + 0.5 * h - y_fe_) / L;
      // mean of 1 - profile(s) over [s0, s1] (or [s1, s0]) with the clamp
      const double a = std::min(s0, s1), b = std::max(s0, s1);
      return 1.0 - (primitive(b) - primitive(a)) / (b - a);
    }
    double height() const { return std::abs(y_dem_ - y_fe_); }
    double fe_end() const { return y_fe_; }
    double dem_end() const { return y_dem_; }
    WeightShape shape() const { return shape_; }
    /// Inside the band (FE weight strictly between 0 and 1, or at its ends).
    bool in_band(double y) const
    {
      const double t = (y - y_fe_) / (y_dem_ - y_fe_);
      return t >= 0 && t <= 1;
    }

  private:
    /// FE weight as a function of s in [0, 1]: 1 at 0, 0 at 1.
    double profile(double s) const
    {
      return shape_ == WeightShape::linear ? 1.0 - s : 0.5 * (1.0 + std::cos(M_PI * s));
    }
    /// Integral of the clamped profile from 0 to s (s may lie outside [0, 1]).
    double primitive(double s) const
    {
      if (s <= 0)
        return s; // profile 1 before the band
      const double c = s < 1 ? s : 1.0;
      double v = shape_ == WeightShape::linear ? c - 0.5 * c * c
                                               : 0.5 * c + 0.5 / M_PI * std::sin(M_PI * c);
      return v; // profile 0 after the band
    }

    double y_fe_, y_dem_;
    WeightShape shape_;
  };
} // namespace coupling
