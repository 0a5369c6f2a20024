// Issue 5, test 2 (tension): the FE specimen (fem/specimen_fe.h) against the
// input material and the analytical J2 curve (tests/unit/j2_reference.h), and
// against the DEM specimen of the same material.
//
// Tolerances:
//  - E (or E/(1-nu^2)), nu, yield (0.2 % offset) and hardening within 1 % (the
//    issue's): the stress state is homogeneous uniaxial stress, so the only
//    errors are the quasi-static dynamics (Rayleigh damping at 2 % of the lowest
//    mode, ~100 wave transits) and the fit; measured 0.01-0.2 %.
//  - plane stress |sigma_zz| < 1e-8 sigma_y at every quadrature point (the
//    issue's; the return iterates to 1e-12 sigma_y).
//  - FE vs DEM within 3 % of the stress up to 5 % strain (the issue's). The DEM
//    writes log strain and the FE small strain: 0.13 % strain apart at 5 %,
//    0.3 % of stress on the hardening slope, inside the band.
#include "fem/specimen_fe.h"
#include "fem_helpers.h"
#include "j2_reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace
{
  dem::SpecimenParameters specimen(double final_strain)
  {
    dem::SpecimenParameters sp;
    sp.width_elements = 24, sp.height_rows = 48; // 24 x 41.6 um at d = 1 um
    sp.final_strain = final_strain;
    sp.strain_rate = 2e4;
    sp.ramp_time = 2e-7;
    return sp;
  }

  dem::SpecimenResult fe_run(dem::PlaneState ps, double final_strain, double *szz = nullptr)
  {
    dem::DEMParameters d;
    d.plane_state = ps;
    fem::FEMParameters fp;
    fp.plane_state = ps;
    fem::FESpecimenParameters fs; // cells 2 d, damping 2 % of the lowest mode
    return fem::run_fe_specimen(MPI_COMM_WORLD, test::bronze(), d, fp, fs, specimen(final_strain),
                                {}, szz);
  }

  void check_material(dem::PlaneState ps)
  {
    const dem::Material m = test::bronze();
    double szz = 0;
    const auto r = fe_run(ps, 0.04, &szz);
    dem::SpecimenSummary ref;
    const bool pe = ps == dem::PlaneState::plane_strain;
    dem::fit_specimen(test::j2_curve(m, pe, 0.04), m, ps, ref);
    const auto &s = r.summary;
    std::printf("FE tension, %s: E %.6g (E' %.6g) nu %.5f (nu' %.5f) sy %.6g (ref %.6g) H %.6g "
                "(ref %.6g) Heq %.6g, max |szz| %.3g Pa, energy %.3g, %zu cells, %zu steps\n",
                test::name(ps), s.youngs_modulus, s.plane_strain_modulus, s.poisson_ratio,
                s.in_plane_poisson_ratio, s.yield_stress, ref.yield_stress, s.hardening_modulus,
                ref.hardening_modulus, s.equivalent_hardening_modulus, szz, s.energy_balance_error,
                s.elements, s.steps);
    const double E = m.youngs_modulus, nu = m.poisson_ratio;
    if (pe)
    {
      EXPECT_NEAR(s.plane_strain_modulus, E / (1 - nu * nu), 0.01 * E / (1 - nu * nu));
      EXPECT_NEAR(s.in_plane_poisson_ratio, nu / (1 - nu), 0.01 * nu / (1 - nu));
    }
    else
    {
      EXPECT_NEAR(s.youngs_modulus, E, 0.01 * E);
      EXPECT_NEAR(s.poisson_ratio, nu, 0.01 * nu);
      EXPECT_LT(szz, 1e-8 * m.yield_stress);
    }
    EXPECT_NEAR(s.yield_stress, ref.yield_stress, 0.01 * ref.yield_stress);
    EXPECT_NEAR(s.hardening_modulus, ref.hardening_modulus, 0.01 * ref.hardening_modulus);
    EXPECT_NEAR(s.equivalent_hardening_modulus, m.hardening_modulus, 0.01 * m.hardening_modulus);
    // the work of the platens is kinetic + elastic + plastic + damping energy
    EXPECT_LT(s.energy_balance_error, 1e-3);
  }

  /// Stress of a curve at strain e (linear interpolation; rows sorted by strain).
  double at(const std::vector<dem::SpecimenRow> &rows, double e)
  {
    for (std::size_t k = 1; k < rows.size(); ++k)
      if (rows[k].strain >= e)
      {
        const auto &a = rows[k - 1], &b = rows[k];
        const double w = (e - a.strain) / (b.strain - a.strain);
        return a.stress + w * (b.stress - a.stress);
      }
    return rows.back().stress;
  }

  void compare_with_dem(dem::PlaneState ps)
  {
    const dem::Material m = test::bronze();
    const auto fe = fe_run(ps, 0.052);
    dem::DEMParameters d;
    d.plane_state = ps;
    d.damping_ratio = 0.1;
    const auto de = dem::run_specimen(m, d, specimen(0.052));
    // compare where the DEM stress is above 10 % of sigma_y (the ramp start is
    // a transient in both) and up to 5 % strain
    double worst = 0, worst_e = 0;
    int n = 0;
    for (const auto &r : de.rows)
      if (r.strain <= 0.05 && r.stress > 0.1 * m.yield_stress)
      {
        const double f = at(fe.rows, r.strain);
        const double err = std::abs(r.stress - f) / f;
        if (err > worst)
          worst = err, worst_e = r.strain;
        ++n;
      }
    std::printf("FE vs DEM, %s: %d points up to 5 %% strain, largest stress difference %.3g %% "
                "at strain %.4f; DEM %zu elements, FE %zu cells\n",
                test::name(ps), n, 100 * worst, worst_e, de.summary.elements, fe.summary.elements);
    EXPECT_GT(n, 100);
    EXPECT_LT(worst, 0.03);
  }
} // namespace

TEST(FemTension, PlaneStressMatchesInputMaterial) { check_material(dem::PlaneState::plane_stress); }
TEST(FemTension, PlaneStrainMatchesAnalyticalJ2Curve)
{
  check_material(dem::PlaneState::plane_strain);
}
TEST(FemTension, PlaneStressAgreesWithDem) { compare_with_dem(dem::PlaneState::plane_stress); }
TEST(FemTension, PlaneStrainAgreesWithDem) { compare_with_dem(dem::PlaneState::plane_strain); }
