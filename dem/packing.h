// Hexagonal close packing of equal hexagonal elements (DESIGN.md 3.1).
// An element of size d (inscribed diameter, = thickness) has
//   V0 = 2 sqrt(3) R^2 d,  S0 = (2R/sqrt(3)) d,  m = rho V0,  I = (5/9) m R^2.
#pragma once

#include "box.h"
#include "parameters.h"
#include "state.h"

namespace dem
{
  struct HexGeometry
  {
    double d, radius, volume, face_area, mass, inertia;
    HexGeometry(double element_size, double density);
  };

  /// Rows of a hexagonal lattice with spacing d: row k at y0 + k d sqrt(3)/2, odd
  /// rows shifted by d/2. Appends nx * ny elements with the given origin.
  void add_hex_block(Elements &e, std::size_t nx, std::size_t ny, double x0, double y0,
                     const HexGeometry &g, Origin origin);

  /// Box that makes an nx x ny block periodic (ny must be even for periodic Y).
  Box periodic_box(std::size_t nx, std::size_t ny, double d, bool px, bool py);

  /// Links every pair of elements closer than 1.01 d (lattice neighbours), using a
  /// cell list. Pairs are ordered by (i, j), i < j. With same_origin_only, elements
  /// of different bodies (Elements::origin) stay unlinked: their interface is a
  /// contact.
  void link_neighbours(const Elements &e, Pairs &p, const Box &box, const HexGeometry &g,
                       bool same_origin_only = false);
} // namespace dem
