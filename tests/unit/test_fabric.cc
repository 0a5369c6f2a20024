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

namespace
{
  // The volume measures of full neighbourhoods are exact for affine motion: an affine
  // map F of a free 9 x 9 block, applied to the positions at rest, must give every
  // interior element ln J = ln det F on the first force computation.
  //  - a full hexagon (isotropic reference fabric): the split closure's metric fit
  //    (metric_fit<6>, C = sum psi_j r_j^2, the four-lane kernel of 2026-12-21);
  //  - an element given a seventh link (to the element two columns on, a welded pair
  //    in the sliding scene): its reference fabric is anisotropic, so in plane strain
  //    it takes the least-squares measure ln(det B / det R), B = sum r (x) X computed
  //    where read (least_squares_sums, since 2026-12-21), checked here against the
  //    same sum formed independently from the positions and reference vectors.
  // Tolerance 1e-12 on ln J (~0.5 %): the terms are O(d^2) sums of seven products,
  // rounding leaves ~1e-15; a dropped or wrong term of B or C moves ln J by O(1e-3)
  // (F differs from a rotation by ~1 %). Checked: the seventh pair left out of B,
  // X for Y in one of its sums, the sixth slot left out of C each fail (a transposed B
  // has the same determinant and passes).
  TEST(VolumeMeasure, FullNeighbourhoodsMeasureTheVolumeOfAnAffineMapExactly)
  {
    const double F[2][2] = {{1.012, 0.004}, {-0.003, 0.991}};
    const double lndet = std::log(F[0][0] * F[1][1] - F[0][1] * F[1][0]);
    for (auto ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
    {
      dem::System s;
      const dem::HexGeometry g = test::lay_lattice(s, 9, 9, false, false, test::bronze(), ps);
      // the element nearest the centre and the one two columns on (distance 2 d)
      auto nearest = [&](double x, double y) {
        std::size_t best = 0;
        for (std::size_t k = 1; k < s.e.size(); ++k)
          if (std::hypot(s.e.x[k] - x, s.e.y[k] - y) <
              std::hypot(s.e.x[best] - x, s.e.y[best] - y))
            best = k;
        return best;
      };
      double cx = 0, cy = 0;
      for (std::size_t k = 0; k < s.e.size(); ++k)
        cx += s.e.x[k] / s.e.size(), cy += s.e.y[k] / s.e.size();
      const std::size_t a = nearest(cx, cy);
      const std::size_t b = nearest(s.e.x[a] + 2 * g.d, s.e.y[a]);
      ASSERT_NEAR(s.e.x[b] - s.e.x[a], 2 * g.d, 1e-6 * g.d);
      s.p.add_linked(static_cast<std::int32_t>(a), static_cast<std::int32_t>(b), g.d, g.d,
                     g.face_area, s.e.x[b] - s.e.x[a], s.e.y[b] - s.e.y[a]);
      s.setup();
      ASSERT_EQ(s.linked_neighbours(a), 7);
      for (std::size_t k = 0; k < s.e.size(); ++k)
      {
        const double x = s.e.x[k], y = s.e.y[k];
        s.e.x[k] = F[0][0] * x + F[0][1] * y;
        s.e.y[k] = F[1][0] * x + F[1][1] * y;
      }
      s.compute_forces();
      std::size_t split = 0;
      for (std::size_t k = 0; k < s.e.size(); ++k)
      {
        if (k == a || k == b || s.linked_neighbours(k) != 6)
          continue;
        EXPECT_EQ(s.e.volume_measure[k], static_cast<std::uint8_t>(dem::VolumeMeasure::split));
        EXPECT_NEAR(s.e.ln_j[k], lndet, 1e-12) << "element " << k;
        ++split;
      }
      EXPECT_GE(split, 40u); // the interior of the 9 x 9 block: 7 x 7 but a and b
      if (ps == dem::PlaneState::plane_stress)
        continue; // seven links keep the pair-based closure in plane stress
      EXPECT_EQ(s.e.volume_measure[a],
                static_cast<std::uint8_t>(dem::VolumeMeasure::least_squares));
      double bxx = 0, bxy = 0, byx = 0, byy = 0, rxx = 0, rxy = 0, ryy = 0;
      for (std::size_t k = 0; k < s.p.size(); ++k)
      {
        if (static_cast<std::size_t>(s.p.i[k]) != a && static_cast<std::size_t>(s.p.j[k]) != a)
          continue;
        const double rx = s.e.x[s.p.j[k]] - s.e.x[s.p.i[k]];
        const double ry = s.e.y[s.p.j[k]] - s.e.y[s.p.i[k]];
        const double X = s.p.xref[k], Y = s.p.yref[k];
        bxx += rx * X, bxy += rx * Y, byx += ry * X, byy += ry * Y;
        rxx += X * X, rxy += X * Y, ryy += Y * Y;
      }
      const double independent = std::log((bxx * byy - bxy * byx) / (rxx * ryy - rxy * rxy));
      EXPECT_NEAR(s.e.ln_j[a], independent, 1e-13);
      EXPECT_NEAR(s.e.ln_j[a], lndet, 1e-12);
      std::printf("%s: %zu split elements, ln J of the seven-link element %.15f, "
                  "independent %.15f, ln det F %.15f\n",
                  ps == dem::PlaneState::plane_strain ? "plane strain" : "plane stress", split,
                  s.e.ln_j[a], independent, lndet);
    }
  }
} // namespace
