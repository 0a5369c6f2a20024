// Hardening curve sigma_y(eps_p) in true stress: linear sigma_y0 + H eps_p or a
// table of (eps_p, sigma_y) points (linear interpolation, constant slope beyond).
#pragma once

#include "parameters.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace dem
{
  class HardeningCurve
  {
  public:
    HardeningCurve() = default;
    explicit HardeningCurve(const Material &m)
        : sy0_(m.yield_stress)
        , h_(m.hardening_modulus)
        , table_(m.hardening_table)
    {
      for (std::size_t k = 1; k < table_.size(); ++k)
        if (!(table_[k].first > table_[k - 1].first))
          throw std::invalid_argument("Material/Hardening table: plastic strains must increase");
      if (!table_.empty() && table_.front().first != 0.0)
        throw std::invalid_argument(
            "Material/Hardening table: the first point must be at eps_p = 0");
    }
    double stress(double ep) const
    {
      if (table_.empty())
        return sy0_ + h_ * ep;
      const std::size_t k = segment(ep);
      if (table_.size() == 1)
        return table_[0].second;
      return table_[k].second + slope_of(k) * (ep - table_[k].first);
    }
    double slope(double ep) const
    {
      if (table_.empty())
        return h_;
      return table_.size() == 1 ? 0.0 : slope_of(segment(ep));
    }
    /// Integral of sigma_y from 0 to ep (plastic work density of a uniaxial path).
    double work(double ep) const
    {
      if (table_.empty())
        return sy0_ * ep + 0.5 * h_ * ep * ep;
      double w = 0, e0 = 0;
      const int nstep = 2000; // tables are piecewise linear: trapezoid is exact per segment
      for (int k = 1; k <= nstep; ++k)
      {
        const double e1 = ep * k / nstep;
        w += 0.5 * (stress(e0) + stress(e1)) * (e1 - e0);
        e0 = e1;
      }
      return w;
    }

  private:
    std::size_t segment(double ep) const
    {
      const auto it = std::upper_bound(table_.begin(), table_.end(), ep,
                                       [](double v, const auto &p) { return v < p.first; });
      const std::size_t k = static_cast<std::size_t>(it - table_.begin());
      return std::min(k == 0 ? 0 : k - 1, table_.size() >= 2 ? table_.size() - 2 : 0);
    }
    double slope_of(std::size_t k) const
    {
      return (table_[k + 1].second - table_[k].second) / (table_[k + 1].first - table_[k].first);
    }
    double sy0_ = 0, h_ = 0;
    std::vector<std::pair<double, double>> table_;
  };
} // namespace dem
