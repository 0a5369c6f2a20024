// Energy (issue 2): undamped elastic free vibration conserves energy and momentum;
// in plastic flow the energy balance kinetic + elastic + plastic + damping =
// external work closes.
#include "lattice_helpers.h"

#include "dem/specimen.h"

#include <gtest/gtest.h>


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace
{
  const char *name(dem::PlaneState ps)
  {
    return ps == dem::PlaneState::plane_stress ? "plane stress" : "plane strain";
  }
} // namespace

TEST(Energy, UndampedElasticFreeVibrationConservesEnergy)
{
  for (auto ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
  {
    const std::size_t n = 30;
    dem::System s;
    s.prm.damping_ratio = 0.0;
    test::make_lattice(s, n, n, false, false, test::bronze(0.295, false), ps);
    const std::size_t ne = s.e.n_local;

    // smooth initial velocity: breathing (a (X, Y)) plus pure shear (b (Y, X)) about
    // the centre of mass; both have zero momentum and zero angular momentum
    double mt = 0, cx = 0, cy = 0;
    for (std::size_t k = 0; k < ne; ++k)
      mt += s.e.mass[k], cx += s.e.mass[k] * s.e.x[k], cy += s.e.mass[k] * s.e.y[k];
    cx /= mt, cy /= mt;
    double vmax = 0;
    for (std::size_t k = 0; k < ne; ++k)
    {
      const double X = s.e.x[k] - cx, Y = s.e.y[k] - cy;
      s.e.vx[k] = X + 0.6 * Y;
      s.e.vy[k] = Y + 0.6 * X;
      vmax = std::max(vmax, std::hypot(s.e.vx[k], s.e.vy[k]));
    }
    double px0 = 0, py0 = 0, pabs = 0;
    for (std::size_t k = 0; k < ne; ++k)
    {
      s.e.vx[k] *= 0.5 / vmax; // max |v| = 0.5 m/s
      s.e.vy[k] *= 0.5 / vmax;
      px0 += s.e.mass[k] * s.e.vx[k];
      py0 += s.e.mass[k] * s.e.vy[k];
      pabs += s.e.mass[k] * std::hypot(s.e.vx[k], s.e.vy[k]);
    }

    auto total = [&]()
    {
      const dem::EnergyReport r = s.energy_report();
      return r.kinetic + r.elastic;
    };
    const double e0 = total();
    // diagnostic only: the work of the internal forces (trapezoid over each drift),
    // which tells a non-conservative dynamics from an inexact elastic-energy observer
    double work = 0, worst_w = 0;
    std::vector<double> fx(s.e.fx), fy(s.e.fy), tq(s.e.torque);
    double worst = 0, worst_p = 0;
    const int steps = 10000, every = 10;
    for (int it = 1; it <= steps; ++it)
    {
      s.step();
      for (std::size_t k = 0; k < ne; ++k)
      {
        work += 0.5 * ((fx[k] + s.e.fx[k]) * s.e.dx[k] + (fy[k] + s.e.fy[k]) * s.e.dy[k] +
                       (tq[k] + s.e.torque[k]) * s.e.dtheta[k]);
        fx[k] = s.e.fx[k], fy[k] = s.e.fy[k], tq[k] = s.e.torque[k];
      }
      if (it % every != 0)
        continue;
      worst = std::max(worst, std::abs(total() - e0) / e0);
      worst_w = std::max(worst_w, std::abs(s.kinetic_energy() - work - e0) / e0);
      double px = 0, py = 0;
      for (std::size_t k = 0; k < ne; ++k)
        px += s.e.mass[k] * s.e.vx[k], py += s.e.mass[k] * s.e.vy[k];
      worst_p = std::max(worst_p, std::hypot(px - px0, py - py0) / pabs);
    }
    const dem::EnergyReport r = s.energy_report();
    std::printf("[ energy  ] %s: %d steps (%.0f d/c_p), E0 %.4e J, max |E - E0| / E0 = %.3e "
                "(E = kinetic + elastic_energy()), max |kinetic - work - E0| / E0 = %.3e, "
                "max |dP| / sum m|v| = %.3e, final kin %.4e el %.4e\n",
                name(ps), steps, steps * s.dt() * s.constants().c_p / s.prm.element_size, e0, worst,
                worst_w, worst_p, r.kinetic, r.elastic);
    // issue 2: undamped elastic energy conserved within 0.1 % at every sampled step
    // issue 2: within 0.1 % over 1e4 steps (measured 1.8e-4 plane stress, 2.1e-4 plane
    // strain; the kinetic energy minus the work of the internal forces, 1.5e-4, is the
    // Verlet floor)
    EXPECT_LT(worst, 1e-3) << name(ps);
    // pair forces are equal and opposite to the last bit, so the total momentum only
    // collects round-off: ~1e4 steps x ~1e-16 relative
    EXPECT_LT(worst_p, 1e-12) << name(ps);
  }
}

TEST(Energy, PlasticityBalanceClosesWithinOnePercentOfWork)
{
  for (auto ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
  {
    dem::DEMParameters prm;
    prm.plane_state = ps;
    prm.damping_ratio = 0.1;
    dem::SpecimenParameters sp;
    sp.width_elements = 20;
    sp.height_rows = 40;
    sp.final_strain = 0.03;
    sp.output_points = 100;
    const dem::SpecimenResult res = dem::run_specimen(test::bronze(), prm, sp);
    ASSERT_FALSE(res.rows.empty());
    double worst = 0;
    for (const auto &row : res.rows)
      if (std::abs(row.energy.external) > 0)
        worst = std::max(worst, std::abs(row.energy.balance()) / std::abs(row.energy.external));
    const dem::EnergyReport &e = res.rows.back().energy;
    const double rel = std::abs(e.balance()) / std::abs(e.external);
    std::printf(
        "[ energy  ] %s: interior strain %.4f, external %.4e J: kin %.3e el %.3e pl %.3e damp "
        "%.3e, "
        "|balance| / |external| = %.3e (worst over rows with W > 0: %.3e), "
        "plastic / external = %.3f, %zu steps; closure work (diagnostic) %.3e = %.3g of the work\n",
        name(ps), res.rows.back().strain, e.external, e.kinetic, e.elastic, e.plastic, e.damping,
        rel, worst, e.plastic / e.external, res.summary.steps, e.closure, e.closure / e.external);
    // issue 2: the balance closes within 1 % of the external work. Measured
    // 2026-12-13 with the split closure (docs/dem_pair_law.md): plane stress 9.8e-6,
    // plane strain 4.0e-5; before, 7.7e-3 with the kinematic form and 1.001e-2 with
    // the trace closure, whose volume terms on uniform weights had no potential. The
    // Verlet floor of the elastic tests is ~2e-4.
    EXPECT_LT(rel, 0.01) << name(ps);
    // the test is meaningful only if plastic dissipation dominates the work
    // (at 3 % strain, ~10x the yield strain, plastic work is ~90 % of the total)
    EXPECT_GT(e.plastic, 0.5 * e.external) << name(ps);
  }
}
