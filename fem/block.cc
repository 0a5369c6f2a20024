#include "fem/block.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
#include <deal.II/distributed/cell_data_transfer.h>
#include <deal.II/distributed/cell_data_transfer.templates.h> // instantiated here for the packed history
#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/numerics/data_out.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fem
{
  namespace
  {
    dem::Material elastic_copy(dem::Material m)
    {
      m.plasticity = false;
      return m;
    }

    std::string num(double x)
    {
      std::ostringstream os;
      os.precision(6);
      os << x;
      return os.str();
    }

    /// Row heights from the fine face outwards: uniform_rows (at least one) rows
    /// of the face height, then face r, face r^2, ... capped
    /// at max; the last (coarsest) row absorbs the remainder so that they sum to H
    /// (it ends between 0.5 and 1.5 of its neighbour).
    std::vector<double> graded_rows(const MeshParameters &mp)
    {
      std::vector<double> hs;
      const double H = mp.height;
      const double h0 = mp.face_height > 0 ? mp.face_height : mp.face_size;
      if (mp.fine_face == FineFace::none || (mp.growth_ratio == 1.0 && mp.uniform_rows == 0))
      {
        const unsigned int n = std::max(1u, static_cast<unsigned int>(std::lround(H / h0)));
        return std::vector<double>(n, H / n);
      }
      double sum = 0, h = h0;
      unsigned int n = 0;
      while (sum < H * (1 - 1e-12))
      {
        hs.push_back(std::min(h, mp.max_size));
        sum += hs.back();
        if (++n >= mp.uniform_rows)
          h *= mp.growth_ratio;
      }
      const double excess = sum - H;
      if (hs.size() > 1 && hs.back() - excess < 0.5 * hs[hs.size() - 2])
      {
        const double last = hs.back();
        hs.pop_back();
        hs.back() += last - excess;
      }
      else
        hs.back() -= excess;
      return hs;
    }
  } // namespace

  Block::Block(MPI_Comm comm, const dem::Material &mat, const FEMParameters &fp,
               const MeshParameters &mp)
      : comm_(comm)
      , mat_(mat)
      , fp_(fp)
      , mp_(mp)
      , j2_(mat, fp.plane_state)
      , j2_elastic_(elastic_copy(mat), fp.plane_state)
      , tria_(comm)
      , fe_(FE_Q<2>(1), 2)
      , mapping_(1)
  {
    if (!(mp.length > 0) || !(mp.height > 0))
      throw std::invalid_argument("FEM mesh: Length and Height must be > 0 (got " +
                                  num(mp.length) + ", " + num(mp.height) + ")");
    if (!(mp.face_size > 0) || mp.face_size > mp.height)
      throw std::invalid_argument("FEM mesh: Face cell size must be > 0 and <= the height (got " +
                                  num(mp.face_size) + " m)");
    if (!(mp.growth_ratio >= 1.0))
      throw std::invalid_argument("FEM mesh: Growth ratio must be >= 1 (got " +
                                  num(mp.growth_ratio) + ")");
    if (!(mp.max_size >= mp.face_size))
      throw std::invalid_argument("FEM mesh: Max cell size must be >= Face cell size (got " +
                                  num(mp.max_size) + " < " + num(mp.face_size) + ")");
    if (!(mp.distortion >= 0 && mp.distortion < 0.3))
      throw std::invalid_argument("FEM mesh: distortion must lie in [0, 0.3)");
    if (!(fp.time_step_factor > 0 && fp.time_step_factor <= 1.0))
      throw std::invalid_argument("FEM/Time step factor must lie in (0, 1] (got " +
                                  num(fp.time_step_factor) + ")");
    if (!(fp.time_step >= 0) || !(fp.mass_damping >= 0) || !(fp.stiffness_damping >= 0))
      throw std::invalid_argument("FEM/Time step and the damping coefficients must be >= 0");
    bbar_ = fp.bbar && fp.plane_state == dem::PlaneState::plane_strain;
    for (unsigned int i = 0; i < 8; ++i)
      comp_[i] = fe_.system_to_component_index(i).first;
    make_mesh();
    dof_.reinit(tria_);
    setup_dofs();
    compute_cells();
  }

  void Block::make_mesh()
  {
    heights_ = graded_rows(mp_);
    std::vector<double> ys = heights_;
    if (mp_.fine_face == FineFace::top)
      std::reverse(ys.begin(), ys.end()); // steps are listed from the bottom up
    const unsigned int nx =
        std::max(2u, static_cast<unsigned int>(std::lround(mp_.length / mp_.face_size)));
    const std::vector<double> xs(nx, mp_.length / nx);
    GridGenerator::subdivided_hyper_rectangle(tria_, {xs, ys}, Point<2>(0, mp_.y0),
                                              Point<2>(mp_.length, mp_.y0 + mp_.height), true);
    if (mp_.distortion > 0)
    {
      // a deterministic pseudo-random shift of the interior vertices (the same on
      // every rank: a hash of the grid indices), on the coarse mesh
      std::vector<double> yv(1, mp_.y0);
      for (double h : ys)
        yv.push_back(yv.back() + h);
      const double hx = mp_.length / nx;
      const double hmin = std::min(hx, *std::min_element(ys.begin(), ys.end()));
      const double a = mp_.distortion * hmin, L = mp_.length, y1 = mp_.y0 + mp_.height;
      GridTools::transform(
          [&](const Point<2> &p)
          {
            const double tol = 1e-9 * hmin;
            if (p[0] < tol || p[0] > L - tol || p[1] < mp_.y0 + tol || p[1] > y1 - tol)
              return p;
            const long i = std::lround(p[0] / hx);
            const long j = std::lower_bound(yv.begin(), yv.end(), p[1] - tol) - yv.begin();
            unsigned long h = 2166136261ul ^ static_cast<unsigned long>(i * 73856093l) ^
                              static_cast<unsigned long>(j * 19349663l);
            h = h * 6364136223846793005ul + 1442695040888963407ul;
            const double r1 = ((h >> 11) & 0xffff) / 65535.0 * 2 - 1;
            const double r2 = ((h >> 33) & 0xffff) / 65535.0 * 2 - 1;
            return Point<2>(p[0] + a * r1, p[1] + a * r2);
          },
          tria_);
    }
    if (mp_.periodic)
    {
      std::vector<GridTools::PeriodicFacePair<
          typename parallel::distributed::Triangulation<2>::cell_iterator>>
          pairs;
      GridTools::collect_periodic_faces(tria_, left, right, 0, pairs);
      tria_.add_periodicity(pairs);
    }
    double hmin = 1e300;
    for (const auto &cell : tria_.active_cell_iterators())
      if (cell->is_locally_owned())
        hmin = std::min(hmin, cell->minimum_vertex_distance());
    hmin = Utilities::MPI::min(hmin, comm_);
    // Critical step of lumped Q1: 2 / w_max = h_min / c_p on rectangular cells
    // (power iteration in FemStability: ratio 1.000); at exactly that step the
    // energy grew 150-300x in 5000 steps, so the bound keeps a 10 % margin.
    dt_bound_ = 0.9 * hmin / std::sqrt(j2_.p_wave_modulus() / mat_.density);
    if (fp_.stiffness_damping > 0)
    {
      // central differences with damping: dt <= 2/w (sqrt(1 + z^2) - z), z = beta w / 2,
      // at the highest frequency w ~ 2 / dt_bound
      const double w = 2.0 / dt_bound_, z = 0.5 * fp_.stiffness_damping * w;
      dt_bound_ *= std::sqrt(1 + z * z) - z;
    }
  }

  void Block::setup_dofs()
  {
    bdof_cache_.clear();
    dof_.distribute_dofs(fe_);
    const IndexSet &owned = dof_.locally_owned_dofs();
    IndexSet relevant;
    DoFTools::extract_locally_relevant_dofs(dof_, relevant);
    constraints_.clear();
    constraints_.reinit(relevant);
    DoFTools::make_hanging_node_constraints(dof_, constraints_);
    if (mp_.periodic)
      DoFTools::make_periodicity_constraints(dof_, left, right, 0, constraints_);
    constraints_.close();
    for (Vec *v : {&u_, &v_, &force_, &mass_, &inv_mass_, &fext_, &work_force_, &u_old_, &damp_force_})
      v->reinit(owned, relevant, comm_);
    const auto &part = *u_.get_partitioner();
    slaves_.clear();
    for (const auto &line : constraints_.get_lines())
    {
      if (line.entries.size() != 1 || std::abs(line.entries[0].second - 1.0) > 1e-14 ||
          line.inhomogeneity != 0.0)
        throw std::logic_error("fem::Block: only identity (periodic) constraints are expected");
      const auto m = line.entries[0].first;
      if (relevant.is_element(line.index) && relevant.is_element(m))
        slaves_.emplace_back(part.global_to_local(line.index), part.global_to_local(m));
    }
    prescribed_.assign(u_.locally_owned_size() + part.n_ghost_indices(), 0);
  }

  void Block::compute_cells()
  {
    const QGauss<2> q(2);
    FEValues<2> fv(mapping_, fe_, q, update_gradients | update_JxW_values | update_quadrature_points);
    const auto &part = *u_.get_partitioner();
    std::vector<types::global_dof_index> g(8);
    cells_.clear();
    for (const auto &cell : dof_.active_cell_iterators())
    {
      if (!cell->is_locally_owned())
        continue;
      fv.reinit(cell);
      cell->get_dof_indices(g);
      CellData c;
      c.volume = 0;
      for (unsigned int i = 0; i < 8; ++i)
        c.dofs[i] = part.global_to_local(g[i]), c.bbar[i] = 0;
      for (unsigned int k = 0; k < 4; ++k)
      {
        c.jxw[k] = fv.JxW(k);
        c.qp[k] = fv.quadrature_point(k);
        c.wq[k] = weight_ ? weight_(c.qp[k]) : 1.0;
        if (!(c.wq[k] >= 0.0 && c.wq[k] <= 1.0))
          throw std::invalid_argument("fem::Block: the handshake weight must lie in [0, 1]");
        c.volume += c.jxw[k];
        for (unsigned int i = 0; i < 8; ++i)
        {
          const Tensor<1, 2> gr = fv.shape_grad(i, k);
          c.grad[k][i][0] = gr[0], c.grad[k][i][1] = gr[1];
          c.bbar[i] += gr[comp_[i]] * c.jxw[k];
        }
      }
      for (unsigned int i = 0; i < 8; ++i)
        c.bbar[i] /= c.volume;
      c.center = cell->center();
      c.active_index = cell->active_cell_index();
      cells_.push_back(c);
    }
    state_.assign(4 * cells_.size(), PointState());
    stress_.assign(4 * cells_.size(), {{0, 0, 0, 0}});
    strain_.assign(4 * cells_.size(), {{0, 0, 0}});
  }

  void Block::condense(Vec &v) const
  {
    for (const auto &[s, m] : slaves_)
    {
      v.local_element(m) += v.local_element(s);
      v.local_element(s) = 0;
    }
  }

  void Block::copy_to_slaves(Vec &v) const
  {
    for (const auto &[s, m] : slaves_)
      v.local_element(s) = v.local_element(m);
  }

  std::vector<unsigned int> Block::boundary_dofs(types::boundary_id b, int component) const
  {
    std::set<unsigned int> out;
    const auto &part = *u_.get_partitioner();
    std::set<unsigned int> slave_set;
    for (const auto &sm : slaves_)
      slave_set.insert(sm.first);
    for (const auto &cell : dof_.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == b)
            for (unsigned int v = 0; v < 2; ++v)
              for (unsigned int c = 0; c < 2; ++c)
              {
                if (component >= 0 && static_cast<unsigned int>(component) != c)
                  continue;
                const auto gi = cell->face(f)->vertex_dof_index(v, c);
                if (!part.in_local_range(gi))
                  continue;
                const unsigned int li = part.global_to_local(gi);
                if (!slave_set.count(li))
                  out.insert(li);
              }
    return {out.begin(), out.end()};
  }

  void Block::prescribe_velocity(types::boundary_id b, unsigned int component,
                                 std::function<double(double)> v)
  {
    if (initialized_)
      throw std::logic_error("fem::Block: boundary conditions must come before initialize()");
    VelocityBC bc{b, component, boundary_dofs(b, static_cast<int>(component)), std::move(v)};
    for (unsigned int i : bc.dofs)
      prescribed_[i] = 1;
    vbcs_.push_back(std::move(bc));
  }

  void Block::assemble_boundary(types::boundary_id b,
                                const std::function<Tensor<1, 2>(const Point<2> &, const Tensor<1, 2> &)> &traction,
                                Vec &out) const
  {
    const QGauss<1> q(2);
    FEFaceValues<2> fv(mapping_, fe_, q,
                       update_values | update_normal_vectors | update_JxW_values |
                           update_quadrature_points);
    out = 0;
    const auto &part = *u_.get_partitioner();
    std::vector<types::global_dof_index> g(8);
    for (const auto &cell : dof_.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == b)
          {
            fv.reinit(cell, f);
            cell->get_dof_indices(g);
            for (unsigned int k = 0; k < q.size(); ++k)
            {
              const Tensor<1, 2> t = traction(fv.quadrature_point(k), fv.normal_vector(k));
              for (unsigned int i = 0; i < 8; ++i)
                out.local_element(part.global_to_local(g[i])) +=
                    t[comp_[i]] * fv.shape_value(i, k) * fv.JxW(k);
            }
          }
    condense(out);
    out.compress(VectorOperation::add);
  }

  void Block::apply_traction(types::boundary_id b, const Tensor<1, 2> &t0,
                             std::function<double(double)> scale)
  {
    Load l;
    l.boundary = b;
    l.traction = [t0](const Point<2> &, const Tensor<1, 2> &) { return t0; };
    l.f.reinit(u_);
    assemble_boundary(b, l.traction, l.f);
    l.scale = std::move(scale);
    loads_.push_back(std::move(l));
  }

  void Block::apply_traction_field(
      types::boundary_id b,
      std::function<Tensor<1, 2>(const Point<2> &, const Tensor<1, 2> &)> traction,
      std::function<double(double)> scale)
  {
    Load l;
    l.boundary = b;
    l.traction = std::move(traction);
    l.f.reinit(u_);
    assemble_boundary(b, l.traction, l.f);
    l.scale = std::move(scale);
    loads_.push_back(std::move(l));
  }

  void Block::apply_pressure(types::boundary_id b, std::function<double(double)> p)
  {
    Load l;
    l.boundary = b;
    l.traction = [](const Point<2> &, const Tensor<1, 2> &n) { return -n; };
    l.f.reinit(u_);
    assemble_boundary(b, l.traction, l.f);
    l.scale = std::move(p);
    loads_.push_back(std::move(l));
  }

  void Block::set_initial(const std::function<Tensor<1, 2>(const Point<2> &)> &u0,
                          const std::function<Tensor<1, 2>(const Point<2> &)> &v0)
  {
    u0_ = u0, v0_ = v0;
  }

  void Block::external_force(double t, Vec &out) const
  {
    out = 0;
    for (const auto &l : loads_)
      out.add(l.scale(t), l.f);
  }

  void Block::internal_force(const Vec &u, Vec &out, bool commit, bool elastic_only)
  {
    out = 0; // owned and ghost entries
    const J2Material &mat = elastic_only ? j2_elastic_ : j2_;
    const PointState zero;
    double wp = 0;
    for (std::size_t ci = 0; ci < cells_.size(); ++ci)
    {
      const CellData &c = cells_[ci];
      double ue[8];
      for (unsigned int i = 0; i < 8; ++i)
        ue[i] = u.local_element(c.dofs[i]);
      double h[4][2][2], th[4], thbar = 0;
      for (unsigned int k = 0; k < 4; ++k)
      {
        h[k][0][0] = h[k][0][1] = h[k][1][0] = h[k][1][1] = 0;
        for (unsigned int i = 0; i < 8; ++i)
        {
          h[k][comp_[i]][0] += ue[i] * c.grad[k][i][0];
          h[k][comp_[i]][1] += ue[i] * c.grad[k][i][1];
        }
        th[k] = h[k][0][0] + h[k][1][1];
        thbar += th[k] * c.jxw[k];
      }
      thbar /= c.volume;
      double fe[8] = {0, 0, 0, 0, 0, 0, 0, 0};
      for (unsigned int k = 0; k < 4; ++k)
      {
        const double corr = bbar_ ? 0.5 * (thbar - th[k]) : 0.0;
        const double e[3] = {h[k][0][0] + corr, h[k][1][1] + corr,
                             0.5 * (h[k][0][1] + h[k][1][0])};
        double s[4], dwp = 0;
        const std::size_t qi = 4 * ci + k;
        if (elastic_only)
        {
          PointState tmp;
          mat.update(e, zero, tmp, s, dwp);
        }
        else
        {
          PointState now;
          mat.update(e, state_[qi], now, s, dwp);
          if (commit)
          {
            state_[qi] = now;
            wp += dwp * c.jxw[k] * c.wq[k];
          }
        }
        if (commit)
        {
          for (int a = 0; a < 4; ++a)
            stress_[qi][a] = s[a];
          strain_[qi] = {{e[0], e[1], e[2]}};
        }
        const double sig[2][2] = {{s[0], s[3]}, {s[3], s[1]}};
        const double sm = 0.5 * (s[0] + s[1]);
        for (unsigned int i = 0; i < 8; ++i)
        {
          const unsigned int a = comp_[i];
          double fi = sig[a][0] * c.grad[k][i][0] + sig[a][1] * c.grad[k][i][1];
          if (bbar_)
            fi += sm * (c.bbar[i] - c.grad[k][i][a]);
          fe[i] += fi * c.jxw[k] * c.wq[k];
        }
      }
      for (unsigned int i = 0; i < 8; ++i)
        out.local_element(c.dofs[i]) -= fe[i];
    }
    if (commit)
      plastic_ += wp;
    condense(out);
    out.compress(VectorOperation::add);
  }

  void Block::assemble_mass()
  {
    // lumped mass: Gauss-Lobatto points at the vertices make it diagonal. With a
    // handshake weight: the row sum of the weighted consistent mass, int rho w N_i
    // (Gauss 2x2), positive also at nodes where w = 0.
    const bool weighted = static_cast<bool>(weight_);
    const QGaussLobatto<2> ql(2);
    const QGauss<2> qg(2);
    const Quadrature<2> &q = weighted ? static_cast<const Quadrature<2> &>(qg) : ql;
    FEValues<2> fv(mapping_, fe_, q, update_values | update_JxW_values | update_quadrature_points);
    mass_ = 0;
    const auto &part = *u_.get_partitioner();
    std::vector<types::global_dof_index> g(8);
    for (const auto &cell : dof_.active_cell_iterators())
      if (cell->is_locally_owned())
      {
        fv.reinit(cell);
        cell->get_dof_indices(g);
        for (unsigned int i = 0; i < 8; ++i)
          for (unsigned int k = 0; k < q.size(); ++k)
            mass_.local_element(part.global_to_local(g[i])) +=
                weighted ? mat_.density * weight_(fv.quadrature_point(k)) * fv.shape_value(i, k) *
                               fv.JxW(k)
                         : mat_.density * fv.shape_value(i, k) * fv.shape_value(i, k) * fv.JxW(k);
      }
    condense(mass_);
    mass_.compress(VectorOperation::add);
    for (unsigned int i = 0; i < mass_.locally_owned_size(); ++i)
      inv_mass_.local_element(i) = mass_.local_element(i) > 0 ? 1.0 / mass_.local_element(i) : 0;
  }

  void Block::set_weight(std::function<double(const Point<2> &)> w)
  {
    if (initialized_)
      throw std::logic_error("fem::Block::set_weight() must come before initialize()");
    weight_ = std::move(w);
    compute_cells();
  }

  void Block::velocity_changed()
  {
    v_.update_ghost_values();
    copy_to_slaves(v_);
  }

  void Block::collect_prescribed()
  {
    std::fill(prescribed_.begin(), prescribed_.end(), 0);
    for (auto &bc : vbcs_)
    {
      bc.dofs = boundary_dofs(bc.boundary, static_cast<int>(bc.component));
      for (unsigned int i : bc.dofs)
        prescribed_[i] = 1;
    }
  }

  void Block::repartition(const std::function<unsigned int(const Point<2> &)> &weight)
  {
    if (!initialized_)
      throw std::logic_error("fem::Block::repartition() before initialize()");
    // 1. history per cell, indexed by active cell index
    constexpr unsigned int per_q = 13; // ep[4], alpha, ezz, stress[4], strain[3]
    using Packed = std::array<double, 4 * per_q>;
    std::vector<Packed> packed(tria_.n_active_cells());
    for (std::size_t ci = 0; ci < cells_.size(); ++ci)
    {
      Packed &p = packed[cells_[ci].active_index];
      for (unsigned int k = 0; k < 4; ++k)
      {
        const std::size_t qi = 4 * ci + k;
        double *d = p.data() + per_q * k;
        for (int j = 0; j < 4; ++j)
          d[j] = state_[qi].ep[j], d[6 + j] = stress_[qi][j];
        d[4] = state_[qi].alpha, d[5] = state_[qi].ezz;
        for (int j = 0; j < 3; ++j)
          d[10 + j] = strain_[qi][j];
      }
    }
    // 2. nodal vectors: the condensed ones (forces) get their master's value on
    //    the slave too, since the new partition may pick the other side as master
    for (Vec *v : {&force_, &work_force_})
    {
      v->update_ghost_values();
      copy_to_slaves(*v);
    }
    u_.update_ghost_values();
    v_.update_ghost_values();
    parallel::distributed::CellDataTransfer<2, 2, std::vector<Packed>> cdt(tria_);
    cdt.prepare_for_coarsening_and_refinement(packed);
    parallel::distributed::SolutionTransfer<2, Vec> st(dof_);
    st.prepare_for_coarsening_and_refinement(
        std::vector<const Vec *>{&u_, &v_, &force_, &work_force_});
    auto conn = tria_.signals.weight.connect(
        [&](const typename Triangulation<2>::cell_iterator &cell,
            const typename Triangulation<2>::CellStatus) { return weight(cell->center()); });
    tria_.repartition();
    conn.disconnect();

    // 3. the new partition: dofs, constraints, cells, mass, boundary data
    setup_dofs();
    compute_cells();
    Vec nu, nv, nf, nw;
    for (Vec *v : {&nu, &nv, &nf, &nw})
      v->reinit(u_);
    std::vector<Vec *> out{&nu, &nv, &nf, &nw};
    st.interpolate(out);
    std::vector<Packed> unpacked(tria_.n_active_cells());
    cdt.unpack(unpacked);
    for (std::size_t ci = 0; ci < cells_.size(); ++ci)
    {
      const Packed &p = unpacked[cells_[ci].active_index];
      for (unsigned int k = 0; k < 4; ++k)
      {
        const std::size_t qi = 4 * ci + k;
        const double *d = p.data() + per_q * k;
        for (int j = 0; j < 4; ++j)
          state_[qi].ep[j] = d[j], stress_[qi][j] = d[6 + j];
        state_[qi].alpha = d[4], state_[qi].ezz = d[5];
        for (int j = 0; j < 3; ++j)
          strain_[qi][j] = d[10 + j];
      }
    }
    const unsigned int n = u_.locally_owned_size();
    for (unsigned int i = 0; i < n; ++i)
    {
      u_.local_element(i) = nu.local_element(i), v_.local_element(i) = nv.local_element(i);
      force_.local_element(i) = nf.local_element(i), work_force_.local_element(i) = nw.local_element(i);
    }
    for (const auto &[sl, m] : slaves_)
      if (sl < n)
        force_.local_element(sl) = 0, work_force_.local_element(sl) = 0;
    u_.update_ghost_values();
    v_.update_ghost_values();
    copy_to_slaves(u_);
    copy_to_slaves(v_);
    assemble_mass();
    collect_prescribed();
    for (auto &l : loads_)
    {
      l.f.reinit(u_);
      assemble_boundary(l.boundary, l.traction, l.f);
    }
    external_force(time_, fext_);
    // 4. the energy accumulators are sums over ranks: keep them on rank 0
    const double acc[3] = {Utilities::MPI::sum(plastic_, comm_), Utilities::MPI::sum(damping_, comm_),
                           Utilities::MPI::sum(external_, comm_)};
    const bool root = Utilities::MPI::this_mpi_process(comm_) == 0;
    plastic_ = root ? acc[0] : 0, damping_ = root ? acc[1] : 0, external_ = root ? acc[2] : 0;
  }

  void Block::initialize()
  {
    if (initialized_)
      throw std::logic_error("fem::Block::initialize() called twice");
    assemble_mass();
    if (fp_.time_step > 0)
    {
      if (fp_.time_step > dt_bound_)
        throw std::invalid_argument("FEM/Time step = " + num(fp_.time_step) +
                                    " s is above the stability bound " + num(dt_bound_) +
                                    " s (0.9 x smallest cell / P-wave speed, less with stiffness damping); "
                                    "use at most that");
      dt_ = fp_.time_step;
    }
    else
      dt_ = fp_.time_step_factor * dt_bound_;
    // initial fields at the nodes (Q1: local dof i sits at vertex i's node)
    if (u0_ || v0_)
    {
      const auto &part = *u_.get_partitioner();
      std::vector<types::global_dof_index> g(8);
      for (const auto &cell : dof_.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          cell->get_dof_indices(g);
          for (unsigned int i = 0; i < 8; ++i)
          {
            const unsigned int node = fe_.system_to_component_index(i).second;
            const Point<2> p = cell->vertex(node);
            const unsigned int li = part.global_to_local(g[i]);
            if (u0_)
              u_.local_element(li) = u0_(p)[comp_[i]];
            if (v0_)
              v_.local_element(li) = v0_(p)[comp_[i]];
          }
        }
    }
    for (const auto &bc : vbcs_)
      for (unsigned int i : bc.dofs)
        v_.local_element(i) = bc.v(0.0);
    u_.update_ghost_values();
    v_.update_ghost_values();
    copy_to_slaves(u_);
    copy_to_slaves(v_);
    internal_force(u_, force_, true, false);
    plastic_ = 0; // an initial field is not plastic work
    external_force(0.0, fext_);
    force_ += fext_;
    initialized_ = true;
    // force at t = 0 for the work integral (reactions from the prescribed velocity)
    const unsigned int n = force_.locally_owned_size();
    for (unsigned int i = 0; i < n; ++i)
      work_force_.local_element(i) = fext_.local_element(i);
    for (const auto &bc : vbcs_)
      for (unsigned int i : bc.dofs)
      {
        const double a = (bc.v(0.5 * dt_) - bc.v(0.0)) / (0.5 * dt_);
        work_force_.local_element(i) =
            fext_.local_element(i) + mass_.local_element(i) * a - force_.local_element(i);
      }
  }

  void Block::step()
  {
    if (!initialized_)
      throw std::logic_error("fem::Block::step() before initialize()");
    const double t = time_, th = t + 0.5 * dt_, t1 = t + dt_, al = fp_.mass_damping;
    const unsigned int n = u_.locally_owned_size();
    double damp = 0;
    for (unsigned int i = 0; i < n; ++i)
    {
      double &v = v_.local_element(i);
      v += 0.5 * dt_ * (force_.local_element(i) * inv_mass_.local_element(i) - al * v);
    }
    for (const auto &bc : vbcs_)
    {
      const double vb = bc.v(th);
      for (unsigned int i : bc.dofs)
        v_.local_element(i) = vb;
    }
    for (unsigned int i = 0; i < n; ++i)
    {
      u_old_.local_element(i) = u_.local_element(i);
      u_.local_element(i) += dt_ * v_.local_element(i);
      if (al > 0)
        damp += al * mass_.local_element(i) * v_.local_element(i) * v_.local_element(i) * dt_;
    }
    u_.update_ghost_values();
    copy_to_slaves(u_);
    internal_force(u_, force_, true, false);
    external_force(t1, fext_);
    force_ += fext_;
    if (fp_.stiffness_damping > 0)
    {
      // -beta K v at the half step (lagged by half a step: explicit)
      v_.update_ghost_values();
      copy_to_slaves(v_);
      internal_force(v_, damp_force_, false, true);
      const double b = fp_.stiffness_damping;
      for (unsigned int i = 0; i < n; ++i)
      {
        const double fd = b * damp_force_.local_element(i);
        force_.local_element(i) += fd;
        damp -= fd * v_.local_element(i) * dt_;
      }
    }
    const double c2 = 1.0 / (1.0 + 0.5 * dt_ * al);
    for (unsigned int i = 0; i < n; ++i)
    {
      double &v = v_.local_element(i);
      v = (v + 0.5 * dt_ * force_.local_element(i) * inv_mass_.local_element(i)) * c2;
    }
    // work of the loads and of the reactions at prescribed dofs (trapezoid)
    double w = 0;
    for (unsigned int i = 0; i < n; ++i)
    {
      const double f1 = fext_.local_element(i);
      w += 0.5 * (work_force_.local_element(i) + (prescribed_[i] ? 0.0 : f1)) *
           (u_.local_element(i) - u_old_.local_element(i));
      if (!prescribed_[i])
        work_force_.local_element(i) = f1;
    }
    for (const auto &bc : vbcs_)
    {
      const double vb = bc.v(t1), a = (bc.v(t1 + 0.5 * dt_) - bc.v(th)) / dt_;
      for (unsigned int i : bc.dofs)
      {
        v_.local_element(i) = vb;
        // the force that keeps the prescribed velocity: m a - (f_ext - f_int) + alpha m v
        const double r = fext_.local_element(i) + mass_.local_element(i) * (a + al * vb) -
                         force_.local_element(i);
        w += 0.5 * r * (u_.local_element(i) - u_old_.local_element(i));
        work_force_.local_element(i) = r;
      }
    }
    external_ += w;
    damping_ += damp;
    v_.update_ghost_values();
    copy_to_slaves(v_);
    time_ = t1;
    ++steps_;
  }

  unsigned int Block::static_preload(double tolerance)
  {
    if (!initialized_)
      throw std::logic_error("fem::Block::static_preload() before initialize()");
    const IndexSet &owned = dof_.locally_owned_dofs();
    IndexSet relevant;
    DoFTools::extract_locally_relevant_dofs(dof_, relevant);
    const auto &part = *u_.get_partitioner();
    // constraints of the increment: periodic, and zero at the prescribed components
    AffineConstraints<double> sc;
    sc.reinit(relevant);
    sc.merge(constraints_);
    for (unsigned int i = 0; i < prescribed_.size(); ++i)
      if (prescribed_[i])
      {
        const auto gi = part.local_to_global(i);
        if (!sc.is_constrained(gi))
          sc.add_line(gi);
      }
    // prescribed dofs are owned: other ranks that see them as ghosts must know too
    {
      std::vector<types::global_dof_index> mine;
      for (unsigned int i = 0; i < prescribed_.size(); ++i)
        if (prescribed_[i])
          mine.push_back(part.local_to_global(i));
      const auto all = Utilities::MPI::all_gather(comm_, mine);
      for (const auto &list : all)
        for (const auto gi : list)
          if (relevant.is_element(gi) && !sc.is_constrained(gi))
            sc.add_line(gi);
    }
    sc.close();

    TrilinosWrappers::SparsityPattern sp(owned, owned, relevant, comm_);
    DoFTools::make_sparsity_pattern(dof_, sp, sc, false, Utilities::MPI::this_mpi_process(comm_));
    sp.compress();
    TrilinosWrappers::SparseMatrix K;
    K.reinit(sp);
    double cm[3][3];
    j2_.elastic_matrix(cm);
    std::vector<types::global_dof_index> g(8);
    FullMatrix<double> ke(8, 8);
    std::size_t ci = 0;
    for (const auto &cell : dof_.active_cell_iterators())
    {
      if (!cell->is_locally_owned())
        continue;
      const CellData &c = cells_[ci++];
      cell->get_dof_indices(g);
      ke = 0;
      for (unsigned int k = 0; k < 4; ++k)
      {
        double b[8][3];
        for (unsigned int i = 0; i < 8; ++i)
        {
          const unsigned int a = comp_[i];
          const double gx = c.grad[k][i][0], gy = c.grad[k][i][1];
          b[i][0] = a == 0 ? gx : 0;
          b[i][1] = a == 1 ? gy : 0;
          b[i][2] = a == 0 ? gy : gx;
          if (bbar_)
          {
            const double corr = 0.5 * (c.bbar[i] - c.grad[k][i][a]);
            b[i][0] += corr, b[i][1] += corr;
          }
        }
        for (unsigned int i = 0; i < 8; ++i)
          for (unsigned int j = 0; j < 8; ++j)
          {
            double s = 0;
            for (int p = 0; p < 3; ++p)
              for (int q = 0; q < 3; ++q)
                s += b[i][p] * cm[p][q] * b[j][q];
            ke(i, j) += s * c.jxw[k];
          }
      }
      sc.distribute_local_to_global(ke, g, K);
    }
    K.compress(VectorOperation::add);

    // right-hand side: the out-of-balance force at the current state, zero where
    // the increment is constrained
    internal_force(u_, force_, false, true);
    external_force(time_, fext_);
    TrilinosWrappers::MPI::Vector rhs(owned, comm_), du(owned, comm_);
    for (unsigned int i = 0; i < force_.locally_owned_size(); ++i)
    {
      const auto gi = part.local_to_global(i);
      rhs[gi] = sc.is_constrained(gi) ? 0.0 : force_.local_element(i) + fext_.local_element(i);
    }
    rhs.compress(VectorOperation::insert);
    TrilinosWrappers::PreconditionAMG amg;
    TrilinosWrappers::PreconditionAMG::AdditionalData ad;
    ad.elliptic = true;
    std::vector<std::vector<bool>> modes;
    DoFTools::extract_constant_modes(dof_, ComponentMask(), modes);
    ad.constant_modes = modes;
    amg.initialize(K, ad);
    SolverControl control(2000, std::max(1e-300, tolerance * rhs.l2_norm()));
    SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
    if (rhs.l2_norm() > 0)
      cg.solve(K, du, rhs, amg);
    sc.distribute(du);
    for (unsigned int i = 0; i < u_.locally_owned_size(); ++i)
      u_.local_element(i) += du[part.local_to_global(i)];
    u_.update_ghost_values();
    copy_to_slaves(u_);
    v_ = 0;
    for (const auto &bc : vbcs_)
      for (unsigned int i : bc.dofs)
        v_.local_element(i) = bc.v(time_);
    v_.update_ghost_values();
    copy_to_slaves(v_);
    // the pre-load is elastic by assumption: check it
    const double wp0 = plastic_;
    internal_force(u_, force_, true, false);
    force_ += fext_;
    if (Utilities::MPI::sum(plastic_ - wp0, comm_) > 0)
      throw std::runtime_error("fem::Block::static_preload: the static elastic solution "
                               "exceeds the yield stress; start from a dynamic ramp instead");
    const unsigned int n = force_.locally_owned_size();
    for (unsigned int i = 0; i < n; ++i)
      work_force_.local_element(i) = fext_.local_element(i);
    // the loads did work 1/2 f.u on the way to the static state (elastic, linear)
    double w = 0;
    for (unsigned int i = 0; i < n; ++i)
      w += 0.5 * fext_.local_element(i) * du[part.local_to_global(i)];
    external_ += w;
    return control.last_step();
  }

  double Block::max_frequency(unsigned int iterations)
  {
    Vec x, y;
    x.reinit(u_);
    y.reinit(u_);
    const unsigned int n = x.locally_owned_size();
    const auto &part = *u_.get_partitioner();
    for (unsigned int i = 0; i < n; ++i)
    {
      const auto gi = part.local_to_global(i);
      x.local_element(i) = prescribed_[i] ? 0.0 : std::sin(1.0 + 12.9898 * gi) ;
    }
    double lambda = 0;
    for (unsigned int it = 0; it < iterations; ++it)
    {
      x.update_ghost_values();
      copy_to_slaves(x);
      internal_force(x, y, false, true); // y = -K x
      double xkx = 0, xmx = 0;
      for (unsigned int i = 0; i < n; ++i)
        if (!prescribed_[i] && mass_.local_element(i) > 0)
        {
          xkx -= x.local_element(i) * y.local_element(i);
          xmx += x.local_element(i) * x.local_element(i) * mass_.local_element(i);
        }
      lambda = Utilities::MPI::sum(xkx, comm_) / Utilities::MPI::sum(xmx, comm_);
      double nrm = 0;
      for (unsigned int i = 0; i < n; ++i)
      {
        const double z = prescribed_[i] ? 0.0 : -y.local_element(i) * inv_mass_.local_element(i);
        x.local_element(i) = z;
        nrm += z * z * mass_.local_element(i);
      }
      nrm = std::sqrt(Utilities::MPI::sum(nrm, comm_));
      for (unsigned int i = 0; i < n; ++i)
        x.local_element(i) /= nrm;
    }
    return std::sqrt(lambda);
  }

  Energy Block::energy() const
  {
    Energy e;
    // Kinetic energy of central differences: 1/2 v_{n-1/2} M v_{n+1/2}, with
    // v_{n -/+ 1/2} = v_n -/+ dt/2 a_n. With 1/2 u K u it is exactly conserved by
    // undamped linear elastic steps (the leapfrog energy identity); 1/2 v_n M v_n
    // oscillates by ~(w dt)^2 / 4 of the energy of a mode w (0.7 % for the 20-cell
    // mode of FemEnergy at dt = 0.5 x bound).
    const unsigned int n = u_.locally_owned_size();
    for (unsigned int i = 0; i < n; ++i)
    {
      const double m = mass_.local_element(i), v = v_.local_element(i);
      const double a = prescribed_[i] ? 0.0 : force_.local_element(i) * inv_mass_.local_element(i);
      e.kinetic += 0.5 * m * (v * v - 0.25 * dt_ * dt_ * a * a);
    }
    for (std::size_t ci = 0; ci < cells_.size(); ++ci)
      for (unsigned int k = 0; k < 4; ++k)
        e.elastic += j2_.elastic_energy(stress_[4 * ci + k].data()) * cells_[ci].jxw[k] *
                     cells_[ci].wq[k];
    e.plastic = plastic_, e.damping = damping_, e.external = external_;
    double a[5] = {e.kinetic, e.elastic, e.plastic, e.damping, e.external};
    Utilities::MPI::sum(ArrayView<const double>(a, 5), comm_, ArrayView<double>(a, 5));
    return {a[0], a[1], a[2], a[3], a[4]};
  }

  Averages Block::average(const std::function<bool(const Point<2> &)> &in) const
  {
    double s[14] = {};
    for (std::size_t ci = 0; ci < cells_.size(); ++ci)
    {
      const CellData &c = cells_[ci];
      if (!in(c.center))
        continue;
      s[0] += c.volume;
      for (unsigned int k = 0; k < 4; ++k)
      {
        const auto &st = stress_[4 * ci + k];
        const auto &ep = strain_[4 * ci + k];
        const double w = c.jxw[k];
        s[1] += st[0] * w, s[2] += st[1] * w, s[3] += st[3] * w, s[4] += st[2] * w;
        s[5] += J2Material::von_mises(st.data()) * w;
        s[6] += ep[0] * w, s[7] += ep[1] * w, s[8] += ep[2] * w;
        s[9] += state_[4 * ci + k].alpha * w;
      }
      for (unsigned int i = 0; i < 8; ++i)
      {
        s[10 + comp_[i]] += 0.25 * u_.local_element(c.dofs[i]) * c.volume;
        s[12 + comp_[i]] += 0.25 * v_.local_element(c.dofs[i]) * c.volume;
      }
    }
    Utilities::MPI::sum(ArrayView<const double>(s, 14), comm_, ArrayView<double>(s, 14));
    Averages a;
    a.volume = s[0];
    if (s[0] <= 0)
      return a;
    const double iv = 1.0 / s[0];
    a.sxx = s[1] * iv, a.syy = s[2] * iv, a.sxy = s[3] * iv, a.szz = s[4] * iv, a.seq = s[5] * iv;
    a.exx = s[6] * iv, a.eyy = s[7] * iv, a.exy = s[8] * iv, a.alpha = s[9] * iv;
    a.ux = s[10] * iv, a.uy = s[11] * iv, a.vx = s[12] * iv, a.vy = s[13] * iv;
    return a;
  }

  double Block::boundary_force(types::boundary_id b, unsigned int component) const
  {
    double f = 0;
    const auto key = std::make_pair(b, static_cast<int>(component));
    auto it = bdof_cache_.find(key);
    if (it == bdof_cache_.end())
      it = bdof_cache_.emplace(key, boundary_dofs(b, static_cast<int>(component))).first;
    for (unsigned int i : it->second)
      f += fext_.local_element(i) - force_.local_element(i);
    return Utilities::MPI::sum(f, comm_);
  }

  double Block::max_abs_szz() const
  {
    double m = 0;
    for (const auto &s : stress_)
      m = std::max(m, std::abs(s[2]));
    return Utilities::MPI::max(m, comm_);
  }

  double Block::max_free_force() const
  {
    double m = 0;
    for (unsigned int i = 0; i < force_.locally_owned_size(); ++i)
      if (!prescribed_[i] && mass_.local_element(i) > 0)
        m = std::max(m, std::abs(force_.local_element(i)));
    return Utilities::MPI::max(m, comm_);
  }

  bool Block::any_plastic() const
  {
    int p = 0;
    for (const auto &s : state_)
      if (s.alpha > 0)
      {
        p = 1;
        break;
      }
    return Utilities::MPI::max(p, comm_) > 0;
  }

  std::string Block::write_output(const std::string &directory, unsigned int index) const
  {
    DataOut<2> out;
    out.attach_dof_handler(dof_);
    const std::vector<DataComponentInterpretation::DataComponentInterpretation> vec(
        2, DataComponentInterpretation::component_is_part_of_vector);
    out.add_data_vector(u_, std::vector<std::string>(2, "displacement"), DataOut<2>::type_dof_data,
                        vec);
    out.add_data_vector(v_, std::vector<std::string>(2, "velocity"), DataOut<2>::type_dof_data,
                        vec);
    const unsigned int nc = tria_.n_active_cells();
    std::vector<Vector<float>> cd(6, Vector<float>(nc));
    for (std::size_t ci = 0; ci < cells_.size(); ++ci)
    {
      double a[6] = {};
      for (unsigned int k = 0; k < 4; ++k)
      {
        const auto &st = stress_[4 * ci + k];
        a[0] += 0.25 * st[0], a[1] += 0.25 * st[1], a[2] += 0.25 * st[3], a[3] += 0.25 * st[2];
        a[4] += 0.25 * J2Material::von_mises(st.data());
        a[5] += 0.25 * state_[4 * ci + k].alpha;
      }
      for (int j = 0; j < 6; ++j)
        cd[j][cells_[ci].active_index] = static_cast<float>(a[j]);
    }
    const char *names[6] = {"sigma_xx", "sigma_yy", "sigma_xy", "sigma_zz", "sigma_eq", "eps_p"};
    for (int j = 0; j < 6; ++j)
      out.add_data_vector(cd[j], names[j], DataOut<2>::type_cell_data);
    out.build_patches(mapping_);
    // each rank writes its piece under a temporary name and renames it; rank 0
    // writes the record last, the same way
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm_);
    const unsigned int ranks = Utilities::MPI::n_mpi_processes(comm_);
    const std::string stem = "fem_" + Utilities::int_to_string(index, 4);
    auto piece = [&](unsigned int r) { return stem + "." + Utilities::int_to_string(r, 4) + ".vtu"; };
    auto write_renamed = [&](const std::string &name, const auto &writer)
    {
      const std::string path = directory + "/" + name;
      {
        std::ofstream o(path + ".part");
        writer(o);
        if (!o)
          throw std::runtime_error("fem::Block::write_output: cannot write " + path + ".part");
      }
      if (std::rename((path + ".part").c_str(), path.c_str()) != 0)
        throw std::runtime_error("fem::Block::write_output: cannot rename " + path + ".part");
    };
    write_renamed(piece(rank), [&](std::ostream &o) { out.write_vtu(o); });
    MPI_Barrier(comm_);
    const std::string final_rec = stem + ".pvtu";
    if (rank == 0)
    {
      std::vector<std::string> names;
      for (unsigned int r = 0; r < ranks; ++r)
        names.push_back(piece(r));
      write_renamed(final_rec, [&](std::ostream &o) { out.write_pvtu_record(o, names); });
    }
    MPI_Barrier(comm_);
    return final_rec;
  }

  namespace
  {
    /// A vector's local entries (owned and ghost), through a std::vector.
    template <class Archive>
    void vector_io(Archive &ar, Vec &v)
    {
      std::vector<double> x(v.locally_owned_size() + v.get_partitioner()->n_ghost_indices());
      if constexpr (!Archive::loading)
        for (std::size_t i = 0; i < x.size(); ++i)
          x[i] = v.local_element(static_cast<unsigned int>(i));
      const std::size_t n = x.size();
      ar(x);
      if constexpr (Archive::loading)
      {
        if (x.size() != n)
          throw std::runtime_error("the checkpoint's FE block has another number of dofs (" +
                                   std::to_string(x.size()) + " local entries, this block " +
                                   std::to_string(n) + ")");
        for (std::size_t i = 0; i < n; ++i)
          v.local_element(static_cast<unsigned int>(i)) = x[i];
      }
    }
  } // namespace

  void Block::save(dem::CheckpointWriter &w) const
  {
    w.section("fem::Block");
    w(dt_);
    for (const Vec *v : {&u_, &v_, &force_, &fext_, &work_force_, &u_old_, &damp_force_})
      vector_io(w, const_cast<Vec &>(*v));
    w(state_), w(stress_), w(strain_), w(time_), w(steps_), w(plastic_), w(damping_), w(external_);
  }

  void Block::load(dem::CheckpointReader &r)
  {
    r.section("fem::Block");
    double dt = 0;
    r(dt);
    if (dt != dt_)
      throw std::runtime_error("the checkpoint's FE block has another time step");
    for (Vec *v : {&u_, &v_, &force_, &fext_, &work_force_, &u_old_, &damp_force_})
      vector_io(r, *v);
    const std::size_t nq = state_.size();
    r(state_), r(stress_), r(strain_), r(time_), r(steps_), r(plastic_), r(damping_), r(external_);
    if (state_.size() != nq)
      throw std::runtime_error("the checkpoint's FE block has another number of cells");
  }
} // namespace fem
