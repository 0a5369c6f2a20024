#include "coupling/handshake.h"

#include <deal.II/grid/grid_tools.h>

#include <cmath>
#include <map>
#include <stdexcept>

namespace coupling
{
  std::size_t apply_dem_weights(dem::System &s, const OverlapWeights &w, double row)
  {
    auto &e = s.e;
    std::size_t band = 0;
    for (std::size_t k = 0; k < e.size(); ++k)
    {
      const double wk = w.dem_cell_weight(e.y[k], row);
      if (!(wk > 1e-12))
        throw std::invalid_argument("coupling: a DEM element lies wholly on the FE side of the "
                                    "overlap band (weight 0); the DEM region must end where its "
                                    "weight reaches 0");
      e.weight[k] = wk;
      e.mass[k] *= wk, e.inv_mass[k] = 1.0 / e.mass[k];
      e.inertia[k] *= wk, e.inv_inertia[k] = 1.0 / e.inertia[k];
      if (wk < 1.0)
      {
        e.no_fracture[k] = 1; // the overlap is elastic: no fracture there
        ++band;
      }
    }
    for (std::size_t k = 0; k < s.p.size(); ++k)
      s.p.weight[k] = w.dem_weight(0.5 * (e.y[s.p.i[k]] + e.y[s.p.j[k]]));
    return band;
  }

  Handshake::Handshake(fem::Block &fe, dem::System &s, const OverlapWeights &w)
      : fe_(fe)
      , s_(s)
      , w_(w)
  {
    if (dealii::Utilities::MPI::n_mpi_processes(fe.communicator()) != 1)
      throw std::invalid_argument("coupling::Handshake: the coupled model runs on one MPI rank "
                                  "for now (the DEM is not distributed)");
    const auto &dof = fe.dof_handler();
    const auto &fel = dof.get_fe();
    const auto &part = *fe.velocity().get_partitioner();
    double lx = s.box.lx;
    std::map<unsigned int, int> node_of; // master x entry -> node
    std::vector<dealii::types::global_dof_index> g(fel.dofs_per_cell);
    for (std::size_t k = 0; k < s.e.size(); ++k)
    {
      if (!(s.e.weight[k] < 1.0))
        continue;
      double x = s.e.x[k], y = s.e.y[k];
      if (s.box.periodic_x && lx > 0)
        x -= lx * std::floor(x / lx);
      const auto found = dealii::GridTools::find_active_cell_around_point(
          fe.mapping(), dof, dealii::Point<2>(x, y));
      if (found.first.state() != dealii::IteratorState::valid)
        throw std::invalid_argument("coupling::Handshake: a DEM element of the overlap band lies "
                                    "outside the FE block");
      const auto cell = found.first;
      cell->get_dof_indices(g);
      BandElement b;
      b.k = k;
      b.q = s.e.volume0[k];
      int nn = 0;
      for (unsigned int i = 0; i < fel.dofs_per_cell; ++i)
      {
        const auto ci = fel.system_to_component_index(i);
        if (ci.first != 0)
          continue;
        unsigned int iy = 0;
        for (unsigned int j = 0; j < fel.dofs_per_cell; ++j)
          if (fel.system_to_component_index(j) == std::make_pair(1u, ci.second))
            iy = j;
        const unsigned int lx_e = fe.master_of(part.global_to_local(g[i]));
        const unsigned int ly_e = fe.master_of(part.global_to_local(g[iy]));
        auto it = node_of.find(lx_e);
        if (it == node_of.end())
        {
          // FE masses are per unit thickness, the DEM's for the thickness d
          const double m = fe.lumped_mass().local_element(lx_e) * s.prm.element_size;
          if (!(m > 0))
            throw std::logic_error("coupling::Handshake: an overlap FE node without mass");
          if (fe.is_prescribed(lx_e) || fe.is_prescribed(ly_e))
            throw std::invalid_argument("coupling::Handshake: a prescribed FE node lies in the "
                                        "overlap band");
          it = node_of.emplace(lx_e, static_cast<int>(nodes_.size())).first;
          nodes_.push_back(Node{{lx_e, ly_e}, 1.0 / m});
        }
        b.node[nn] = it->second;
        b.phi[nn] = fel.shape_value(i, found.second);
        ++nn;
      }
      band_.push_back(b);
    }
    if (band_.empty())
      throw std::invalid_argument("coupling::Handshake: no DEM element in the overlap band");
    // A = B M_fe^-1 B^T + C M_dem^-1 C^T
    const int n = static_cast<int>(nodes_.size());
    std::vector<Eigen::Triplet<double>> tb, tc;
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
    solver_ = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(a_);
    if (solver_->info() != Eigen::Success)
      throw std::runtime_error("coupling::Handshake: the multiplier matrix is singular (an "
                               "overlap FE node without DEM elements near it?)");
  }

  void Handshake::constraint(const std::vector<double> &vfe, const std::vector<double> &vdem,
                             int c, Eigen::VectorXd &g) const
  {
    g.setZero(static_cast<int>(nodes_.size()));
    for (const auto &b : band_)
    {
      double vf = 0;
      for (int a = 0; a < 4; ++a)
        vf += b.phi[a] * vfe[nodes_[b.node[a]].dof[c]];
      const double mis = b.q * (vf - vdem[b.k]);
      for (int a = 0; a < 4; ++a)
        g[b.node[a]] += b.phi[a] * mis;
    }
  }

  double Handshake::correct_velocities()
  {
    fem::Vec &v = fe_.velocity();
    const unsigned int nl = v.locally_owned_size();
    std::vector<double> vfe(nl);
    for (unsigned int i = 0; i < nl; ++i)
      vfe[i] = v.local_element(i);
    double gmax = 0;
    for (int c = 0; c < 2; ++c)
    {
      std::vector<double> &vd = c == 0 ? s_.e.vx : s_.e.vy;
      Eigen::VectorXd g;
      constraint(vfe, vd, c, g);
      gmax = std::max(gmax, g.cwiseAbs().maxCoeff());
      const Eigen::VectorXd lam = solver_->solve(-g);
      // B^T l onto the FE nodes, C^T l onto the DEM elements
      std::vector<double> bt(nodes_.size(), 0.0);
      for (const auto &b : band_)
      {
        double pl = 0;
        for (int a = 0; a < 4; ++a)
          pl += b.phi[a] * lam[b.node[a]];
        for (int a = 0; a < 4; ++a)
          bt[b.node[a]] += b.q * b.phi[a] * pl;
        vd[b.k] -= s_.e.inv_mass[b.k] * b.q * pl;
      }
      for (std::size_t n = 0; n < nodes_.size(); ++n)
        v.local_element(nodes_[n].dof[c]) += nodes_[n].inv_mass * bt[n];
    }
    fe_.velocity_changed();
    return gmax;
  }

  void Handshake::constraint_forces(std::vector<double> &out_fe, std::vector<double> &out_dem_x,
                                    std::vector<double> &out_dem_y) const
  {
    const fem::Vec &f = fe_.net_force();
    const fem::Vec &m = fe_.lumped_mass();
    const unsigned int nl = f.locally_owned_size();
    std::vector<double> afe(nl, 0.0);
    for (unsigned int i = 0; i < nl; ++i)
      afe[i] = m.local_element(i) > 0 ? f.local_element(i) / m.local_element(i) : 0.0;
    out_fe.assign(nl, 0.0);
    out_dem_x.assign(s_.e.size(), 0.0);
    out_dem_y.assign(s_.e.size(), 0.0);
    for (int c = 0; c < 2; ++c)
    {
      const std::vector<double> &fd = c == 0 ? s_.e.fx : s_.e.fy;
      std::vector<double> ad(s_.e.size());
      for (std::size_t k = 0; k < ad.size(); ++k)
        ad[k] = fd[k] * s_.e.inv_mass[k];
      Eigen::VectorXd g;
      constraint(afe, ad, c, g);
      const Eigen::VectorXd lam = solver_->solve(-g);
      std::vector<double> &od = c == 0 ? out_dem_x : out_dem_y;
      for (const auto &b : band_)
      {
        double pl = 0;
        for (int a = 0; a < 4; ++a)
          pl += b.phi[a] * lam[b.node[a]];
        // FE forces per unit thickness (N/m), the DEM's for the thickness d (N)
        for (int a = 0; a < 4; ++a)
          out_fe[nodes_[b.node[a]].dof[c]] += b.q * b.phi[a] * pl / s_.prm.element_size;
        od[b.k] -= b.q * pl;
      }
    }
  }

  double Handshake::residual() const
  {
    const fem::Vec &v = fe_.velocity();
    const unsigned int nl = v.locally_owned_size();
    std::vector<double> vfe(nl);
    double vmax = 0;
    for (unsigned int i = 0; i < nl; ++i)
      vfe[i] = v.local_element(i), vmax = std::max(vmax, std::abs(vfe[i]));
    double gmax = 0, qmax = 0;
    for (const auto &b : band_)
      qmax = std::max(qmax, b.q);
    for (int c = 0; c < 2; ++c)
    {
      Eigen::VectorXd g;
      constraint(vfe, c == 0 ? s_.e.vx : s_.e.vy, c, g);
      gmax = std::max(gmax, g.cwiseAbs().maxCoeff());
    }
    return vmax > 0 ? gmax / (qmax * vmax) : gmax;
  }

  void Handshake::step()
  {
    fe_.step();
    s_.step();
    correct_velocities();
  }
} // namespace coupling
