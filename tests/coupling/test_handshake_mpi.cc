// The handshake on more than one MPI rank (issue 6: nothing may assume one
// rank). Run under mpirun -np 2 (ctest fem_mpi_two_ranks). As in test_mpi.cc,
// every rank also runs the same problem alone on MPI_COMM_SELF, and the
// distributed run must give the same results to 1e-10 relative: the only
// differences are the order of the FE additions at nodes shared by two ranks
// (~1e-16 per step), since the DEM is replicated and the multipliers are solved
// from the same gathered values on every rank.
//  - a coupled vibration of the handshake column (plane strain, pads, fine
//    damping) whose band nodes are owned by both ranks;
//  - a short coupled slide (CoupledSlide: two FE blocks, two bands, contacts,
//    plasticity, welding and fracture).
#include "coupled_column.h"
#include "coupling/coupled_slide.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace
{
  struct ColumnState
  {
    std::vector<double> ux, uy, vx, vy; ///< DEM displacements since the start, velocities
    double energy = 0, damped = 0, residual = 0, px = 0, py = 0;
    unsigned int owned_band_entries = 0; ///< this rank's FE entries with a constraint column
  };

  ColumnState vibrate(MPI_Comm comm, int steps)
  {
    test::Column c;
    c.comm = comm;
    c.mat.plasticity = false;
    // 2 m/s: strains ~ a / c_p ~ 5e-4, elastic. Not the 0.02 m/s of
    // Handshake.ConstraintMomentumAndEnergyOfACoupledVibration: the rounding of
    // positions, the same in absolute terms at any amplitude, is then 100 times
    // larger against the motion (below)
    c.build({}, test::vibration_velocity(c, 2.0));
    c.hs->fine_damping = 1e9;
    c.hs->correct_velocities();
    const std::vector<double> x0 = c.dem.e.x, y0 = c.dem.e.y;
    for (int n = 0; n < steps; ++n)
      c.hs->step();
    ColumnState r;
    r.ux = c.dem.e.x, r.uy = c.dem.e.y, r.vx = c.dem.e.vx, r.vy = c.dem.e.vy;
    for (std::size_t k = 0; k < x0.size(); ++k)
      r.ux[k] -= x0[k], r.uy[k] -= y0[k];
    const fem::Energy ef = c.fe->energy();
    const dem::EnergyReport ed = c.dem.energy_report();
    r.energy = (ef.kinetic + ef.elastic) * c.d + ed.kinetic + ed.elastic;
    r.damped = c.hs->damping_work();
    r.residual = c.hs->residual();
    const auto &v = c.fe->velocity();
    const auto &m = c.fe->lumped_mass();
    test::for_each_fe_entry(*c.fe,
                            [&](unsigned int li, unsigned int comp, const dealii::Point<2> &)
                            { (comp == 0 ? r.px : r.py) += m.local_element(li) * v.local_element(li) * c.d; });
    r.px = dealii::Utilities::MPI::sum(r.px, comm), r.py = dealii::Utilities::MPI::sum(r.py, comm);
    for (std::size_t k = 0; k < c.dem.e.size(); ++k)
      r.px += c.dem.e.mass[k] * c.dem.e.vx[k], r.py += c.dem.e.mass[k] * c.dem.e.vy[k];
    for (double s : c.hs->column_sums())
      r.owned_band_entries += s != 0.0;
    return r;
  }

  double max_diff(const std::vector<double> &a, const std::vector<double> &b)
  {
    double m = 0;
    for (std::size_t k = 0; k < a.size(); ++k)
      m = std::max(m, std::abs(a[k] - b[k]));
    return m;
  }

  double max_abs(const std::vector<double> &a)
  {
    double m = 0;
    for (double x : a)
      m = std::max(m, std::abs(x));
    return m;
  }
} // namespace

TEST(HandshakeMpi, CoupledVibrationSameAsSerial)
{
  const int steps = 2000;
  const ColumnState par = vibrate(MPI_COMM_WORLD, steps);
  const ColumnState ser = vibrate(MPI_COMM_SELF, steps);
  const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const unsigned int ranks_with_band =
      dealii::Utilities::MPI::sum(par.owned_band_entries > 0 ? 1u : 0u, MPI_COMM_WORLD);
  ASSERT_EQ(par.ux.size(), ser.ux.size());
  // against the largest displacement and the largest velocity
  const double dx = std::max(max_diff(par.ux, ser.ux), max_diff(par.uy, ser.uy));
  const double uscale = std::max(max_abs(ser.ux), max_abs(ser.uy));
  const double dv = std::max(max_diff(par.vx, ser.vx), max_diff(par.vy, ser.vy));
  const double vscale = std::max(max_abs(ser.vx), max_abs(ser.vy));
  const double de = std::abs(par.energy - ser.energy) / ser.energy;
  const double dd = std::abs(par.damped - ser.damped) / ser.energy;
  // the DEM is replicated: every rank must hold the same state, to the last bit
  const double xr = par.ux[par.ux.size() / 2] + par.vy[par.vy.size() / 3];
  const double x_lo = dealii::Utilities::MPI::min(xr, MPI_COMM_WORLD);
  const double x_hi = dealii::Utilities::MPI::max(xr, MPI_COMM_WORLD);
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::printf("coupled vibration on %u ranks (%u own band nodes) against one, %d steps: DEM "
                "displacements %.3g, velocities %.3g, energy %.3g, damping work %.3g "
                "(of the energy); residual %.3g / %.3g; momentum %.6g %.6g / %.6g %.6g\n",
                ranks, ranks_with_band, steps, dx / uscale, dv / vscale, de, dd, par.residual,
                ser.residual, par.px, par.py, ser.px, ser.py);
  // the bound for distributed runs (test_mpi.cc): 1e-10 relative
  EXPECT_LT(dx / uscale, 1e-10);
  // Velocities: a floor of ~6e-10 m/s whatever the amplitude (measured 0.02,
  // 0.2, 2, 5 m/s: 5.1e-10, 5.1e-10, 6.2e-10, 5.6e-10 m/s). A pad's velocity is
  // (X + u_fe - x) / dt, so one ulp of a position (1.7e-21 m at 10 um) is
  // 3.8e-11 m/s there, and the band's pair forces carry the same rounding of the
  // positions into their strains. 3.1e-10 of 2 m/s measured; bound 1e-9.
  EXPECT_LT(dv / vscale, 1e-9);
  EXPECT_LT(de, 1e-10);
  EXPECT_LT(dd, 1e-10);
  // the constraint holds on both (issue 6: 1e-10)
  EXPECT_LT(par.residual, 1e-10);
  EXPECT_EQ(x_lo, x_hi);
  // the test crossed ranks: both own part of the band
  if (ranks > 1)
  {
    EXPECT_EQ(ranks_with_band, ranks);
  }
}

// A short coupled slide on the quick scene's material and element size (60 x
// 80 um, d = 2 um): both FE blocks are distributed, the DEM (contacts,
// plasticity, welding, fracture) is replicated. The rows (platen forces, the
// approach, the energies) must follow the serial run.
namespace
{
  std::vector<dem::SlideRow> slide(MPI_Comm comm, std::size_t &bonds, unsigned int &ranks_with_cells)
  {
    dem::SlideSceneParameters sp;
    sp.length = 60e-6, sp.height = 80e-6;
    sp.sm = 23e-6, sp.rmax = 5e-6, sp.seed = 1;
    dem::DEMParameters dp;
    dp.element_size = 2e-6;
    dp.plane_state = dem::PlaneState::plane_stress;
    dem::SlideRunParameters rp;
    rp.sliding_distance = 1.5e-6;
    rp.output_interval = 1e-7;
    coupling::CoupledSlideParameters cp;
    cp.dem_layer = 12e-6;
    // d = 2 um: no absorbing layer (4 h = 13.9 um would not fit), as slide_quick.prm
    cp.handshake.fine_damping_layer = 0.0, cp.handshake.fine_damping = 2e9;
    coupling::CoupledSlide cs(dem::Material(), dp, sp, rp, cp, comm);
    ranks_with_cells = dealii::Utilities::MPI::sum(
        cs.lower.fe->n_local_cells() > 0 && cs.upper.fe->n_local_cells() > 0 ? 1u : 0u, comm);
    dem::SlideRun &r = cs.run();
    r.observe();
    while (!r.done())
    {
      r.step_to_next_output();
      r.observe();
    }
    const auto &pc = r.rows.back().pairs;
    bonds = pc.welding + pc.breaking;
    return r.rows;
  }
} // namespace

TEST(HandshakeMpi, CoupledSlideSameAsSerial)
{
  std::size_t bonds_par = 0, bonds_ser = 0;
  unsigned int with_cells = 0, one = 0;
  const auto par = slide(MPI_COMM_WORLD, bonds_par, with_cells);
  const auto ser = slide(MPI_COMM_SELF, bonds_ser, one);
  // both blocks are distributed over all ranks
  EXPECT_EQ(with_cells, dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD));
  ASSERT_EQ(par.size(), ser.size());
  double fscale = 0, escale = 0, uscale = 0;
  for (const auto &r : ser)
    fscale = std::max({fscale, std::abs(r.fn), std::abs(r.ft)}),
    escale = std::max(escale, std::abs(r.energy.external)), uscale = std::max(uscale, std::abs(r.approach));
  double df = 0, de = 0, du = 0;
  for (std::size_t k = 0; k < par.size(); ++k)
  {
    const auto &a = par[k], &b = ser[k];
    df = std::max({df, std::abs(a.fn - b.fn), std::abs(a.ft - b.ft), std::abs(a.fn_interval - b.fn_interval),
                   std::abs(a.ft_interval - b.ft_interval)});
    de = std::max({de, std::abs(a.energy.external - b.energy.external),
                   std::abs(a.energy.plastic - b.energy.plastic), std::abs(a.energy.kinetic - b.energy.kinetic)});
    du = std::max(du, std::abs(a.approach - b.approach));
  }
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::printf("coupled slide on %u ranks against one, %zu rows to %.3g um: platen forces %.3g, "
                "energies %.3g, approach %.3g (relative to their largest); welding + breaking "
                "pairs at the end %zu / %zu; last COF %.6f / %.6f\n",
                dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), par.size(),
                par.back().distance * 1e6, df / fscale, de / escale, du / uscale, bonds_par, bonds_ser,
                par.back().cof_interval, ser.back().cof_interval);
  EXPECT_LT(df / fscale, 1e-10);
  EXPECT_LT(de / escale, 1e-10);
  EXPECT_LT(du / uscale, 1e-10);
  EXPECT_EQ(bonds_par, bonds_ser);
  EXPECT_GT(bonds_ser, 0u); // welding or fracture happened: the DEM's events are replicated too
}
