// Contact search (issue 3, test 6): the cell-list candidate pairs equal brute force on
// random dense and sparse configurations, across the periodic boundary too; between
// rebuilds every contact stays in the candidate list.
#include "dem/contact_search.h"
#include "dem/packing.h"

#include <gtest/gtest.h>

#include <random>

namespace
{
  dem::Elements random_elements(std::size_t n, double lx, double ly, double r, unsigned seed)
  {
    dem::Elements e;
    e.resize(n);
    e.n_local = n;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(0.0, lx), uy(0.0, ly);
    for (std::size_t k = 0; k < n; ++k)
      e.x[k] = ux(rng), e.y[k] = uy(rng), e.radius[k] = r;
    return e;
  }

  std::vector<std::pair<int, int>> contacts(const dem::Elements &e, const dem::Box &box,
                                            const std::vector<std::pair<int, int>> &from)
  {
    std::vector<std::pair<int, int>> out;
    for (auto [a, b] : from)
    {
      double dx = e.x[b] - e.x[a], dy = e.y[b] - e.y[a];
      box.minimum_image(dx, dy);
      const double rr = e.radius[a] + e.radius[b];
      if (dx * dx + dy * dy < rr * rr)
        out.emplace_back(a, b);
    }
    return out;
  }
} // namespace

TEST(ContactSearch, CandidatesEqualBruteForceDenseAndSparsePeriodic)
{
  const double d = 1e-6, r = 0.5 * d;
  struct Case
  {
    std::size_t n;
    double lx, ly;
    bool py;
  };
  // dense (~1 element per d^2), sparse (~0.05), a narrow periodic box (2 cells)
  for (const Case c : {Case{2000, 50e-6, 40e-6, false}, Case{300, 80e-6, 70e-6, false},
                       Case{400, 2.5e-6, 160e-6, false}, Case{1500, 40e-6, 40e-6, true}})
    for (unsigned seed : {1u, 2u, 3u})
    {
      dem::Box box;
      box.lx = c.lx, box.ly = c.ly, box.periodic_x = true, box.periodic_y = c.py;
      dem::Elements e = random_elements(c.n, c.lx, c.ly, r, seed);
      dem::ContactSearch cs;
      cs.setup(r, 0.2 * d);
      cs.update(e, box);
      const auto brute = dem::ContactSearch::brute_force(e, box, cs.cutoff());
      EXPECT_EQ(cs.candidates(), brute) << "n " << c.n << " seed " << seed;
      bool across = false;
      for (auto [a, b] : brute)
        across |= std::abs(e.x[b] - e.x[a]) > 0.5 * c.lx;
      if (c.n >= 1500)
        EXPECT_TRUE(across); // the periodic boundary was exercised

      // moves below skin / 2: no rebuild, and every contact is still a candidate
      std::mt19937 rng(seed + 100);
      std::uniform_real_distribution<double> u(-0.07 * d, 0.07 * d); // |move| < 0.1 d = skin/2
      for (int step = 0; step < 3; ++step)
      {
        for (std::size_t k = 0; k < e.size(); ++k)
          e.x[k] += u(rng) / 3.0, e.y[k] += u(rng) / 3.0;
        EXPECT_FALSE(cs.update(e, box));
        EXPECT_EQ(contacts(e, box, cs.candidates()),
                  contacts(e, box, dem::ContactSearch::brute_force(e, box, 2 * r)));
      }
      // one element moves by more than skin / 2: rebuild
      e.x[0] += 0.15 * d;
      EXPECT_TRUE(cs.update(e, box));
      EXPECT_EQ(cs.candidates(), dem::ContactSearch::brute_force(e, box, cs.cutoff()));
    }
}
