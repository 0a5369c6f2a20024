// B-bar against volumetric locking (DESIGN.md 5): plane strain, nearly
// incompressible (nu = 0.499; isochoric plastic flow constrains the volume the
// same way), a periodic block with a fixed base under a cosine pressure on the
// top, solved statically. Full integration locks: on a coarse mesh its top
// deflection is far below the converged one. B-bar does not: the coarse mesh is
// already close, and refining changes it little.
//
// Measure: the stored elastic energy at equilibrium (the compliance of the
// load). Measured: B-bar coarse (4 cells per half wave) 0.34 % below B-bar fine
// (4x finer); full integration 15 % (coarse) and 71 % (fine) of it. Bounds: B-bar
// within 2 %, full integration on the coarse mesh below half. A mesh-convergence statement, not an
// analytical one: the test fails if B-bar is switched off or broken.
#include "fem_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace
{
  double deflection(bool bbar, double h)
  {
    dem::Material m = test::bronze();
    m.poisson_ratio = 0.499;
    m.plasticity = false;
    fem::MeshParameters mp;
    mp.length = 16e-6, mp.height = 8e-6, mp.face_size = h, mp.fine_face = fem::FineFace::none;
    mp.periodic = true;
    fem::FEMParameters fp;
    fp.plane_state = dem::PlaneState::plane_strain;
    fp.bbar = bbar;
    fem::Block b(MPI_COMM_WORLD, m, fp, mp);
    const double p0 = 10e6;
    b.apply_traction_field(
        fem::Block::top,
        [&](const dealii::Point<2> &x, const dealii::Tensor<1, 2> &n)
        { return -p0 * std::cos(2 * M_PI * x[0] / mp.length) * n; },
        [](double) { return 1.0; });
    b.prescribe_velocity(fem::Block::bottom, 0, [](double) { return 0.0; });
    b.prescribe_velocity(fem::Block::bottom, 1, [](double) { return 0.0; });
    b.initialize();
    b.static_preload(1e-12);
    // the compliance of the load: the stored elastic energy at equilibrium (a
    // displacement method converges to it from below; locking makes it small)
    return b.energy().elastic;
  }
} // namespace

TEST(FemLocking, BbarDoesNotLockNearlyIncompressible)
{
  const double coarse = 2e-6, fine = 0.5e-6;
  const double bb_c = deflection(true, coarse), bb_f = deflection(true, fine);
  const double fi_c = deflection(false, coarse), fi_f = deflection(false, fine);
  std::printf("locking, nu 0.499, plane strain, stored energy of the load: B-bar %.5g (h %.3g) / "
              "%.5g (h %.3g) J/m; full integration %.5g / %.5g J/m\n",
              bb_c, coarse, bb_f, fine, fi_c, fi_f);
  ASSERT_GT(bb_f, 0);
  EXPECT_NEAR(bb_c, bb_f, 0.02 * bb_f);
  EXPECT_LT(fi_c, 0.5 * bb_f);
}
