// Boundary groups (issue 2): applied force per element and a rigid platen under a
// total force, checked against Newton's laws and static equilibrium.
#include "lattice_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

TEST(BoundaryGroups, AppliedForcePerElementAcceleratesTheBodyAndDoesWork)
{
  dem::System s;
  test::make_lattice(s, 10, 10, false, false, test::bronze(0.295, false),
                     dem::PlaneState::plane_stress);
  dem::BoundaryGroup g;
  g.name = "pull";
  g.kind = dem::GroupKind::force;
  g.fx = 1e-6, g.fy = -2e-6; // N per element
  for (std::size_t k = 0; k < s.e.size(); ++k)
    g.members.push_back(k);
  s.groups.clear();
  s.add_group(g);
  s.setup();
  const int steps = 2000;
  for (int it = 0; it < steps; ++it)
    s.step();
  double px = 0, py = 0, mass = 0;
  for (std::size_t k = 0; k < s.e.size(); ++k)
    px += s.e.mass[k] * s.e.vx[k], py += s.e.mass[k] * s.e.vy[k], mass += s.e.mass[k];
  const double t = steps * s.dt(), n = static_cast<double>(s.e.size());
  // uniform body force: momentum = F t exactly (round-off only)
  EXPECT_NEAR(px, n * g.fx * t, 1e-10 * n * std::abs(g.fx) * t);
  EXPECT_NEAR(py, n * g.fy * t, 1e-10 * n * std::abs(g.fy) * t);
  // rigid acceleration: the work done equals the kinetic energy, no strain energy
  const auto en = s.energy_report();
  EXPECT_NEAR(en.kinetic, en.external, 1e-9 * en.external);
  EXPECT_LT(en.elastic, 1e-9 * en.external);
}

TEST(BoundaryGroups, RigidPlatenUnderTotalForceReachesStaticEquilibrium)
{
  for (auto ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
  {
    dem::System s;
    s.prm.damping_ratio = 0.3; // quasi-static settling
    const std::size_t nx = 16, ny = 24;
    test::make_lattice(s, nx, ny, false, false, test::bronze(0.295, false), ps);
    dem::BoundaryGroup base, platen;
    base.name = "base";
    base.kind = dem::GroupKind::kinematic; // fixed in x, y and rotation
    platen.name = "platen";
    platen.kind = dem::GroupKind::platen;
    const double pressure = 36e6; // the paper's 10 % sigma_y
    const double width = nx * s.prm.element_size, thickness = s.prm.element_size;
    platen.fy_total = -pressure * width * thickness;
    platen.ramp_time = 2e-8;
    for (std::size_t c = 0; c < nx; ++c)
      base.members.push_back(c), platen.members.push_back((ny - 1) * nx + c);
    s.add_group(base);
    const std::size_t gp = s.add_group(platen);
    s.setup();
    for (int it = 0; it < 20000; ++it)
      s.step();
    // equilibrium: the lattice pushes back on the platen with the applied force
    EXPECT_NEAR(s.groups[gp].reaction_y, -platen.fy_total, 1e-3 * std::abs(platen.fy_total));
    // nearly at rest: 1 cm/s of residual vibration is rho c v = 0.35 MPa, 1 % of p
    EXPECT_LT(std::abs(s.groups[gp].platen_vy), 1e-2);
    // static equilibrium inside: the pair forces across the mid-height section add
    // up to the applied force (the pairs between rows ny/2 - 1 and ny/2), 1e-3
    const std::size_t r0 = ny / 2 - 1;
    double fy = 0;
    for (std::size_t k = 0; k < s.p.size(); ++k)
    {
      const std::size_t ra = s.p.i[k] / nx, rb = s.p.j[k] / nx;
      if (std::min(ra, rb) != r0 || std::max(ra, rb) != r0 + 1)
        continue;
      const double sig = 0.5 * (s.p.s_ij[k] + s.p.s_ji[k]), tau = 0.5 * (s.p.t_ij[k] + s.p.t_ji[k]);
      const double area = s.p.area0[k] * 0.5 *
                          (std::exp(s.e.ln_j[s.p.i[k]]) * s.e.radius[s.p.i[k]] / s.p.q_ij[k] +
                           std::exp(s.e.ln_j[s.p.j[k]]) * s.e.radius[s.p.j[k]] / s.p.q_ji[k]);
      // y force on the upper element (the pair vector points from i to j)
      const double sign = rb > ra ? -1.0 : 1.0;
      fy += sign * area * (sig * s.p.ny[k] + tau * s.p.nx[k]);
    }
    // plane stress: the thickness change (~1e-4) enters the face areas
    double syy = 0;
    for (std::size_t r = ny / 3; r < 2 * ny / 3; ++r)
      for (std::size_t c = nx / 4; c < 3 * nx / 4; ++c)
        syy += s.e.syy[r * nx + c] / ((ny / 3) * (nx / 2));
    std::printf("%s: platen reaction / applied %.6f, section force / applied %.6f, interior "
                "Eq. 1 sigma_yy %.4g MPa\n",
                ps == dem::PlaneState::plane_strain ? "plane strain" : "plane stress",
                s.groups[gp].reaction_y / -platen.fy_total, fy / -platen.fy_total, syy / 1e6);
    EXPECT_NEAR(fy / -platen.fy_total, 1.0, 2e-3) << int(ps); // residual vibration: 4e-4
  }
}
