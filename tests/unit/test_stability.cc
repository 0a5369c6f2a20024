// Stability of the time integration (issue 2, DESIGN.md 3.9): the default step is
// stable over 1e5 undamped steps; the measured critical step is the rotational-mode
// bound 2 sqrt(I / (6 d G S0)); a prescribed step above the bound is refused.
#include "lattice_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
  const char *name(dem::PlaneState ps)
  {
    return ps == dem::PlaneState::plane_stress ? "plane stress" : "plane strain";
  }

  const std::size_t n_side = 12; // 12 x 12 elements, periodic both ways

  // Rotational-mode bound of the test lattice (computed by a throw-away system).
  double lattice_bound(dem::PlaneState ps)
  {
    dem::System t;
    test::make_lattice(t, n_side, n_side, true, true, test::bronze(0.295, false), ps);
    return t.critical_time_step();
  }

  // Periodic elastic lattice, undamped; time_step 0 means the default step.
  void make(dem::System &s, dem::PlaneState ps, double time_step)
  {
    s.prm.damping_ratio = 0.0;
    s.prm.time_step = time_step;
    test::make_lattice(s, n_side, n_side, true, true, test::bronze(0.295, false), ps);
  }

  // Random velocities, uniform in [-1, 1] m/s per component, and random angular
  // velocities uniform in [-1, 1] (m/s) / R (rotational and translational kinetic
  // energy of the same order).
  void randomise(dem::System &s, unsigned seed)
  {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t k = 0; k < s.e.n_local; ++k)
    {
      s.e.vx[k] = u(rng);
      s.e.vy[k] = u(rng);
      s.e.omega[k] = u(rng) / s.e.radius[k];
    }
  }

  double total_energy(const dem::System &s)
  {
    const dem::EnergyReport r = s.energy_report();
    return r.kinetic + r.elastic;
  }

  struct EnergyRun
  {
    bool blew_up = false;
    std::size_t steps_done = 0;
    double first = 0, last = 0; // mean E / E0 over the first and the last tenth
    double lo = 1e300, hi = 0;  // min and max of E / E0 over the run
  };

  // Runs `steps` steps, sampling the energy every `every` steps. A blow-up is an
  // energy above 1e3 E0 (a stable linear lattice stays within a factor ~2 here).
  EnergyRun run(dem::System &s, std::size_t steps, std::size_t every)
  {
    EnergyRun r;
    const double e0 = total_energy(s);
    const std::size_t w = steps / 10;
    std::size_t na = 0, nb = 0;
    for (std::size_t it = 1; it <= steps; ++it)
    {
      s.step();
      if (it % every != 0)
        continue;
      const double e = total_energy(s) / e0;
      r.steps_done = it;
      if (!(e < 1e3))
      {
        r.blew_up = true;
        return r;
      }
      r.lo = std::min(r.lo, e), r.hi = std::max(r.hi, e);
      if (it <= w)
        r.first += e, ++na;
      if (it > steps - w)
        r.last += e, ++nb;
    }
    r.first /= static_cast<double>(na);
    r.last /= static_cast<double>(nb);
    return r;
  }
} // namespace

TEST(Stability, DefaultTimeStepStableOver1e5Steps)
{
  for (auto ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
  {
    dem::System s;
    make(s, ps, 0.0);
    randomise(s, 12345);
    const std::size_t steps = 100000;
    const EnergyRun r = run(s, steps, 100);
    const double drift = (r.last - r.first) / r.first;
    std::printf("[ stable  ] %s: dt = %.3f d/c_p = %.3f bound, %zu steps: E/E0 in [%.4f, %.4f], "
                "mean of first tenth %.4f, of last tenth %.4f, drift %+.2e\n",
                name(ps), s.dt() * s.constants().c_p / s.prm.element_size,
                s.dt() / s.critical_time_step(), r.steps_done, r.lo, r.hi, r.first, r.last, drift);
    ASSERT_FALSE(r.blew_up) << name(ps) << " blew up after " << r.steps_done << " steps";
    // No growth: the mean energy of the last tenth of the run within 1 % of that of
    // the first tenth. (E itself is not compared with E0: starting from zero elastic
    // energy, the sampled energy of velocity Verlet sits above E0 by its O(omega^2
    // dt^2) modified-energy offset, plus the observer's error for lattice-scale
    // waves: measured ~2-3 %, flat over the run.)
    EXPECT_LT(std::abs(drift), 0.01) << name(ps);
    // a bounded, non-growing run stays within a factor 1.1 of E0 (measured < 1.04)
    EXPECT_LT(r.hi, 1.1) << name(ps);
  }
}

TEST(Stability, MeasuredCriticalStepMatchesRotationalBound)
{
  for (auto ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
  {
    const double bound = lattice_bound(ps);

    // (1) Below the bound, at the real element inertia: stable, no energy growth.
    for (double f : {0.9, 0.97, 0.995})
    {
      dem::System s;
      make(s, ps, f * bound);
      randomise(s, 2024);
      const EnergyRun r = run(s, 20000, 10);
      const double drift = (r.last - r.first) / r.first;
      std::printf("[ stable  ] %s: dt = %.3f bound (%.4f d/c_p), 2e4 steps: E/E0 in [%.3f, %.3f], "
                  "drift of the mean (last vs first tenth) %+.2e\n",
                  name(ps), f, f * bound * s.constants().c_p / s.prm.element_size, r.lo, r.hi,
                  drift);
      ASSERT_FALSE(r.blew_up) << name(ps) << " f " << f;
      // near the bound the sampled energy swings far above E0 (the in-phase rotation
      // mode's Verlet amplitude grows as 1/sqrt(1 - (dt/bound)^2)) but must not grow:
      // mean of the last tenth within 1 % of the first tenth's
      EXPECT_LT(std::abs(drift), 0.01) << name(ps) << " f " << f;
    }

    // (2) Independent eigenvalue estimate: all elements rotated in phase by theta0,
    // released from rest; the period of the free oscillation of theta at a small step
    // gives the mode's frequency. For velocity Verlet theta_n = theta0 cos(n phi)
    // exactly, with sin(phi / 2) = omega dt / 2, so omega = (2 / dt) sin(phi / 2)
    // and the stability limit of that mode is dt_crit = 2 / omega.
    double dt_eigen = 0;
    {
      dem::System s;
      make(s, ps, 0.02 * bound);
      const double theta0 = 1e-4;
      for (std::size_t k = 0; k < s.e.n_local; ++k)
        s.e.theta[k] = theta0, s.e.dtheta[k] = theta0;
      s.compute_forces(); // side shear values and torques of the rotated state
      auto mean_theta = [&]()
      {
        double m = 0;
        for (std::size_t k = 0; k < s.e.n_local; ++k)
          m += s.e.theta[k];
        return m / static_cast<double>(s.e.n_local);
      };
      // zero crossings of theta(t), linearly interpolated in the step index
      std::vector<double> crossings;
      double prev = mean_theta();
      for (std::size_t it = 1; it <= 2000 && crossings.size() < 9; ++it)
      {
        s.step();
        const double th = mean_theta();
        if ((prev > 0) != (th > 0))
          crossings.push_back(static_cast<double>(it - 1) + prev / (prev - th));
        prev = th;
      }
      ASSERT_GE(crossings.size(), 3u) << name(ps);
      const double half_period_steps =
          (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
      const double phi = M_PI / half_period_steps; // phase advance per step
      const double omega = 2.0 / s.dt() * std::sin(0.5 * phi);
      dt_eigen = 2.0 / omega;
      std::printf("[ eigen   ] %s: in-phase rotation, %zu half periods of %.3f steps: "
                  "2/omega = %.6e s, bound %.6e s, ratio %.6f\n",
                  name(ps), crossings.size() - 1, half_period_steps, dt_eigen, bound,
                  dt_eigen / bound);
    }
    // issue 2: within 5 % (the mode is linear at theta0 = 1e-4 to ~1e-8, and the
    // interpolated crossings locate a 78-step half period to ~1e-4 of a step)
    EXPECT_NEAR(dt_eigen, bound, 0.05 * bound) << name(ps);

    // (3) Bisection of the critical step. setup() refuses dt above the bound, so
    // the step is set at 0.9 bound and the rotational frequency is raised instead by
    // lowering the element inertia after setup (public state; critical_time_step()
    // recomputes the bound from it): the effective ratio dt / bound(I') is what the
    // integrator sees in the rotational mode, while the translational modes stay at
    // their default distance from their own limits. Together with (1), which shows
    // stability up to 0.995 bound at the real inertia, this brackets the measured
    // critical step. Unstable: energy above 1e3 E0 within 2e4 steps (the growth
    // factor per step exceeds exp(sqrt(8 (f - 1))) above the bound).
    auto stable_at = [&](double f_eff)
    {
      dem::System s;
      make(s, ps, 0.9 * bound);
      const double scale = (0.9 / f_eff) * (0.9 / f_eff);
      for (std::size_t k = 0; k < s.e.size(); ++k)
        s.e.inertia[k] *= scale, s.e.inv_inertia[k] /= scale;
      randomise(s, 7);
      return !run(s, 20000, 10).blew_up;
    };
    double lo = 0.9, hi = 1.1;
    ASSERT_TRUE(stable_at(lo)) << name(ps);
    ASSERT_FALSE(stable_at(hi)) << name(ps);
    for (int it = 0; it < 12; ++it)
    {
      const double mid = 0.5 * (lo + hi);
      (stable_at(mid) ? lo : hi) = mid;
    }
    const double f_crit = 0.5 * (lo + hi);
    const double c_p = dem::material_constants(test::bronze(0.295, false), ps).c_p;
    std::printf("[ bisect  ] %s: measured critical step = %.5f x bound (bracket [%.5f, %.5f]), "
                "bound = %.4f d/c_p\n",
                name(ps), f_crit, lo, hi, bound * c_p / dem::DEMParameters().element_size);
    // issue 2: the measured critical step within 5 % of the rotational-mode bound
    EXPECT_NEAR(f_crit, 1.0, 0.05) << name(ps);
  }
}

TEST(Stability, PrescribedStepAboveBoundIsRefused)
{
  for (auto ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
  {
    const double bound = lattice_bound(ps);
    dem::System s;
    std::string what;
    try
    {
      make(s, ps, 1.5 * bound);
    }
    catch (const std::invalid_argument &ex)
    {
      what = ex.what();
    }
    std::printf("[ refuse  ] %s: \"%s\"\n", name(ps), what.c_str());
    ASSERT_FALSE(what.empty()) << name(ps) << ": setup() accepted dt = 1.5 x bound";
    EXPECT_NE(what.find("stability bound"), std::string::npos) << what;
    // the message names the bound's value (default ostream formatting)
    std::ostringstream os;
    os << bound;
    EXPECT_NE(what.find(os.str()), std::string::npos) << what << " lacks " << os.str();
    // and a step just below the bound is accepted
    dem::System ok;
    EXPECT_NO_THROW(make(ok, ps, 0.999 * bound)) << name(ps);
  }
}
