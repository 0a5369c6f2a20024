#include "j2.h"

#include <cmath>
#include <stdexcept>

namespace fem
{
  J2Material::J2Material(const dem::Material &m, dem::PlaneState ps, double tolerance)
      : m_(m)
      , ps_(ps)
      , curve_(m)
      , tol_(tolerance)
      , k_(m.bulk_modulus())
      , g_(m.shear_modulus())
      , lambda_(m.lame_lambda())
  {
  }

  double J2Material::von_mises(const double s[4])
  {
    const double p = (s[0] + s[1] + s[2]) / 3.0;
    const double a = s[0] - p, b = s[1] - p, c = s[2] - p;
    return std::sqrt(1.5 * (a * a + b * b + c * c + 2.0 * s[3] * s[3]));
  }

  double J2Material::elastic_energy(const double s[4]) const
  {
    const double p = (s[0] + s[1] + s[2]) / 3.0;
    const double a = s[0] - p, b = s[1] - p, c = s[2] - p;
    const double ss = a * a + b * b + c * c + 2.0 * s[3] * s[3];
    return 0.5 * (p * p / k_ + ss / (2.0 * g_));
  }

  double J2Material::p_wave_modulus() const
  {
    const double e = m_.youngs_modulus, nu = m_.poisson_ratio;
    return ps_ == dem::PlaneState::plane_strain ? lambda_ + 2.0 * g_ : e / (1.0 - nu * nu);
  }

  void J2Material::elastic_matrix(double c[3][3]) const
  {
    double a, b;
    if (ps_ == dem::PlaneState::plane_strain)
      a = lambda_ + 2.0 * g_, b = lambda_;
    else
    {
      const double e = m_.youngs_modulus, nu = m_.poisson_ratio;
      a = e / (1.0 - nu * nu), b = nu * a;
    }
    c[0][0] = a, c[0][1] = b, c[0][2] = 0;
    c[1][0] = b, c[1][1] = a, c[1][2] = 0;
    c[2][0] = 0, c[2][1] = 0, c[2][2] = g_;
  }

  void J2Material::return3d(const double eps[4], const PointState &old, PointState &now,
                            double s[4], double &dwp, double &czz) const
  {
    double ee[4];
    for (int i = 0; i < 4; ++i)
      ee[i] = eps[i] - old.ep[i];
    const double tr = ee[0] + ee[1] + ee[2];
    const double p = k_ * tr;
    double dev[4] = {2 * g_ * (ee[0] - tr / 3), 2 * g_ * (ee[1] - tr / 3),
                     2 * g_ * (ee[2] - tr / 3), 2 * g_ * ee[3]};
    const double ss = dev[0] * dev[0] + dev[1] * dev[1] + dev[2] * dev[2] + 2 * dev[3] * dev[3];
    const double q = std::sqrt(1.5 * ss);
    for (int i = 0; i < 4; ++i)
      now.ep[i] = old.ep[i];
    now.alpha = old.alpha;
    dwp = 0;
    czz = k_ + 4.0 / 3.0 * g_;
    if (!m_.plasticity || q <= curve_.stress(old.alpha))
    {
      s[0] = p + dev[0], s[1] = p + dev[1], s[2] = p + dev[2], s[3] = dev[3];
      return;
    }
    // q - 3 G dg - sigma_y(alpha + dg) = 0: Newton, exact on each linear segment
    double dg = 0;
    for (int it = 0; it < 60; ++it)
    {
      const double r = q - 3 * g_ * dg - curve_.stress(old.alpha + dg);
      const double dr = -3 * g_ - curve_.slope(old.alpha + dg);
      const double step = -r / dr;
      dg = std::max(0.0, dg + step);
      if (std::abs(step) <= 1e-15 * (old.alpha + dg) + 1e-300)
        break;
    }
    const double theta = 1.0 - 3 * g_ * dg / q;
    for (int i = 0; i < 4; ++i)
    {
      now.ep[i] += 1.5 * dg * dev[i] / q;
      dev[i] *= theta;
    }
    now.alpha = old.alpha + dg;
    s[0] = p + dev[0], s[1] = p + dev[1], s[2] = p + dev[2], s[3] = dev[3];
    dwp = dg * curve_.stress(now.alpha); // = sigma_new : d eps_p
    // algorithmic tangent, zz-zz: K + 4/3 G theta - 2 G theta_bar n_zz^2
    const double h = curve_.slope(now.alpha);
    const double theta_bar = 1.0 / (1.0 + h / (3 * g_)) - (1.0 - theta);
    const double nzz2 = dev[2] * dev[2] / (theta * theta * ss);
    czz = k_ + 4.0 / 3.0 * g_ * theta - 2 * g_ * theta_bar * nzz2;
  }

  int J2Material::update(const double e[3], const PointState &old, PointState &now, double s[4],
                         double &dwp) const
  {
    double eps[4] = {e[0], e[1], 0.0, e[2]};
    double czz;
    if (ps_ == dem::PlaneState::plane_strain)
    {
      return3d(eps, old, now, s, dwp, czz);
      now.ezz = 0;
      return 0;
    }
    // plane stress: sigma_zz(eps_zz) is increasing; Newton from the elastic guess
    // with a bracket (bisection when a Newton step leaves it)
    const double target = tol_ * m_.yield_stress;
    const double ezz_el =
        old.ep[2] - lambda_ / (lambda_ + 2 * g_) * (e[0] - old.ep[0] + e[1] - old.ep[1]);
    if (!m_.plasticity)
    {
      // elastic: the closed form (exact to rounding at any magnitude, e.g. the
      // strain rates of the stiffness damping)
      eps[2] = ezz_el;
      return3d(eps, old, now, s, dwp, czz);
      s[2] = 0;
      now.ezz = ezz_el;
      return 1;
    }
    double x = ezz_el, lo = -1e300, hi = 1e300;
    for (int it = 1; it <= 100; ++it)
    {
      eps[2] = x;
      return3d(eps, old, now, s, dwp, czz);
      if (std::abs(s[2]) <= target)
      {
        now.ezz = x;
        return it;
      }
      if (s[2] > 0)
        hi = std::min(hi, x);
      else
        lo = std::max(lo, x);
      double xn = x - s[2] / czz;
      if (!(xn > lo && xn < hi) && lo > -1e299 && hi < 1e299)
        xn = 0.5 * (lo + hi);
      if (xn == x)
        break;
      x = xn;
    }
    throw std::runtime_error("fem::J2Material: the plane-stress return did not reach "
                             "|sigma_zz| <= tolerance (strain increment too large?)");
  }
} // namespace fem
