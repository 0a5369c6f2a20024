// Lattice Hooke's law (issue 2, test 1) and objectivity (test 2).
#include "lattice_helpers.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
  // Averaged stress of all elements of a periodic lattice after one affine step.
  // A periodic box cannot be sheared by moving elements only, so the test uses a
  // large free block and reads the stress of elements two or more rows from the
  // faces (their neighbourhood is the full periodic one).
  struct Stress
  {
    double xx, yy, xy, zz;
  };
  Stress interior_stress(double nu, dem::PlaneState ps, double exx, double eyy, double exy)
  {
    dem::System s;
    test::make_lattice(s, 12, 12, false, false, test::bronze(nu, false), ps);
    s.compute_forces(); // a zero step, so that the geometric closure is in use
    test::affine_displace(s, exx, exy, exy, eyy);
    s.compute_forces();
    // element in the middle
    const std::size_t k = 6 * 12 + 6;
    return {s.e.sxx[k], s.e.syy[k], s.e.sxy[k], s.e.szz[k]};
  }
} // namespace

class LatticeHooke : public ::testing::TestWithParam<std::tuple<double, int>>
{
};

TEST_P(LatticeHooke, AveragedStressIsIsotropicHookesLaw)
{
  const double nu = std::get<0>(GetParam());
  const auto ps =
      std::get<1>(GetParam()) == 0 ? dem::PlaneState::plane_strain : dem::PlaneState::plane_stress;
  const dem::Material m = test::bronze(nu, false);
  const double G = m.shear_modulus(), lam = m.lame_lambda();
  const double lp = ps == dem::PlaneState::plane_strain ? lam : 2 * G * lam / (lam + 2 * G);
  // a generic strain tensor; its linear response is measured by a central difference
  // over +-h, which cancels the second-order (finite-strain) terms exactly
  const double exx = 0.7, eyy = -0.3, exy = 0.45, h = 1e-5;
  const Stress p = interior_stress(nu, ps, h * exx, h * eyy, h * exy);
  const Stress n = interior_stress(nu, ps, -h * exx, -h * eyy, -h * exy);
  const double tr = exx + eyy;
  const double ref_xx = 2 * G * exx + lp * tr, ref_yy = 2 * G * eyy + lp * tr, ref_xy = 2 * G * exy;
  const double scale = std::abs(ref_xx) + std::abs(ref_yy) + std::abs(ref_xy);
  // 1e-9 relative (issue 2): the central difference leaves O(h^2) = 1e-10 and round-off
  // of ~1e-16 / h = 1e-11.
  EXPECT_NEAR((p.xx - n.xx) / (2 * h), ref_xx, 1e-9 * scale);
  EXPECT_NEAR((p.yy - n.yy) / (2 * h), ref_yy, 1e-9 * scale);
  EXPECT_NEAR((p.xy - n.xy) / (2 * h), ref_xy, 1e-9 * scale);
  const double ref_zz = ps == dem::PlaneState::plane_strain ? lam * tr : 0.0;
  EXPECT_NEAR((p.zz - n.zz) / (2 * h), ref_zz, 1e-9 * scale);
}

INSTANTIATE_TEST_SUITE_P(PoissonAndPlaneState, LatticeHooke,
                         ::testing::Combine(::testing::Values(0.1, 0.295, 0.45),
                                            ::testing::Values(0, 1)));

TEST(Objectivity, RigidTranslationAndRotationLeaveStressAtZero)
{
  for (auto ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
  {
    dem::System s;
    test::make_lattice(s, 10, 10, false, false, test::bronze(), ps);
    const std::size_t n = s.e.size();
    std::vector<double> x0(s.e.x), y0(s.e.y);
    const double cx = 5e-6, cy = 4e-6;
    const int steps = 3000;
    const double total = M_PI / 6.0; // 30 degrees
    for (int it = 1; it <= steps; ++it)
    {
      const double a = total * it / steps;
      const double tx = 2e-6 * it / steps, ty = -1e-6 * it / steps;
      for (std::size_t k = 0; k < n; ++k)
      {
        const double X = x0[k] - cx, Y = y0[k] - cy;
        const double nx = cx + tx + std::cos(a) * X - std::sin(a) * Y;
        const double ny = cy + ty + std::sin(a) * X + std::cos(a) * Y;
        s.e.dx[k] = nx - s.e.x[k];
        s.e.dy[k] = ny - s.e.y[k];
        s.e.x[k] = nx;
        s.e.y[k] = ny;
        s.e.dtheta[k] = total / steps;
        s.e.theta[k] = a;
      }
      s.compute_forces();
    }
    double worst = 0;
    for (std::size_t k = 0; k < n; ++k)
      worst = std::max({worst, std::abs(s.e.sxx[k]), std::abs(s.e.syy[k]), std::abs(s.e.sxy[k]),
                        std::abs(s.e.szz[k])});
    // issue 2: below 1e-9 sigma_y after a finite rotation of 30 degrees in 3000 steps
    EXPECT_LT(worst, 1e-9 * s.material.yield_stress) << "plane state " << int(ps);
  }
}
