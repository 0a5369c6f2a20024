// Issue 5, test 5 (MPI): run under mpirun -np 2 (ctest). Every rank also runs
// the same problem alone on MPI_COMM_SELF; the distributed run must give the
// same results to 1e-10 relative (the bound; the only differences are
// the order of the additions at shared nodes, ~1e-16 per step).
//  - the FE tension specimen (stress-strain rows, energies);
//  - a periodic, graded, vibrating block whose periodic pairs cross ranks
//    (energies and mean fields after 3000 steps), and a static pre-load solve
//    on it (CG to 1e-13, so 1e-10 holds there too).
#include "fem/specimen_fe.h"
#include "fem_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace
{
  double rel(double a, double b, double scale) { return std::abs(a - b) / scale; }

  void tension(dem::PlaneState ps)
  {
    dem::DEMParameters d;
    d.plane_state = ps;
    fem::FEMParameters fp;
    fp.plane_state = ps;
    fem::FESpecimenParameters fs;
    dem::SpecimenParameters sp;
    sp.width_elements = 24, sp.height_rows = 48, sp.final_strain = 0.02;
    const auto par = fem::run_fe_specimen(MPI_COMM_WORLD, test::bronze(), d, fp, fs, sp);
    const auto ser = fem::run_fe_specimen(MPI_COMM_SELF, test::bronze(), d, fp, fs, sp);
    ASSERT_EQ(par.rows.size(), ser.rows.size());
    double worst = 0;
    const double smax = std::abs(ser.rows.back().stress), emax = ser.rows.back().energy.external;
    for (std::size_t k = 0; k < par.rows.size(); ++k)
    {
      const auto &a = par.rows[k], &b = ser.rows[k];
      worst = std::max({worst, rel(a.stress, b.stress, smax), rel(a.lateral_stress, b.lateral_stress, smax),
                        rel(a.section_nominal, b.section_nominal, smax),
                        rel(a.strain, b.strain, std::abs(ser.rows.back().strain)),
                        rel(a.energy.plastic, b.energy.plastic, emax),
                        rel(a.energy.external, b.energy.external, emax)});
    }
    if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      std::printf("MPI tension, %s: %u ranks vs 1, %zu rows, largest difference %.3g relative\n",
                  test::name(ps), dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD),
                  par.rows.size(), worst);
    EXPECT_LT(worst, 1e-10);
  }

  struct Vibration
  {
    fem::Energy e;
    fem::Averages top;
    double u_static;
    unsigned int local_cells, cells_before;
  };

  /// repartition: after 1500 of the 3000 steps, new cell weights (8 on the
  /// right half) move cells between the ranks with their history.
  Vibration vibrate(MPI_Comm comm, bool repartition = false)
  {
    fem::MeshParameters mp;
    // wide and shallow (40 x 3 cells): a split of the 120 cells into two halves
    // runs through a row, so periodic partners sit on different ranks
    mp.length = 80e-6, mp.height = 6e-6, mp.face_size = 2e-6, mp.growth_ratio = 1.25;
    mp.max_size = 6e-6, mp.fine_face = fem::FineFace::top, mp.periodic = true;
    fem::FEMParameters fp;
    fp.plane_state = dem::PlaneState::plane_strain;
    Vibration out;
    {
      fem::Block b(comm, test::bronze(), fp, mp);
      b.set_initial(
          [&](const dealii::Point<2> &p)
          {
            dealii::Tensor<1, 2> u;
            const double sy = std::sin(0.5 * M_PI * p[1] / mp.height);
            u[0] = 2e-10 * std::sin(2 * M_PI * p[0] / mp.length) * sy;
            u[1] = 1e-10 * std::cos(2 * M_PI * p[0] / mp.length) * sy;
            return u;
          },
          {});
      b.prescribe_velocity(fem::Block::bottom, 0, [](double) { return 0.0; });
      b.prescribe_velocity(fem::Block::bottom, 1, [](double) { return 0.0; });
      // large enough to yield near the top: the history must move with the cells
      b.apply_traction(fem::Block::top, dealii::Tensor<1, 2>({250e6, -400e6}),
                       [](double t) { return std::min(1.0, t / 1e-8); });
      b.initialize();
      out.cells_before = b.n_local_cells();
      for (int n = 0; n < 3000; ++n)
      {
        if (repartition && n == 1500)
          b.repartition([&](const dealii::Point<2> &x) { return x[0] > 0.5 * mp.length ? 8u : 1u; });
        b.step();
      }
      out.e = b.energy();
      out.top = b.average([&](const dealii::Point<2> &x) { return x[1] > mp.height - mp.face_size; });
      out.local_cells = b.n_local_cells();
    }
    {
      fem::Block b(comm, test::bronze(), fp, mp);
      b.apply_pressure(fem::Block::top, [](double) { return 36e6; });
      b.prescribe_velocity(fem::Block::bottom, 0, [](double) { return 0.0; });
      b.prescribe_velocity(fem::Block::bottom, 1, [](double) { return 0.0; });
      b.initialize();
      b.static_preload(1e-13);
      out.u_static =
          b.average([&](const dealii::Point<2> &x) { return x[1] > mp.height - mp.face_size; }).uy;
    }
    return out;
  }
} // namespace

TEST(FemMpi, TensionPlaneStressSameAsSerial) { tension(dem::PlaneState::plane_stress); }
TEST(FemMpi, TensionPlaneStrainSameAsSerial) { tension(dem::PlaneState::plane_strain); }

namespace
{
  double vibration_difference(const Vibration &p, const Vibration &s)
  {
  const double E = s.e.kinetic + s.e.elastic;
  const double d[] = {rel(p.e.kinetic, s.e.kinetic, E), rel(p.e.elastic, s.e.elastic, E),
                      rel(p.e.external, s.e.external, E), rel(p.e.plastic, s.e.plastic, E),
                      rel(p.top.ux, s.top.ux, std::abs(s.top.ux) + std::abs(s.top.uy)),
                      rel(p.top.uy, s.top.uy, std::abs(s.top.ux) + std::abs(s.top.uy)),
                      rel(p.top.vx, s.top.vx, std::abs(s.top.vx) + std::abs(s.top.vy)),
                      rel(p.u_static, s.u_static, std::abs(s.u_static))};
    double worst = 0;
    for (double x : d)
      worst = std::max(worst, x);
    return worst;
  }
} // namespace

TEST(FemMpi, PeriodicVibrationAndPreloadSameAsSerial)
{
  const Vibration p = vibrate(MPI_COMM_WORLD), s = vibrate(MPI_COMM_SELF);
  const double worst = vibration_difference(p, s);
  const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::printf("MPI periodic block: %u ranks (this rank owns %u of the cells), largest "
                "difference %.3g relative (energies, top displacement and velocity, static "
                "pre-load)\n",
                ranks, p.local_cells, worst);
  EXPECT_LT(worst, 1e-10);
  if (ranks > 1)
  {
    EXPECT_GT(p.local_cells, 0u);
  }
}

TEST(FemMpi, RepartitionCarriesTheHistory)
{
  const Vibration r = vibrate(MPI_COMM_WORLD, true), s = vibrate(MPI_COMM_SELF);
  const double worst = vibration_difference(r, s);
  const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  std::printf("MPI repartition, rank %u of %u: %u cells before, %u after; plastic work %.4g J/m; "
              "largest difference to the serial run %.3g relative\n",
              rank, ranks, r.cells_before, r.local_cells, r.e.plastic, worst);
  EXPECT_GT(s.e.plastic, 0.0); // the history is not trivial
  EXPECT_LT(worst, 1e-10);
  if (ranks > 1)
  {
    EXPECT_NE(r.cells_before, r.local_cells); // cells did move
  }
}
