#pragma once
// The fabric tensor of an element's sides, F = sum_s w_s n_s (x) n_s (Eq. 1 of the
// source paper with the fabric correction), its pseudo-inverse, and how much the
// stress recovery sigma_hat = F^+ S amplifies a uniform shift of the sides.
#include <algorithm>
#include <cmath>

namespace dem
{
  /// A symmetric 2x2 tensor (xx, xy, yy).
  struct Sym2
  {
    double xx = 0.0, xy = 0.0, yy = 0.0;
  };

  /// Eigenvalues below this are dropped by the pseudo-inverse (a full hexagonal
  /// neighbourhood has both eigenvalues 1: w = R S0 / V0 = 1/3 on six sides).
  inline constexpr double fabric_eigenvalue_cutoff = 0.1;

  /// Largest amplification of a uniform side shift that the stress recovery may
  /// show before the element's current fabric is inverted instead (System::return_range).
  /// A consistent recovery gives 1; the re-anchor of P at (lambda / K) sigma_m has
  /// the loop gain (lambda / K) tr(P) / 3 <= 0.69 * 2 * limit / 3 < 1 for nu = 0.3.
  inline constexpr double shift_gain_limit = 1.5;

  /// Pseudo-inverse of the symmetric fabric (a, b; b, c): the inverse if both
  /// eigenvalues exceed the cut-off, else the inverse on the larger eigenvector only,
  /// zero if neither does.
  /// Eigenvalues l1 >= l2 of the symmetric fabric (a, b; b, c)
  inline void fabric_eigenvalues(double a, double b, double c, double &l1, double &l2)
  {
    const double tr = a + c, df = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
    l1 = 0.5 * tr + df, l2 = 0.5 * tr - df;
  }
  /// Inverse of the symmetric fabric (a, b; b, c)
  inline Sym2 fabric_inverse(double a, double b, double c)
  {
    const double det = a * c - b * b;
    return Sym2{c / det, -b / det, a / det};
  }
  inline Sym2 fabric_pseudo_inverse(double a, double b, double c)
  {
    Sym2 r;
    if (a + c <= 0.0)
      return r;
    double l1, l2;
    fabric_eigenvalues(a, b, c, l1, l2);
    if (l2 > fabric_eigenvalue_cutoff)
      return fabric_inverse(a, b, c);
    // keep only the eigenvector of l1
    double vx = b, vy = l1 - a;
    if (std::abs(vx) + std::abs(vy) < 1e-14 * (std::abs(l1) + 1e-300))
      vx = l1 - c, vy = b;
    if (std::abs(vx) + std::abs(vy) < 1e-300)
      vx = 1.0, vy = 0.0;
    const double nv = 1.0 / std::hypot(vx, vy);
    vx *= nv, vy *= nv;
    const double il = l1 > fabric_eigenvalue_cutoff ? 1.0 / l1 : 0.0;
    r.xx = il * vx * vx, r.xy = il * vx * vy, r.yy = il * vy * vy;
    return r;
  }

  /// The reference fabric G = (a, b; b, c) turned by the rotation R of the polar
  /// decomposition of B = sum r (x) X (current pair vectors r against reference X):
  /// R G R^T. For a rigid rotation B = R sum X (x) X, whose polar rotation is R
  /// exactly; the angle comes from (B_xx + B_yy, B_yx - B_xy) without trigonometry.
  /// An isotropic G (a full neighbourhood) is returned untouched.
  /// Whether the fabric (a, b; b, c) is isotropic (to rounding): rotations leave it
  inline bool isotropic_fabric(double a, double b, double c)
  {
    return std::abs(a - c) + std::abs(b) <= 1e-12 * (std::abs(a) + std::abs(c));
  }
  inline void rotate_reference_fabric(double &a, double &b, double &c, double bxx, double bxy,
                                      double byx, double byy)
  {
    if (isotropic_fabric(a, b, c))
      return;
    const double cs = bxx + byy, sn = byx - bxy, h = std::hypot(cs, sn);
    if (!(h > 0.0))
      return;
    const double co = cs / h, si = sn / h;
    const double cc = co * co, ss = si * si, csn = co * si;
    const double na = cc * a - 2.0 * csn * b + ss * c;
    const double nc = ss * a + 2.0 * csn * b + cc * c;
    const double nb = csn * (a - c) + (cc - ss) * b;
    a = na, b = nb, c = nc;
  }

  /// sym(inv . F): what sigma_hat = inv S makes of a uniform normal stress of 1 on
  /// every side of fabric F = (fxx, fxy; fxy, fyy) (the identity on the fabric's span
  /// for a consistent recovery).
  inline Sym2 shift_response(const Sym2 &inv, double fxx, double fxy, double fyy)
  {
    Sym2 p;
    p.xx = inv.xx * fxx + inv.xy * fxy;
    p.yy = inv.xy * fxy + inv.yy * fyy;
    p.xy = 0.5 * ((inv.xx * fxy + inv.xy * fyy) + (inv.xy * fxx + inv.yy * fxy));
    return p;
  }

  /// The recovered stress sym(inv . S) of the Eq. 1 tensor S = (sxx, sxy; syx, syy)
  inline Sym2 recovered_stress(const Sym2 &inv, double sxx, double sxy, double syx, double syy)
  {
    Sym2 s;
    s.xx = inv.xx * sxx + inv.xy * syx;
    s.yy = inv.xy * sxy + inv.yy * syy;
    s.xy = 0.5 * ((inv.xx * sxy + inv.xy * syy) + (inv.xy * sxx + inv.yy * syx));
    return s;
  }
  /// Largest eigenvalue of shift_response(inv, F): how much the recovery amplifies a
  /// uniform side shift.
  inline double shift_gain(const Sym2 &inv, double fxx, double fxy, double fyy)
  {
    const Sym2 p = shift_response(inv, fxx, fxy, fyy);
    return 0.5 * (p.xx + p.yy) + std::sqrt(0.25 * (p.xx - p.yy) * (p.xx - p.yy) + p.xy * p.xy);
  }
} // namespace dem
