// Two-block scenes for the contact, welding and fracture tests.
#pragma once

#include "dem/packing.h"
#include "dem/system.h"

#include <cmath>
#include <vector>

namespace test
{
  /// Two hexagonal blocks, periodic in X, unlinked across a flat interface whose
  /// rows are stacked vertically (each interface element of the top block sits
  /// right above one of the bottom block, at distance d): the contact normals are
  /// vertical, so a slide along X is resisted by friction alone, not by elements
  /// climbing over each other as in a continued hexagonal stacking.
  /// The bottom row of the bottom block is a kinematic group (fixed; set vx and the
  /// ramp to slide), the top row of the top block a platen under total force
  /// -pressure * lx * d (ramped over press_time).
  struct TwoBlocks
  {
    std::size_t base = 0, platen = 0;
    std::vector<std::size_t> bottom_face, top_face; // interface rows
    double lx = 0.0, area = 0.0;                    // nominal interface area lx * d
  };

  inline TwoBlocks make_two_blocks(dem::System &s, std::size_t nx, std::size_t nb, std::size_t nt,
                                   double pressure, double press_time)
  {
    const dem::HexGeometry g(s.prm.element_size, s.material.density);
    const double d = g.d, dy = d * std::sqrt(3.0) / 2.0;
    s.box = dem::periodic_box(nx, nb + nt + 2, d, true, false);
    const double x0 = 0.25 * d, y0 = 0.25 * d;
    dem::add_hex_block(s.e, nx, nb, x0, y0, g, dem::Origin::lower);
    const double shift = (nb - 1) % 2 ? 0.5 * d : 0.0;
    const double ytop = y0 + static_cast<double>(nb - 1) * dy + d;
    dem::add_hex_block(s.e, nx, nt, x0 + shift, ytop, g, dem::Origin::upper);
    dem::link_neighbours(s.e, s.p, s.box, g, true);
    TwoBlocks t;
    t.lx = s.box.lx;
    t.area = t.lx * d;
    dem::BoundaryGroup base;
    base.name = "base";
    dem::BoundaryGroup top;
    top.name = "platen";
    top.kind = dem::GroupKind::platen;
    top.fy_total = -pressure * t.area;
    top.ramp_time = press_time;
    for (std::size_t c = 0; c < nx; ++c)
    {
      base.members.push_back(c);
      t.bottom_face.push_back((nb - 1) * nx + c);
      t.top_face.push_back(nb * nx + c);
      top.members.push_back((nb + nt - 1) * nx + c);
    }
    t.base = s.add_group(base);
    t.platen = s.add_group(top);
    s.setup();
    return t;
  }
} // namespace test
