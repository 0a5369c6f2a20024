// The handshake (coupling/handshake.h), issue 6:
//  - patch test: a uniform strain (periodic in X: eps_yy and eps_xy, with the
//    Poisson sigma_xx; the DEM elements turned with the material rotation)
//    across FE + overlap + DEM with the real pair law; the out-of-balance force
//    after the multipliers, away from the two free faces. Exact (to the DEM
//    lattice's own rounding floor) when FE node rows lie on even DEM rows, the
//    band's ends on DEM rows, the constraint weights are halved on the end rows,
//    and pad rows complete the first rows' neighbourhoods (docs/coupling.md);
//  - the constraint holds after each correction and the coupled vibration keeps
//    its energy and momentum.
#include "coupled_column.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numeric>

namespace
{
  /// Residual forces of the coupled uniform-strain state u = sign (gam y, eps y),
  /// in N for the thickness d: FE entries (above the lowest 3 cell rows), DEM
  /// elements (below the top 4 rows, pads excluded); raw (weighted model forces)
  /// and after the multipliers.
  struct Residual
  {
    std::vector<double> fe_raw, fe_res, dem_raw, dem_res;
    std::vector<char> dem_in_band;
    std::size_t multipliers = 0, band = 0;
  };

  Residual patch_state(dem::PlaneState ps, double sign, double wavelength)
  {
    test::Column c;
    c.ps = ps;
    c.mat.plasticity = false;
    const double gam = sign * 2e-5, eps = -sign * 1.5e-5;
    c.build(
        [&](const dealii::Point<2> &p)
        {
          dealii::Tensor<1, 2> u;
          u[0] = gam * p[1];
          u[1] = eps * p[1];
          return u;
        },
        {}, -0.5 * gam); // rotation 1/2 (du_y/dx - du_x/dy)
    std::vector<double> cfe, cdx, cdy;
    c.hs->constraint_wavelength = wavelength;
    c.hs->constraint_forces(cfe, cdx, cdy);
    Residual r;
    r.multipliers = c.hs->n_multipliers(), r.band = c.hs->n_band_elements();
    const double y_lo = 6 * c.row() + 1e-9, y_hi = c.y_a() + (c.dem_rows - 4) * c.row();
    const auto &f = c.fe->net_force();
    test::for_each_fe_entry(*c.fe,
                            [&](unsigned int li, unsigned int, const dealii::Point<2> &x)
                            {
                              if (x[1] < y_lo)
                                return;
                              r.fe_raw.push_back(f.local_element(li) * c.d);
                              r.fe_res.push_back((f.local_element(li) + cfe[li]) * c.d);
                            });
    for (std::size_t k = 0; k < c.dem.e.size(); ++k)
    {
      // by the reference position (u_y = eps y): the current one put the row at
      // y_hi in one of the two states only, and lin_max then paired other elements
      // and read past the shorter state's arrays (a failure 15 times in 40)
      if (c.dem.e.y[k] / (1.0 + eps) > y_hi || c.dem.e.weight[k] == 0.0)
        continue;
      for (int comp = 0; comp < 2; ++comp)
      {
        const double fk = comp == 0 ? c.dem.e.fx[k] : c.dem.e.fy[k];
        r.dem_raw.push_back(fk);
        r.dem_res.push_back(fk + (comp == 0 ? cdx[k] : cdy[k]));
        r.dem_in_band.push_back(c.dem.e.weight[k] < 1.0);
      }
    }
    return r;
  }

  void patch(dem::PlaneState ps, double wavelength = 0.0)
  {
    // central difference of the +/- states: the linear part (the DEM is
    // geometrically nonlinear, the FE linear: at a strain of 2e-5 their forces
    // differ by ~1e-5 relative; the difference removes the even orders, leaving
    // O(eps^2) = 4e-10 relative and a rounding of ~1e-16 / 2e-5 = 5e-12)
    const Residual p = patch_state(ps, 1.0, wavelength), n = patch_state(ps, -1.0, wavelength);
    // the two states must select the same entries, in the same order
    ASSERT_EQ(p.fe_raw.size(), n.fe_raw.size());
    ASSERT_EQ(p.dem_raw.size(), n.dem_raw.size());
    auto lin_max = [](const std::vector<double> &a, const std::vector<double> &b,
                      const std::vector<char> *mask, bool want)
    {
      double m = 0;
      for (std::size_t k = 0; k < a.size(); ++k)
        if (!mask || ((*mask)[k] != 0) == want)
          m = std::max(m, std::abs(0.5 * (a[k] - b[k])));
      return m;
    };
    const double fe_raw = lin_max(p.fe_raw, n.fe_raw, nullptr, true);
    const double fe_res = lin_max(p.fe_res, n.fe_res, nullptr, true);
    const double dem_raw = lin_max(p.dem_raw, n.dem_raw, nullptr, true);
    const double dem_band = lin_max(p.dem_res, n.dem_res, &p.dem_in_band, true);
    const double dem_out = lin_max(p.dem_res, n.dem_res, &p.dem_in_band, false);
    // pair force at the test strain (E strain S0), and a typical pair force of
    // the sliding scenes (sigma_y S0)
    const double s0 = 1e-12 / std::sqrt(3.0);
    const double fpair = test::bronze().youngs_modulus * 2e-5 * s0;
    const double ftyp = test::bronze().yield_stress * s0;
    std::printf("patch test, %s: %zu multipliers, %zu band elements; linear out-of-balance / pair "
                "force at the strain: FE %.3g -> %.3g, DEM %.3g -> %.3g in the band, %.3g outside "
                "(the lattice's own floor); largest %.3g N = %.3g of sigma_y S0\n",
                test::name(ps), p.multipliers, p.band, fe_raw / fpair, fe_res / fpair,
                dem_raw / fpair, dem_band / fpair, dem_out / fpair,
                std::max({fe_res, dem_band, dem_out}), std::max({fe_res, dem_band, dem_out}) / ftyp);
    // The bound, 1e-10 of a typical pair force: sigma_y S0 (measured 2e-12).
    EXPECT_LT(std::max({fe_res, dem_band, dem_out}), 1e-10 * ftyp);
    // Against the pair force of the test strain itself the floor is the DEM
    // lattice's (3.4e-10 outside the band: rounding of forces from positions at a
    // strain of 2e-5, measured the same with smaller strains in N); the coupling
    // adds nothing above it.
    EXPECT_LT(fe_res, std::max(1e-10 * fpair, 1.5 * dem_out));
    EXPECT_LT(dem_band, std::max(1e-10 * fpair, 1.5 * dem_out));
    EXPECT_LT(dem_out, 1e-9 * fpair);
    // and the weighted models alone are far from balance (the test can fail)
    EXPECT_GT(fe_raw, 1e-2 * fpair);
    EXPECT_GT(dem_raw, 1e-2 * fpair);
  }
} // namespace

TEST(Handshake, PatchTestPlaneStrain) { patch(dem::PlaneState::plane_strain); }
TEST(Handshake, PatchTestPlaneStress) { patch(dem::PlaneState::plane_stress); }
// The band-limited constraint (Handshake::constraint_wavelength, an option since
// 2026-12-13) passes the patch test as exactly: its end rows' profiles along x
// carry the out-of-balance the weight's kinks put there (without them 4.5e-4
// sigma_y S0; measured with them 4.7e-16 N, as the nodal constraint).
TEST(Handshake, PatchTestBandLimitedConstraint)
{
  patch(dem::PlaneState::plane_strain, 3.0);
  patch(dem::PlaneState::plane_stress, 3.0);
}

// The constraint after each correction and a coupled, undamped vibration: a
// smooth standing wave across FE, band and DEM (the same continuous field on
// both, projected once), run with the constraint on the half-step velocities
// (the default) and on the full-step ones. The constraint residual after a
// correction is at rounding (exact LDL^T solve); momentum stays at rounding
// (equal column sums of B and C); the energy of the coupled system (FE + DEM,
// both weighted) is bounded, and the half-step constraint keeps it far better.
namespace
{
  struct VibrationResult
  {
    double g0, r0, worst_r, worst_e, worst_p, e_end, worst_cd, e_max, damped;
    double cd_max_first, cd_max_last; ///< largest rise of the cd energy in the first / last quarter
  };

  VibrationResult coupled_vibration(bool half_step, int steps, double fine_damping = 0.0,
                                    double amplitude = 0.02,
                                    coupling::WeightShape shape = coupling::WeightShape::linear,
                                    bool lumped = false, bool filtered = false,
                                    bool rotations = false)
  {
    test::Column c;
    c.mat.plasticity = false;
    c.shape = shape;
    // m/s: strains ~ a / c_p ~ 5e-6 at 0.02
    c.build({}, test::vibration_velocity(c, amplitude));
    c.hs->at_half_step = half_step;
    c.hs->fine_damping = fine_damping;
    c.hs->lumped = lumped;
    if (filtered) // the band-limited constraint (an option) and the filtered damping
      c.hs->constraint_wavelength = 3.0, c.hs->fine_damping_width = 0.6, c.hs->fine_damping_layer = 4.0;
    c.hs->fine_damping_rotations = rotations;
    VibrationResult r{};
    r.g0 = c.hs->correct_velocities();
    r.r0 = c.hs->residual();
    auto energy = [&]()
    {
      const fem::Energy ef = c.fe->energy();
      const dem::EnergyReport ed = c.dem.energy_report();
      return (ef.kinetic + ef.elastic) * c.d + ed.kinetic + ed.elastic;
    };
    // central differences' kinetic energy for both: 1/2 v_{n-1/2} M v_{n+1/2}
    // (v_{n-1/2}: the last drift; v_{n+1/2} = v_n + dt/2 a_n, the next one)
    auto energy_cd = [&]()
    {
      const fem::Energy ef = c.fe->energy();
      const dem::EnergyReport ed = c.dem.energy_report();
      const double dt = c.dem.dt();
      const auto &u = c.fe->displacement(), &u0 = c.fe->previous_displacement();
      const auto &v = c.fe->velocity(), &f = c.fe->net_force(), &m = c.fe->lumped_mass();
      double kf = 0;
      for (unsigned int i = 0; i < v.locally_owned_size(); ++i)
        if (m.local_element(i) > 0)
          kf += 0.5 * m.local_element(i) * (u.local_element(i) - u0.local_element(i)) / dt *
                (v.local_element(i) + 0.5 * dt * f.local_element(i) / m.local_element(i));
      double kd = 0;
      const auto &e = c.dem.e;
      for (std::size_t k = 0; k < e.size(); ++k)
        kd += 0.5 * e.mass[k] * (e.dx[k] / dt * (e.vx[k] + 0.5 * dt * e.fx[k] * e.inv_mass[k]) +
                                 e.dy[k] / dt * (e.vy[k] + 0.5 * dt * e.fy[k] * e.inv_mass[k])) +
              0.5 * e.inertia[k] * e.dtheta[k] / dt *
                  (e.omega[k] + 0.5 * dt * e.torque[k] * e.inv_inertia[k]);
      return kf * c.d + ef.elastic * c.d + kd + ed.elastic;
    };
    auto momentum = [&]()
    {
      double px = 0, py = 0;
      const auto &v = c.fe->velocity();
      const auto &m = c.fe->lumped_mass();
      test::for_each_fe_entry(*c.fe,
                              [&](unsigned int li, unsigned int comp, const dealii::Point<2> &)
                              {
                                const double pm = m.local_element(li) * v.local_element(li) * c.d;
                                (comp == 0 ? px : py) += pm;
                              });
      for (std::size_t k = 0; k < c.dem.e.size(); ++k)
        px += c.dem.e.mass[k] * c.dem.e.vx[k], py += c.dem.e.mass[k] * c.dem.e.vy[k];
      return std::make_pair(px, py);
    };
    const double e0 = energy();
    const auto p0 = momentum();
    double pscale = 0;
    for (std::size_t k = 0; k < c.dem.e.size(); ++k)
      pscale += c.dem.e.mass[k] * std::hypot(c.dem.e.vx[k], c.dem.e.vy[k]);
    double e0cd = 0, worst_cd = 0;
    for (int n = 0; n < steps; ++n)
    {
      c.hs->step();
      if (n == 0)
        e0cd = energy_cd();
      else if (n % 20 == 0)
      {
        const double de = energy_cd() / e0cd - 1;
        worst_cd = std::max(worst_cd, std::abs(de));
        if (n <= steps / 4)
          r.cd_max_first = std::max(r.cd_max_first, de);
        else if (n > 3 * steps / 4)
          r.cd_max_last = std::max(r.cd_max_last, de);
      }

      r.worst_r = std::max(r.worst_r, c.hs->residual());
      if (std::getenv("FDC_DEBUG") && n % (steps / 20) == 0)
      {
        std::printf("  step %d: energy %+.4e of E0, cd %+.4e\n", n, energy() / e0 - 1,
                    n > 0 ? energy_cd() / e0cd - 1 : 0.0);
        if (energy() > 3 * e0)
        {
          // where the energy sits: DEM kinetic energy by row, relative speeds
          std::map<long, std::pair<double, double>> rows; // row -> (KE, max |v|)
          const auto &e = c.dem.e;
          for (std::size_t k = 0; k < e.size(); ++k)
          {
            const long j = std::lround((e.y[k] - e.dy[k] - c.y_a()) / c.row());
            auto &rr = rows[j];
            rr.first += 0.5 * e.mass[k] * (e.vx[k] * e.vx[k] + e.vy[k] * e.vy[k]);
            rr.second = std::max(rr.second, std::hypot(e.vx[k], e.vy[k]));
          }
          for (const auto &[j, rr] : rows)
            if (j < 12)
              std::printf("    row %ld (weight %.3f): KE %.3e, max |v| %.3e\n", j,
                          c.w->dem_cell_weight(c.y_a() + j * c.row(), c.row()), rr.first, rr.second);
        }
      }
      if (n % 20 == 0)
      {
        r.worst_e = std::max(r.worst_e, std::abs(energy() - e0) / e0);
        r.e_max = std::max(r.e_max, energy() / e0 - 1);
        const auto p = momentum();
        r.worst_p = std::max(r.worst_p, std::hypot(p.first - p0.first, p.second - p0.second) / pscale);
      }
    }
    r.e_end = energy() / e0 - 1;
    r.damped = c.hs->damping_work() / e0;
    r.worst_cd = worst_cd;
    std::printf("coupled vibration, constraint on %s-step velocities, fine damping %.3g 1/s: "
                "initial |g| %.3g (residual after %.3g); %d steps at dt %.3g s: residual <= %.3g, "
                "energy error <= %.3g (end %+.3g, max %+.3g; with central differences' kinetic "
                "energy for both %.3g; damped %.3g), momentum drift %.3g of sum m|v|%s\n",
                half_step ? "half" : "full", fine_damping, r.g0, r.r0, steps, c.dem.dt(), r.worst_r,
                r.worst_e, r.e_end, r.e_max, r.worst_cd, r.damped, r.worst_p,
                lumped ? " (lumped multipliers)" : "");
    return r;
  }
} // namespace

TEST(Handshake, ConstraintMomentumAndEnergyOfACoupledVibration)
{
  // ~20 transits of a P wave across the 45 um column (FDC_VIBRATION_STEPS: more)
  const int steps = std::getenv("FDC_VIBRATION_STEPS") ? std::atoi(std::getenv("FDC_VIBRATION_STEPS")) : 4000;
  const VibrationResult h = coupled_vibration(true, steps), f = coupled_vibration(false, steps);
  for (const auto *r : {&h, &f})
  {
    EXPECT_LT(r->r0, 1e-12);
    EXPECT_LT(r->worst_r, 1e-10); // the bound
    EXPECT_LT(r->worst_p, 1e-10); // momentum: rounding over 4000 steps
  }
  // Measured (4000 steps): half-step constraint, energy with the central
  // differences' kinetic energy 1/2 v_{n-1/2} M v_{n+1/2} (the quantity the
  // scheme conserves for a linear system) 2.9e-6, with the integer-step
  // velocities 1.3e-4 (their O(dt^2) oscillation, bounded: no trend over 1e5
  // steps, UndampedCouplingKeepsItsEnergyOver1e5Steps); full-step -36 % (the
  // projection of the integer-step velocity removes the violation each trial
  // step makes). Bounds: the 1e-4 on the conserved measure, 5e-4 on the
  // integer-step one, the default at least 10x better than full-step.
  EXPECT_LT(h.worst_cd, 1e-4);
  EXPECT_LT(h.worst_e, 5e-4);
  EXPECT_LT(10 * h.worst_e, f.worst_e);
}

// Fine-fluctuation damping (DESIGN.md 6): on the same vibration it only takes
// energy (what the damping books), conserves momentum (the DEM's loss goes to
// the FE), and leaves the smooth standing wave (what the mesh carries) nearly
// untouched.
TEST(Handshake, FineFluctuationDampingOnlyTakesEnergy)
{
  const int steps = std::getenv("FDC_VIBRATION_STEPS") ? std::atoi(std::getenv("FDC_VIBRATION_STEPS")) : 4000;
  const VibrationResult d = coupled_vibration(true, steps, 1e9);
  EXPECT_LT(d.worst_r, 1e-10);
  EXPECT_LT(d.worst_p, 1e-10);
  // measured (4000 steps, 1e9 1/s = 4 % of the DEM step's rate): at most
  // +1.0e-4 above E0 (the integer-step oscillation, as undamped), the end
  // below E0, the damping's take of the standing wave small
  EXPECT_LT(d.e_max, 5e-4);
  EXPECT_LT(d.e_end, 0.0);
  EXPECT_GT(d.e_end, -5e-3);
  EXPECT_GT(d.damped, 0.0);
}

// Over 1e5 steps (the length), undamped. Until the volumetric forces
// of the band's elements carried the element's weight (dem::System's mixed
// pairs) and the pads' reactions went to the FE (Handshake::kick_pad_reactions),
// this vibration was unstable: a mode of the band's FE-end row (element weight
// 0.016, pairs to the row above at 0.125, to the pads at 0) grew x10 per 2000
// steps after step 10,000 and was NaN at 26,000, and the fine-fluctuation
// damping was needed to hold it. Now the coupled system conserves energy.
TEST(Handshake, UndampedCouplingKeepsItsEnergyOver1e5Steps)
{
  const int steps = 100000;
  const VibrationResult u = coupled_vibration(true, steps, 0.0);
  EXPECT_LT(u.worst_r, 1e-10); // the constraint bound
  EXPECT_LT(u.worst_p, 1e-10); // momentum to rounding
  // the bound, relative energy error < 1e-4 over 1e5 steps, on the
  // scheme's conserved energy (measured 2.3e-5); the integer-step energy
  // oscillates within +3e-5..+1.8e-4 (measured) without a trend
  EXPECT_LT(u.worst_cd, 1e-4);
  EXPECT_LT(u.worst_e, 5e-4);
  // The conserved measure does drift, slowly: +2.1e-5 over the 1e5 steps,
  // about linearly in time (measured). The drift is of the DEM's geometric
  // nonlinearity (the measure is exact for a linear system), not of the
  // coupling's algebra: it scales with the amplitude (0.005, 0.02, 0.08 m/s
  // gave 5.3e-6, 2.1e-5, 8.5e-5 at 1e5 steps), where a coupling inconsistency
  // would give the same relative drift at any amplitude. Checked here with a
  // quarter of the amplitude over half the steps: drift per step x0.25
  // (0.28 measured), bound 0.5.
  const VibrationResult q = coupled_vibration(true, steps / 2, 0.0, 0.005);
  const double rate = u.cd_max_last / steps, rate_q = q.cd_max_last / (steps / 2);
  std::printf("undamped coupling: cd energy drift %.3g per step at 0.02 m/s, %.3g at 0.005 m/s "
              "(ratio %.3g)\n",
              rate, rate_q, rate_q / rate);
  EXPECT_LT(rate_q, 0.5 * rate);
}

// The same for the band-limited constraint (an option) with the filtered damping
// and its absorbing layer (the scenes' default damping): undamped over 1e5 steps
// it keeps its energy as the nodal constraint does (the constraint is an exact
// projection on its subspace; the residual is R g), and with the damping on it
// only takes energy and keeps the momentum (G 1 = 1 over the band and the layer).
TEST(Handshake, FilteredHandshakeKeepsItsEnergyAndOnlyDampsIt)
{
  const VibrationResult u = coupled_vibration(true, 100000, 0.0, 0.02, coupling::WeightShape::linear, false, true);
  EXPECT_LT(u.worst_r, 1e-10); // the constraint bound (on R g)
  EXPECT_LT(u.worst_p, 1e-10); // momentum to rounding
  EXPECT_LT(u.worst_cd, 1e-4); // the energy bound, as the nodal constraint
  EXPECT_LT(u.worst_e, 5e-4);
  const VibrationResult d = coupled_vibration(true, 4000, 4e9, 0.02, coupling::WeightShape::linear, false, true);
  std::printf("filtered handshake: undamped 1e5 steps, conserved-energy error %.3g, integer-step "
              "%.3g, residual %.3g; damped (4e9 1/s) 4000 steps: damping took %.3g, energy at the "
              "end %+.3g\n",
              u.worst_cd, u.worst_e, u.worst_r, d.damped, d.e_end);
  EXPECT_LT(d.worst_r, 1e-10);
  EXPECT_LT(d.worst_p, 1e-10);
  EXPECT_GT(d.damped, 0.0);
  EXPECT_LT(d.e_end, 0.0);
  // the smooth standing wave (what the mesh carries) is nearly untouched
  EXPECT_GT(d.e_end, -5e-3);
  // with the rotations' fine part damped too (Handshake::fine_damping_rotations):
  // still internal (momentum to rounding) and dissipative, a little more taken
  const VibrationResult r =
      coupled_vibration(true, 4000, 4e9, 0.02, coupling::WeightShape::linear, false, true, true);
  std::printf("filtered handshake with the rotations damped: took %.3g, energy at the end %+.3g\n",
              r.damped, r.e_end);
  EXPECT_LT(r.worst_r, 1e-10);
  EXPECT_LT(r.worst_p, 1e-10);
  EXPECT_GE(r.damped, d.damped);
  EXPECT_LT(r.e_end, 0.0);
  EXPECT_GT(r.e_end, -5e-3);
}

// The filter reproduces linear velocity fields and their spin (degree 2 for the
// value, degree 3 for the gradient, one-sided at the layer's outer edge and the
// band's FE end): a uniform shear flow v_x = gamma y with the elements spinning at
// its rate, -gamma / 2, has no fine part, so the filtered damping (translations
// and rotations, a 4 h layer, the defaults' rate) leaves it exactly as it was.
// Measured: the largest change 1.96e-11 of gamma h.
TEST(Handshake, FilteredDampingLeavesALinearFieldAndItsSpin)
{
  test::Column c;
  c.mat.plasticity = false;
  const double gamma = 1e4; // 1/s: v_x ~ 1 m/s across the column
  c.build({}, [&](const dealii::Point<2> &p)
          {
            dealii::Tensor<1, 2> v;
            v[0] = gamma * p[1];
            return v;
          },
          0.0, [](const dealii::Point<2> &) { return 0.0; },
          [&](const dealii::Point<2> &) { return -0.5 * gamma; });
  c.hs->fine_damping = 4e9, c.hs->fine_damping_width = 0.6, c.hs->fine_damping_layer = 4.0;
  c.hs->fine_damping_rotations = true;
  const std::vector<double> vx = c.dem.e.vx, vy = c.dem.e.vy, om = c.dem.e.omega;
  c.hs->correct_velocities();
  const double h = std::sqrt(3.0) * c.d;
  double worst = 0;
  for (std::size_t k = 0; k < vx.size(); ++k)
    worst = std::max({worst, std::abs(c.dem.e.vx[k] - vx[k]), std::abs(c.dem.e.vy[k] - vy[k]),
                      std::abs(c.dem.e.omega[k] - om[k]) * h});
  std::printf("linear shear flow through the filtered damping: largest change %.3g of gamma h\n",
              worst / (gamma * h));
  // rounding: the velocities reach ~1e2 gamma h at the column's top, and the fit
  // accepts moment matrices up to a condition number of 1e6 (one-sided stencils at
  // the filter's edges), so 1e-16 x 1e2 x 1e6 = 1e-8 gamma h at worst; the bound
  // is 50x the measured 1.96e-11
  EXPECT_LT(worst, 1e-9 * gamma * h);
  EXPECT_LT(std::abs(c.hs->damping_work()), 1e-12 * c.dem.kinetic_energy());
  // and a field that is not linear is damped: the elements' spin alone set off
  for (std::size_t k = 0; k < vx.size(); ++k)
    c.dem.e.omega[k] = 0.0;
  c.hs->correct_velocities();
  EXPECT_GT(c.hs->damping_work(), 0.0);
}

// Cosine weights (the other Weight function): before the element-weighted P
// forces they grew faster than the linear ones (x2.5 in 4000 steps); the
// energy consistency holds for any weight profile, so they keep their energy
// too (measured over 30,000 steps: 7.1e-6 conserved measure, 1.6e-4 integer
// step). Not the patch test: their pair midpoint weight is not the mean of the
// ends', so a uniform P puts a force the FE shape functions cannot take exactly.
TEST(Handshake, CosineWeightsKeepTheirEnergyToo)
{
  const VibrationResult c =
      coupled_vibration(true, 20000, 0.0, 0.02, coupling::WeightShape::cosine);
  EXPECT_LT(c.worst_r, 1e-10);
  EXPECT_LT(c.worst_p, 1e-10);
  EXPECT_LT(c.worst_cd, 1e-4);
  EXPECT_LT(c.worst_e, 5e-4);
}

// The lumped multiplier solve (an option, Handshake::lumped) on the same vibration as
// the exact one: momentum is still conserved to rounding, the constraint is met only
// in part, and the motion loses energy. The bounds are the measured values with a
// margin of about 2 (they record the option's error; the exact solve is the default).
TEST(Handshake, LumpedMultipliersHaveAMeasuredError)
{
  const int steps = 4000;
  const VibrationResult x = coupled_vibration(true, steps);
  const VibrationResult l =
      coupled_vibration(true, steps, 0.0, 0.02, coupling::WeightShape::linear, true);
  std::printf("exact vs lumped multipliers, %d steps: residual %.3g vs %.3g, conserved energy "
              "error %.3g vs %.3g, momentum %.3g vs %.3g\n",
              steps, x.worst_r, l.worst_r, x.worst_cd, l.worst_cd, x.worst_p, l.worst_p);
  EXPECT_LT(l.worst_p, 1e-10); // momentum: equal column sums, whatever the multipliers
  EXPECT_GT(l.worst_r, 1e3 * x.worst_r); // the lumped solve does not meet the constraint
  // measured: residual 7.8e-2 of max |q v| (exact 9e-16); the conserved energy falls by
  // 5.1 % in 4000 steps (exact 5.9e-7) and never rises above E0 by more than 5.5e-5 (the
  // integer-step oscillation): the part of the constraint left unmet each step is
  // taken out of the motion, so the lumped solve is dissipative, not unstable
  EXPECT_LT(l.worst_r, 0.15);
  EXPECT_LT(l.worst_cd, 0.1);
  EXPECT_LT(l.e_max, 1e-3);
  EXPECT_LT(l.e_end, 0.0);
}

// The overlap is elastic (DESIGN.md 6): under a uniform strain past yield, the
// band's DEM elements keep eps_p = 0 while the DEM outside the band yields.
TEST(Handshake, OverlapBandStaysElastic)
{
  test::Column c; // plasticity on
  const double eps = 6e-3; // twice the yield strain
  c.build(
      [&](const dealii::Point<2> &p)
      {
        dealii::Tensor<1, 2> u;
        u[1] = eps * p[1];
        return u;
      });
  double band_max = 0, out_min = 1;
  std::size_t nb = 0, no = 0;
  for (std::size_t k = 0; k < c.dem.e.size(); ++k)
  {
    if (c.dem.e.weight[k] < 1.0)
      band_max = std::max(band_max, c.dem.e.eps_p[k]), ++nb;
    else if (c.dem.e.y[k] < c.y_a() + (c.dem_rows - 4) * c.row() && c.dem.e.y[k] > c.fe_height + 2 * c.row())
      out_min = std::min(out_min, c.dem.e.eps_p[k]), ++no;
  }
  std::printf("overlap elastic: %zu band elements max eps_p %.3g; %zu elements outside min eps_p %.3g\n",
              nb, band_max, no, out_min);
  EXPECT_EQ(band_max, 0.0);
  EXPECT_GT(out_min, 0.0);
}
