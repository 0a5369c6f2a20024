// Issue 5, test 4 (energy) and the time-step bound.
//  - Undamped elastic vibration of a periodic, graded block with a fixed base
//    conserves kinetic + elastic energy within 0.1 % over 10,000 steps (the
//    issue's). The kinetic energy is central differences' own, 1/2 v_{n-1/2} M
//    v_{n+1/2}, exactly conserved with 1/2 u K u by linear steps, so what is
//    left is rounding; with 1/2 v_n M v_n instead the sum oscillates by
//    (w dt)^2 / 4 (0.73 % / 0.18 % / 0.046 % at dt factors 0.5 / 0.25 / 0.125,
//    measured before the change; fem/block.cc, Block::energy).
//  - The bound (0.9 h_min / c_p) is stable: 2 / w_max (power iteration on
//    M^-1 K) is above it (it equals h_min / c_p on rectangles: at dt = h_min/c_p
//    the energy grew 150-300x in 5000 steps), and 5,000 steps at dt = bound
//    with a random initial velocity (all modes excited) do not grow the energy.
#include "fem_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace
{
  fem::MeshParameters graded()
  {
    fem::MeshParameters mp;
    mp.length = 40e-6, mp.height = 30e-6, mp.face_size = 2e-6, mp.growth_ratio = 1.25;
    mp.max_size = 6e-6, mp.fine_face = fem::FineFace::top, mp.periodic = true;
    return mp;
  }

  void vibration(dem::PlaneState ps)
  {
    const fem::MeshParameters mp = graded();
    fem::FEMParameters fp;
    fp.plane_state = ps;
    fem::Block b(MPI_COMM_WORLD, test::bronze(), fp, mp);
    const double a = 2e-10; // strains ~3e-5: elastic
    b.set_initial(
        [&](const dealii::Point<2> &p)
        {
          dealii::Tensor<1, 2> u;
          const double sx = std::sin(2 * M_PI * p[0] / mp.length), cx = std::cos(2 * M_PI * p[0] / mp.length);
          const double sy = std::sin(0.5 * M_PI * p[1] / mp.height);
          u[0] = a * sx * sy;
          u[1] = a * (0.7 * cx * sy + 0.5 * sy * sy);
          return u;
        },
        {});
    b.prescribe_velocity(fem::Block::bottom, 0, [](double) { return 0.0; });
    b.prescribe_velocity(fem::Block::bottom, 1, [](double) { return 0.0; });
    b.initialize();
    const fem::Energy e0 = b.energy();
    const double E0 = e0.kinetic + e0.elastic;
    double worst = 0, kmax = 0;
    for (int n = 0; n < 10000; ++n)
    {
      b.step();
      if (n % 10 == 0)
      {
        const fem::Energy e = b.energy();
        worst = std::max(worst, std::abs(e.kinetic + e.elastic - E0) / E0);
        kmax = std::max(kmax, e.kinetic / E0);
      }
    }
    std::printf("free vibration, %s: %u cells, 10000 steps at dt %.3g s (bound %.3g): energy "
                "drift %.3g of E0, max kinetic share %.3f, plastic %s\n",
                test::name(ps), static_cast<unsigned>(b.n_cells()), b.time_step(),
                b.stable_time_step(), worst, kmax, b.any_plastic() ? "yes" : "no");
    EXPECT_FALSE(b.any_plastic());
    EXPECT_GT(kmax, 0.3); // it really vibrates
    EXPECT_LT(worst, 1e-3);
  }

  void bound(dem::PlaneState ps)
  {
    fem::FEMParameters fp;
    fp.plane_state = ps;
    fp.time_step_factor = 1.0;
    fem::MeshParameters mp = graded();
    mp.length = 16e-6, mp.height = 16e-6; // small: the power iteration converges
    fem::Block b(MPI_COMM_WORLD, test::bronze(), fp, mp);
    b.set_initial({},
                  [](const dealii::Point<2> &p)
                  {
                    dealii::Tensor<1, 2> v;
                    v[0] = std::sin(1e7 * p[0] + 3e6 * p[1] * p[1] * 1e6);
                    v[1] = std::cos(7e6 * p[1] + 2e6 * p[0]);
                    return v;
                  });
    b.prescribe_velocity(fem::Block::bottom, 1, [](double) { return 0.0; });
    b.initialize();
    const double w = b.max_frequency(4000);
    const double exact = 2.0 / w;
    const fem::Energy e0 = b.energy();
    double emax = 0;
    for (int n = 0; n < 5000; ++n)
    {
      b.step();
      if (n % 50 == 0)
      {
        const fem::Energy e = b.energy();
        emax = std::max(emax, (e.kinetic + e.elastic) / (e0.kinetic + e0.elastic));
      }
    }
    std::printf("time-step bound, %s: bound %.4g s, 2/w_max %.4g s (ratio %.3f); 5000 steps "
                "at the bound: max energy %.4f of E0\n",
                test::name(ps), b.stable_time_step(), exact, exact / b.stable_time_step(), emax);
    EXPECT_GE(exact, b.stable_time_step() / 0.9 * 0.99); // the critical step is h_min / c_p
    EXPECT_GE(exact, b.stable_time_step());
    EXPECT_LT(emax, 1.05); // central differences: the energy oscillates, it does not grow
  }
} // namespace

TEST(FemEnergy, UndampedVibrationPlaneStrain) { vibration(dem::PlaneState::plane_strain); }
TEST(FemEnergy, UndampedVibrationPlaneStress) { vibration(dem::PlaneState::plane_stress); }
TEST(FemStability, BoundIsStablePlaneStrain) { bound(dem::PlaneState::plane_strain); }
TEST(FemStability, BoundIsStablePlaneStress) { bound(dem::PlaneState::plane_stress); }
