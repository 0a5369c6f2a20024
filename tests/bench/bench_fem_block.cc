// Throughput of the FEM bulk block (issue 5; prints figures, never a test):
// a graded, periodic block of ~20,000 cells (1000 um wide, 220 um high, 2 um
// cells at the top face growing by 1.05 per row up to 16 um), the paper's
// bronze, under a top pressure with the base fixed, loaded until plastic
// somewhere is not needed: the elastic path is the common one in the bulk.
//   bench_fem_block [steps] [plane stress|plane strain] [stiffness damping 0|1]
//   mpirun -np 2 bench_fem_block ...
// Prints cell-steps per second and the cost of one FE step at the DEM time step
// of d = 1 um (0.2 d / c_p), as a share of a coupled step with DEM layers of
// 50,000 and 250,000 elements (the paper's scale) at the measured DEM rate.
#include "fem/block.h"

#include <deal.II/base/mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  const int steps = argc > 1 ? std::atoi(argv[1]) : 200;
  const bool pe = argc > 2 && std::string(argv[2]) == "plane strain";
  const bool damped = argc > 3 && std::atoi(argv[3]) != 0;
  dem::Material m;
  fem::MeshParameters mp;
  mp.length = 1000e-6, mp.height = 220e-6, mp.face_size = 2e-6, mp.growth_ratio = 1.05;
  mp.max_size = 16e-6, mp.fine_face = fem::FineFace::top, mp.periodic = true;
  fem::FEMParameters fp;
  fp.plane_state = pe ? dem::PlaneState::plane_strain : dem::PlaneState::plane_stress;
  if (damped)
    fp.stiffness_damping = 1e-11;
  const auto t0 = std::chrono::steady_clock::now();
  fem::Block b(comm, m, fp, mp);
  b.apply_pressure(fem::Block::top, [](double t) { return 36e6 * std::min(1.0, t / 1e-8); });
  b.prescribe_velocity(fem::Block::bottom, 0, [](double) { return 0.0; });
  b.prescribe_velocity(fem::Block::bottom, 1, [](double) { return 0.0; });
  b.initialize();
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (int n = 0; n < 10; ++n) // warm-up
    b.step();
  MPI_Barrier(comm);
  const auto t1 = std::chrono::steady_clock::now();
  for (int n = 0; n < steps; ++n)
    b.step();
  MPI_Barrier(comm);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  const double cells = static_cast<double>(b.n_cells());
  const double rate = cells * steps / wall;
  if (root)
  {
    const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
    const double c_dem = std::sqrt(m.youngs_modulus / m.density); // DEM dt uses c_p ~ this scale
    const double dt_dem = 0.2 * 1e-6 / c_dem;
    const double dem_rate = 4.5e6; // element-steps/s, tests/bench/RESULTS.md (paper scale)
    const double fe_step = cells / rate;
    std::printf("bench_fem_block: %s%s, %.0f cells (%zu rows), %u rank(s), %d steps in %.3f s "
                "(set-up %.2f s): %.3g cell-steps/s\n",
                pe ? "plane strain" : "plane stress", damped ? ", stiffness damping" : "", cells,
                b.row_heights().size(), ranks, steps, wall, setup, rate);
    std::printf("  FE dt %.3g s (bound %.3g s); at the DEM dt of d = 1 um (%.3g s) one FE step "
                "costs %.3g ms\n",
                b.time_step(), b.stable_time_step(), dt_dem, 1e3 * fe_step);
    for (double dem_elements : {50000.0, 250000.0})
    {
      const double dem_step = dem_elements / dem_rate;
      std::printf("  with a DEM layer of %.0f elements (%.3g ms a step at %.2g element-steps/s): "
                  "FE share of a coupled step %.0f %% at the same dt, %.0f %% with the FE "
                  "sub-cycled at its own dt\n",
                  dem_elements, 1e3 * dem_step, dem_rate, 100 * fe_step / (fe_step + dem_step),
                  100 * fe_step * dt_dem / b.time_step() /
                      (fe_step * dt_dem / b.time_step() + dem_step));
    }
  }
  // the static elastic pre-load solve (Trilinos CG + AMG) of the same block
  {
    fem::Block q(comm, m, fp, mp);
    q.apply_pressure(fem::Block::top, [](double) { return 36e6; });
    q.prescribe_velocity(fem::Block::bottom, 0, [](double) { return 0.0; });
    q.prescribe_velocity(fem::Block::bottom, 1, [](double) { return 0.0; });
    q.initialize();
    const auto s0 = std::chrono::steady_clock::now();
    const unsigned int its = q.static_preload(1e-10);
    const double ts = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
    if (root)
      std::printf("  static pre-load (36 MPa, CG + AMG to 1e-10): %u iterations, %.3f s\n", its, ts);
  }
  return 0;
}
