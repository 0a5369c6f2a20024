// Tension test of a DEM specimen (issue 2, test 3): elastic constants, yield,
// hardening and plastic lateral contraction against the input and against the
// analytical J2 curve. Measured on the interior half of a 32 x 64 specimen (the
// softer free faces, ~0.3 d each, and the platens do not enter).
#include "dem/specimen.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace
{
  dem::SpecimenParameters small_specimen()
  {
    dem::SpecimenParameters sp;
    sp.width_elements = 32;
    sp.height_rows = 64;
    sp.final_strain = 0.04;
    sp.strain_rate = 2e4;
    sp.ramp_time = 2e-7;
    return sp;
  }

  // Analytical J2 curve for uniaxial stress in the plane: sigma_xx = 0, eps_zz = 0
  // (plane strain) or sigma_zz = 0 (plane stress); 3-D radial return at a material
  // point, the lateral strain found by Newton on sigma_xx = 0 (and eps_zz on
  // sigma_zz = 0 in plane stress). Small strain, linear hardening.
  std::vector<dem::SpecimenRow> j2_curve(const dem::Material &m, bool plane_strain, double emax)
  {
    const double G = m.shear_modulus(), K = m.bulk_modulus(), lam = K - 2 * G / 3;
    double ep = 0, epl[3] = {0, 0, 0}; // plastic strain xx, yy, zz
    std::vector<dem::SpecimenRow> rows;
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
      dem::SpecimenRow r{};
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

  void print(const char *what, const dem::SpecimenSummary &s)
  {
    std::printf(
        "%s: E %.5g E' %.5g nu %.4f nu' %.4f sy %.5g H %.5g Heq %.5g Htrue %.5g lateral %.4f "
        "energy %.3g, %zu elements, %zu steps, %.3g element-steps/s\n",
        what, s.youngs_modulus, s.plane_strain_modulus, s.poisson_ratio, s.in_plane_poisson_ratio,
        s.yield_stress, s.hardening_modulus, s.equivalent_hardening_modulus,
        s.true_section_hardening_modulus, s.plastic_lateral_ratio, s.energy_balance_error,
        s.elements, s.steps, s.element_steps_per_s);
  }
  /// The DEM specimen (damping 0.1, quasi-static) and the analytical J2 curve,
  /// both fitted the same way.
  struct Measured
  {
    dem::SpecimenSummary dem, j2;
  };
  Measured tension(const dem::Material &m, dem::PlaneState ps)
  {
    dem::DEMParameters d;
    d.plane_state = ps;
    d.damping_ratio = 0.1;
    Measured out;
    out.dem = dem::run_specimen(m, d, small_specimen()).summary;
    dem::fit_specimen(j2_curve(m, ps == dem::PlaneState::plane_strain, 0.04), m, ps, out.j2);
    const bool pe = ps == dem::PlaneState::plane_strain;
    print(pe ? "DEM plane strain" : "DEM plane stress", out.dem);
    print(pe ? "J2  plane strain" : "J2  plane stress", out.j2);
    return out;
  }
} // namespace

TEST(Tension, PlaneStressMatchesInputMaterial)
{
  const dem::Material m;
  const Measured r = tension(m, dem::PlaneState::plane_stress);
  const auto &s = r.dem, &ref = r.j2;
  // tolerances of issue 2; the interior measure is exact for affine states, the
  // remainder is quasi-static (dynamic) error and the finite strain of the DEM
  EXPECT_NEAR(s.youngs_modulus, m.youngs_modulus, 0.02 * m.youngs_modulus);
  EXPECT_NEAR(s.poisson_ratio, m.poisson_ratio, 0.03 * m.poisson_ratio);
  EXPECT_NEAR(s.yield_stress, ref.yield_stress, 0.02 * ref.yield_stress);
  EXPECT_NEAR(s.hardening_modulus, m.hardening_modulus, 0.05 * m.hardening_modulus);
  // no spurious plastic dilatancy: the plastic lateral ratio is 1/2 (DESIGN.md 3.5)
  EXPECT_NEAR(s.plastic_lateral_ratio, 0.5, 0.03 * 0.5);
  // issue 2, test 8: the true stress the section transmits (force per current width
  // and thickness, mid-height) hardens within 5 % of H
  EXPECT_NEAR(s.true_section_hardening_modulus, m.hardening_modulus, 0.05 * m.hardening_modulus);
}

TEST(Tension, PlaneStrainMatchesAnalyticalJ2Curve)
{
  const dem::Material m;
  const Measured r = tension(m, dem::PlaneState::plane_strain);
  const auto &s = r.dem, &ref = r.j2;
  const double nu = m.poisson_ratio, E = m.youngs_modulus;
  EXPECT_NEAR(s.plane_strain_modulus, E / (1 - nu * nu), 0.02 * E / (1 - nu * nu));
  EXPECT_NEAR(s.in_plane_poisson_ratio, nu / (1 - nu), 0.03 * nu / (1 - nu));
  // axial stress at yield is not sigma_y: sigma_zz builds up (analytical J2 curve)
  EXPECT_GT(ref.yield_stress, m.yield_stress);
  EXPECT_LT(ref.yield_stress, 2 * m.yield_stress / std::sqrt(3.0));
  EXPECT_NEAR(s.yield_stress, ref.yield_stress, 0.02 * ref.yield_stress);
  // The element-level hardening (sigma_eq vs eps_p) is exact: 900 MPa within 0.1 %.
  EXPECT_NEAR(s.equivalent_hardening_modulus, m.hardening_modulus, 1e-3 * m.hardening_modulus);
  // issue 2: hardening modulus within 5 % of the analytical plane-strain J2 curve
  // (one platen row: see SpecimenParameters::platen_rows)
  EXPECT_NEAR(s.hardening_modulus, ref.hardening_modulus, 0.05 * ref.hardening_modulus);
  // issue 2, test 8: the true section stress (force per current width) hardens like
  // the analytical curve, within 5 %
  EXPECT_NEAR(s.true_section_hardening_modulus, ref.hardening_modulus,
              0.05 * ref.hardening_modulus);
  // issue 2, test 8: the plastic lateral ratio in plane-strain tension stays <= 1
  EXPECT_LE(s.plastic_lateral_ratio, 1.0);
}

TEST(Tension, CompressionMatchesTension)
{
  // J2 is symmetric: uniaxial compression gives the same modulus, Poisson ratio and
  // yield stress (signs are folded into the measures by specimen_test)
  dem::Material m;
  dem::DEMParameters d;
  d.damping_ratio = 0.1;
  dem::SpecimenParameters sp = small_specimen();
  sp.mode = dem::LoadMode::compression;
  sp.final_strain = 0.015;
  const auto s = dem::run_specimen(m, d, sp).summary;
  print("DEM compression, plane stress", s);
  EXPECT_NEAR(s.youngs_modulus, m.youngs_modulus, 0.02 * m.youngs_modulus);
  EXPECT_NEAR(s.poisson_ratio, m.poisson_ratio, 0.03 * m.poisson_ratio);
  EXPECT_NEAR(s.yield_stress, m.yield_stress + m.hardening_modulus * 0.002, 0.02 * m.yield_stress);
}
