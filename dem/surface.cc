#include "surface.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace dem
{
  double SurfaceProfile::operator()(double x) const
  {
    if (x0.empty())
      return 0.0;
    x = std::fmod(x, length);
    if (x < 0.0)
      x += length;
    // the asperity whose interval holds x (x0 ascending from 0)
    const auto it = std::upper_bound(x0.begin(), x0.end(), x);
    const std::size_t k = it == x0.begin() ? 0 : static_cast<std::size_t>(it - x0.begin()) - 1;
    const double s = std::sin(M_PI * (x - x0[k]) / w[k]);
    return h[k] * s * s;
  }

  SurfaceProfile make_profile(double length, double sm, double rmax, std::uint64_t seed)
  {
    if (!(length > 0.0) || !(sm > 0.0) || !(rmax > 0.0) || sm > length)
      throw std::invalid_argument("surface profile: need 0 < Sm <= length and Rmax > 0");
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> width(0.5, 1.5), height(0.3, 1.0);
    SurfaceProfile p;
    p.length = length;
    double total = 0.0;
    while (total < length || p.w.empty())
    {
      const double wi = width(rng) * sm;
      p.w.push_back(wi);
      total += wi;
    }
    // drop the last one if that brings the count closer to length / Sm
    if (p.w.size() > 1 && total - length > 0.5 * p.w.back())
      total -= p.w.back(), p.w.pop_back();
    double x = 0.0;
    for (double &wi : p.w)
    {
      wi *= length / total;
      p.x0.push_back(x);
      x += wi;
      p.h.push_back(height(rng) * rmax);
    }
    *std::max_element(p.h.begin(), p.h.end()) = rmax;
    return p;
  }

  ProfileStats measure_profile(const SurfaceProfile &p, std::size_t samples)
  {
    ProfileStats s;
    std::vector<double> z(samples);
    double mean = 0.0, lo = 1e300, hi = -1e300;
    for (std::size_t k = 0; k < samples; ++k)
    {
      z[k] = p(p.length * static_cast<double>(k) / static_cast<double>(samples));
      mean += z[k], lo = std::min(lo, z[k]), hi = std::max(hi, z[k]);
    }
    mean /= static_cast<double>(samples);
    std::size_t crossings = 0;
    for (std::size_t k = 0; k < samples; ++k)
    {
      s.ra += std::abs(z[k] - mean);
      const double a = z[k] - mean, b = z[(k + 1) % samples] - mean;
      crossings += a < 0.0 && b >= 0.0;
    }
    s.ra /= static_cast<double>(samples);
    s.rmax = hi - lo;
    s.asperities = crossings;
    s.sm = crossings ? p.length / static_cast<double>(crossings) : p.length;
    return s;
  }
} // namespace dem
