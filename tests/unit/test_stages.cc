// Stage detection on constructed COF curves (dem/stages.h): a rise, a fall and a
// plateau with seeded noise; a slow ramp; a steady curve; a short run that never
// settles.
#include "dem/stages.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <random>

namespace
{
  // n points over [0, L] (the first at L / n: the app's rows start after the ramp's
  // first output), COF = f(s) + uniform noise of half-width a
  void curve(std::size_t n, double L, const std::function<double(double)> &f, double a,
             std::vector<double> &s, std::vector<double> &c)
  {
    std::mt19937_64 rng(20261212);
    std::uniform_real_distribution<double> u(-a, a);
    s.clear(), c.clear();
    for (std::size_t i = 1; i <= n; ++i)
    {
      const double x = L * static_cast<double>(i) / static_cast<double>(n);
      s.push_back(x), c.push_back(f(x) + u(rng));
    }
  }

  void print(const char *name, const dem::StageSplit &r)
  {
    std::printf("%s: %s; stage I ends %.1f um, stage III starts %.1f um; mean COF %.3f / "
                "%.3f / %.3f (%zu / %zu / %zu points, window %zu)\n",
                name, r.description().c_str(), r.stage_i_end * 1e6, r.stage_iii_start * 1e6,
                r.mean_cof[0], r.mean_cof[1], r.mean_cof[2], r.points[0], r.points[1],
                r.points[2], r.window_used);
  }

  // The paper's Fig. 6 in outline: 900 um, COF 0.3 -> 1.3 over the first 100 um, down
  // to 0.7 by 400 um, then steady at 0.7; noise of half-width 0.5 (standard deviation
  // 0.29, like the quick scene's instantaneous COF), 1800 points.
  TEST(Stages, RiseFallAndPlateauAreFound)
  {
    std::vector<double> s, c;
    curve(1800, 900e-6,
          [](double x)
          {
            if (x < 100e-6)
              return 0.3 + 1.0 * x / 100e-6;
            if (x < 400e-6)
              return 1.3 - 0.6 * (x - 100e-6) / 300e-6;
            return 0.7;
          },
          0.5, s, c);
    const dem::StageSplit r = dem::detect_stages(s, c);
    print("rise, fall, plateau", r);
    EXPECT_TRUE(r.peak_found);
    EXPECT_TRUE(r.steady_found);
    // the 100-point (50 um) centred mean of the tent peaks within a few um of its apex
    // (the steeper rise shifts it back); the noise on the mean is 0.29 / 10 = 0.03,
    // against a slope of 0.002 / um after the apex: +-25 um covers both
    EXPECT_NEAR(r.stage_i_end, 100e-6, 25e-6);
    // the fall comes within the band plus the noise allowance (0.15 x 0.7 + 3 x 0.029
    // = 0.19) of the plateau at 305 um, within the band alone at 348 um; the moving
    // mean's half width (25 um) shifts either: 280-373 um, and +-30 um more for the
    // trend rule and the noise
    EXPECT_GT(r.stage_iii_start, 250e-6);
    EXPECT_LT(r.stage_iii_start, 400e-6);
    // the plateau's mean over >= 1000 points: standard error 0.29 / sqrt(1000) = 0.009,
    // plus what the tail of the fall adds if stage III starts early (<= 0.01): 0.03
    EXPECT_NEAR(r.mean_cof[2], 0.7, 0.03);
    EXPECT_GT(r.mean_cof[1], r.mean_cof[2]);
  }

  // A ramp from 0.3 to 2.0 over the run has no steady stage: over its last quarter it
  // stays within +-12 % of its mean, inside the band, but its trend leaves the band.
  TEST(Stages, ASlowRampIsNotSteady)
  {
    std::vector<double> s, c;
    curve(1800, 900e-6, [](double x) { return 0.3 + 1.7 * x / 900e-6; }, 0.5, s, c);
    const dem::StageSplit r = dem::detect_stages(s, c);
    print("ramp", r);
    EXPECT_FALSE(r.steady_found);
    EXPECT_FALSE(r.peak_found); // its largest mean in the first half is below the end
  }

  // A curve that is steady from the start: no stage I, stage III from (nearly) the
  // start: within the first 10 % (the moving mean starts half a window in).
  TEST(Stages, ASteadyCurveHasNoStageI)
  {
    std::vector<double> s, c;
    // mean 0.8: the band (0.12) is wider than the noise allowance (3 x 0.29 / 10)
    curve(1800, 900e-6, [](double) { return 0.8; }, 0.5, s, c);
    const dem::StageSplit r = dem::detect_stages(s, c);
    print("steady", r);
    EXPECT_FALSE(r.peak_found);
    EXPECT_TRUE(r.steady_found);
    EXPECT_LT(r.stage_iii_start, 90e-6);
    EXPECT_NEAR(r.mean_cof[2], 0.8, 0.03); // standard error 0.007
  }

  // A short run like the quick scene (40 um, 200 points): the COF peaks at 8 um and is
  // still falling at the end. Stage III is not called, and the report says why.
  TEST(Stages, AShortNoisyRunReportsStageIIIAsNotResolved)
  {
    std::vector<double> s, c;
    curve(200, 40e-6,
          [](double x) { return x < 8e-6 ? 0.3 + 0.8 * x / 8e-6 : 1.1 - 0.6 * (x - 8e-6) / 32e-6; },
          0.5, s, c);
    const dem::StageSplit r = dem::detect_stages(s, c);
    print("short, falling", r);
    EXPECT_TRUE(r.peak_found);
    EXPECT_FALSE(r.steady_found);
    // the window is 20 points (4 um): three standard errors of its mean (0.19) exceed
    // the band (0.15 x ~0.6): stage III cannot be resolved, and the report says which
    // window would (about (0.19 / 0.09)^2 x 20 = 90 points)
    EXPECT_TRUE(r.noise_limited);
    EXPECT_GT(r.window_needed, 40u);
    EXPECT_LT(r.window_needed, 200u);
    EXPECT_NE(r.description().find("III not resolved"), std::string::npos);
    // its mean's noise 0.29 / sqrt(20) = 0.065: the largest of ~10 such windows can
    // sit where the true mean is 2.5 x 0.065 = 0.16 below the apex, 8.5 um down the
    // fall (0.019 / um): 8 um + 10 um
    EXPECT_GT(r.stage_i_end, 5e-6);
    EXPECT_LT(r.stage_i_end, 18e-6);
    EXPECT_EQ(r.points[2], 0u);
  }

  TEST(Stages, BadInputIsRefused)
  {
    EXPECT_THROW(dem::detect_stages({1.0, 2.0}, {0.5}), std::invalid_argument);
    dem::StageParameters p;
    p.band = 0.0;
    EXPECT_THROW(dem::detect_stages({1.0}, {0.5}, p), std::invalid_argument);
  }
} // namespace
