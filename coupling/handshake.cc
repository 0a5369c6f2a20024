#include "coupling/handshake.h"

#include "coupling/fe_points.h"

#include <deal.II/dofs/dof_tools.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <map>
#include <stdexcept>

namespace coupling
{
  namespace
  {
    /// The nodes of the FE cell a point lies in: the global x and y dofs
    /// (periodic masters), N and its gradient there. skip_zero: leave out nodes
    /// with N = 0 (a point on a face: the nodes across it).
    struct Located
    {
      int n = 0;
      dealii::types::global_dof_index ex[4], ey[4];
      double phi[4], gx[4], gy[4];
    };

    /// Locates points (DEM reference positions, wrapped into the periodic
    /// block) through RemotePointEvaluation (FEPoints::shape_data): the cell
    /// may be on any rank, which also maps its dofs to their periodic masters.
    std::vector<Located> locate(const fem::Block &fe, const dem::Box &box,
                                const std::vector<dealii::Point<2>> &at, bool skip_zero,
                                const char *what)
    {
      std::vector<dealii::Point<2>> pts(at);
      if (box.periodic_x && box.lx > 0)
        for (auto &p : pts)
          p[0] -= box.lx * std::floor(p[0] / box.lx);
      FEPoints fp(fe);
      fp.reinit(pts, what);
      std::vector<PointShape> shapes;
      fp.shape_data(shapes, true);
      std::vector<Located> out(shapes.size());
      for (std::size_t k = 0; k < shapes.size(); ++k)
      {
        const PointShape &ps = shapes[k];
        Located &l = out[k];
        for (unsigned int i = 0; i < ps.n; ++i)
        {
          if (skip_zero && std::abs(ps.phi[i]) < 1e-12)
            continue;
          l.ex[l.n] = ps.dof_x[i], l.ey[l.n] = ps.dof_y[i];
          l.phi[l.n] = ps.phi[i], l.gx[l.n] = ps.gx[i], l.gy[l.n] = ps.gy[i];
          ++l.n;
        }
      }
      return out;
    }

    /// The leading discrete prolate spheroidal sequences of n samples with
    /// half-bandwidth W (cycles per sample): the eigenvectors of the sinc matrix
    /// sin(2 pi W d) / (pi d) with eigenvalue >= 1/2, largest first, and at least the
    /// leading one.
    Eigen::MatrixXd dpss(int n, double W)
    {
      Eigen::MatrixXd S(n, n);
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
        {
          const int d = a - b;
          S(a, b) = d == 0 ? 2.0 * W : std::sin(2.0 * M_PI * W * d) / (M_PI * d);
        }
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
      std::vector<int> keep;
      for (int m = n - 1; m >= 0; --m)
        if (es.eigenvalues()[m] >= 0.5 || m == n - 1)
          keep.push_back(m);
      Eigen::MatrixXd V(n, static_cast<int>(keep.size()));
      for (std::size_t m = 0; m < keep.size(); ++m)
        V.col(static_cast<int>(m)) = es.eigenvectors().col(keep[m]);
      return V;
    }

    /// The same for a periodic row of n samples: its Fourier modes (the exact
    /// band-limited profiles there) of frequency m / n <= W cycles per sample, the
    /// uniform one always, cos and sin alike, orthonormal. (The circular-distance
    /// sinc matrix tried first has these as eigenvectors, but put a mode right at the
    /// cut below 1/2: a 4 h P packet at 30 deg, X wavelength 8.05 h on a 7-node row,
    /// lost its end-row constraint at an 8 h cut and returned 1.5e-2.)
    Eigen::MatrixXd fourier_modes(int n, double W)
    {
      std::vector<Eigen::VectorXd> cols;
      cols.push_back(Eigen::VectorXd::Constant(n, 1.0 / std::sqrt(double(n))));
      for (int m = 1; 2 * m <= n && m <= W * n * (1 + 1e-12); ++m)
      {
        Eigen::VectorXd c(n), sn(n);
        for (int j = 0; j < n; ++j)
          c[j] = std::cos(2 * M_PI * m * j / n), sn[j] = std::sin(2 * M_PI * m * j / n);
        cols.push_back(c.normalized());
        if (2 * m < n)
          cols.push_back(sn.normalized());
      }
      Eigen::MatrixXd V(n, static_cast<int>(cols.size()));
      for (std::size_t m = 0; m < cols.size(); ++m)
        V.col(static_cast<int>(m)) = cols[m];
      return V;
    }

  } // namespace

  std::size_t apply_dem_weights(dem::System &s, const OverlapWeights &w, double row,
                                std::vector<std::size_t> *pads)
  {
    auto &e = s.e;
    std::size_t band = 0;
    for (std::size_t k = 0; k < e.size(); ++k)
    {
      // weights multiply: a second band (the other body of a sliding scene) leaves
      // the first's untouched (each is 1 outside its band)
      if (e.weight[k] == 0.0)
        continue; // a pad of another band
      const double wk = w.dem_cell_weight(e.y[k], row);
      if (!(wk > 1e-12))
      {
        if (!pads)
          throw std::invalid_argument("coupling: a DEM element lies wholly on the FE side of the "
                                      "overlap band (weight 0); the DEM region must end where "
                                      "its weight reaches 0");
        // a pad: completes the neighbourhood of the band's first rows, carries no
        // force (its pairs have weight 0) and moves with the FE; a token mass
        // keeps the integrator finite (its velocity is prescribed)
        pads->push_back(k);
        e.weight[k] = 0.0;
        e.vol_weight[k] = 0.0;
        e.mass[k] *= 1e-12, e.inv_mass[k] = 1.0 / e.mass[k];
        e.inertia[k] *= 1e-12, e.inv_inertia[k] = 1.0 / e.inertia[k];
        e.no_fracture[k] = 1;
        e.elastic[k] = 1;
        continue;
      }
      e.weight[k] *= wk;
      // the volumetric energy at the point weight: with linear weights the mean
      // of a pair's ends equals its midpoint weight, so a uniform P puts the
      // same forces as the pair weight (patch test) while the forces of a
      // varying P stay the gradient of the booked energy (System's mixed pairs)
      e.vol_weight[k] *= w.dem_weight(e.y[k]);
      e.mass[k] *= wk, e.inv_mass[k] = 1.0 / e.mass[k];
      e.inertia[k] *= wk, e.inv_inertia[k] = 1.0 / e.inertia[k];
      if (wk < 1.0)
      {
        e.no_fracture[k] = 1; // the overlap is elastic: no fracture, no plasticity
        e.elastic[k] = 1;
        ++band;
      }
    }
    for (std::size_t k = 0; k < s.p.size(); ++k)
      s.p.weight[k] *= w.dem_weight(0.5 * (e.y[s.p.i[k]] + e.y[s.p.j[k]]));
    return band;
  }

  Handshake::Handshake(fem::Block &fe, dem::System &s, const OverlapWeights &w, int pad_group)
      : fe_(fe)
      , s_(s)
      , w_(w)
      , pad_group_(pad_group)
      , comm_(fe.communicator())
      , parallel_(dealii::Utilities::MPI::n_mpi_processes(fe.communicator()) > 1)
  {
    if (parallel_)
    {
      // the DEM is replicated: every rank must hold the same system (the same
      // elements at the same places), or the ranks would solve different
      // multiplier systems
      double sig[3] = {static_cast<double>(s.e.size()), 0.0, 0.0};
      for (std::size_t k = 0; k < s.e.size(); ++k)
        sig[1] += s.e.x[k] * static_cast<double>(k % 7 + 1), sig[2] += s.e.y[k] * static_cast<double>(k % 5 + 1);
      double lo[3], hi[3];
      MPI_Allreduce(sig, lo, 3, MPI_DOUBLE, MPI_MIN, comm_);
      MPI_Allreduce(sig, hi, 3, MPI_DOUBLE, MPI_MAX, comm_);
      for (int i = 0; i < 3; ++i)
        if (lo[i] != hi[i])
          throw std::invalid_argument("coupling::Handshake: the DEM differs between the MPI ranks "
                                      "(it is replicated: every rank must build the same system)");
    }
    const auto &part = *fe.velocity().get_partitioner();
    auto new_node = [&](dealii::types::global_dof_index gx, dealii::types::global_dof_index gy)
    {
      Node nd{};
      nd.dof[0] = gx, nd.dof[1] = gy;
      for (int c = 0; c < 2; ++c)
        nd.local[c] = part.in_local_range(nd.dof[c]) ? static_cast<int>(part.global_to_local(nd.dof[c])) : -1;
      return nd;
    };
    std::map<dealii::types::global_dof_index, int> node_of; // master x dof -> node
    // constraint quadrature: an element's area times the share of its row cell
    // inside the band (1/2 for the rows on the band's ends), so that the sum over
    // the band's elements integrates bilinear FE functions over the band exactly
    // when FE and DEM rows are aligned (docs/coupling.md)
    const double row = s.prm.element_size * std::sqrt(3.0) / 2.0;
    const double blo = std::min(w.fe_end(), w.dem_end()), bhi = std::max(w.fe_end(), w.dem_end());
    std::vector<std::size_t> in_band;
    std::vector<double> shares;
    std::vector<dealii::Point<2>> at;
    for (std::size_t k = 0; k < s.e.size(); ++k)
    {
      const double c0 = std::max(s.e.y[k] - 0.5 * row, blo), c1 = std::min(s.e.y[k] + 0.5 * row, bhi);
      const double share = c1 > c0 ? (c1 - c0) / row : 0.0;
      if (!(share > 1e-12) || s.e.weight[k] == 0.0)
        continue;
      in_band.push_back(k), shares.push_back(share), at.emplace_back(s.e.x[k], s.e.y[k]);
    }
    const std::vector<Located> located = locate(fe, s.box, at, true, "a DEM element of the band");
    for (std::size_t m = 0; m < in_band.size(); ++m)
    {
      const std::size_t k = in_band[m];
      const Located &l = located[m];
      BandElement b;
      b.k = k;
      b.q = s.e.volume0[k] * shares[m];
      for (int a = 0; a < 4; ++a)
      {
        if (a >= l.n)
        {
          b.node[a] = b.node[0], b.phi[a] = 0.0;
          continue;
        }
        auto it = node_of.find(l.ex[a]);
        if (it == node_of.end())
        {
          it = node_of.emplace(l.ex[a], static_cast<int>(nodes_.size())).first;
          nodes_.push_back(new_node(l.ex[a], l.ey[a]));
        }
        b.node[a] = it->second;
        b.phi[a] = l.phi[a];
      }
      band_.push_back(b);
      band_x0_.push_back(s.e.x[k]), band_y0_.push_back(s.e.y[k]);
    }
    if (band_.empty())
      throw std::invalid_argument("coupling::Handshake: no DEM element in the overlap band");
    {
      // the DEM elements beyond the band's DEM end, up to the largest absorbing
      // layer (fine_damping_layer), with their reference positions and distances
      const double h = std::sqrt(3.0) * s.prm.element_size;
      const double sgn = w.dem_end() > w.fe_end() ? 1.0 : -1.0;
      std::vector<char> banded(s.e.size(), 0);
      for (std::size_t k : in_band)
        banded[k] = 1;
      for (std::size_t k = 0; k < s.e.size(); ++k)
      {
        const double dist = sgn * (s.e.y[k] - w.dem_end());
        if (banded[k] || s.e.weight[k] == 0.0 || !(dist > 0.0) || dist > max_fine_damping_layer * h)
          continue;
        near_k_.push_back(k), near_x0_.push_back(s.e.x[k]), near_y0_.push_back(s.e.y[k]);
        near_dist_.push_back(dist);
      }
    }
    complete_nodes(nodes_);
    for (const Node &nd : nodes_)
    {
      if (!(nd.mass > 0))
        throw std::logic_error("coupling::Handshake: an overlap FE node without mass");
      if (nd.prescribed[0] || nd.prescribed[1])
        throw std::invalid_argument("coupling::Handshake: a prescribed FE node lies in the "
                                    "overlap band");
    }
    // pads: shape functions and their gradients at the reference positions
    if (pad_group >= 0)
    {
      const auto &grp = s.groups.at(static_cast<std::size_t>(pad_group));
      std::map<dealii::types::global_dof_index, int> pnode_of;
      std::vector<dealii::Point<2>> pad_at;
      for (std::size_t k : grp.members)
        pad_at.emplace_back(s.e.x[k], s.e.y[k]);
      const std::vector<Located> pad_located = locate(fe, s.box, pad_at, false, "a pad element");
      for (std::size_t m = 0; m < grp.members.size(); ++m)
      {
        const std::size_t k = grp.members[m];
        const Located &l = pad_located[m];
        Pad pd;
        pd.k = k, pd.x0 = s.e.x[k], pd.y0 = s.e.y[k], pd.theta0 = s.e.theta[k];
        for (int a = 0; a < 4; ++a)
        {
          auto it = pnode_of.find(l.ex[a]);
          if (it == pnode_of.end())
          {
            it = pnode_of.emplace(l.ex[a], static_cast<int>(pad_nodes_.size())).first;
            pad_nodes_.push_back(new_node(l.ex[a], l.ey[a]));
            const auto bn = node_of.find(l.ex[a]);
            pad_band_node_.push_back(bn == node_of.end() ? -1 : bn->second);
          }
          pd.node[a] = it->second;
          pd.phi[a] = l.phi[a], pd.gx[a] = l.gx[a], pd.gy[a] = l.gy[a];
        }
        pads_.push_back(pd);
      }
      complete_nodes(pad_nodes_);
      pad_fx_.assign(pads_.size(), 0.0);
      pad_fy_.assign(pads_.size(), 0.0);
      pad_force_.assign(2 * pad_nodes_.size(), 0.0);
      auto &gr = s.groups[static_cast<std::size_t>(pad_group)];
      gr.kind = dem::GroupKind::kinematic;
      gr.fix_x = gr.fix_y = gr.fix_rotation = true;
      gr.member_vx.assign(gr.members.size(), 0.0);
      gr.member_vy.assign(gr.members.size(), 0.0);
      gr.member_omega.assign(gr.members.size(), 0.0);
    }
    // A = B M_fe^-1 B^T + C M_dem^-1 C^T
    const int n = static_cast<int>(nodes_.size());
    std::vector<Eigen::Triplet<double>> tb;
    for (const auto &b : band_)
      for (int a = 0; a < 4; ++a)
      {
        for (int c = 0; c < 4; ++c)
          tb.emplace_back(b.node[a], b.node[c], b.q * b.phi[a] * b.phi[c]);
      }
    Eigen::SparseMatrix<double> B(n, n);
    B.setFromTriplets(tb.begin(), tb.end());
    Eigen::VectorXd minv(n);
    for (int i = 0; i < n; ++i)
      minv[i] = nodes_[i].inv_mass;
    Eigen::SparseMatrix<double> A = B * minv.asDiagonal() * B.transpose();
    std::vector<Eigen::Triplet<double>> ta;
    for (const auto &b : band_)
    {
      const double im = s.e.inv_mass[b.k];
      for (int a = 0; a < 4; ++a)
        for (int c = 0; c < 4; ++c)
          ta.emplace_back(b.node[a], b.node[c], b.q * b.q * im * b.phi[a] * b.phi[c]);
    }
    Eigen::SparseMatrix<double> Ad(n, n);
    Ad.setFromTriplets(ta.begin(), ta.end());
    a_ = A + Ad;
    inv_lumped_.resize(n);
    {
      const Eigen::VectorXd rows = a_ * Eigen::VectorXd::Ones(n);
      for (int i = 0; i < n; ++i)
        inv_lumped_[i] = rows[i] > 0.0 ? 1.0 / rows[i] : 0.0;
    }
    solver_ = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(a_);
    if (solver_->info() != Eigen::Success)
      throw std::runtime_error("coupling::Handshake: the multiplier matrix is singular (an "
                               "overlap FE node without DEM elements near it?)");
    // the nodes' positions for the band-limited constraint (collective: here, once)
    {
      std::map<dealii::types::global_dof_index, dealii::Point<2>> sp;
      dealii::DoFTools::map_dofs_to_support_points(fe.mapping(), fe.dof_handler(), sp);
      std::vector<double> px, py;
      auto coord = [&](int d)
      {
        return [&, d](unsigned int i)
        {
          const auto it = sp.find(part.local_to_global(i));
          return it == sp.end() ? 0.0 : it->second[d];
        };
      };
      gather(nodes_, coord(0), px);
      gather(nodes_, coord(1), py);
      node_x_.resize(nodes_.size()), node_y_.resize(nodes_.size());
      for (std::size_t i = 0; i < nodes_.size(); ++i)
        node_x_[i] = px[2 * i], node_y_[i] = py[2 * i];
    }
    gather_pad_forces(false); // of the forces s.setup() computed: the first step's first kick
  }

  // The band-limited constraint space (constraint_wavelength > 0): per column of
  // the band's nodes (the same x, periodic images folded), the leading discrete
  // prolate spheroidal sequences of its node rows with half-bandwidth W = h /
  // lambda_min (eigenvalue >= 1/2 of the sinc matrix sin(2 pi W (a - b)) / (pi (a -
  // b)): the node profiles most concentrated in Y wavelengths >= lambda_min, both
  // phases alike). The modes' cosines cos(pi m j / (rows - 1)) were tried first
  // (docs/coupling.md): a cosine basis carries a sine-phase profile poorly, and
  // 4 h packets reflected up to 2.9e-2.
  void Handshake::prepare_constraint() const
  {
    if (constraint_wavelength <= 0.0 || limited_for_ == constraint_wavelength)
      return;
    const int n = static_cast<int>(nodes_.size());
    const double h = std::sqrt(3.0) * s_.prm.element_size, tol = 1e-6 * h;
    auto wrap = [&](double x)
    { return s_.box.periodic_x && s_.box.lx > 0 ? x - s_.box.lx * std::floor(x / s_.box.lx + tol / s_.box.lx) : x; };
    std::vector<int> order(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      order[static_cast<std::size_t>(i)] = i;
    std::sort(order.begin(), order.end(),
              [&](int a, int b)
              {
                const double xa = wrap(node_x_[static_cast<std::size_t>(a)]), xb = wrap(node_x_[static_cast<std::size_t>(b)]);
                if (std::abs(xa - xb) > tol)
                  return xa < xb;
                return node_y_[static_cast<std::size_t>(a)] < node_y_[static_cast<std::size_t>(b)];
              });
    std::vector<Eigen::Triplet<double>> tr;
    int nc = 0;
    std::map<int, Eigen::MatrixXd> modes_of; // (rows, spacing) -> kept modes (columns)
    for (std::size_t c0 = 0; c0 < order.size();)
    {
      std::size_t c1 = c0 + 1;
      while (c1 < order.size() && std::abs(wrap(node_x_[static_cast<std::size_t>(order[c1])]) -
                                           wrap(node_x_[static_cast<std::size_t>(order[c0])])) <= tol)
        ++c1;
      const int rows = static_cast<int>(c1 - c0);
      for (std::size_t q = c0 + 2; q < c1; ++q)
      {
        const double d0 = node_y_[static_cast<std::size_t>(order[c0 + 1])] - node_y_[static_cast<std::size_t>(order[c0])];
        const double dq = node_y_[static_cast<std::size_t>(order[q])] - node_y_[static_cast<std::size_t>(order[q - 1])];
        if (std::abs(dq - d0) > 1e-6 * d0)
        {
          std::ostringstream os;
          os << "coupling::Handshake: the band-limited constraint (constraint wavelength "
             << constraint_wavelength << " h) needs equally spaced FE node rows in the band; a column at x = "
             << node_x_[static_cast<std::size_t>(order[c0])] << " m has spacings " << d0 << " and " << dq
             << " m (set the constraint wavelength to 0 for the nodal constraint)";
          throw std::invalid_argument(os.str());
        }
      }
      // (the columns' node spacing is h in every scene built here; W per sample anyway)
      const double dy = rows > 1 ? node_y_[static_cast<std::size_t>(order[c0 + 1])] -
                                       node_y_[static_cast<std::size_t>(order[c0])]
                                 : h;
      const int key = rows * 1000 + static_cast<int>(std::lround(1000.0 * dy / h) % 1000);
      auto it = modes_of.find(key);
      if (it == modes_of.end())
      {
        // a column of one or two nodes keeps all its profiles
        const Eigen::MatrixXd V = rows <= 2 ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(rows, rows))
                                            : dpss(rows, dy / (constraint_wavelength * h));
        it = modes_of.emplace(key, V).first;
      }
      const Eigen::MatrixXd &V = it->second;
      for (int m = 0; m < V.cols(); ++m, ++nc)
        for (int j = 0; j < rows; ++j)
          tr.emplace_back(nc, order[c0 + static_cast<std::size_t>(j)], V(j, m));
      c0 = c1;
    }
    // the band's two end rows: their node profiles along x, band-limited alike
    // (the DPSS of the row, periodic if the box is). The weight's kinks at the
    // band's ends put the out-of-balance of a uniform strain on the end rows as a
    // spike in y that no Y-band-limited profile carries (patch test: 4.5e-4 of
    // sigma_y S0 without these, 4.7e-16 N with them); along x it is smooth.
    {
      double ylo = 1e300, yhi = -1e300;
      for (int i = 0; i < n; ++i)
        ylo = std::min(ylo, node_y_[static_cast<std::size_t>(i)]), yhi = std::max(yhi, node_y_[static_cast<std::size_t>(i)]);
      for (double yend : {ylo, yhi})
      {
        std::vector<int> rown; // in x order (order is sorted by x)
        for (int i : order)
          if (std::abs(node_y_[static_cast<std::size_t>(i)] - yend) <= tol)
            rown.push_back(i);
        const int nx = static_cast<int>(rown.size());
        if (nx == 0)
          continue;
        const double dx = nx > 1 ? wrap(node_x_[static_cast<std::size_t>(rown[1])]) -
                                       wrap(node_x_[static_cast<std::size_t>(rown[0])])
                                 : h;
        // at least the leading profile (the uniform one of a short periodic row)
        // (a row's Fourier modes have global support: on the paper's 1000 um rows,
        // 289 modes per end row at 4 h, R A R^T's factor has 2.0e6 entries against
        // the nodal 5.5e4, and the solve took 17 % of the coupled step)
        const double w_end = dx / (std::max(constraint_end_wavelength, constraint_wavelength) * h);
        const Eigen::MatrixXd V = s_.box.periodic_x ? fourier_modes(nx, w_end) : dpss(nx, w_end);
        for (int m = 0; m < V.cols(); ++m, ++nc)
          for (int j = 0; j < nx; ++j)
            tr.emplace_back(nc, rown[static_cast<std::size_t>(j)], V(j, m));
      }
    }
    r_.resize(nc, n);
    r_.setFromTriplets(tr.begin(), tr.end());
    r_.prune(0.0); // exact zeros of the profiles (sines at 0, identity columns) would fill R A R^T
    const Eigen::SparseMatrix<double> ar = r_ * a_ * Eigen::SparseMatrix<double>(r_.transpose());
    solver_r_ = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(ar);
    if (solver_r_->info() != Eigen::Success)
      throw std::runtime_error("coupling::Handshake: the band-limited multiplier matrix is singular");
    limited_for_ = constraint_wavelength;
  }

  void Handshake::solve_multipliers(const Eigen::VectorXd &minus_g, Eigen::VectorXd &lam) const
  {
    if (constraint_wavelength > 0.0)
    {
      prepare_constraint();
      const Eigen::VectorXd rg = r_ * minus_g;
      const Eigen::VectorXd lr = solver_r_->solve(rg);
      lam = r_.transpose() * lr;
    }
    else
      lam = solver_->solve(minus_g);
  }

  // The Gaussian filter of the fine damping (fine_damping_width > 0): for each
  // filtered element i (the band's and the absorbing layer's) its neighbours j
  // within 3 sigma among them (reference positions, kept by the constructor: a
  // restart builds the same filter; the periodic image nearest) and the row G_ij of
  // a moving least-squares fit of degree 2 with the weights m_j exp(-r^2 / 2 sigma^2):
  // (G v)_i is the fit's value at X_i, exact for velocity fields up to quadratic,
  // also where the filtered strip ends (one-sided there; a plain Gaussian mean took
  // a shear flow for fine motion). Lower degrees where the moment matrix is
  // ill-conditioned. Why degree 2 (2026-12-13, docs/coupling.md): in the interior
  // the fit's response to a wave of wavenumber k is exp(-u)(1 + u), u = (k sigma)^2
  // / 2, so the fine part of a long wave is ~u^2 / 2 (degree 1: ~u, as a plain
  // mean); a 9 h pulse lost 1.9e-3..4.1e-3 to the degree-1 filter at 6e9 1/s and
  // 1.9e-5..1.7e-4 to this one, the 1.5 h burst still 64 % fine at sigma = 0.5 h.
  void Handshake::prepare_filter()
  {
    if (filter_for_ == fine_damping_width && filter_layer_for_ == fine_damping_layer &&
        filter_power_for_ == fine_damping_ramp_power && (filter_spin_for_ || !fine_damping_rotations))
      return;
    if (!(fine_damping_layer >= 0.0 && fine_damping_layer <= max_fine_damping_layer))
      throw std::invalid_argument("coupling::Handshake: fine_damping_layer must be in [0, " +
                                  std::to_string(max_fine_damping_layer) + "] h");
    if (!(fine_damping_ramp_power >= 1.0 && fine_damping_ramp_power <= 8.0))
      throw std::invalid_argument("coupling::Handshake: fine_damping_ramp_power must be in [1, 8]");
    const double h = std::sqrt(3.0) * s_.prm.element_size;
    const double sigma = fine_damping_width * h, cut = 3.0 * sigma;
    // the filtered elements: the band's, then the absorbing layer's (their
    // reference positions, DEM indices and the rate's ramp from 0 at the layer's
    // outer edge, linear in y up to 1 at the band's FE end; the band's part is the
    // FE weight's profile when there is no layer)
    const double la = fine_damping_layer * h, lb = w_.height();
    std::vector<double> filt_x0, filt_y0; // reference positions, for the set-up only
    filt_k_.clear(), filt_ramp_.clear();
    for (std::size_t i = 0; i < band_.size(); ++i)
    {
      filt_k_.push_back(band_[i].k), filt_x0.push_back(band_x0_[i]), filt_y0.push_back(band_y0_[i]);
      filt_ramp_.push_back((la + lb * w_.fe_weight(band_y0_[i])) / (la + lb));
    }
    for (std::size_t i = 0; i < near_k_.size(); ++i)
      if (near_dist_[i] < la)
      {
        filt_k_.push_back(near_k_[i]), filt_x0.push_back(near_x0_[i]), filt_y0.push_back(near_y0_[i]);
        filt_ramp_.push_back((la - near_dist_[i]) / (la + lb));
      }
    const std::size_t nb = filt_k_.size();
    if (fine_damping_ramp_power != 1.0)
      for (double &r : filt_ramp_)
        r = std::pow(r, fine_damping_ramp_power);
    filter_start_.assign(1, 0);
    filter_j_.clear(), filter_w_.clear(), filter_sx_.clear(), filter_sy_.clear(), filt_spin_.clear();
    std::vector<double> rxs, rys;
    auto basis = [](int deg, double x, double y, double *b)
    {
      b[0] = 1.0;
      if (deg >= 1)
        b[1] = x, b[2] = y;
      if (deg >= 2)
        b[3] = x * x, b[4] = x * y, b[5] = y * y;
      if (deg >= 3)
        b[6] = x * x * x, b[7] = x * x * y, b[8] = x * y * y, b[9] = y * y * y;
      return (deg + 1) * (deg + 2) / 2;
    };
    // neighbours by bins along x at least cut wide (the band is a strip; periodic
    // bins wrap, and a row of fewer than 3 bins is searched whole, each bin once)
    const bool px = s_.box.periodic_x;
    double xmin = 1e300, xmax = -1e300;
    for (std::size_t i = 0; i < nb; ++i)
      xmin = std::min(xmin, filt_x0[i]), xmax = std::max(xmax, filt_x0[i]);
    const double span = std::max(px ? s_.box.lx : xmax - xmin, cut);
    const int nbx = std::max(1, static_cast<int>(std::floor(span / cut)));
    auto bin_of = [&](double x)
    {
      double t = (x - (px ? 0.0 : xmin)) / span;
      if (px)
        t -= std::floor(t);
      return std::min(nbx - 1, std::max(0, static_cast<int>(t * nbx)));
    };
    std::vector<std::vector<std::size_t>> bins(static_cast<std::size_t>(nbx));
    for (std::size_t i = 0; i < nb; ++i)
      bins[static_cast<std::size_t>(bin_of(filt_x0[i]))].push_back(i);
    std::vector<int> near_bins;
    for (std::size_t i = 0; i < nb; ++i)
    {
      const std::size_t s0 = filter_j_.size();
      rxs.clear(), rys.clear();
      near_bins.clear();
      const int bi = bin_of(filt_x0[i]);
      for (int db = -1; db <= 1; ++db)
      {
        int bb = bi + db;
        if (px)
          bb = (bb % nbx + nbx) % nbx;
        if (bb < 0 || bb >= nbx || std::find(near_bins.begin(), near_bins.end(), bb) != near_bins.end())
          continue;
        near_bins.push_back(bb);
      }
      for (int bb : near_bins)
      for (std::size_t j : bins[static_cast<std::size_t>(bb)])
      {
        double rx = filt_x0[j] - filt_x0[i], ry = filt_y0[j] - filt_y0[i];
        if (std::abs(ry) > cut)
          continue;
        s_.box.minimum_image(rx, ry);
        const double r2 = rx * rx + ry * ry;
        if (r2 > cut * cut)
          continue;
        const double wgt = s_.e.mass[filt_k_[j]] * std::exp(-0.5 * r2 / (sigma * sigma));
        filter_j_.push_back(j), filter_w_.push_back(wgt), rxs.push_back(rx / sigma), rys.push_back(ry / sigma);
      }
      // The fit at X_i: a^T A^-1 sum w b v over the stencil, for the highest degree
      // <= deg whose moment matrix is well conditioned (returns it; the
      // coefficients A^-1 e_c per unit vector c in `units`). The value: e_1 and
      // degree 2. The gradient (the spin): e_2, e_3 over sigma (the basis is in
      // r / sigma) and degree 3. On a symmetric stencil the cubic terms do not
      // touch the value, but they are the gradient's leading error: degree 2
      // leaves (k sigma)^2 / 2 of a wave's gradient as "fine" (8.8 % of the
      // spin of a 9 h wave at sigma = 0.6 h; the long S pulse lost 1.3e-3 to the
      // damping of the rotations that way, against the 1e-3).
      auto fit = [&](int deg, std::initializer_list<int> units, std::vector<Eigen::VectorXd> &cs)
      {
        double b[10];
        for (int used = deg; used >= 0; --used)
        {
          const int n = basis(used, 0, 0, b);
          Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
          for (std::size_t q = s0; q < filter_j_.size(); ++q)
          {
            basis(used, rxs[q - s0], rys[q - s0], b);
            const Eigen::Map<const Eigen::VectorXd> bv(b, n);
            A += filter_w_[q] * bv * bv.transpose();
          }
          const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
          if (used == 0 || es.eigenvalues().minCoeff() > 1e-6 * es.eigenvalues().maxCoeff())
          {
            const auto ldlt = A.ldlt();
            cs.clear();
            for (int u : units)
              if (u < n)
                cs.push_back(ldlt.solve(Eigen::VectorXd::Unit(n, u)));
            return used;
          }
        }
        return 0;
      };
      std::vector<Eigen::VectorXd> cv, cg;
      const int used = fit(2, {0}, cv), used_g = fine_damping_rotations ? fit(3, {1, 2}, cg) : 0;
      filt_spin_.push_back(used_g >= 1 ? 1 : 0);
      double b[10];
      for (std::size_t q = s0; q < filter_j_.size(); ++q)
      {
        const std::size_t o = q - s0;
        const double w0 = filter_w_[q];
        int n = basis(used, rxs[o], rys[o], b);
        filter_w_[q] = w0 * Eigen::Map<const Eigen::VectorXd>(b, n).dot(cv[0]);
        if (!fine_damping_rotations)
          continue;
        n = basis(used_g, rxs[o], rys[o], b);
        const Eigen::Map<const Eigen::VectorXd> bg(b, n);
        filter_sx_.push_back(used_g >= 1 ? 0.5 * w0 * bg.dot(cg[1]) / sigma : 0.0); // -dvx/dy / 2
        filter_sy_.push_back(used_g >= 1 ? 0.5 * w0 * bg.dot(cg[0]) / sigma : 0.0); // dvy/dx / 2
      }
      filter_start_.push_back(filter_j_.size());
    }
    fine_z_.assign(2 * nb, 0.0), filter_y_.assign(2 * nb, 0.0), filt_v_.assign(2 * nb, 0.0);
    filt_f_.clear();
    filter_for_ = fine_damping_width, filter_layer_for_ = fine_damping_layer;
    filter_power_for_ = fine_damping_ramp_power, filter_spin_for_ = fine_damping_rotations;
  }

  template <typename Value>
  void Handshake::gather(const std::vector<Node> &nodes, Value &&value, std::vector<double> &out) const
  {
    out.resize(2 * nodes.size());
    for (std::size_t n = 0; n < nodes.size(); ++n)
      for (int c = 0; c < 2; ++c)
        out[2 * n + static_cast<std::size_t>(c)] =
            nodes[n].local[c] >= 0 ? value(static_cast<unsigned int>(nodes[n].local[c])) : 0.0;
    // each dof has one owner: the sum is its value, exactly
    if (parallel_ && !out.empty())
      MPI_Allreduce(MPI_IN_PLACE, out.data(), static_cast<int>(out.size()), MPI_DOUBLE, MPI_SUM, comm_);
  }

  void Handshake::complete_nodes(std::vector<Node> &nodes) const
  {
    // FE masses are per unit thickness, the DEM's for the thickness d
    const fem::Vec &m = fe_.lumped_mass();
    std::vector<double> mass, fixed;
    gather(nodes, [&](unsigned int i) { return m.local_element(i); }, mass);
    gather(nodes, [&](unsigned int i) { return fe_.is_prescribed(i) ? 1.0 : 0.0; }, fixed);
    for (std::size_t n = 0; n < nodes.size(); ++n)
    {
      nodes[n].mass = mass[2 * n] * s_.prm.element_size;
      nodes[n].inv_mass = 1.0 / nodes[n].mass;
      nodes[n].prescribed[0] = fixed[2 * n] != 0.0, nodes[n].prescribed[1] = fixed[2 * n + 1] != 0.0;
    }
  }

  void Handshake::forces_changed() { gather_pad_forces(false); }

  void Handshake::gather_pad_forces(bool book_work)
  {
    if (pads_.empty())
      return;
    pad_step_ = s_.step_count;
    std::fill(pad_force_.begin(), pad_force_.end(), 0.0);
    for (std::size_t m = 0; m < pads_.size(); ++m)
    {
      const Pad &pd = pads_[m];
      const double fx = s_.e.fx[pd.k], fy = s_.e.fy[pd.k], tq = s_.e.torque[pd.k];
      // their work on the FE over the last drift (trapezoid, as the DEM books
      // the pads' work on it as external: the two cancel in a coupled balance)
      if (book_work)
        pad_work_ += 0.5 * ((pad_fx_[m] + fx) * s_.e.dx[pd.k] + (pad_fy_[m] + fy) * s_.e.dy[pd.k]);
      pad_fx_[m] = fx, pad_fy_[m] = fy;
      for (int a = 0; a < 4; ++a)
      {
        // work f . u(X) + tq rot(X), rot = (du_y/dx - du_x/dy) / 2
        double *fn = &pad_force_[2 * static_cast<std::size_t>(pd.node[a])];
        fn[0] += pd.phi[a] * fx - 0.5 * pd.gy[a] * tq;
        fn[1] += pd.phi[a] * fy + 0.5 * pd.gx[a] * tq;
      }
    }
  }

  template <typename Add>
  void Handshake::add_pad_accelerations(double scale, Add &&add) const
  {
    for (std::size_t n = 0; n < pad_nodes_.size(); ++n)
      for (int c = 0; c < 2; ++c)
        if (!pad_nodes_[n].prescribed[c]) // a prescribed FE node keeps its velocity
          add(n, c, scale * pad_force_[2 * n + static_cast<std::size_t>(c)] / pad_nodes_[n].mass);
  }

  void Handshake::add_pad_accelerations_at_band(double scale, std::vector<double> &out) const
  {
    add_pad_accelerations(scale,
                          [&](std::size_t n, int c, double dv)
                          {
                            if (pad_band_node_[n] >= 0)
                              out[2 * static_cast<std::size_t>(pad_band_node_[n]) +
                                  static_cast<std::size_t>(c)] += dv;
                          });
  }

  void Handshake::kick_pad_reactions()
  {
    if (pads_.empty())
      return;
    fem::Vec &v = fe_.velocity();
    add_pad_accelerations(0.5 * s_.dt(),
                          [&](std::size_t n, int c, double dv)
                          {
                            if (pad_nodes_[n].local[c] >= 0) // this rank's nodes
                              v.local_element(static_cast<unsigned int>(pad_nodes_[n].local[c])) += dv;
                          });
    fe_.velocity_changed();
  }

  void Handshake::constraint(const std::vector<double> &vfe, const std::vector<double> &vdem,
                             int c, Eigen::VectorXd &g) const
  {
    g.setZero(static_cast<int>(nodes_.size()));
    const std::size_t cc = static_cast<std::size_t>(c);
    for (std::size_t i = 0; i < band_.size(); ++i)
    {
      const BandElement &b = band_[i];
      double vf = 0;
      for (int a = 0; a < 4; ++a)
        vf += b.phi[a] * vfe[2 * static_cast<std::size_t>(b.node[a]) + cc];
      const double mis = b.q * (vf - vdem[i]);
      for (int a = 0; a < 4; ++a)
        g[b.node[a]] += b.phi[a] * mis;
    }
  }

  double Handshake::fe_trial_velocity(unsigned int i, double h) const
  {
    const double m = fe_.lumped_mass().local_element(i);
    return fe_.velocity().local_element(i) +
           (h > 0 && m > 0 ? h * fe_.net_force().local_element(i) / m : 0.0);
  }

  void Handshake::constrained_velocities(std::vector<double> &vfe, std::vector<double> &vdx,
                                         std::vector<double> &vdy) const
  {
    const double h = at_half_step ? 0.5 * s_.dt() : 0.0;
    gather(nodes_, [&](unsigned int i) { return fe_trial_velocity(i, h); }, vfe);
    if (h > 0)
      add_pad_accelerations_at_band(h, vfe);
    // the band's elements only (indexed as band_)
    vdx.resize(band_.size());
    vdy.resize(band_.size());
    for (std::size_t i = 0; i < band_.size(); ++i)
    {
      const std::size_t k = band_[i].k;
      vdx[i] = s_.e.vx[k] + h * s_.e.fx[k] * s_.e.inv_mass[k];
      vdy[i] = s_.e.vy[k] + h * s_.e.fy[k] * s_.e.inv_mass[k];
    }
  }

  template <typename DemShare>
  void Handshake::transpose(const Eigen::VectorXd &lam, std::vector<double> &bt,
                            DemShare &&dem) const
  {
    bt.assign(nodes_.size(), 0.0);
    for (const auto &b : band_)
    {
      double pl = 0;
      for (int a = 0; a < 4; ++a)
        pl += b.phi[a] * lam[b.node[a]];
      for (int a = 0; a < 4; ++a)
        bt[b.node[a]] += b.q * b.phi[a] * pl;
      dem(b.k, b.q * pl);
    }
  }

  double Handshake::correct_velocities()
  {
    fem::Vec &v = fe_.velocity();
    // the pads' reactions of the DEM forces just computed: the second half of
    // their kick (the first comes before the next FE step); not again if the DEM
    // has not stepped since (the projection of initial velocities)
    if (s_.step_count != pad_step_)
    {
      gather_pad_forces(true);
      kick_pad_reactions();
    }
    // scratch kept between steps: nothing is allocated once the sizes are set
    constrained_velocities(vfe_, vdx_, vdy_);
    if (fine_damping > 0)
      damp_fluctuations(vfe_, vdx_, vdy_);
    double gmax = 0;
    for (int c = 0; c < 2; ++c)
    {
      std::vector<double> &vd = c == 0 ? s_.e.vx : s_.e.vy;
      constraint(vfe_, c == 0 ? vdx_ : vdy_, c, g_);
      gmax = std::max(gmax, g_.cwiseAbs().maxCoeff());
      g_ = -g_;
      if (lumped)
        lam_ = g_.cwiseProduct(inv_lumped_);
      else
        solve_multipliers(g_, lam_);
      // B^T l onto the FE nodes (this rank's), C^T l onto the DEM elements (all:
      // the DEM is replicated)
      transpose(lam_, bt_, [&](std::size_t k, double ct) { vd[k] -= s_.e.inv_mass[k] * ct; });
      for (std::size_t n = 0; n < nodes_.size(); ++n)
        if (nodes_[n].local[c] >= 0)
          v.local_element(static_cast<unsigned int>(nodes_[n].local[c])) += nodes_[n].inv_mass * bt_[n];
    }
    fe_.velocity_changed();
    return gmax;
  }

  void Handshake::damp_fluctuations(std::vector<double> &vfe, std::vector<double> &vdx,
                                    std::vector<double> &vdy)
  {
    // on the constrained (half-step) velocities and, by the same change, on the
    // integer-step ones the next half kick starts from
    const double dt = s_.dt();
    if (fine_damping_width > 0.0)
    {
      // against the filter: the force -(I - G)^T M F (I - G) v (F the ramped rates,
      // per step f = 1 - exp(-rate ramp dt), the ramp fixed by the reference
      // positions), which takes energy for every v (its power
      // is -|(I - G) v|^2 in M F) and keeps the momentum (G 1 = 1: the columns of
      // (I - G)^T M F sum to 0), so no FE share is needed. The first form tried, the
      // velocities relaxed by -f (I - G) v like the FE-interpolation form, put energy
      // in: the plane-strain quick scene booked -1.0e-7 J of damping with a plain
      // Gaussian mean, -8.9e-8 J with the degree-1 fit (a quarter of the work); this
      // form +3.1e-9 J, and the scene's balance closed to 0.64 % (docs/coupling.md).
      prepare_filter();
      const std::size_t nb = filt_k_.size(), nband = band_.size();
      // the per-step factors f (one exp per element when the rate or dt changes)
      if (filt_f_for_[0] != fine_damping || filt_f_for_[1] != dt || filt_f_.size() != nb)
      {
        filt_f_.resize(nb);
        for (std::size_t i = 0; i < nb; ++i)
          filt_f_[i] = 1.0 - std::exp(-fine_damping * filt_ramp_[i] * dt);
        filt_f_for_[0] = fine_damping, filt_f_for_[1] = dt;
      }
      // both components in one pass over the filter's rows (x, y interleaved)
      double *v = filt_v_.data(), *z = fine_z_.data(), *y = filter_y_.data();
      for (std::size_t i = 0; i < nband; ++i)
        v[2 * i] = vdx[i], v[2 * i + 1] = vdy[i];
      for (std::size_t i = nband; i < nb; ++i)
        v[2 * i] = s_.e.vx[filt_k_[i]], v[2 * i + 1] = s_.e.vy[filt_k_[i]];
      for (std::size_t i = 0; i < nb; ++i)
      {
        double gx = 0, gy = 0;
        for (std::size_t q = filter_start_[i]; q < filter_start_[i + 1]; ++q)
        {
          const double w = filter_w_[q];
          const std::size_t j = filter_j_[q];
          gx += w * v[2 * j], gy += w * v[2 * j + 1];
        }
        const double fm = filt_f_[i] * s_.e.mass[filt_k_[i]];
        z[2 * i] = fm * (v[2 * i] - gx), z[2 * i + 1] = fm * (v[2 * i + 1] - gy);
      }
      // y = (I - G)^T z, dv = -y / m
      std::copy(z, z + 2 * nb, y);
      for (std::size_t i = 0; i < nb; ++i)
        for (std::size_t q = filter_start_[i]; q < filter_start_[i + 1]; ++q)
        {
          const double w = filter_w_[q];
          const std::size_t j = filter_j_[q];
          y[2 * j] -= w * z[2 * i], y[2 * j + 1] -= w * z[2 * i + 1];
        }
      // the rotations' fine part, r = omega - S v (S v the fit's spin): the force
      // -I F r on omega and S^T I F r on v, power -r^T I F r <= 0. S 1 = 0 (the
      // momentum is kept) and S reproduces a rigid rotation (the fit is exact on
      // linear fields: the angular momentum is kept, x S_x + y S_y = 1).
      // Measured (2026-12-13, wave_test, 4 h layer, 4e9 1/s, read when the
      // reference had left): a 1 h S burst at normal incidence returned 0.11 of
      // what reached the band, 54 % of it in rotation; with this 5.6e-2 (with a
      // 16 h layer and p = 3: 1.7e-2 -> 1.2e-2; 2.17e-2 read settled, 2.16e-2 with
      // session 11's reading floor; with 24 h at 1.7e9 1/s, 1.19e-2 settled:
      // parameters/wave_burst.prm).
      if (fine_damping_rotations)
        for (std::size_t i = 0; i < nb; ++i)
        {
          if (!filt_spin_[i])
            continue;
          double spin = 0;
          for (std::size_t q = filter_start_[i]; q < filter_start_[i + 1]; ++q)
          {
            const std::size_t j = filter_j_[q];
            spin += filter_sy_[q] * v[2 * j + 1] - filter_sx_[q] * v[2 * j];
          }
          const std::size_t k = filt_k_[i];
          const double om = s_.e.omega[k], zr = filt_f_[i] * s_.e.inertia[k] * (om - spin);
          for (std::size_t q = filter_start_[i]; q < filter_start_[i + 1]; ++q)
          {
            const std::size_t j = filter_j_[q];
            y[2 * j] += filter_sx_[q] * zr, y[2 * j + 1] -= filter_sy_[q] * zr;
          }
          const double dom = -zr / s_.e.inertia[k];
          damping_work_ -= 0.5 * s_.e.inertia[k] * (dom * (2.0 * om + dom));
          s_.e.omega[k] = om + dom;
        }
      for (int c = 0; c < 2; ++c)
      {
        std::vector<double> &vb = c == 0 ? vdx : vdy;
        std::vector<double> &ve = c == 0 ? s_.e.vx : s_.e.vy;
        for (std::size_t i = 0; i < nb; ++i)
        {
          const std::size_t k = filt_k_[i];
          const double m = s_.e.mass[k], dv = -y[2 * i + c] / m;
          damping_work_ -= 0.5 * m * (dv * (2.0 * v[2 * i + c] + dv));
          ve[k] += dv;
          if (i < nband)
            vb[i] += dv;
        }
      }
      return;
    }
    fe_dv_.assign(vfe.size(), 0.0);
    for (std::size_t i = 0; i < band_.size(); ++i)
    {
      const BandElement &b = band_[i];
      const std::size_t k = b.k;
      double ux = 0, uy = 0;
      for (int a = 0; a < 4; ++a)
      {
        const std::size_t nn = 2 * static_cast<std::size_t>(b.node[a]);
        ux += b.phi[a] * vfe[nn], uy += b.phi[a] * vfe[nn + 1];
      }
      const double fx = vdx[i] - ux, fy = vdy[i] - uy;
      const double f = 1.0 - std::exp(-fine_damping * w_.fe_weight(s_.e.y[k]) * dt);
      const double dx = -f * fx, dy = -f * fy;
      const double m = s_.e.mass[k];
      damping_work_ += 0.5 * m * (vdx[i] * vdx[i] + vdy[i] * vdy[i]) -
                       0.5 * m * ((vdx[i] + dx) * (vdx[i] + dx) + (vdy[i] + dy) * (vdy[i] + dy));
      vdx[i] += dx, vdy[i] += dy;
      s_.e.vx[k] += dx, s_.e.vy[k] += dy;
      // the momentum the element lost goes to the FE nodes of its cell (shares
      // N_n, which sum to 1): the damping is internal, momentum is conserved
      for (int a = 0; a < 4; ++a)
      {
        const Node &nd = nodes_[b.node[a]];
        const std::size_t nn = 2 * static_cast<std::size_t>(b.node[a]);
        fe_dv_[nn] += -b.phi[a] * m * dx * nd.inv_mass;
        fe_dv_[nn + 1] += -b.phi[a] * m * dy * nd.inv_mass;
      }
    }
    // apply the FE share to the constrained copies and to this rank's FE velocities
    fem::Vec &v = fe_.velocity();
    for (std::size_t i = 0; i < fe_dv_.size(); ++i)
      if (fe_dv_[i] != 0.0)
      {
        const Node &nd = nodes_[i / 2];
        const double v0 = vfe[i], v1 = v0 + fe_dv_[i];
        damping_work_ -= 0.5 * nd.mass * (v1 * v1 - v0 * v0); // the FE's gain
        vfe[i] = v1;
        if (nd.local[i % 2] >= 0)
          v.local_element(static_cast<unsigned int>(nd.local[i % 2])) += fe_dv_[i];
        fe_dv_[i] = 0.0;
      }
  }

  void Handshake::constraint_forces(std::vector<double> &out_fe, std::vector<double> &out_dem_x,
                                    std::vector<double> &out_dem_y) const
  {
    const fem::Vec &f = fe_.net_force();
    const fem::Vec &m = fe_.lumped_mass();
    std::vector<double> afe;
    gather(nodes_,
           [&](unsigned int i) { return m.local_element(i) > 0 ? f.local_element(i) / m.local_element(i) : 0.0; },
           afe);
    add_pad_accelerations_at_band(1.0, afe);
    out_fe.assign(f.locally_owned_size(), 0.0);
    out_dem_x.assign(s_.e.size(), 0.0);
    out_dem_y.assign(s_.e.size(), 0.0);
    for (int c = 0; c < 2; ++c)
    {
      const std::vector<double> &fd = c == 0 ? s_.e.fx : s_.e.fy;
      std::vector<double> ad(band_.size());
      for (std::size_t i = 0; i < band_.size(); ++i)
        ad[i] = fd[band_[i].k] * s_.e.inv_mass[band_[i].k];
      Eigen::VectorXd g;
      constraint(afe, ad, c, g);
      Eigen::VectorXd lam;
      solve_multipliers(-g, lam);
      std::vector<double> &od = c == 0 ? out_dem_x : out_dem_y;
      std::vector<double> bt;
      transpose(lam, bt, [&](std::size_t k, double ct) { od[k] -= ct; });
      // FE forces per unit thickness (N/m), the DEM's for the thickness d (N)
      for (std::size_t n = 0; n < nodes_.size(); ++n)
        if (nodes_[n].local[c] >= 0)
          out_fe[static_cast<std::size_t>(nodes_[n].local[c])] += bt[n] / s_.prm.element_size;
    }
  }

  std::vector<double> Handshake::quadrature_weights() const
  {
    std::vector<double> q(s_.e.size(), 0.0);
    for (const auto &b : band_)
      q[b.k] = b.q;
    return q;
  }

  std::vector<double> Handshake::column_sums() const
  {
    std::vector<double> c(fe_.velocity().locally_owned_size(), 0.0);
    for (const auto &b : band_)
      for (int a = 0; a < 4; ++a)
        for (int comp = 0; comp < 2; ++comp)
          if (nodes_[b.node[a]].local[comp] >= 0)
            c[static_cast<std::size_t>(nodes_[b.node[a]].local[comp])] += b.q * b.phi[a];
    return c;
  }

  double Handshake::residual() const
  {
    std::vector<double> vfe, vdx, vdy;
    constrained_velocities(vfe, vdx, vdy);
    // the scale: the largest constrained FE velocity anywhere in the block (its
    // owned entries, the pads' nodes with their reactions' share)
    const double h = at_half_step ? 0.5 * s_.dt() : 0.0;
    double vmax = 0;
    for (unsigned int i = 0; i < fe_.velocity().locally_owned_size(); ++i)
      vmax = std::max(vmax, std::abs(fe_trial_velocity(i, h)));
    for (double x : vfe)
      vmax = std::max(vmax, std::abs(x));
    vmax = dealii::Utilities::MPI::max(vmax, comm_);
    double gmax = 0, qmax = 0;
    for (const auto &b : band_)
      qmax = std::max(qmax, b.q);
    for (int c = 0; c < 2; ++c)
    {
      Eigen::VectorXd g;
      constraint(vfe, c == 0 ? vdx : vdy, c, g);
      if (constraint_wavelength > 0.0 && !lumped)
      {
        prepare_constraint();
        g = r_ * g;
      }
      gmax = std::max(gmax, g.cwiseAbs().maxCoeff());
    }
    return vmax > 0 ? gmax / (qmax * vmax) : gmax;
  }

  void Handshake::move_pads()
  {
    // velocities that carry each pad over the DEM's drift onto X + u_fe(X) (and
    // its rotation onto theta0 + the FE's rotation), u_fe already at t_{n+1}
    if (pads_.empty())
      return;
    const fem::Vec &u = fe_.displacement();
    gather(pad_nodes_, [&](unsigned int i) { return u.local_element(i); }, pu_);
    auto &gr = s_.groups[static_cast<std::size_t>(pad_group_)];
    const double dt = s_.dt();
    for (std::size_t m = 0; m < pads_.size(); ++m)
    {
      const Pad &pd = pads_[m];
      double ux = 0, uy = 0, rot = 0;
      for (int a = 0; a < 4; ++a)
      {
        const std::size_t nn = 2 * static_cast<std::size_t>(pd.node[a]);
        const double nx = pu_[nn], ny = pu_[nn + 1];
        ux += pd.phi[a] * nx, uy += pd.phi[a] * ny;
        rot += 0.5 * (pd.gx[a] * ny - pd.gy[a] * nx);
      }
      double dx = pd.x0 + ux - s_.e.x[pd.k], dy = pd.y0 + uy - s_.e.y[pd.k];
      s_.box.nearest_image(dx, dy);
      gr.member_vx[m] = dx / dt, gr.member_vy[m] = dy / dt;
      gr.member_omega[m] = (pd.theta0 + rot - s_.e.theta[pd.k]) / dt;
    }
  }

  void Handshake::step()
  {
    kick_pad_reactions();
    fe_.step();
    move_pads();
    s_.step();
    correct_velocities();
  }

  void Handshake::save(dem::CheckpointWriter &w) const
  {
    w.section("coupling::Handshake");
    w(band_.size()), w(pads_.size());
    w(pad_force_), w(pad_fx_), w(pad_fy_), w(pad_work_), w(pad_step_), w(damping_work_), w(fe_dv_);
  }

  void Handshake::load(dem::CheckpointReader &r)
  {
    r.section("coupling::Handshake");
    std::size_t nb = 0, np = 0;
    r(nb), r(np);
    if (nb != band_.size() || np != pads_.size())
      throw std::runtime_error("the checkpoint's overlap band has other elements");
    // fe_dv_ is scratch (zero between steps); older checkpoints hold it per FE entry
    r(pad_force_), r(pad_fx_), r(pad_fy_), r(pad_work_), r(pad_step_), r(damping_work_), r(fe_dv_);
    fe_dv_.assign(2 * nodes_.size(), 0.0);
  }
} // namespace coupling
