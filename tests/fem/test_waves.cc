// Issue 5, test 3 (waves): P and S pulses down a periodic column (4 cells wide,
// so the waves are plane), speeds from the centroid times of the pulse's v^2 at
// two rows, and the reflection at the fixed base.
//
// Tolerances:
//  - speed within 2 % (the issue's). The pulse spans 30 cells; lumped Q1 is
//    dispersive, the pulse centroid travels at the group speed c cos(kh/2),
//    ~0.5 % slow for these wavelengths.
//  - at a fixed base the velocity reverses and the stress keeps its sign; the
//    reflected peak velocity within 5 % of the incident one (dispersion widens
//    the pulse and lowers its peak over the extra 300 cells it travels).
#include "fem_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace
{
  struct Monitor
  {
    double y;
    std::vector<double> t, v, s;
  };

  void wave(dem::PlaneState ps, bool shear)
  {
    const dem::Material m = test::bronze();
    const double h = 1e-6, H = 400e-6;
    fem::MeshParameters mp;
    mp.length = 4 * h, mp.height = H, mp.face_size = h, mp.fine_face = fem::FineFace::none;
    mp.periodic = true;
    fem::FEMParameters fp;
    fp.plane_state = ps;
    fem::Block b(MPI_COMM_WORLD, m, fp, mp);
    const double c_exact = shear ? std::sqrt(m.shear_modulus() / m.density)
                                 : std::sqrt(b.material().p_wave_modulus() / m.density);
    const double T = 30 * h / c_exact, p0 = 10e6;
    dealii::Tensor<1, 2> dir;
    dir[shear ? 0 : 1] = shear ? p0 : -p0; // P: compressive push down; S: shear in +X
    b.apply_traction(fem::Block::top, dir,
                     [T](double t)
                     {
                       const double s = t < T ? std::sin(M_PI * t / T) : 0.0;
                       return s * s;
                     });
    b.prescribe_velocity(fem::Block::bottom, 0, [](double) { return 0.0; });
    b.prescribe_velocity(fem::Block::bottom, 1, [](double) { return 0.0; });
    b.initialize();
    std::vector<Monitor> mon = {{300e-6, {}, {}, {}}, {150e-6, {}, {}, {}}};
    const double t_end = (H + 150e-6) / c_exact + T + 20 * h / c_exact;
    while (b.time() < t_end)
    {
      b.step();
      for (auto &mo : mon)
      {
        const auto a = b.average([&](const dealii::Point<2> &p)
                                 { return std::abs(p[1] - mo.y) < 0.5 * h; });
        mo.t.push_back(b.time());
        mo.v.push_back(shear ? a.vx : a.vy);
        mo.s.push_back(shear ? a.sxy : a.syy);
      }
    }
    // centroid time of v^2 and the signed extremes inside a window around the
    // expected passage (incident: (H - y)/c; reflected: (H + y)/c)
    auto passage = [&](const Monitor &mo, double t_mid, double &tc, double &vpk, double &spk)
    {
      double w = 0, wt = 0;
      vpk = spk = 0;
      for (std::size_t k = 0; k < mo.t.size(); ++k)
        if (std::abs(mo.t[k] - t_mid) < 0.5 * T + 40 * h / c_exact)
        {
          const double v2 = mo.v[k] * mo.v[k];
          w += v2, wt += v2 * mo.t[k];
          if (std::abs(mo.v[k]) > std::abs(vpk))
            vpk = mo.v[k];
          if (std::abs(mo.s[k]) > std::abs(spk))
            spk = mo.s[k];
        }
      tc = wt / w;
    };
    double t1, t2, v1, v2, s1, s2, tr, vr, sr;
    passage(mon[0], (H - mon[0].y) / c_exact + 0.5 * T, t1, v1, s1);
    passage(mon[1], (H - mon[1].y) / c_exact + 0.5 * T, t2, v2, s2);
    passage(mon[1], (H + mon[1].y) / c_exact + 0.5 * T, tr, vr, sr);
    const double c = (mon[0].y - mon[1].y) / (t2 - t1);
    std::printf("%s wave, %s: speed %.6g m/s (exact %.6g, %+.3f %%); at y = 150 um incident v "
                "%.4g, stress %.4g; reflected v %.4g, stress %.4g (|v| ratio %.4f)\n",
                shear ? "S" : "P", test::name(ps), c, c_exact, 100 * (c / c_exact - 1), v2, s2,
                vr, sr, std::abs(vr / v2));
    EXPECT_NEAR(c, c_exact, 0.02 * c_exact);
    // incident: P pushes down (v < 0, compressive), S shears in +X (v > 0, sxy > 0)
    const double sg = shear ? 1.0 : -1.0;
    EXPECT_GT(sg * v2, 0);
    EXPECT_GT(sg * s2, 0);
    // fixed base: velocity reverses, stress keeps its sign
    EXPECT_LT(vr * v2, 0);
    EXPECT_GT(sr * s2, 0);
    EXPECT_NEAR(std::abs(vr / v2), 1.0, 0.05);
  }
} // namespace

TEST(FemWaves, PWavePlaneStrain) { wave(dem::PlaneState::plane_strain, false); }
TEST(FemWaves, PWavePlaneStress) { wave(dem::PlaneState::plane_stress, false); }
TEST(FemWaves, SWavePlaneStrain) { wave(dem::PlaneState::plane_strain, true); }
