// A small coupled scene for the handshake tests: a periodic FE block (bottom)
// under a periodic DEM lattice (top), overlapping in a band at the FE's top.
//   FE:   y in [0, fe_height], cells h at the top (fine face), periodic X
//   band: FE weight 1 at y_a = fe_height - overlap, 0 at fe_height
//   DEM:  rows from y_a (weight 0 at the first row's centre) up, periodic X
#pragma once

#include "coupling/handshake.h"
#include "dem/packing.h"
#include "fem_helpers.h"

#include <memory>

namespace test
{
  struct Column
  {
    double d = 1e-6;
    std::size_t nx = 24;       ///< DEM columns (L = nx d)
    std::size_t dem_rows = 24;
    double fe_height = 20e-6, overlap = 8e-6, h = 2e-6, growth = 1.0;
    dem::PlaneState ps = dem::PlaneState::plane_strain;
    dem::Material mat = bronze();

    std::unique_ptr<fem::Block> fe;
    dem::System dem;
    std::unique_ptr<coupling::OverlapWeights> w;
    std::unique_ptr<coupling::Handshake> hs;
    std::size_t band = 0;

    double length() const { return nx * d; }
    double row() const { return d * std::sqrt(3.0) / 2.0; }
    double y_a() const { return fe_height - overlap; }

    /// Builds both models. u0 / v0: initial displacement / velocity (a continuous
    /// field applied to FE nodes and DEM elements alike); dt: common time step
    /// (0: the DEM's).
    void build(const std::function<dealii::Tensor<1, 2>(const dealii::Point<2> &)> &u0 = {},
               const std::function<dealii::Tensor<1, 2>(const dealii::Point<2> &)> &v0 = {})
    {
      w = std::make_unique<coupling::OverlapWeights>(y_a(), fe_height);
      // DEM
      dem.material = mat;
      dem.prm.plane_state = ps;
      dem.prm.element_size = d;
      dem.prm.interaction.contacts = false;
      dem.prm.interaction.welding = false;
      dem.prm.interaction.fracture = false;
      const dem::HexGeometry g(d, mat.density);
      dem.box = dem::periodic_box(nx, dem_rows, d, true, false);
      dem::add_hex_block(dem.e, nx, dem_rows, 0.25 * d, y_a(), g, dem::Origin::lower);
      dem::link_neighbours(dem.e, dem.p, dem.box, g);
      band = coupling::apply_dem_weights(dem, *w, row());
      dem.setup();
      // FE
      fem::MeshParameters mp;
      mp.length = length(), mp.height = fe_height, mp.face_size = h, mp.growth_ratio = growth;
      mp.max_size = 4 * h, mp.fine_face = growth > 1 ? fem::FineFace::top : fem::FineFace::none;
      mp.periodic = true;
      fem::FEMParameters fp;
      fp.plane_state = ps;
      fp.time_step = dem.dt();
      fe = std::make_unique<fem::Block>(MPI_COMM_WORLD, mat, fp, mp);
      const coupling::OverlapWeights ww = *w;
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
        }
      }
      // reference positions for the handshake: before the displacement
      hs = std::make_unique<coupling::Handshake>(*fe, dem, *w);
      if (u0)
      {
        for (std::size_t k = 0; k < dem.e.size(); ++k)
          dem.e.x[k] += dem.e.dx[k], dem.e.y[k] += dem.e.dy[k];
        dem.compute_forces();
      }
      if (v0)
        for (std::size_t k = 0; k < dem.e.size(); ++k)
        {
          const auto v = v0(dealii::Point<2>(dem.e.x[k] - dem.e.dx[k], dem.e.y[k] - dem.e.dy[k]));
          dem.e.vx[k] = v[0], dem.e.vy[k] = v[1];
        }
    }
  };
} // namespace test
