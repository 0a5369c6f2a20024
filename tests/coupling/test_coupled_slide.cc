// The coupled sliding scene (coupling/coupled_slide.h), issue 6:
//  - equivalence: a pressed rough contact (no sliding) gives the same normal
//    approach of the top and the same contact forces along X coupled (DEM layers
//    on FE blocks) and pure DEM, with the same boundary conditions (bottom held,
//    pressure on the top with v_x held) and enough mass damping for a static
//    pressed state; the constraint holds throughout;
//  - the damage margins of the thin-layer warning follow the layer.
#include "coupling/coupled_slide.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

namespace
{
  struct Pressed
  {
    double approach = 0, fn = 0;
    std::vector<double> cf;
  };

  dem::SlideSceneParameters press_scene()
  {
    dem::SlideSceneParameters sp;
    sp.length = 60e-6, sp.height = 80e-6; // one asperity spacing 23 um: 2-3 asperities
    sp.sm = 23e-6, sp.rmax = 5e-6, sp.seed = 1;
    sp.pressure = 36e6, sp.pressure_ramp = 5e-7;
    sp.top_pressure = true; // as the coupled model's FE top: pressure, v_x held
    return sp;
  }

  dem::DEMParameters press_dem()
  {
    dem::DEMParameters dp;
    dp.element_size = 2e-6;
    dp.plane_state = dem::PlaneState::plane_stress;
    dp.time_step_factor = 0.2;
    // alpha 1e7 1/s damps the whole-body bounce on the contacts (period ~1 us);
    // it only shapes the approach to the static state, the same in both models
    dp.mass_damping = 1e7;
    dp.damping_ratio = 0.3;         // pair damping (the FE blocks get the same fraction)
    dp.interaction.welding = false; // contacts and plasticity only: no bonds across
    dp.interaction.fracture = false;
    return dp;
  }

  dem::SlideRunParameters press_run()
  {
    dem::SlideRunParameters rp;
    rp.sliding_distance = 1e-6; // unused when pressing
    rp.output_interval = 1e-7;
    rp.press_hold = 1e-6;
    return rp;
  }

  Pressed press(dem::SlideRun &r)
  {
    r.observe();
    while (!r.done())
    {
      r.step_to_next_output();
      r.observe();
    }
    return Pressed{r.mean_approach(), r.rows.back().fn, r.mean_contact_forces()};
  }
} // namespace

TEST(CoupledSlide, PressedContactMatchesPureDem)
{
  const dem::Material mat;
  const auto sp = press_scene();
  const auto dp = press_dem();
  const auto rp = press_run();
  dem::SlideRun pure(mat, dp, sp, rp);
  const Pressed a = press(pure);
  coupling::CoupledSlideParameters cp;
  cp.dem_layer = 12e-6;
  // d = 2 um: no absorbing layer (4 h = 13.9 um would not fit the 12 um layer),
  // the rate scaled to d as slide_quick.prm does (the press is static anyway)
  cp.handshake.fine_damping_layer = 0.0, cp.handshake.fine_damping = 2e9;
  coupling::CoupledSlide cs(mat, dp, sp, rp, cp);
  const Pressed b = press(cs.run());
  const double applied = sp.pressure * pure.scene.area;
  double l1 = 0, total = 0;
  ASSERT_EQ(a.cf.size(), b.cf.size());
  for (std::size_t k = 0; k < a.cf.size(); ++k)
    l1 += std::abs(a.cf[k] - b.cf[k]), total += a.cf[k];
  std::printf("pressed contact: approach pure DEM %.6g um, coupled %.6g um (%+.2e); contact "
              "forces %.6g / %.6g N (applied %.6g N), L1 difference over bins of 2 d %.3e; "
              "top force %.6g / %.6g N; DEM elements %zu / %zu; residual %.2e\n",
              a.approach * 1e6, b.approach * 1e6, b.approach / a.approach - 1, total,
              std::accumulate(b.cf.begin(), b.cf.end(), 0.0), applied, l1 / total, a.fn, b.fn,
              pure.sys.e.size(), cs.run().sys.e.size(), cs.residual());
  // static: the top force and the transmitted contact force match the applied
  // load within 1 % (the bounce is damped; what is left is rounding of the means)
  EXPECT_NEAR(a.fn / applied, 1.0, 0.01);
  EXPECT_NEAR(b.fn / applied, 1.0, 0.01);
  EXPECT_NEAR(total / applied, 1.0, 0.01);
  // the gate: within 2 % (the quick scene measured 1.4e-4 and 8e-3)
  EXPECT_LT(std::abs(b.approach / a.approach - 1), 0.02);
  EXPECT_LT(l1 / total, 0.02);
  // the approach is mostly the asperities' plastic flattening: a real test
  EXPECT_GT(a.approach, 0.5e-6);
  // the constraint gate
  EXPECT_LT(cs.residual(), 1e-10);
  EXPECT_FALSE(cs.layer_too_thin());
}

TEST(CoupledSlide, DamageMarginsFollowTheLayer)
{
  // the same pressed scene with a 2 um and a 12 um layer: plastic work in the
  // asperities comes within Safe distance (4 d) of the band only with the thin one
  const dem::Material mat;
  const auto sp = press_scene();
  const auto dp = press_dem();
  auto rp = press_run();
  rp.press_hold = 2e-7;
  double margin[3];
  bool thin[3];
  const double layers[3] = {2e-6, 12e-6, 12e-6};
  for (int k = 0; k < 3; ++k)
  {
    coupling::CoupledSlideParameters cp;
    cp.dem_layer = layers[k];
    // no absorbing layer, but in the third run one of 1 h (d sqrt(3) = 3.46 um)
    cp.handshake.fine_damping_layer = k == 2 ? 1.0 : 0.0, cp.handshake.fine_damping = 2e9;
    coupling::CoupledSlide cs(mat, dp, sp, rp, cp);
    press(cs.run());
    margin[k] = cs.margins(true).plastic;
    thin[k] = cs.layer_too_thin();
    std::printf("layer %.3g um: plastic margin above the lower band %.3g um, too thin: %d\n%s\n",
                layers[k] * 1e6, margin[k] * 1e6, thin[k] ? 1 : 0,
                cs.thin_layer_message().c_str());
  }
  EXPECT_TRUE(thin[0]);
  EXPECT_FALSE(thin[1]);
  // the band moved down by about 10 um (rows of d sqrt(3)/2 round it)
  EXPECT_NEAR(margin[1] - margin[0], 10e-6, 2e-6);
  // the margins count from the absorbing layer's outer edge: 1 h less (the
  // damping is not exactly the same, so the plastic reach may differ by a row)
  EXPECT_NEAR(margin[1] - margin[2], std::sqrt(3.0) * 2e-6, 1e-6);
}
