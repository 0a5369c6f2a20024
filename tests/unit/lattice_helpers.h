// Small builders shared by the DEM unit tests.
#pragma once

#include "dem/packing.h"
#include "dem/system.h"

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace test
{
  inline dem::Material bronze(double nu = 0.295, bool plastic = true)
  {
    dem::Material m;
    m.poisson_ratio = nu;
    m.plasticity = plastic;
    return m;
  }

  /// nx x ny hexagonal lattice, optionally periodic, its neighbours linked; setup() not
  /// yet called (a test may add pairs first). Returns the lattice's geometry.
  inline dem::HexGeometry lay_lattice(dem::System &s, std::size_t nx, std::size_t ny, bool px,
                                      bool py, const dem::Material &m, dem::PlaneState ps)
  {
    s.material = m;
    s.prm.plane_state = ps;
    const dem::HexGeometry g(s.prm.element_size, m.density);
    s.box = dem::periodic_box(nx, ny, g.d, px, py);
    dem::add_hex_block(s.e, nx, ny, 0.25 * g.d, 0.25 * g.d, g, dem::Origin::lower);
    dem::link_neighbours(s.e, s.p, s.box, g);
    return g;
  }

  /// nx x ny hexagonal lattice, optionally periodic; setup() called.
  inline void make_lattice(dem::System &s, std::size_t nx, std::size_t ny, bool px, bool py,
                           const dem::Material &m, dem::PlaneState ps)
  {
    lay_lattice(s, nx, ny, px, py, m, ps);
    s.setup();
  }

  /// Drives a block past yield, as bench_dem_lattice: every pair side prestrained to
  /// a deviatoric ~1.7 sigma_y of the bronze, velocity noise of standard deviation
  /// `noise` m/s (seeded), then `steps` steps.
  inline void yield_and_shake(dem::System &s, unsigned seed, double noise, int steps)
  {
    for (std::size_t k = 0; k < s.p.size(); ++k)
    {
      const double c2 = s.p.nx[k] * s.p.nx[k] - s.p.ny[k] * s.p.ny[k];
      s.p.s_ij[k] = s.p.s_ji[k] = 3.0 * 360e6 * c2;
    }
    std::mt19937 rng(seed);
    std::normal_distribution<double> v(0.0, noise);
    for (std::size_t k = 0; k < s.e.size(); ++k)
      s.e.vx[k] = v(rng), s.e.vy[k] = v(rng);
    for (int n = 0; n < steps; ++n)
      s.step();
  }

  /// The switches of a yielding-lattice case of the bit-for-bit tests (CorrectionPass,
  /// Pipeline) set on s, and its material: the bronze, with a tabulated hardening
  /// curve if asked
  inline dem::Material yielding_case(dem::System &s, dem::FaceArea areas, double w_fract,
                                     double damping, bool table)
  {
    s.prm.face_area = areas;
    s.prm.interaction.w_fract = w_fract;
    s.prm.damping_ratio = damping;
    dem::Material m = bronze();
    if (table)
      m.hardening_table = {{0.0, 360e6}, {0.002, 380e6}, {0.01, 420e6}, {0.05, 470e6}};
    return m;
  }

  /// Two arrays equal byte for byte (no tolerance: for claims of identity).
  inline bool same_bits(const std::vector<double> &a, const std::vector<double> &b)
  {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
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
