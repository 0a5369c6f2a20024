// The interleaved passes of a force computation (dem/pass_schedule.h, 2026-12-21).
// PassSchedule: on pair lists of several shapes (a lattice numbered row by row, pairs
// between random elements in random order, elements without pairs, no pairs at all),
// every item of every pass must run exactly once, each pass in index order, and only
// after the pass before it has done what the item depends on; on the lattice the
// first pass must run only a few rows ahead of the last (the point of it).
// System: the interleaved passes must give the passes run one after the other
// (System::sequential_passes) bit for bit (operator== on the bytes, no tolerance:
// the claim is identity), in both plane states, with free faces and in a strip
// periodic in x, with a tabulated hardening curve, the reference face areas, noise
// with pair damping, and a work to fracture low enough that pairs start breaking
// (breaking pairs are outside the lattice: the passes then go back to the sequence).
// The lattice is long enough (40 x 240) that the scratch by pair goes round its ring.
#include "dem/pass_schedule.h"
#include "lattice_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace
{
  using dem::PassKind;

  struct Graph
  {
    std::size_t n = 0;
    std::vector<std::int32_t> i, j;
  };

  /// Pairs (k, k + 1) and (k, k + w), (k, k + w + 1) of an n = w x h grid, by k
  Graph grid(std::size_t w, std::size_t h)
  {
    Graph g;
    g.n = w * h;
    for (std::size_t k = 0; k < g.n; ++k)
      for (std::size_t o : {std::size_t(1), w, w + 1})
        if (k + o < g.n)
          g.i.push_back(static_cast<std::int32_t>(k)), g.j.push_back(static_cast<std::int32_t>(k + o));
    return g;
  }

  /// np pairs between random elements, in random order (elements may have none)
  Graph scattered(std::size_t n, std::size_t np, unsigned seed)
  {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<std::int32_t> el(0, static_cast<std::int32_t>(n) - 1);
    Graph g;
    g.n = n;
    for (std::size_t k = 0; k < np; ++k)
    {
      const std::int32_t a = el(rng);
      std::int32_t b = el(rng);
      if (b == a)
        b = (a + 1) % static_cast<std::int32_t>(n);
      g.i.push_back(a), g.j.push_back(b);
    }
    return g;
  }

  /// Runs the schedule on g with the given passes and checks every call against the
  /// dependencies; returns the window
  std::size_t check(const Graph &g, const std::vector<PassKind> &kinds)
  {
    const std::size_t np = g.i.size();
    std::vector<std::vector<std::size_t>> pairs_of(g.n);
    for (std::size_t k = 0; k < np; ++k)
      pairs_of[g.i[k]].push_back(k), pairs_of[g.j[k]].push_back(k);
    dem::PassSchedule s;
    s.build(g.n, np, g.i.data(), g.j.data());
    EXPECT_TRUE(s.built_for(g.n, np));
    std::vector<std::size_t> done(kinds.size(), 0);
    std::size_t calls = 0, span = 0;
    const auto first_pairs = std::find(kinds.begin(), kinds.end(), PassKind::pairs);
    const auto last_pairs = std::find(kinds.rbegin(), kinds.rend(), PassKind::pairs);
    bool ok = true;
    s.run(kinds.data(), kinds.size(),
          [&](std::size_t pass, std::size_t begin, std::size_t end)
          {
            ++calls;
            // in index order, each item once, no empty piece
            ok = ok && pass < kinds.size() && begin == done[pass] && end > begin;
            const std::size_t all = kinds[pass] == PassKind::elements ? g.n : np;
            ok = ok && end <= all;
            if (pass > 0)
              for (std::size_t t = begin; t < end && ok; ++t)
              {
                const std::size_t before = done[pass - 1];
                if (kinds[pass] == kinds[pass - 1])
                  ok = t < before;
                else if (kinds[pass] == PassKind::pairs)
                  ok = static_cast<std::size_t>(std::max(g.i[t], g.j[t])) < before;
                else
                  for (std::size_t k : pairs_of[t])
                    ok = ok && k < before;
              }
            done[pass] = end;
            // how far the first pair pass is ahead of the last (the ring of scratch
            // by pair is sized from pair_span)
            if (first_pairs != kinds.end())
              span = std::max(span, done[first_pairs - kinds.begin()] -
                                        done[kinds.size() - 1 - (last_pairs - kinds.rbegin())]);
          });
    EXPECT_TRUE(ok);
    EXPECT_EQ(span, s.pair_span());
    for (std::size_t p = 0; p < kinds.size(); ++p)
      EXPECT_EQ(done[p], kinds[p] == PassKind::elements ? g.n : np) << "pass " << p;
    if (g.n > 0 && (np > 0 || std::count(kinds.begin(), kinds.end(), PassKind::elements) > 0))
      EXPECT_GT(calls, 0u);
    return s.window();
  }
} // namespace

TEST(PassSchedule, EveryPieceRunsOnceInOrderAfterWhatItDependsOn)
{
  const PassKind E = PassKind::elements, P = PassKind::pairs;
  const std::vector<std::vector<PassKind>> sequences = {
      {E, P, E, P, E, P}, {P, E, P}, {E, E, P, P, E}, {E}, {P}, {P, E, E, P, E, P, E, P}};
  for (const auto &kinds : sequences)
  {
    SCOPED_TRACE("passes: " + std::to_string(kinds.size()));
    // a lattice numbered row by row (1,000 elements of rows of 100; 300 a row of a
    // 100 x 3 strip); random pairs in random order, with elements left without
    // pairs; one element; no pairs
    check(grid(100, 10), kinds);
    check(grid(100, 3), kinds);
    check(scattered(777, 1500, 3), kinds);
    check(scattered(1000, 200, 4), kinds);
    check(Graph{1, {}, {}}, kinds);
    check(Graph{130, {}, {}}, kinds);
  }
  // On the grid of rows of 200 elements the six passes of a force computation run
  // interleaved: each of the three passes over the pairs waits for the row after its
  // pairs' (200 elements) and a piece (256 pairs, 64 elements) more, so the first
  // pass runs at most 3 x (200 + 86 + 64) = 1,050 elements ahead of the last one's
  // finished elements, of 20,000 (768 measured)
  const std::size_t w = check(grid(200, 100), {E, P, E, P, E, P});
  EXPECT_GT(w, 0u);
  EXPECT_LE(w, 1050u);
  // pairs from the first to the last element (a periodic wrap) make the pieces wait
  // for the whole pass before: nearly the plain sequence, still in order
  Graph wrap = grid(200, 100);
  wrap.i.insert(wrap.i.begin(), 0), wrap.j.insert(wrap.j.begin(), 19999);
  EXPECT_GE(check(wrap, {E, P, E, P, E, P}), 19000u);
}

namespace
{
  struct Case
  {
    dem::PlaneState plane;
    bool periodic_x;        // a strip periodic in x (else a free block)
    dem::FaceArea areas;
    bool table;
    double w_fract; // J/m^3
    double noise;   // m/s
    double damping; // DEM/Damping ratio
  };

  void drive(dem::System &s, const Case &c, bool sequential)
  {
    s.sequential_passes = sequential;
    const dem::Material m = test::yielding_case(s, c.areas, c.w_fract, c.damping, c.table);
    test::make_lattice(s, 40, 240, c.periodic_x, false, m, c.plane);
    test::yield_and_shake(s, 5, c.noise, 150);
  }
} // namespace

TEST(Pipeline, InterleavedPassesEqualTheSequenceBitForBit)
{
  using dem::FaceArea;
  using dem::PlaneState;
  for (const Case c : {Case{PlaneState::plane_stress, true, FaceArea::current, false, 141e6, 2.0, 0.0},
                       Case{PlaneState::plane_strain, true, FaceArea::current, false, 141e6, 2.0, 0.0},
                       Case{PlaneState::plane_stress, false, FaceArea::current, false, 141e6, 2.0, 0.0},
                       Case{PlaneState::plane_strain, false, FaceArea::reference, true, 141e6, 2.0, 0.0},
                       Case{PlaneState::plane_stress, true, FaceArea::reference, true, 141e6, 2.0, 0.0},
                       Case{PlaneState::plane_strain, true, FaceArea::current, false, 20e6, 20.0, 0.05},
                       Case{PlaneState::plane_stress, false, FaceArea::current, false, 1e6, 20.0, 0.05},
                       Case{PlaneState::plane_strain, true, FaceArea::current, false, 1e6, 20.0, 0.05}})
  {
    SCOPED_TRACE(std::string(c.plane == PlaneState::plane_strain ? "plane strain" : "plane stress") +
                 (c.periodic_x ? ", periodic strip" : ", free block") +
                 (c.areas == FaceArea::current ? ", current areas" : ", reference areas") +
                 (c.table ? ", hardening table" : "") + ", W_fract " + std::to_string(c.w_fract));
    dem::System piped, seq;
    drive(piped, c, false);
    drive(seq, c, true);
    const std::size_t n = piped.e.size();
    // the case covers what it claims: elements yielded, plastic work was booked
    std::size_t plastic = 0;
    for (std::size_t k = 0; k < n; ++k)
      plastic += piped.e.eps_p[k] > 0.0;
    EXPECT_GT(plastic, n / 2);
    EXPECT_GT(piped.energy.plastic, 0.0);
    EXPECT_EQ(seq.pass_window(), 0u);
    EXPECT_EQ(seq.interleaved_force_computations, 0u);
    // the interleaved passes ran (in the breaking cases too, before the first break)
    EXPECT_GT(piped.interleaved_force_computations, 0u);
    if (c.w_fract < 2e6)
    {
      // breaking pairs leave the lattice: the last steps ran in sequence
      EXPECT_GT(piped.bonds.breaks_started, 0u);
      EXPECT_EQ(piped.pass_window(), 0u);
      EXPECT_LT(piped.interleaved_force_computations, piped.step_count);
    }
    else
    {
      // interleaved: rows of 40 elements, three waits of a row (two at a periodic
      // wrap of x, which joins a row's first element to the next row's last) and a
      // piece each (384 to 448 measured), and never the whole block
      EXPECT_GT(piped.pass_window(), 0u);
      EXPECT_LE(piped.pass_window(), 3u * (2u * 40u + 86u + 64u));
      // the scratch by pair went round its ring (dr_, du_, dvb_a_, dvb_b_ at k &
      // pair_ring_): the ring holds fewer pairs than the lattice has
      EXPECT_GT(piped.pass_ring(), 0u);
      EXPECT_LT(piped.pass_ring(), piped.p.size() / 2);
    }
    EXPECT_EQ(piped.bonds.breaks_started, seq.bonds.breaks_started);
    for (dem::Vec dem::Elements::*v :
         {&dem::Elements::x, &dem::Elements::y, &dem::Elements::vx, &dem::Elements::vy,
          &dem::Elements::theta, &dem::Elements::omega, &dem::Elements::sxx, &dem::Elements::syy,
          &dem::Elements::sxy, &dem::Elements::szz, &dem::Elements::eps_p,
          &dem::Elements::p_side, &dem::Elements::p_uni, &dem::Elements::ln_j,
          &dem::Elements::fx, &dem::Elements::torque})
      EXPECT_TRUE(test::same_bits(piped.e.*v, seq.e.*v));
    for (dem::Vec dem::Pairs::*v :
         {&dem::Pairs::s_ij, &dem::Pairs::s_ji, &dem::Pairs::t_ij, &dem::Pairs::t_ji,
          &dem::Pairs::w_ij, &dem::Pairs::w_ji, &dem::Pairs::q_ij, &dem::Pairs::q_ji,
          &dem::Pairs::r, &dem::Pairs::nx})
      EXPECT_TRUE(test::same_bits(piped.p.*v, seq.p.*v));
    // every energy counter, to the bit (the plastic one is a sum two passes share)
    static_assert(sizeof(dem::EnergyCounters) == 8 * sizeof(double), "all doubles");
    EXPECT_EQ(0, std::memcmp(&piped.energy, &seq.energy, sizeof(dem::EnergyCounters)));
  }
}
