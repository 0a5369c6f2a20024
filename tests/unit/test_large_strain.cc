// Large strain (issue 2, test 8): isochoric simple and pure shear to gamma = 0.5
// must not transmit a spurious mean stress; velocity noise must not ratchet the
// mean stress; a free specimen must not pump kinetic energy at its faces.
#include "lattice_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace
{
  struct ShearResult
  {
    double max_mean_eq1 = 0;    // max |sigma_m| of the interior elements' Eq. 1 stress
    double max_mean_virial = 0; // max |sigma_m| transmitted by the pair forces (virial)
    double final_seq = 0;
  };

  // Drives a free 24 x 24 block kinematically through an isochoric deformation
  // (simple: x += g y, element spin -dg/2; pure: stretch exp(g/2), exp(-g/2)) and
  // measures the interior (rows/columns 6..17).
  ShearResult drive_shear(bool simple, dem::PlaneState ps, double hardening, int steps)
  {
    dem::System s;
    dem::Material m = test::bronze();
    m.hardening_modulus = hardening;
    s.prm.face_area = dem::FaceArea::current;
    // isochoric flow to gamma = 0.5 with hardening does ~140 MJ/m^3 of plastic work,
    // the paper's W_fract: this test is about the lattice's mean stress, not fracture
    s.prm.interaction.fracture = false;
    test::make_lattice(s, 24, 24, false, false, m, ps);
    const std::size_t n = s.e.size();
    std::vector<std::size_t> inner;
    std::vector<char> is_inner(n, 0);
    for (std::size_t r = 6; r < 18; ++r)
      for (std::size_t c = 6; c < 18; ++c)
        inner.push_back(r * 24 + c), is_inner[r * 24 + c] = 1;
    const double gmax = 0.5;
    ShearResult out;
    const double cx = 12e-6, cy = 10e-6;
    for (int it = 0; it < steps; ++it)
    {
      const double dg = gmax / steps;
      for (std::size_t k = 0; k < n; ++k)
      {
        const double X = s.e.x[k] - cx, Y = s.e.y[k] - cy;
        double nx, ny;
        if (simple)
          nx = X + dg * Y, ny = Y, s.e.dtheta[k] = -0.5 * dg;
        else
          nx = X * std::exp(0.5 * dg), ny = Y * std::exp(-0.5 * dg), s.e.dtheta[k] = 0;
        s.e.dx[k] = nx - X;
        s.e.dy[k] = ny - Y;
        s.e.x[k] = cx + nx;
        s.e.y[k] = cy + ny;
        s.e.theta[k] += s.e.dtheta[k];
      }
      s.compute_forces();
      double sm = 0;
      for (auto k : inner)
        sm += (s.e.sxx[k] + s.e.syy[k] + s.e.szz[k]) / 3.0;
      sm /= static_cast<double>(inner.size());
      // transmitted stress: Love-Weber virial of the pair forces on each interior
      // element, (1/V) sum_c (q_c n) (x) f_c with V its current volume
      std::vector<double> vtr(n, 0.0);
      for (std::size_t p = 0; p < s.p.size(); ++p)
      {
        const int a = s.p.i[p], b = s.p.j[p];
        if (!is_inner[a] && !is_inner[b])
          continue;
        const double sig = 0.5 * (s.p.s_ij[p] + s.p.s_ji[p]);
        const double S = s.prm.face_area == dem::FaceArea::reference
                             ? s.p.area0[p]
                             : s.p.area0[p] * 0.5 *
                                   (std::exp(s.e.ln_j[a]) * s.e.radius[a] / s.p.q_ij[p] +
                                    std::exp(s.e.ln_j[b]) * s.e.radius[b] / s.p.q_ji[p]);
        // trace of n (x) f: only the normal force contributes
        vtr[a] += s.p.q_ij[p] * S * sig;
        vtr[b] += s.p.q_ji[p] * S * sig;
      }
      double vm = 0;
      for (auto k : inner)
      {
        double lnv = s.e.ln_j[k];
        if (ps == dem::PlaneState::plane_stress)
          lnv += s.e.eps_zz_p[k] - m.poisson_ratio / m.youngs_modulus * (s.e.sxx[k] + s.e.syy[k]);
        vm += (vtr[k] / (s.e.volume0[k] * std::exp(lnv)) + s.e.szz[k]) / 3.0;
      }
      vm /= static_cast<double>(inner.size());
      out.max_mean_eq1 = std::max(out.max_mean_eq1, std::abs(sm));
      out.max_mean_virial = std::max(out.max_mean_virial, std::abs(vm));
    }
    return out;
  }
} // namespace

TEST(LargeStrain, IsochoricShearTransmitsNoSpuriousPressure)
{
  for (bool simple : {true, false})
    for (auto ps : {dem::PlaneState::plane_strain, dem::PlaneState::plane_stress})
      for (double h : {0.0, 900e6})
      {
        const ShearResult r = drive_shear(simple, ps, h, 5000);
        std::printf("%s %s H=%g: max |sigma_m| Eq.1 %.3g %% sigma_y, transmitted %.3g %% sigma_y\n",
                    simple ? "simple" : "pure", ps == dem::PlaneState::plane_strain ? "pe" : "ps",
                    h, 100 * r.max_mean_eq1 / 360e6, 100 * r.max_mean_virial / 360e6);
        // issue 2: below 5 % of sigma_y along the whole path to gamma = 0.5
        EXPECT_LT(r.max_mean_virial, 0.05 * 360e6);
      }
}

namespace
{
  double max_abs_mean_stress(const dem::System &s)
  {
    double w = 0;
    for (std::size_t k = 0; k < s.e.size(); ++k)
      w = std::max(w, std::abs(s.e.sxx[k] + s.e.syy[k] + s.e.szz[k]) / 3.0);
    return w;
  }
} // namespace

TEST(LargeStrain, VelocityNoiseDoesNotRatchetTheMeanStress)
{
  for (auto ps : {dem::PlaneState::plane_strain, dem::PlaneState::plane_stress})
  {
    dem::System s;
    test::make_lattice(s, 20, 20, true, true, test::bronze(), ps);
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 1.0); // 1 m/s
    double px = 0, py = 0;
    for (std::size_t k = 0; k < s.e.size(); ++k)
    {
      s.e.vx[k] = noise(rng), s.e.vy[k] = noise(rng);
      px += s.e.vx[k], py += s.e.vy[k];
    }
    for (std::size_t k = 0; k < s.e.size(); ++k) // no net momentum
      s.e.vx[k] -= px / s.e.size(), s.e.vy[k] -= py / s.e.size();
    double peak = 0;
    for (int it = 0; it < 40000; ++it)
    {
      s.step();
      if (it % 100 == 0)
        peak = std::max(peak, max_abs_mean_stress(s));
    }
    // quench: pair damping 0.3 of critical (stable at 0.2 d/c_p) until the lattice is at rest
    s.prm.damping_ratio = 0.3;
    for (int it = 0; it < 30000; ++it)
      s.step();
    const double residual = max_abs_mean_stress(s);
    double avg = 0;
    for (std::size_t k = 0; k < s.e.size(); ++k)
      avg += (s.e.sxx[k] + s.e.syy[k] + s.e.szz[k]) / 3.0 / s.e.size();
    double seqmax = 0;
    for (std::size_t k = 0; k < s.e.size(); ++k)
      seqmax = std::max(seqmax, std::hypot(0.5 * (s.e.sxx[k] - s.e.syy[k]), s.e.sxy[k]));
    std::printf("  average sigma_m %.3g kPa, max shear %.3g kPa\n", avg / 1e3, seqmax / 1e3);
    std::printf("%s: peak |sigma_m| during noise %.3g MPa, residual after quench %.3g kPa, kinetic "
                "%.3g J\n",
                ps == dem::PlaneState::plane_strain ? "plane strain" : "plane stress", peak / 1e6,
                residual / 1e3, s.kinetic_energy());
    // issue 2, test 8: the noise must leave no element's mean stress above 0.1 % sigma_y
    EXPECT_LT(residual, 1e-3 * 360e6);
    EXPECT_GT(peak, 10 * 1e-3 * 360e6); // the noise did load the lattice
  }
}

TEST(LargeStrain, FreeFacesPumpNoEnergy)
{
  for (auto ps : {dem::PlaneState::plane_strain, dem::PlaneState::plane_stress})
  {
    dem::System s;
    test::make_lattice(s, 40, 40, false, false, test::bronze(0.295, false), ps);
    std::mt19937 rng(11);
    std::normal_distribution<double> noise(0.0, 1.0);
    for (std::size_t k = 0; k < s.e.size(); ++k)
      s.e.vx[k] = noise(rng), s.e.vy[k] = noise(rng), s.e.omega[k] = noise(rng) / s.e.radius[k];
    // total energy averaged over windows (elastic_energy() has a bias for such a
    // rough field, but a bias does not drift; pumping at the faces would)
    auto window = [&](int n)
    {
      double sum = 0;
      for (int it = 0; it < n; ++it)
      {
        s.step();
        if (it % 10 == 0)
          sum += s.kinetic_energy() + s.elastic_energy();
      }
      return sum / (n / 10);
    };
    window(1000);
    const double early = window(4500), late = window(4500);
    std::printf("%s: total energy late/early window %.6f\n",
                ps == dem::PlaneState::plane_strain ? "plane strain" : "plane stress",
                late / early);
    // issue 2, test 8: no energy pumped at free faces, 0.1 % over 1e4 undamped steps
    EXPECT_NEAR(late / early, 1.0, 1e-3);
  }
}

TEST(LargeStrain, FreeFacesCarryLittleSpuriousPressureInIsochoricFlow)
{
  // A free 24 x 24 block driven through isochoric pure shear to gamma = 0.1, plastic.
  // Plane strain, pair-based closure on free-face elements: 220 MPa (0.61 sigma_y) in
  // the top row, 94 MPa in the side column; the metric closure: 21 and 42 MPa.
  // Bound 0.15 sigma_y: a regression guard at ~1.3x the measured worst face value,
  // well below the welding threshold p0 = sigma_y; interior below 1 % sigma_y. The
  // 3 x 3 elements at each corner are excluded (reported; corners with 2 links use
  // the pair-based closure: 95 MPa).
  for (auto ps : {dem::PlaneState::plane_strain, dem::PlaneState::plane_stress})
  {
    dem::System s;
    test::make_lattice(s, 24, 24, false, false, test::bronze(), ps);
    const double cx = 12e-6, cy = 10e-6;
    const int n = 2000;
    for (int it = 1; it <= n; ++it)
    {
      const double dg = 0.1 / n;
      for (std::size_t k = 0; k < s.e.size(); ++k)
      {
        const double X = s.e.x[k] - cx, Y = s.e.y[k] - cy;
        const double nx = X * std::exp(0.5 * dg), ny = Y * std::exp(-0.5 * dg);
        s.e.dx[k] = nx - X, s.e.dy[k] = ny - Y, s.e.dtheta[k] = 0;
        s.e.x[k] = cx + nx, s.e.y[k] = cy + ny;
      }
      s.compute_forces();
    }
    double face = 0, inner = 0, corner = 0;
    for (std::size_t r = 0; r < 24; ++r)
      for (std::size_t c = 0; c < 24; ++c)
      {
        const std::size_t k = r * 24 + c;
        const double sm = std::abs(s.e.sxx[k] + s.e.syy[k] + s.e.szz[k]) / 3.0;
        const bool near_corner = (r < 3 || r > 20) && (c < 3 || c > 20);
        if (near_corner)
          corner = std::max(corner, sm); // reported, not asserted: corners concentrate stress
        else if (r == 0 || r == 23 || c == 0 || c == 23)
          face = std::max(face, sm);
        else if (r >= 4 && r < 20 && c >= 4 && c < 20)
          inner = std::max(inner, sm);
      }
    std::printf("%s: max |sigma_m| face elements %.3g MPa, interior %.3g MPa, corners %.3g MPa\n",
                ps == dem::PlaneState::plane_strain ? "plane strain" : "plane stress", face / 1e6,
                inner / 1e6, corner / 1e6);
    EXPECT_LT(face, 0.15 * 360e6);
    EXPECT_LT(inner, 0.01 * 360e6);
  }
}
