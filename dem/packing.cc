#include "packing.h"

#include "contact_search.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dem
{
  HexGeometry::HexGeometry(double element_size, double density)
      : d(element_size)
      , radius(0.5 * element_size)
      , volume(2.0 * std::sqrt(3.0) * radius * radius * element_size)
      , face_area(2.0 * radius / std::sqrt(3.0) * element_size)
      , mass(density * volume)
      , inertia(5.0 / 9.0 * mass * radius * radius)
  {
  }

  void add_hex_block(Elements &e, std::size_t nx, std::size_t ny, double x0, double y0,
                     const HexGeometry &g, Origin origin)
  {
    const std::size_t n0 = e.size();
    e.resize(n0 + nx * ny);
    const double dy = g.d * std::sqrt(3.0) / 2.0;
    std::size_t k = n0;
    for (std::size_t row = 0; row < ny; ++row)
      for (std::size_t col = 0; col < nx; ++col, ++k)
      {
        e.x[k] = x0 + (static_cast<double>(col) + 0.5 * static_cast<double>(row % 2)) * g.d;
        e.y[k] = y0 + static_cast<double>(row) * dy;
        e.gid[k] = static_cast<std::int64_t>(k);
        e.origin[k] = static_cast<std::uint8_t>(origin);
        e.radius[k] = g.radius;
        e.volume0[k] = g.volume;
        e.mass[k] = g.mass;
        e.inv_mass[k] = 1.0 / g.mass;
        e.inertia[k] = g.inertia;
        e.inv_inertia[k] = 1.0 / g.inertia;
        e.weight[k] = 1.0;
      }
    e.n_local = e.size();
  }

  Box periodic_box(std::size_t nx, std::size_t ny, double d, bool px, bool py)
  {
    if (py && ny % 2 != 0)
      throw std::invalid_argument("a hexagonal lattice periodic in Y needs an even number of rows");
    Box b;
    b.lx = static_cast<double>(nx) * d;
    b.ly = static_cast<double>(ny) * d * std::sqrt(3.0) / 2.0;
    b.periodic_x = px;
    b.periodic_y = py;
    return b;
  }

  void link_neighbours(const Elements &e, Pairs &p, const Box &box, const HexGeometry &g,
                       bool same_origin_only)
  {
    // lattice neighbours: closer than 1.01 d (a contact search with cut 2R + 0.01 d)
    ContactSearch cs;
    cs.setup(g.radius, 0.01 * g.d);
    cs.update(e, box, true);
    p.resize(0);
    for (auto [a, b] : cs.candidates()) // sorted, i < j
    {
      if (same_origin_only && e.origin[a] != e.origin[b])
        continue;
      double rx = e.x[b] - e.x[a], ry = e.y[b] - e.y[a];
      box.minimum_image(rx, ry);
      p.add_linked(static_cast<std::int32_t>(a), static_cast<std::int32_t>(b), e.radius[a],
                   e.radius[b], g.face_area, rx, ry);
    }
  }
} // namespace dem
