// The stress recovery sigma_hat = F^+ S of an element (Eq. 1 with the fabric
// correction) on elements with few links: the fabric functions against closed forms,
// and a debris cluster that is turned rigidly while it carries a plastic stress.
#include "dem/fabric.h"
#include "lattice_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace
{
  constexpr double pi = 3.14159265358979323846;

  // w n (x) n summed over sides at the given angles, w = 1/3 (R S0 / V0 of a hexagon)
  void fabric_of(std::initializer_list<double> angles, double rot, double &a, double &b,
                 double &c)
  {
    a = b = c = 0.0;
    for (const double t : angles)
    {
      const double nx = std::cos(t + rot), ny = std::sin(t + rot);
      a += nx * nx / 3.0, b += nx * ny / 3.0, c += ny * ny / 3.0;
    }
  }

  TEST(Fabric, FullNeighbourhoodIsTheIdentityAndDoesNotAmplify)
  {
    double a, b, c;
    fabric_of({0.0, pi / 3, 2 * pi / 3, pi, 4 * pi / 3, 5 * pi / 3}, 0.3, a, b, c);
    const dem::Sym2 inv = dem::fabric_pseudo_inverse(a, b, c);
    // six sides of weight 1/3: sum n (x) n = 3 I, so F = I to round-off
    EXPECT_NEAR(inv.xx, 1.0, 1e-14);
    EXPECT_NEAR(inv.yy, 1.0, 1e-14);
    EXPECT_NEAR(inv.xy, 0.0, 1e-14);
    EXPECT_NEAR(dem::shift_gain(inv, a, b, c), 1.0, 1e-14);
    // isotropic: the rotation leaves it exactly as it is
    double ra = a, rb = b, rc = c;
    dem::rotate_reference_fabric(ra, rb, rc, 0.0, -1.0, 1.0, 0.0);
    EXPECT_EQ(ra, a);
    EXPECT_EQ(rb, b);
    EXPECT_EQ(rc, c);
  }

  // Two links 60 deg apart (a corner of a cluster): eigenvalues (1 +- 1/2) / 3. Turned
  // by 90 deg, the reference fabric's inverse meets the current fabric with the
  // eigenvalue ratio 0.5 / (1/6) = 3 along one direction: a uniform side stress comes
  // back three times too large. Turning G with the polar rotation of B = R sum X (x) X
  // restores a gain of 1.
  TEST(Fabric, TurnedTwoLinkFabricAmplifiesUnlessTheReferenceTurnsWithIt)
  {
    double ga, gb, gc, fa, fb, fc;
    fabric_of({0.0, pi / 3}, 0.0, ga, gb, gc);
    fabric_of({0.0, pi / 3}, pi / 2, fa, fb, fc);
    const double gain = dem::shift_gain(dem::fabric_pseudo_inverse(ga, gb, gc), fa, fb, fc);
    EXPECT_NEAR(gain, 3.0, 1e-12);
    EXPECT_GT(gain, dem::shift_gain_limit); // the guard of return_range would catch it
    // B = sum r (x) X with r = R X, X = (cos t, sin t) (unit length is enough)
    double bxx = 0, bxy = 0, byx = 0, byy = 0;
    for (const double t : {0.0, pi / 3})
    {
      const double X = std::cos(t), Y = std::sin(t);
      const double rx = -Y, ry = X; // R(90 deg) X
      bxx += rx * X, bxy += rx * Y, byx += ry * X, byy += ry * Y;
    }
    dem::rotate_reference_fabric(ga, gb, gc, bxx, bxy, byx, byy);
    EXPECT_NEAR(ga, fa, 1e-15);
    EXPECT_NEAR(gb, fb, 1e-15);
    EXPECT_NEAR(gc, fc, 1e-15);
    EXPECT_NEAR(dem::shift_gain(dem::fabric_pseudo_inverse(ga, gb, gc), fa, fb, fc), 1.0,
                1e-12);
  }

  // A free four-element cluster (two corner elements with two links 60 deg apart, two
  // with three) is compressed past yield, then turned rigidly through a full turn in
  // 1 deg increments. Material frame indifference: every element's von Mises stress,
  // mean stress, plastic strain and volumetric part P must come back unchanged at every
  // angle. With the reference fabric in the lab frame (the code before 2026-12-12)
  // the corner elements' sigma_hat is recovered in the wrong directions: sigma_eq
  // changes by tens of percent, and the spurious yield re-anchors P.
  TEST(Fabric, TurnedDebrisClusterKeepsItsStress)
  {
    for (const dem::PlaneState ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
    {
      dem::System s;
      s.prm.interaction.welding = false;
      s.prm.interaction.fracture = false;
      test::make_lattice(s, 2, 2, false, false, test::bronze(), ps);
      const std::size_t n = s.e.size();
      ASSERT_EQ(n, 4u);
      double cx = 0, cy = 0;
      for (std::size_t k = 0; k < n; ++k)
        cx += s.e.x[k] / n, cy += s.e.y[k] / n;
      // move all elements by x <- c + H (x - c) in small increments
      auto move = [&](double hxx, double hxy, double hyx, double hyy, double dth)
      {
        for (std::size_t k = 0; k < n; ++k)
        {
          const double X = s.e.x[k] - cx, Y = s.e.y[k] - cy;
          const double nx = hxx * X + hxy * Y, ny = hyx * X + hyy * Y;
          s.e.dx[k] = nx - X, s.e.dy[k] = ny - Y, s.e.dtheta[k] = dth;
          s.e.x[k] = cx + nx, s.e.y[k] = cy + ny, s.e.theta[k] += dth;
        }
        s.compute_forces();
      };
      // uniaxial compression in x to 0.8 % (yield at ~0.3 %), 80 increments
      for (int it = 0; it < 80; ++it)
        move(1.0 - 1e-4, 0.0, 0.0, 1.0, 0.0);
      // then held: the return map of a cluster this small settles over a few tens of
      // increments (a turn started at once sees sigma_eq settle by 8e-3 sigma_y in
      // plane strain, 2.3e-5 after 5 held increments, 6e-12 after 50)
      for (int it = 0; it < 50; ++it)
        move(1.0, 0.0, 0.0, 1.0, 0.0);
      auto invariants = [&](std::size_t k, double &seq, double &sm)
      {
        const double sx = s.e.sxx[k], sy = s.e.syy[k], sz = s.e.szz[k], txy = s.e.sxy[k];
        sm = (sx + sy + sz) / 3.0;
        seq = std::sqrt(0.5 * ((sx - sy) * (sx - sy) + (sy - sz) * (sy - sz) +
                               (sz - sx) * (sz - sx)) +
                        3.0 * txy * txy);
      };
      std::vector<double> seq0(n), sm0(n), ep0(n), p0(n);
      double ep_max = 0.0;
      for (std::size_t k = 0; k < n; ++k)
      {
        invariants(k, seq0[k], sm0[k]);
        ep0[k] = s.e.eps_p[k], p0[k] = s.e.p_side[k];
        ep_max = std::max(ep_max, ep0[k]);
      }
      ASSERT_GT(ep_max, 1e-3) << "the cluster must have yielded";
      const double dth = pi / 180.0, co = std::cos(dth), si = std::sin(dth);
      double worst_seq = 0.0, worst_sm = 0.0, worst_ep = 0.0, worst_p = 0.0;
      for (int it = 0; it < 360; ++it)
      {
        move(co, -si, si, co, dth);
        for (std::size_t k = 0; k < n; ++k)
        {
          double seq, sm;
          invariants(k, seq, sm);
          const double sy = s.material.yield_stress;
          worst_seq = std::max(worst_seq, std::abs(seq - seq0[k]) / sy);
          worst_sm = std::max(worst_sm, std::abs(sm - sm0[k]) / sy);
          worst_ep = std::max(worst_ep, std::abs(s.e.eps_p[k] - ep0[k]));
          worst_p = std::max(worst_p, std::abs(s.e.p_side[k] - p0[k]) / sy);
        }
      }
      std::printf("%s: eps_p max %.2e; over a full turn: |d sigma_eq| %.2e, |d sigma_m| %.2e, "
                  "|d P| %.2e (of sigma_y), |d eps_p| %.2e\n",
                  ps == dem::PlaneState::plane_stress ? "plane stress" : "plane strain", ep_max,
                  worst_seq, worst_sm, worst_p, worst_ep);
      // a rigid turn changes no length, so the pair law's sides do not change; what is
      // left is the round-off of 360 incremental rotations (measured 6e-12 of sigma_y;
      // the lab-frame fabric gave 0.69 in plane stress and 1.8e16 in plane strain)
      EXPECT_LT(worst_seq, 1e-9);
      EXPECT_LT(worst_sm, 1e-9);
      EXPECT_LT(worst_p, 1e-9);
      EXPECT_LT(worst_ep, 1e-12);
    }
  }
} // namespace
