#include "slide_scene.h"

#include "packing.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dem
{
  SlideGeometry slide_geometry(double d, const SlideSceneParameters &sp)
  {
    auto fail = [](const std::string &m) { throw std::invalid_argument(m); };
    if (!(sp.length > 0) || !(sp.height > 0))
      fail("Scene/Length and Scene/Height must be > 0");
    if (!(sp.pressure > 0))
      fail("Loading/Pressure must be > 0 Pa");
    if (!(sp.speed > 0))
      fail("Loading/Sliding speed must be > 0 m/s");
    const double dy = d * std::sqrt(3.0) / 2.0;
    SlideGeometry sc;
    sc.row = dy;
    sc.nx = static_cast<std::size_t>(std::lround(sp.length / d));
    sc.ny = static_cast<std::size_t>(std::floor(sp.height / dy)) + 1;
    if (sc.nx < 8)
      fail("Scene/Length must hold at least 8 elements of size DEM/Element size");
    sc.length = static_cast<double>(sc.nx) * d;
    sc.area = sc.length * d;
    if (!(sp.sm > 0) || sp.sm > sc.length)
      fail("Scene/Asperity spacing must lie in (0, Scene/Length]");
    if (!(sp.rmax > 0))
      fail("Scene/Asperity height must be > 0");
    sc.lower = make_profile(sc.length, sp.sm, sp.rmax, sp.seed);
    sc.upper = make_profile(sc.length, sp.sm, sp.rmax, sp.seed + 1);
    const SurfaceProfile &lower = sc.lower, &upper = sc.upper;
    // the upper surface is placed so that the surfaces are gap * d apart where they
    // come closest: y_l(x) = y0 + z_l(x), y_u(x) = y0 + c - z_u(x)
    double c = 0.0;
    for (std::size_t k = 0; k < 4 * sc.nx; ++k)
    {
      const double x = sc.length * static_cast<double>(k) / static_cast<double>(4 * sc.nx);
      c = std::max(c, lower(x) + upper(x));
    }
    c += sp.gap * d;
    sc.h_total = static_cast<double>(sc.ny - 1) * dy;
    sc.c = c;
    sc.y0 = 0.5 * (sc.h_total - c);
    return sc;
  }

  SlideScene build_slide_scene(System &s, const SlideSceneParameters &sp, const SlideCut *cut)
  {
    const double d = s.prm.element_size;
    auto fail = [](const std::string &m) { throw std::invalid_argument(m); };
    const SlideGeometry geo = slide_geometry(d, sp);
    const double dy = geo.row, h_total = geo.h_total, y0 = geo.y0, c = geo.c;
    const SurfaceProfile &lower = geo.lower, &upper = geo.upper;
    SlideScene sc;
    sc.nx = geo.nx, sc.ny = geo.ny, sc.length = geo.length, sc.area = geo.area;
    sc.lower_valley = y0, sc.upper_valley = y0 + c;
    sc.lower = measure_profile(lower);
    sc.upper = measure_profile(upper);
    const HexGeometry g(d, s.material.density);
    const double margin = (static_cast<double>(std::max(sp.base_rows, sp.platen_rows)) + 8) * dy;
    if (!cut && y0 < margin)
    {
      std::ostringstream os;
      os << "Scene/Asperity height = " << sp.rmax
         << " m is too large for Scene/Height = " << sp.height
         << " m: each block needs at least 8 rows between its boundary rows and its surface "
            "(the surfaces take "
         << c << " m, the height allows at most " << h_total - 2 * margin << " m)";
      fail(os.str());
    }
    // one lattice over the domain; elements below the lower surface are the lower
    // body, above the upper surface the upper body, the rest is left out
    Elements all;
    add_hex_block(all, sc.nx, sc.ny, 0.25 * d, 0.0, g, Origin::lower);
    std::vector<char> keep(all.size(), 0);
    std::vector<std::size_t> row_of(all.size());
    for (std::size_t k = 0; k < all.size(); ++k)
    {
      row_of[k] = k / sc.nx;
      const double x = all.x[k], y = all.y[k];
      const double lo = cut ? cut->lower : -1e300, hi = cut ? cut->upper : 1e300;
      if (y <= y0 + lower(x))
        keep[k] = y >= lo, all.origin[k] = static_cast<std::uint8_t>(Origin::lower);
      else if (y >= y0 + c - upper(x))
        keep[k] = y <= hi, all.origin[k] = static_cast<std::uint8_t>(Origin::upper);
    }
    {
      std::size_t m = 0;
      for (std::size_t k = 0; k < keep.size(); ++k)
        if (keep[k])
          row_of[m++] = row_of[k];
      row_of.resize(m);
    }
    all.compact(keep);
    for (std::size_t k = 0; k < all.size(); ++k)
      all.gid[k] = static_cast<std::int64_t>(k);
    s.e = all;
    s.box = Box{};
    s.box.lx = sc.length;
    s.box.ly = h_total + d;
    s.box.periodic_x = true;
    s.box.periodic_y = false;
    link_neighbours(s.e, s.p, s.box, g, true);

    sc.slide_start = sp.pressure_ramp;
    if (cut)
    {
      for (std::size_t k = 0; k < s.e.size(); ++k)
        ++(s.e.origin[k] == static_cast<std::uint8_t>(Origin::lower) ? sc.lower_elements
                                                                       : sc.upper_elements);
      if (cut->prepare)
        cut->prepare(s, sc);
      s.setup();
      return sc;
    }
    BoundaryGroup base, top;
    base.name = "base";
    base.kind = GroupKind::kinematic;
    base.fix_x = base.fix_y = base.fix_rotation = true;
    base.vx = sp.speed;
    base.ramp_start = sp.pressure_ramp;
    base.ramp_time = sp.speed_ramp;
    top.name = "platen";
    top.kind = GroupKind::platen;
    top.fy_total = -sp.pressure * sc.area;
    top.ramp_time = sp.pressure_ramp;
    for (std::size_t k = 0; k < s.e.size(); ++k)
    {
      if (s.e.origin[k] == static_cast<std::uint8_t>(Origin::lower))
      {
        ++sc.lower_elements;
        if (row_of[k] < sp.base_rows)
          base.members.push_back(k);
      }
      else
      {
        ++sc.upper_elements;
        if (row_of[k] >= sc.ny - (sp.top_pressure ? 1 : sp.platen_rows))
          top.members.push_back(k);
      }
    }
    if (sp.top_pressure)
    {
      // the pressure as equal forces on the top row's elements (d apart), v_x held
      // (as the coupled model's FE top), the rest free
      top.kind = GroupKind::force;
      top.hold_x = true;
      top.fy = -sp.pressure * sc.area / static_cast<double>(top.members.size());
    }
    sc.base = s.add_group(base);
    sc.platen = s.add_group(top);
    s.setup();
    return sc;
  }
} // namespace dem
