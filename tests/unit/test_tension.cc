// Tension test of a DEM specimen (issue 2, test 3): elastic constants, yield,
// hardening and plastic lateral contraction against the input and against the
// analytical J2 curve. Measured on the interior half of a 32 x 64 specimen (the
// softer free faces, ~0.3 d each, and the platens do not enter).
#include "dem/specimen.h"
#include "j2_reference.h"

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
    dem::fit_specimen(test::j2_curve(m, ps == dem::PlaneState::plane_strain, 0.04), m, ps, out.j2);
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
  // the whole curve against the analytical one (issue 7's accuracy measure,
  // summary.json j2_curve_rms_distance), in sigma_y: measured 5.8e-4 (plane
  // stress) and 1.8e-3 (plane strain); bound 5e-3, below the 2 % the yield-stress
  // gate above allows at one point; the J2 curve against itself is 0
  std::printf("j2_rms_distance: DEM %.3g, J2 %.3g (sigma_y)\n", s.j2_rms_distance,
              ref.j2_rms_distance);
  EXPECT_LT(s.j2_rms_distance, 5e-3);
  EXPECT_GE(s.j2_rms_distance, 0.0);
  EXPECT_LT(ref.j2_rms_distance, 1e-12);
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
  // the whole curve against the analytical one, as in plane stress
  std::printf("j2_rms_distance: DEM %.3g, J2 %.3g (sigma_y)\n", s.j2_rms_distance,
              ref.j2_rms_distance);
  EXPECT_LT(s.j2_rms_distance, 5e-3);
  EXPECT_LT(ref.j2_rms_distance, 1e-12);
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
