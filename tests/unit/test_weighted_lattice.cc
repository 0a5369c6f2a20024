// The DEM side of the overlap band (coupling/handshake.h, issue 6) on its own:
// a lattice weighted as apply_dem_weights weights it (masses by the cell mean
// of 1 - w, pairs by 1 - w at the midpoint, the element's volumetric energy by
// 1 - w at its centre), resting on pads of weight 0 that are held fixed. Held
// pads do no work, so the weighted lattice must keep its energy: the forces must
// be the gradient of the energy it books. Before the element-weighted forces of
// P (System's "mixed pairs"), they were not: the band's elements measured their
// volume from pads they could not push, and the energy grew as t^2 (x50 of E0
// in 8000 steps, measured) in this test's setting. No deal.II here.
#include "lattice_helpers.h"

#include "coupling/weights.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace
{
  const char *name(dem::PlaneState ps)
  {
    return ps == dem::PlaneState::plane_stress ? "plane stress" : "plane strain";
  }

  struct WeightedResult
  {
    double worst_e, e_max_first, e_max_last, worst_p, band_ke_share;
  };

  WeightedResult weighted_vibration(dem::PlaneState ps, int steps)
  {
    dem::System s;
    s.prm.damping_ratio = 0.0;
    s.material = test::bronze(0.295, false);
    s.prm.plane_state = ps;
    const std::size_t nx = 24, ny = 30;
    const dem::HexGeometry g(s.prm.element_size, s.material.density);
    s.box = dem::periodic_box(nx, ny, g.d, true, false);
    dem::add_hex_block(s.e, nx, ny, 0.25 * g.d, 0.25 * g.d, g, dem::Origin::lower);
    dem::link_neighbours(s.e, s.p, s.box, g);
    // band from row 2 (DEM weight 0) to row 10 (DEM weight 1), on rows, linear;
    // rows 0 and 1 are pads
    const double row = g.d * std::sqrt(3.0) / 2.0;
    const double y0 = s.e.y[0];
    const coupling::OverlapWeights w(y0 + 2 * row, y0 + 10 * row);
    dem::BoundaryGroup pads;
    pads.name = "pads";
    for (std::size_t k = 0; k < s.e.size(); ++k)
    {
      const double wk = w.dem_cell_weight(s.e.y[k], row);
      if (!(wk > 1e-12))
      {
        pads.members.push_back(k);
        s.e.weight[k] = s.e.vol_weight[k] = 0.0;
        s.e.mass[k] *= 1e-12, s.e.inertia[k] *= 1e-12;
      }
      else
      {
        s.e.weight[k] = wk, s.e.vol_weight[k] = w.dem_weight(s.e.y[k]);
        s.e.mass[k] *= wk, s.e.inertia[k] *= wk;
      }
      s.e.inv_mass[k] = 1.0 / s.e.mass[k], s.e.inv_inertia[k] = 1.0 / s.e.inertia[k];
    }
    for (std::size_t k = 0; k < s.p.size(); ++k)
      s.p.weight[k] = w.dem_weight(0.5 * (s.e.y[s.p.i[k]] + s.e.y[s.p.j[k]]));
    s.add_group(pads);
    s.setup();
    // a smooth standing shear and breathing wave above the pads (strain ~ 1e-5)
    const double top = y0 + ny * row;
    for (std::size_t k = 0; k < s.e.size(); ++k)
      if (s.e.weight[k] > 0)
      {
        const double ys = (s.e.y[k] - y0 - 2 * row) / (top - y0 - 2 * row);
        s.e.vx[k] = 0.02 * std::sin(M_PI * ys) * std::cos(2 * M_PI * s.e.x[k] / s.box.lx);
        s.e.vy[k] = 0.02 * std::sin(0.5 * M_PI * ys);
      }
    auto total = [&]()
    {
      const dem::EnergyReport r = s.energy_report();
      return r.kinetic + r.elastic;
    };
    const double e0 = total();
    WeightedResult res{};
    for (int n = 1; n <= steps; ++n)
    {
      s.step();
      if (n % 20 != 0)
        continue;
      const double de = total() / e0 - 1.0;
      res.worst_e = std::max(res.worst_e, std::abs(de));
      if (n <= steps / 4)
        res.e_max_first = std::max(res.e_max_first, de);
      else if (n > 3 * steps / 4)
        res.e_max_last = std::max(res.e_max_last, de);
    }
    // how much of the motion sits in the band (the test must exercise it)
    double ke = 0, keb = 0;
    for (std::size_t k = 0; k < s.e.size(); ++k)
    {
      const double kk = 0.5 * s.e.mass[k] * (s.e.vx[k] * s.e.vx[k] + s.e.vy[k] * s.e.vy[k]);
      ke += kk;
      if (s.e.weight[k] > 0 && s.e.weight[k] < 1)
        keb += kk;
    }
    res.band_ke_share = keb / ke;
    res.worst_p = s.energy_report().external / e0; // held pads: no work
    std::printf("weighted lattice on held pads, %s: %d steps, energy error <= %.3g of E0 (max "
                "rise %.3g in the first quarter, %.3g in the last), pads' work %.3g of E0, band's "
                "share of the kinetic energy at the end %.3g\n",
                name(ps), steps, res.worst_e, res.e_max_first, res.e_max_last, res.worst_p,
                res.band_ke_share);
    return res;
  }
} // namespace

TEST(WeightedLattice, HeldOnPadsKeepsItsEnergy)
{
  for (auto ps : {dem::PlaneState::plane_strain, dem::PlaneState::plane_stress})
  {
    // 8000 steps at 0.2 d/c_p: ~30 transits of a P wave across the 30 rows
    const WeightedResult r = weighted_vibration(ps, 8000);
    // the velocity-Verlet energy of an undamped lattice at strain ~1e-5 stays
    // within ~1e-4 (Energy.UndampedElasticFreeVibrationConservesEnergy: the
    // O(dt^2) oscillation); before the element-weighted P forces it was x50.
    EXPECT_LT(r.worst_e, 5e-4);
    // no trend: the last quarter rises no higher than the first (plus the
    // oscillation's own spread)
    EXPECT_LT(r.e_max_last, r.e_max_first + 2e-4);
    EXPECT_LT(std::abs(r.worst_p), 1e-12); // held pads do no work
    EXPECT_GT(r.band_ke_share, 0.02);      // the band takes part
  }
}
