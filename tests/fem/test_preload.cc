// Issue 5, test 6 (static pre-load): a periodic, graded block with a fixed base
// under a top pressure. The static solve (Trilinos CG + AMG) against the exact
// 1-D solution u_y = -p (y - y0) / M (periodic uniform pressure: in-plane
// uniaxial strain, M the P-wave modulus of the 2-D state), and a long damped
// dynamic run under the same (ramped) pressure against the static solve.
//
// Tolerances: static vs exact 1e-8 relative (solver tolerance 1e-12 on a
// smooth problem); dynamic vs static 0.5 % (the issue's), the dynamic run
// settles for ~60 wave transits at 50 % of critical damping of the lowest mode.
#include "fem_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

namespace
{
  void preload(dem::PlaneState ps)
  {
    const dem::Material m = test::bronze();
    fem::MeshParameters mp;
    mp.length = 20e-6, mp.height = 40e-6, mp.face_size = 1e-6, mp.growth_ratio = 1.2;
    mp.max_size = 5e-6, mp.fine_face = fem::FineFace::top, mp.periodic = true;
    const double p = 36e6, ramp = 2e-8;
    auto make = [&](fem::FEMParameters fp, bool ramped)
    {
      fp.plane_state = ps;
      auto b = std::make_unique<fem::Block>(MPI_COMM_WORLD, m, fp, mp);
      b->apply_pressure(fem::Block::top,
                        [=](double t)
                        {
                          return !ramped || t >= ramp ? p
                                                      : p * 0.5 * (1 - std::cos(M_PI * t / ramp));
                        });
      b->prescribe_velocity(fem::Block::bottom, 0, [](double) { return 0.0; });
      b->prescribe_velocity(fem::Block::bottom, 1, [](double) { return 0.0; });
      b->initialize();
      return b;
    };
    auto top = [&](const fem::Block &b)
    {
      return b.average([&](const dealii::Point<2> &x)
                       { return x[1] > mp.height - mp.face_size; });
    };
    fem::FEMParameters fd;
    const double M = fem::J2Material(m, ps).p_wave_modulus();
    const double c = std::sqrt(M / m.density);
    const double w1 = 0.5 * M_PI * c / mp.height; // fixed base, free top
    fd.mass_damping = 2 * 0.5 * w1;               // 50 % of critical
    auto d = make(fd, true);
    const double transit = mp.height / c;
    while (d->time() < 60 * transit)
      d->step();

    // exact top displacement at the top row's cell centres (y = H - h/2)
    const double y_top = mp.height - 0.5 * mp.face_size;
    const double exact = -p * y_top / M;
    // static solve from rest under the full pressure
    auto q = make(fem::FEMParameters(), false);
    const unsigned int its = q->static_preload(1e-12);
    const double u_static = top(*q).uy;
    const double u_dyn = top(*d).uy;
    std::printf("pre-load, %s: top u_y exact %.6g m, static %.6g m (%.2e rel, CG %u its), damped "
                "dynamic %.6g m after %zu steps (%.3f %% from static)\n",
                test::name(ps), exact, u_static, std::abs(u_static / exact - 1), its, u_dyn,
                d->steps(), 100 * std::abs(u_dyn / u_static - 1));
    EXPECT_NEAR(u_static, exact, 1e-8 * std::abs(exact));
    EXPECT_NEAR(u_dyn, u_static, 5e-3 * std::abs(u_static));
    // the static state is at rest and in equilibrium
    EXPECT_LT(q->max_free_force(), 1e-8 * p * mp.face_size);
  }
} // namespace

TEST(FemPreload, StaticMatchesExactAndDampedDynamicsPlaneStrain)
{
  preload(dem::PlaneState::plane_strain);
}
TEST(FemPreload, StaticMatchesExactAndDampedDynamicsPlaneStress)
{
  preload(dem::PlaneState::plane_stress);
}
