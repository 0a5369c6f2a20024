// Small builders shared by the DEM unit tests.
#pragma once

#include "dem/packing.h"
#include "dem/system.h"

#include <cmath>

namespace test
{
  inline dem::Material bronze(double nu = 0.295, bool plastic = true)
  {
    dem::Material m;
    m.poisson_ratio = nu;
    m.plasticity = plastic;
    return m;
  }

  /// nx x ny hexagonal lattice, optionally periodic; setup() called.
  inline void make_lattice(dem::System &s, std::size_t nx, std::size_t ny, bool px, bool py,
                           const dem::Material &m, dem::PlaneState ps)
  {
    s.material = m;
    s.prm.plane_state = ps;
    const dem::HexGeometry g(s.prm.element_size, m.density);
    s.box = dem::periodic_box(nx, ny, g.d, px, py);
    dem::add_hex_block(s.e, nx, ny, 0.25 * g.d, 0.25 * g.d, g, dem::Origin::lower);
    dem::link_neighbours(s.e, s.p, s.box, g);
    s.setup();
  }

  /// Applies x <- x + (H - I) (x - c) to all elements and the box (affine map).
  inline void affine_displace(dem::System &s, double hxx, double hxy, double hyx, double hyy)
  {
    for (std::size_t k = 0; k < s.e.size(); ++k)
    {
      const double x = s.e.x[k], y = s.e.y[k];
      s.e.dx[k] = hxx * x + hxy * y;
      s.e.dy[k] = hyx * x + hyy * y;
      s.e.x[k] += s.e.dx[k];
      s.e.y[k] += s.e.dy[k];
    }
  }
} // namespace test
