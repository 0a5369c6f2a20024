// Wave speed (issue 2): a compressional pulse in a long elastic strip travels at the
// P-wave speed of the in-plane continuum law, c_p = sqrt((lambda_plane + 2G) / rho),
// in plane stress and in plane strain.
#include "lattice_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace
{
  // Centroid (x) of the kinetic energy of the elements with x > x_cut.
  double kinetic_centroid(const dem::System &s, double x_cut)
  {
    double sw = 0.0, swx = 0.0;
    for (std::size_t k = 0; k < s.e.n_local; ++k)
    {
      if (s.e.x[k] <= x_cut)
        continue;
      const double ke = 0.5 * s.e.mass[k] * (s.e.vx[k] * s.e.vx[k] + s.e.vy[k] * s.e.vy[k]) +
                        0.5 * s.e.inertia[k] * s.e.omega[k] * s.e.omega[k];
      sw += ke;
      swx += ke * s.e.x[k];
    }
    return swx / sw;
  }

  void step_until(dem::System &s, double t)
  {
    while (s.time < t)
      s.step();
  }
} // namespace

TEST(WaveSpeed, CompressionalPulseTravelsAtLatticePWaveSpeed)
{
  for (auto ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
  {
    // 600 elements along X (free ends), 4 rows periodic in Y: a one-dimensional
    // uniaxial-strain strip of the in-plane law
    const std::size_t nx = 600, ny = 4;
    dem::System s;
    s.prm.damping_ratio = 0.0;
    test::make_lattice(s, nx, ny, false, true, test::bronze(0.295, false), ps);
    const double d = s.prm.element_size, c = s.constants().c_p;
    const double x0 = 150.0 * d, w = 15.0 * d, amp = 0.1; // centre, Gaussian width, m/s
    for (std::size_t k = 0; k < s.e.n_local; ++k)
    {
      const double u = (s.e.x[k] - x0) / w;
      s.e.vx[k] = amp * std::exp(-0.5 * u * u);
    }
    // The pulse splits into two halves moving at +-c. By t = 60 d/c_p they are
    // 120 d = 8 w apart; at t = 220 d/c_p the right pulse is at ~370 d (far from the
    // end at 600 d) and the left one, reflected at x = 0, is back at ~70 d, 80 d
    // (7.5 widths of its energy profile) below the cut at x0.
    const double ta = 60.0 * d / c, tb = 220.0 * d / c;
    step_until(s, ta);
    const double t1 = s.time, x1 = kinetic_centroid(s, x0);
    step_until(s, tb);
    const double t2 = s.time, x2 = kinetic_centroid(s, x0);
    const double speed = (x2 - x1) / (t2 - t1);
    const double err = speed / c - 1.0;
    std::printf("[ wave    ] %s: c_p %.2f m/s, measured %.2f m/s, error %+.4f %% "
                "(centroid %.2f d at t %.1f d/c_p, %.2f d at %.1f d/c_p)\n",
                ps == dem::PlaneState::plane_stress ? "plane stress" : "plane strain", c, speed,
                100.0 * err, x1 / d, t1 * c / d, x2 / d, t2 * c / d);
    // issue 2: the pulse speed within 3 % of c_p (the lattice is dispersive only at
    // k d ~ 1; this pulse's spectrum lies at k d < ~0.1, a shift of order 0.1 %)
    EXPECT_NEAR(speed, c, 0.03 * c) << "plane state " << int(ps);
  }
}
