// FE fields at points and the transpose (coupling/fe_points.h), serial and on
// 2 ranks (the same source runs in fem_tests and, under mpirun, fem_mpi_tests):
//  - a linear field is interpolated exactly (Q1 contains it): 1e-13 relative,
//    at random points, at mesh vertices (found in up to 4 cells) and on the
//    periodic face x = 0;
//  - distribute is the transpose of interpolate: sum_k f_k . (N v)(X_k) =
//    sum_I (G^T f)_I . v_I for a random nodal field, to 1e-12 relative;
//  - shape_data (the handshake's point location): the nodes, N and grad N it
//    returns for a point of this rank, possibly from a cell of another rank,
//    reproduce a linear field and its gradient (1e-12 relative: rounding of
//    four-term sums), with sum N = 1; points on edges take the lowest cell;
//    a point outside the mesh is an error on every rank that names the point.
#include "coupling/fe_points.h"
#include "fem_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>

namespace
{
  fem::MeshParameters mesh()
  {
    fem::MeshParameters mp;
    mp.length = 24e-6, mp.height = 12e-6, mp.face_size = 1.5e-6, mp.growth_ratio = 1.3;
    mp.max_size = 4e-6, mp.fine_face = fem::FineFace::top, mp.periodic = true;
    return mp;
  }

  /// This rank's share of a deterministic point set (every rank draws all and
  /// keeps those with k % ranks == rank).
  std::vector<dealii::Point<2>> points(const fem::MeshParameters &mp, const fem::Block &b)
  {
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
    const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> ux(0, mp.length), uy(0, mp.height);
    std::vector<dealii::Point<2>> all;
    for (int k = 0; k < 300; ++k)
      all.emplace_back(ux(rng), uy(rng));
    // vertices of the mesh (row boundaries, column lines) and the periodic face
    double y = 0;
    const auto &rows = b.row_heights(); // from the fine face (top) down
    std::vector<double> ys{mp.height};
    for (double h : rows)
      ys.push_back(ys.back() - h);
    for (double yy : ys)
      for (int i = 0; i <= 4; ++i)
        all.emplace_back(std::min(mp.length, i * 6e-6), std::max(0.0, yy));
    (void)y;
    std::vector<dealii::Point<2>> mine;
    for (std::size_t k = 0; k < all.size(); ++k)
      if (k % ranks == rank)
        mine.push_back(all[k]);
    return mine;
  }
} // namespace

namespace
{
  /// A block with the velocity field v = (a + d y, c - 0.5 d y) (periodic in x).
  std::unique_ptr<fem::Block> linear_field_block(const fem::MeshParameters &mp, double a, double c,
                                                 double d)
  {
    auto b = std::make_unique<fem::Block>(MPI_COMM_WORLD, test::bronze(), fem::FEMParameters(), mp);
    b->set_initial({},
                   [&](const dealii::Point<2> &p)
                   {
                     dealii::Tensor<1, 2> v;
                     v[0] = a + d * p[1];
                     v[1] = c - 0.5 * d * p[1];
                     return v;
                   });
    b->initialize();
    return b;
  }
} // namespace

TEST(FEPoints, InterpolatesLinearFieldsAndIsTheTranspose)
{
  const fem::MeshParameters mp = mesh();
  const double a = 0.7, c = -0.4, d = 2.5e5; // v = (a + d y, c - 0.5 d y): periodic in x
  const auto block = linear_field_block(mp, a, c, d);
  fem::Block &b = *block;
  coupling::FEPoints fp_eval(b);
  const auto pts = points(mp, b);
  fp_eval.reinit(pts);
  std::vector<dealii::Tensor<1, 2>> vals;
  fp_eval.interpolate(b.velocity(), vals);
  double err = 0;
  for (std::size_t k = 0; k < pts.size(); ++k)
  {
    const double ex = a + d * pts[k][1], ey = c - 0.5 * d * pts[k][1];
    err = std::max({err, std::abs(vals[k][0] - ex), std::abs(vals[k][1] - ey)});
  }
  err = dealii::Utilities::MPI::max(err, MPI_COMM_WORLD) / (std::abs(a) + d * mp.height);

  // transpose: random nodal field (periodic: slaves follow masters), random f_k
  fem::Vec v;
  v.reinit(b.velocity());
  std::mt19937 rng(7 + dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD));
  std::uniform_real_distribution<double> u(-1, 1);
  for (unsigned int i = 0; i < v.locally_owned_size(); ++i)
    v.local_element(i) = u(rng);
  v.update_ghost_values();
  // copy masters to slaves as the block does: through a block-owned vector
  b.velocity() = v; // owned entries
  b.velocity_changed();
  std::vector<dealii::Tensor<1, 2>> f(pts.size()), nv;
  for (auto &t : f)
    t[0] = u(rng), t[1] = u(rng);
  fp_eval.interpolate(b.velocity(), nv);
  double lhs = 0, scale = 0;
  for (std::size_t k = 0; k < pts.size(); ++k)
    lhs += f[k] * nv[k], scale += f[k].norm() * nv[k].norm();
  fem::Vec gtf;
  gtf.reinit(b.velocity());
  fp_eval.distribute(f, gtf);
  double rhs = 0;
  for (unsigned int i = 0; i < gtf.locally_owned_size(); ++i)
    rhs += gtf.local_element(i) * b.velocity().local_element(i);
  lhs = dealii::Utilities::MPI::sum(lhs, MPI_COMM_WORLD);
  rhs = dealii::Utilities::MPI::sum(rhs, MPI_COMM_WORLD);
  scale = dealii::Utilities::MPI::sum(scale, MPI_COMM_WORLD);
  const std::size_t n = dealii::Utilities::MPI::sum(pts.size(), MPI_COMM_WORLD);
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::printf("FE points: %zu points on %u rank(s): linear field error %.3g relative; "
                "transpose %.12g vs %.12g (%.3g relative)\n",
                n, dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), err, lhs, rhs,
                std::abs(lhs - rhs) / scale);
  EXPECT_LT(err, 1e-13);
  EXPECT_LT(std::abs(lhs - rhs), 1e-12 * scale);
}

TEST(FEPoints, ShapeDataReproducesLinearFieldsFromAnyRank)
{
  const fem::MeshParameters mp = mesh();
  const double a = 0.7, c = -0.4, d = 2.5e5; // v = (a + d y, c - 0.5 d y): periodic in x
  const auto block = linear_field_block(mp, a, c, d);
  fem::Block &b = *block;
  // every rank's owned nodal values, by global index (a small mesh: gather all)
  const auto &part = *b.velocity().get_partitioner();
  std::vector<std::pair<dealii::types::global_dof_index, double>> mine;
  for (unsigned int i = 0; i < b.velocity().locally_owned_size(); ++i)
    mine.emplace_back(part.local_to_global(i), b.velocity().local_element(i));
  std::map<dealii::types::global_dof_index, double> v;
  for (const auto &r : dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, mine))
    v.insert(r.begin(), r.end());

  coupling::FEPoints fpe(b);
  const auto pts = points(mp, b);
  fpe.reinit(pts);
  std::vector<coupling::PointShape> sh;
  fpe.shape_data(sh);
  ASSERT_EQ(sh.size(), pts.size());
  std::vector<double> ys{mp.height}; // the row boundaries, as points() makes them
  for (double h : b.row_heights())
    ys.push_back(ys.back() - h);
  double err = 0, gerr = 0, serr = 0;
  std::size_t lowest = 0, off_rank = 0, edge_points = 0;
  for (std::size_t k = 0; k < pts.size(); ++k)
  {
    const auto &ps = sh[k];
    ASSERT_EQ(ps.n, 4u);
    double vx = 0, vy = 0, gxx = 0, gyx = 0, gyy = 0, sum = 0, sgx = 0;
    for (unsigned int i = 0; i < ps.n; ++i)
    {
      const double ux = v.at(ps.dof_x[i]), uy = v.at(ps.dof_y[i]);
      vx += ps.phi[i] * ux, vy += ps.phi[i] * uy;
      gxx += ps.gx[i] * ux, gyx += ps.gy[i] * ux, gyy += ps.gy[i] * uy;
      sum += ps.phi[i], sgx += ps.gx[i];
      off_rank += !part.in_local_range(ps.dof_x[i]);
    }
    const double ex = a + d * pts[k][1], ey = c - 0.5 * d * pts[k][1];
    err = std::max({err, std::abs(vx - ex), std::abs(vy - ey)});
    gerr = std::max({gerr, std::abs(gxx), std::abs(gyx - d), std::abs(gyy + 0.5 * d)});
    serr = std::max({serr, std::abs(sum - 1.0), std::abs(sgx) * mp.face_size});
    // a point on a row boundary (above the bottom face) lies in the cells
    // above and below it: the lower must be taken
    const bool on_row = pts[k][1] > 0 && std::any_of(ys.begin(), ys.end(), [&](double y)
                                                     { return std::abs(y - pts[k][1]) < 1e-15; });
    edge_points += on_row;
    lowest += on_row && ps.cell_y < pts[k][1];
  }
  err = dealii::Utilities::MPI::max(err, MPI_COMM_WORLD) / (std::abs(a) + d * mp.height);
  gerr = dealii::Utilities::MPI::max(gerr, MPI_COMM_WORLD) / d;
  serr = dealii::Utilities::MPI::max(serr, MPI_COMM_WORLD);
  const std::size_t n = dealii::Utilities::MPI::sum(pts.size(), MPI_COMM_WORLD);
  off_rank = dealii::Utilities::MPI::sum(off_rank, MPI_COMM_WORLD);
  lowest = dealii::Utilities::MPI::sum(lowest, MPI_COMM_WORLD);
  edge_points = dealii::Utilities::MPI::sum(edge_points, MPI_COMM_WORLD);
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::printf("shape data: %zu points on %u rank(s), %zu node references owned by another "
                "rank: field error %.3g, gradient error %.3g (relative), partition of unity %.3g; "
                "%zu of %zu points on row boundaries took the cell below\n",
                n, dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), off_rank, err, gerr,
                serr, lowest, edge_points);
  EXPECT_LT(err, 1e-12);
  EXPECT_LT(gerr, 1e-12);
  EXPECT_LT(serr, 1e-12);
  EXPECT_GT(edge_points, 20u);
  EXPECT_EQ(lowest, edge_points);
  if (dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) > 1)
  {
    EXPECT_GT(off_rank, 0u); // the test crossed ranks
  }

  // a point outside the mesh: an error on every rank (collective), naming it
  std::vector<dealii::Point<2>> out{dealii::Point<2>(0.5 * mp.length, 2 * mp.height)};
  try
  {
    fpe.reinit(dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0 ? out : pts,
               "a test point");
    ADD_FAILURE() << "no error for a point outside the mesh";
  }
  catch (const std::invalid_argument &e)
  {
    EXPECT_NE(std::string(e.what()).find("a test point"), std::string::npos) << e.what();
  }
}

// A weighted block (fem::Block::set_weight): a constant weight 1/2 scales mass
// and stiffness alike, so the motion is the unweighted one (to rounding) and
// the energies are halved; a linear weight keeps every node's mass positive and
// the total mass is int rho w (exact for the row-sum mass).
TEST(FEPoints, WeightedBlockScalesMassAndStiffness)
{
  fem::MeshParameters mp = mesh();
  auto run = [&](std::function<double(const dealii::Point<2> &)> w)
  {
    auto b = std::make_unique<fem::Block>(MPI_COMM_WORLD, test::bronze(), fem::FEMParameters(), mp);
    if (w)
      b->set_weight(w);
    b->set_initial(
        [&](const dealii::Point<2> &p)
        {
          dealii::Tensor<1, 2> u;
          u[0] = 1e-10 * std::sin(2 * M_PI * p[0] / mp.length) * p[1] / mp.height;
          u[1] = 2e-10 * std::cos(2 * M_PI * p[0] / mp.length) * p[1] / mp.height;
          return u;
        },
        {});
    b->prescribe_velocity(fem::Block::bottom, 0, [](double) { return 0.0; });
    b->prescribe_velocity(fem::Block::bottom, 1, [](double) { return 0.0; });
    b->initialize();
    for (int n = 0; n < 500; ++n)
      b->step();
    return b;
  };
  const auto plain = run({});
  const auto half = run([](const dealii::Point<2> &) { return 0.5; });
  const auto top = [&](const fem::Block &b)
  {
    return b.average([&](const dealii::Point<2> &x)
                     { return x[1] > mp.height - 2e-6 && x[0] < 0.25 * mp.length; });
  };
  const auto a = top(*plain), h = top(*half);
  const auto ea = plain->energy(), eh = half->energy();
  const double uscale = std::abs(a.ux) + std::abs(a.uy);
  EXPECT_NEAR(h.ux, a.ux, 1e-10 * uscale);
  EXPECT_NEAR(h.uy, a.uy, 1e-10 * uscale);
  EXPECT_NEAR(eh.elastic, 0.5 * ea.elastic, 1e-10 * ea.elastic);
  EXPECT_NEAR(eh.kinetic, 0.5 * ea.kinetic, 1e-10 * (ea.kinetic + ea.elastic));

  // linear weight from 1 at a row boundary (two rows below the top) to 0 at the
  // top face: linear inside each cell, so Gauss 2x2 integrates the row sums exactly
  fem::Block b(MPI_COMM_WORLD, test::bronze(), fem::FEMParameters(), mp);
  const double yk = mp.height - b.row_heights()[0] - b.row_heights()[1];
  auto lin = [&](const dealii::Point<2> &x)
  { return std::min(1.0, std::max(0.0, (mp.height - x[1]) / (mp.height - yk))); };
  b.set_weight(lin);
  b.initialize();
  double mmin = 1e300, msum = 0;
  for (unsigned int i = 0; i < b.lumped_mass().locally_owned_size(); ++i)
  {
    const double m = b.lumped_mass().local_element(i);
    msum += m;
    if (m > 0) // periodic slaves carry 0 (their mass is on the master)
      mmin = std::min(mmin, m);
  }
  msum = dealii::Utilities::MPI::sum(msum, MPI_COMM_WORLD) / 2; // two components
  mmin = dealii::Utilities::MPI::min(mmin, MPI_COMM_WORLD);
  const double exact = test::bronze().density * mp.length *
                       (yk + 0.5 * (mp.height - yk)); // int rho w over the block
  std::printf("weighted block: total mass %.10g (exact %.10g), smallest nodal mass %.3g kg/m\n",
              msum, exact, mmin);
  EXPECT_NEAR(msum, exact, 1e-12 * exact);
  EXPECT_GT(mmin, 0.0);
}
