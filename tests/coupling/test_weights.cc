// Overlap weights (coupling/weights.h): partition of unity, the ends, and the
// cell means against a fine midpoint rule (exactness: 1e-12; the midpoint rule
// with 1e5 points is accurate to ~1e-10 h^2 / L^2, so the bound is 1e-9).
#include "coupling/weights.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
  double midpoint_mean(const coupling::OverlapWeights &w, double y, double h)
  {
    const int n = 100000;
    double s = 0;
    for (int k = 0; k < n; ++k)
      s += w.dem_weight(y - 0.5 * h + (k + 0.5) * h / n);
    return s / n;
  }
} // namespace

TEST(OverlapWeights, EndsAndPartitionOfUnity)
{
  for (auto shape : {coupling::WeightShape::linear, coupling::WeightShape::cosine})
    for (auto ends : {std::pair<double, double>{10, 16}, std::pair<double, double>{16, 10}})
    {
      const coupling::OverlapWeights w(ends.first, ends.second, shape);
      EXPECT_DOUBLE_EQ(w.fe_weight(ends.first), 1.0);
      EXPECT_DOUBLE_EQ(w.fe_weight(ends.second), 0.0);
      EXPECT_NEAR(w.fe_weight(13.0), 0.5, 1e-15);
      for (double y = 5; y <= 21; y += 0.37)
      {
        EXPECT_NEAR(w.fe_weight(y) + w.dem_weight(y), 1.0, 1e-15);
        EXPECT_GE(w.fe_weight(y), 0.0);
        EXPECT_LE(w.fe_weight(y), 1.0);
      }
    }
  EXPECT_THROW(coupling::OverlapWeights(3, 3), std::invalid_argument);
}

TEST(OverlapWeights, CellMeansAreExact)
{
  for (auto shape : {coupling::WeightShape::linear, coupling::WeightShape::cosine})
    for (auto ends : {std::pair<double, double>{10, 16}, std::pair<double, double>{16, 10}})
    {
      const coupling::OverlapWeights w(ends.first, ends.second, shape);
      double worst = 0;
      for (double y = 8; y <= 18; y += 0.173)
        for (double h : {0.5, 0.866, 2.0, 7.0})
          worst = std::max(worst, std::abs(w.dem_cell_weight(y, h) - midpoint_mean(w, y, h)));
      EXPECT_LT(worst, 1e-9);
      // a cell straddling the DEM end of a linear band: positive weight (mass)
      EXPECT_GT(w.dem_cell_weight(ends.first, 1.0), 0.0);
    }
}
