// A small coupled scene (the handshake tests and wave_test): a periodic FE block (bottom)
// under a periodic DEM lattice (top), overlapping in a band at the FE's top.
//   FE:   y in [0, fe_height], cells 2d wide and 2 rows (d sqrt(3)) high, so FE
//         node rows fall on the DEM's even rows; periodic X
//   band: FE weight 1 at y_a = fe_height - overlap, 0 at fe_height (both on
//         even DEM rows)
//   DEM:  rows from y_a up, periodic X; `pad_rows` rows below y_a (weight 0,
//         moving with the FE) complete the first rows' neighbourhoods
#pragma once

#include "coupling/handshake.h"
#include "dem/packing.h"

#include <memory>

namespace coupling
{
  /// Calls f(local entry, component, node position) once for every locally
  /// owned FE entry (of the block's locally owned cells): over all ranks, each
  /// entry once, so sums over it need only an MPI sum.
  template <typename F>
  void for_each_fe_entry(const fem::Block &b, F &&f)
  {
    const auto &dof = b.dof_handler();
    const auto &part = *b.velocity().get_partitioner();
    std::vector<dealii::types::global_dof_index> g(dof.get_fe().dofs_per_cell);
    std::vector<char> seen(part.locally_owned_size() + part.n_ghost_indices(), 0);
    for (const auto &cell : dof.active_cell_iterators())
    {
      if (!cell->is_locally_owned())
        continue;
      cell->get_dof_indices(g);
      for (unsigned int i = 0; i < g.size(); ++i)
      {
        if (!part.in_local_range(g[i]))
          continue; // a ghost: its owner visits it
        const unsigned int li = part.global_to_local(g[i]);
        if (seen[li])
          continue;
        seen[li] = 1;
        const auto ci = dof.get_fe().system_to_component_index(i);
        f(li, ci.first, cell->vertex(ci.second));
      }
    }
  }

  struct Column
  {
    double d = 1e-6;
    std::size_t nx = 24;       ///< DEM columns (L = nx d)
    std::size_t dem_rows = 24; ///< rows from y_a up
    std::size_t pad_rows = 2;  ///< even
    std::size_t fe_rows = 12, band_rows = 4; ///< FE cell rows (each 2 DEM rows high)
    double growth = 1.0;
    WeightShape shape = WeightShape::linear;
    double dt_factor = 0.2; ///< DEM time step factor (of d / c_p); the FE uses the same dt
    dem::PlaneState ps = dem::PlaneState::plane_strain;
    dem::Material mat; // the paper's bronze by default
    MPI_Comm comm = MPI_COMM_WORLD; ///< the FE block's ranks (the DEM is on every rank)

    std::unique_ptr<fem::Block> fe;
    dem::System dem;
    std::unique_ptr<OverlapWeights> w;
    std::unique_ptr<Handshake> hs;
    std::size_t band = 0;
    std::vector<std::size_t> pads;
    std::size_t pad_group = 0;
    double fe_height = 0, overlap = 0;

    /// 2 x the kinetic energy (J, thickness d) on one side of the band, 2 rows
    /// clear of it: the DEM above (dem_side) or the FE below. A travelling wave
    /// carries as much elastic as kinetic energy.
    double side_energy(bool dem_side) const
    {
      double ke = 0;
      const double y_b = fe_height, y_a = fe_height - overlap;
      if (dem_side)
      {
        const auto &e = dem.e;
        for (std::size_t k = 0; k < e.size(); ++k)
          if (e.weight[k] == 1.0 && e.y[k] > y_b + 2 * row())
            ke += 0.5 * e.mass[k] * (e.vx[k] * e.vx[k] + e.vy[k] * e.vy[k]) +
                  0.5 * e.inertia[k] * e.omega[k] * e.omega[k];
        return 2 * ke;
      }
      const auto &v = fe->velocity();
      const auto &m = fe->lumped_mass();
      for_each_fe_entry(*fe,
                        [&](unsigned int li, unsigned int, const dealii::Point<2> &x)
                        {
                          if (x[1] <= y_a - 2 * row())
                            ke += 0.5 * m.local_element(li) * v.local_element(li) *
                                  v.local_element(li) * d;
                        });
      return 2 * dealii::Utilities::MPI::sum(ke, fe->communicator());
    }

    double length() const { return nx * d; }
    double row() const { return d * std::sqrt(3.0) / 2.0; }
    double y_a() const { return fe_height - overlap; }

    /// Builds both models. u0 / v0: initial displacement / velocity (a continuous
    /// field applied to FE nodes and DEM elements alike); dt: common time step
    /// (0: the DEM's).
    /// rotation0: the material rotation of u0 (DEM elements turn with it); or
    /// fields rot0 (rotation) and omega0 (its rate) if given.
    void build(const std::function<dealii::Tensor<1, 2>(const dealii::Point<2> &)> &u0 = {},
               const std::function<dealii::Tensor<1, 2>(const dealii::Point<2> &)> &v0 = {},
               double rotation0 = 0.0,
               const std::function<double(const dealii::Point<2> &)> &rot0 = {},
               const std::function<double(const dealii::Point<2> &)> &omega0 = {})
    {
      fe_height = fe_rows * 2 * row(), overlap = band_rows * 2 * row();
      w = std::make_unique<OverlapWeights>(y_a(), fe_height, shape);
      // DEM
      dem.material = mat;
      dem.prm.plane_state = ps;
      dem.prm.element_size = d;
      dem.prm.time_step_factor = dt_factor;
      dem.prm.interaction.contacts = false;
      dem.prm.interaction.welding = false;
      dem.prm.interaction.fracture = false;
      const dem::HexGeometry g(d, mat.density);
      dem.box = dem::periodic_box(nx, dem_rows + pad_rows, d, true, false);
      dem::add_hex_block(dem.e, nx, dem_rows + pad_rows, 0.0, y_a() - pad_rows * row(), g,
                         dem::Origin::lower);
      dem::link_neighbours(dem.e, dem.p, dem.box, g);
      band = apply_dem_weights(dem, *w, row(), &pads);
      if (!pads.empty())
      {
        dem::BoundaryGroup pg; // held (patch test); the dynamic tests move them
        pg.name = "pads";
        pg.members = pads;
        pad_group = dem.add_group(pg);
      }
      dem.setup();
      // FE
      fem::MeshParameters mp;
      mp.length = length(), mp.height = fe_height, mp.face_size = 2 * d;
      mp.face_height = 2 * row(), mp.growth_ratio = growth;
      mp.max_size = 8 * row(), mp.fine_face = growth > 1 ? fem::FineFace::top : fem::FineFace::none;
      mp.periodic = true;
      fem::FEMParameters fp;
      fp.plane_state = ps;
      fp.time_step = dem.dt();
      fe = std::make_unique<fem::Block>(comm, mat, fp, mp);
      const OverlapWeights ww = *w;
      fe->set_weight([ww](const dealii::Point<2> &p) { return ww.fe_weight(p[1]); });
      fe->set_initial(u0, v0);
      fe->initialize();
      // the DEM elements follow the same fields
      if (u0)
      {
        for (std::size_t k = 0; k < dem.e.size(); ++k)
        {
          const auto u = u0(dealii::Point<2>(dem.e.x[k], dem.e.y[k]));
          dem.e.dx[k] = u[0], dem.e.dy[k] = u[1];
          dem.e.dtheta[k] = rot0 ? rot0(dealii::Point<2>(dem.e.x[k], dem.e.y[k])) : rotation0;
        }
      }
      // reference positions for the handshake: before the displacement
      hs = std::make_unique<Handshake>(*fe, dem, *w,
                                                 pads.empty() ? -1 : static_cast<int>(pad_group));
      if (u0)
      {
        for (std::size_t k = 0; k < dem.e.size(); ++k)
          dem.e.x[k] += dem.e.dx[k], dem.e.y[k] += dem.e.dy[k], dem.e.theta[k] += dem.e.dtheta[k];
        dem.compute_forces();
        hs->forces_changed();
      }
      if (v0)
        for (std::size_t k = 0; k < dem.e.size(); ++k)
        {
          const dealii::Point<2> X(dem.e.x[k] - dem.e.dx[k], dem.e.y[k] - dem.e.dy[k]);
          const auto v = v0(X);
          dem.e.vx[k] = v[0], dem.e.vy[k] = v[1];
          if (omega0)
            dem.e.omega[k] = omega0(X);
        }
    }
  };
} // namespace coupling
