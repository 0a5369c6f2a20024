#include "packing.h"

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
  {}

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

  void link_neighbours(const Elements &e, Pairs &p, const Box &box, const HexGeometry &g)
  {
    const std::size_t n = e.size();
    if (n == 0)
      return;
    const double cut = 1.01 * g.d;
    double xmin = e.x[0], xmax = e.x[0], ymin = e.y[0], ymax = e.y[0];
    for (std::size_t k = 0; k < n; ++k)
    {
      xmin = std::min(xmin, e.x[k]);
      xmax = std::max(xmax, e.x[k]);
      ymin = std::min(ymin, e.y[k]);
      ymax = std::max(ymax, e.y[k]);
    }
    if (box.periodic_x)
      xmin = 0.0, xmax = box.lx;
    if (box.periodic_y)
      ymin = 0.0, ymax = box.ly;
    const auto ncx = std::max<std::size_t>(1, static_cast<std::size_t>((xmax - xmin) / cut));
    const auto ncy = std::max<std::size_t>(1, static_cast<std::size_t>((ymax - ymin) / cut));
    const double cx = (xmax - xmin) / static_cast<double>(ncx) + 1e-300;
    const double cy = (ymax - ymin) / static_cast<double>(ncy) + 1e-300;
    auto cell_of = [&](std::size_t k, long &ix, long &iy) {
      ix = std::clamp(static_cast<long>((e.x[k] - xmin) / cx), 0L, static_cast<long>(ncx) - 1);
      iy = std::clamp(static_cast<long>((e.y[k] - ymin) / cy), 0L, static_cast<long>(ncy) - 1);
    };
    std::vector<std::size_t> head(ncx * ncy, n), next(n, n);
    for (std::size_t k = 0; k < n; ++k)
    {
      long ix, iy;
      cell_of(k, ix, iy);
      const std::size_t c = static_cast<std::size_t>(iy) * ncx + static_cast<std::size_t>(ix);
      next[k] = head[c];
      head[c] = k;
    }
    std::vector<std::pair<std::size_t, std::size_t>> found;
    for (std::size_t a = 0; a < n; ++a)
    {
      long ix, iy;
      cell_of(a, ix, iy);
      for (long oy = -1; oy <= 1; ++oy)
        for (long ox = -1; ox <= 1; ++ox)
        {
          long jx = ix + ox, jy = iy + oy;
          if (box.periodic_x)
            jx = (jx + static_cast<long>(ncx)) % static_cast<long>(ncx);
          if (box.periodic_y)
            jy = (jy + static_cast<long>(ncy)) % static_cast<long>(ncy);
          if (jx < 0 || jy < 0 || jx >= static_cast<long>(ncx) || jy >= static_cast<long>(ncy))
            continue;
          for (std::size_t b = head[static_cast<std::size_t>(jy) * ncx + static_cast<std::size_t>(jx)];
               b != n; b = next[b])
          {
            if (b <= a)
              continue;
            double rx = e.x[b] - e.x[a], ry = e.y[b] - e.y[a];
            box.minimum_image(rx, ry);
            if (rx * rx + ry * ry < cut * cut)
              found.emplace_back(a, b);
          }
        }
    }
    std::sort(found.begin(), found.end());
    found.erase(std::unique(found.begin(), found.end()), found.end());
    p.resize(0);
    for (auto [a, b] : found)
    {
      double rx = e.x[b] - e.x[a], ry = e.y[b] - e.y[a];
      box.minimum_image(rx, ry);
      p.add_linked(static_cast<std::int32_t>(a), static_cast<std::int32_t>(b), e.radius[a],
                   e.radius[b], g.face_area, rx, ry);
    }
  }
} // namespace dem
