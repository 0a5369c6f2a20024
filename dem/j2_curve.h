// The analytical J2 reference curve of a uniaxial tension test in the plane:
// the DEM and FEM tension tests (tests/unit/test_tension.cc, tests/fem) fit it,
// and specimen_test reports its stress-strain curve's distance to it
// (SpecimenSummary::j2_rms_distance). Independent of both codes: its own 3-D
// radial return and a Newton iteration with a numerical Jacobian on the free
// strain components. No deal.II.
#pragma once

#include "specimen.h"

#include <cmath>
#include <vector>

namespace dem
{
  // Analytical J2 curve for uniaxial stress in the plane: sigma_xx = 0, eps_zz = 0
  // (plane strain) or sigma_zz = 0 (plane stress); 3-D radial return at a material
  // point, the lateral strain found by Newton on sigma_xx = 0 (and eps_zz on
  // sigma_zz = 0 in plane stress). Small strain, linear hardening.
  inline std::vector<SpecimenRow> j2_curve(const dem::Material &m, bool plane_strain, double emax)
  {
    const double G = m.shear_modulus(), K = m.bulk_modulus(), lam = K - 2 * G / 3;
    double ep = 0, epl[3] = {0, 0, 0}; // plastic strain xx, yy, zz
    std::vector<SpecimenRow> rows;
    auto stress = [&](const double e[3], double s[3], double &dep_out)
    {
      double ee[3] = {e[0] - epl[0], e[1] - epl[1], e[2] - epl[2]};
      const double tr = ee[0] + ee[1] + ee[2];
      for (int i = 0; i < 3; ++i)
        s[i] = lam * tr + 2 * G * ee[i];
      const double sm = (s[0] + s[1] + s[2]) / 3;
      const double d[3] = {s[0] - sm, s[1] - sm, s[2] - sm};
      const double seq = std::sqrt(1.5 * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
      const double sy = m.yield_stress + m.hardening_modulus * ep;
      dep_out = 0;
      if (seq > sy)
      {
        dep_out = (seq - sy) / (3 * G + m.hardening_modulus);
        const double M = (sy + m.hardening_modulus * dep_out) / seq;
        for (int i = 0; i < 3; ++i)
          s[i] = sm + M * d[i];
      }
      return seq;
    };
    double e[3] = {0, 0, 0};
    const int n = 4000;
    for (int k = 0; k <= n; ++k)
    {
      e[1] = emax * k / n;
      double s[3], dep = 0;
      // Newton (numerical Jacobian) on the free components
      for (int it = 0; it < 50; ++it)
      {
        stress(e, s, dep);
        const double r0 = s[0], r2 = plane_strain ? 0 : s[2];
        if (std::abs(r0) + std::abs(r2) < 1e-6)
          break;
        const double h = 1e-9;
        double j00, j02, j20, j22, t[3], dd;
        e[0] += h, stress(e, t, dd), j00 = (t[0] - s[0]) / h, j20 = (t[2] - s[2]) / h, e[0] -= h;
        if (plane_strain)
        {
          e[0] -= r0 / j00;
          continue;
        }
        e[2] += h, stress(e, t, dd), j02 = (t[0] - s[0]) / h, j22 = (t[2] - s[2]) / h, e[2] -= h;
        const double det = j00 * j22 - j02 * j20;
        e[0] -= (j22 * r0 - j02 * r2) / det;
        e[2] -= (-j20 * r0 + j00 * r2) / det;
      }
      double seq = stress(e, s, dep);
      (void)seq;
      if (dep > 0)
      {
        // commit the plastic strain increment (flow direction from the trial deviator)
        double ee[3] = {e[0] - epl[0], e[1] - epl[1], e[2] - epl[2]};
        const double tr = ee[0] + ee[1] + ee[2];
        double st[3];
        for (int i = 0; i < 3; ++i)
          st[i] = lam * tr + 2 * G * ee[i];
        const double sm = (st[0] + st[1] + st[2]) / 3;
        const double d[3] = {st[0] - sm, st[1] - sm, st[2] - sm};
        const double sq = std::sqrt(1.5 * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
        for (int i = 0; i < 3; ++i)
          epl[i] += 1.5 * dep * d[i] / sq;
        ep += dep;
      }
      SpecimenRow r{};
      r.strain = e[1];
      r.stress = s[1];
      r.lateral_strain = e[0];
      r.eps_p = ep;
      const double sm = (s[0] + s[1] + s[2]) / 3;
      r.seq = std::sqrt(1.5 * ((s[0] - sm) * (s[0] - sm) + (s[1] - sm) * (s[1] - sm) +
                               (s[2] - sm) * (s[2] - sm)));
      rows.push_back(r);
    }
    return rows;
  }

} // namespace dem
