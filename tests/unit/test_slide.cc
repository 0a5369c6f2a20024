// The sliding scene (issue 4): surface generator, fragment detection on constructed
// configurations, COF observer, determinism of a small scene.
#include "dem/fragments.h"
#include "dem/packing.h"
#include "dem/slide.h"
#include "dem/surface.h"
#include "lattice_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace
{
  TEST(Surface, GeneratorGivesRequestedSmAndRmaxOverALongProfile)
  {
    // 100 mm of profile at the paper's Sm = 23 um, Rmax = 5 um: ~4300 asperities
    for (std::uint64_t seed : {1u, 2u, 3u})
    {
      const dem::SurfaceProfile p = dem::make_profile(0.1, 23e-6, 5e-6, seed);
      const dem::ProfileStats s = dem::measure_profile(p, 2000000);
      std::printf("seed %lu: Sm %.3f um, Rmax %.3f um, Ra %.3f um, %zu asperities\n",
                  static_cast<unsigned long>(seed), s.sm * 1e6, s.rmax * 1e6, s.ra * 1e6,
                  s.asperities);
      // the issue: within 15 % of the request (arches lower than the mean line do not
      // cross it, so the measured Sm is a few % above the requested one)
      EXPECT_NEAR(s.sm, 23e-6, 0.15 * 23e-6);
      EXPECT_NEAR(s.rmax, 5e-6, 0.15 * 5e-6);
    }
    // the paper's 1000 um scene has > 40 asperities
    const dem::ProfileStats s = dem::measure_profile(dem::make_profile(1000e-6, 23e-6, 5e-6, 1));
    EXPECT_GT(s.asperities, 40u);
  }

  // Two bodies (lower block with the base, upper block with the platen) and
  // constructed clusters between them.
  struct Construct
  {
    dem::System s;
    std::size_t base = 0, platen = 0;
    std::size_t lower_n = 0, upper_n = 0;
    dem::HexGeometry g{1e-6, 7800};
    Construct()
    {
      s.material = test::bronze();
      s.box = dem::periodic_box(20, 40, g.d, true, false);
      s.box.ly = 1.0;
      dem::add_hex_block(s.e, 20, 4, 0.25 * g.d, 0.0, g, dem::Origin::lower);
      lower_n = s.e.size();
      dem::add_hex_block(s.e, 20, 4, 0.25 * g.d, 20 * g.d, g, dem::Origin::upper);
      upper_n = s.e.size() - lower_n;
      base = 0;
      platen = s.e.size() - 1;
    }
    /// Adds a 3-element cluster (a triangle) at (x, y) with the given origin.
    std::vector<std::size_t> cluster(double x, double y, dem::Origin o)
    {
      const std::size_t n0 = s.e.size();
      dem::Elements c;
      dem::add_hex_block(c, 2, 2, x, y, g, o);
      for (std::size_t k = 0; k < 3; ++k) // three of the four: a triangle
      {
        s.e.resize(s.e.size() + 1);
        const std::size_t m = s.e.size() - 1;
        s.e.x[m] = c.x[k], s.e.y[m] = c.y[k], s.e.radius[m] = g.radius;
        s.e.volume0[m] = g.volume, s.e.mass[m] = g.mass, s.e.inv_mass[m] = 1 / g.mass;
        s.e.inertia[m] = g.inertia, s.e.inv_inertia[m] = 1 / g.inertia;
        s.e.origin[m] = static_cast<std::uint8_t>(o);
        s.e.gid[m] = static_cast<std::int64_t>(m);
      }
      s.e.n_local = s.e.size();
      std::vector<std::size_t> ids;
      for (std::size_t k = n0; k < s.e.size(); ++k)
        ids.push_back(k);
      return ids;
    }
    void link_all() { dem::link_neighbours(s.e, s.p, s.box, g, true); }
    /// A bond (k_link) between two elements.
    void bond(std::size_t a, std::size_t b, double k)
    {
      double rx = s.e.x[b] - s.e.x[a], ry = s.e.y[b] - s.e.y[a];
      const std::size_t q = s.p.add_linked(static_cast<int>(a), static_cast<int>(b), g.radius,
                                           g.radius, g.face_area, rx, ry);
      if (k < 1.0)
        s.p.stage[q] = static_cast<std::uint8_t>(dem::PairStage::welding), s.p.k_link[q] = k;
    }
  };

  TEST(Fragments, FreeClusterWeldedClusterAndBridgingClusterAreTold)
  {
    // a free, spinning cluster in the gap
    {
      Construct c;
      auto ids = c.cluster(8e-6, 10e-6, dem::Origin::lower);
      c.link_all();
      for (auto k : ids) // rigid rotation about the cluster centre at 5e6 rad/s
      {
        const double cx = (c.s.e.x[ids[0]] + c.s.e.x[ids[1]] + c.s.e.x[ids[2]]) / 3;
        const double cy = (c.s.e.y[ids[0]] + c.s.e.y[ids[1]] + c.s.e.y[ids[2]]) / 3;
        c.s.e.vx[k] = -5e6 * (c.s.e.y[k] - cy), c.s.e.vy[k] = 5e6 * (c.s.e.x[k] - cx);
        c.s.e.omega[k] = 5e6;
      }
      const dem::BodyAnalysis a = dem::analyze_fragments(c.s, c.base, c.platen, 0.5, 5.0);
      ASSERT_EQ(a.fragments.size(), 1u);
      const auto &f = a.fragments[0];
      EXPECT_EQ(f.elements, 3u);
      EXPECT_EQ(f.bonds_lower + f.bonds_upper + f.contacts_lower + f.contacts_upper, 0u);
      EXPECT_FALSE(f.load_carrying);
      // a triangle of three disks: equiaxed (aspect 1 to round-off)
      EXPECT_NEAR(f.aspect, 1.0, 1e-9);
      EXPECT_NEAR(f.omega, 5e6, 1e-6 * 5e6);
      EXPECT_EQ(f.cls, dem::FragmentClass::rolling);
      EXPECT_NEAR(f.area, 3 * c.g.volume / c.g.d, 1e-20);
    }
    // a cluster of upper material welded (k = 0.3, below the piece threshold) onto the
    // lower body: transfer; the same of lower material: a wedge
    for (const auto origin : {dem::Origin::upper, dem::Origin::lower})
    {
      Construct c;
      // on top of the lower block's top row (row 3 at y = 3 * 0.866 d)
      // (0.05 d above the lattice position, so that the lattice links stop at the block)
      auto ids = c.cluster(5.25e-6, 3 * 0.8660254 * 1e-6 + 0.8660254e-6 + 0.05e-6, origin);
      c.link_all();
      // bond its lowest element to the block element just below-left (distance d)
      std::size_t below = 0;
      double best = 1e9;
      for (std::size_t k = 0; k < c.lower_n; ++k)
      {
        const double dd = std::hypot(c.s.e.x[k] - c.s.e.x[ids[0]], c.s.e.y[k] - c.s.e.y[ids[0]]);
        if (dd < best)
          best = dd, below = k;
      }
      c.bond(below, ids[0], 0.3);
      const dem::BodyAnalysis a = dem::analyze_fragments(c.s, c.base, c.platen, 0.5, 5.0);
      ASSERT_EQ(a.fragments.size(), 1u);
      const auto &f = a.fragments[0];
      EXPECT_EQ(f.bonds_lower, 1u);
      EXPECT_EQ(f.bonds_upper, 0u);
      EXPECT_FALSE(f.load_carrying);
      EXPECT_EQ(f.cls, origin == dem::Origin::upper ? dem::FragmentClass::transfer
                                                    : dem::FragmentClass::wedge);
    }
    // a column bridging both bodies through contacts: load-carrying; welded above the
    // threshold to the lower body it becomes part of that body (transferred material)
    {
      Construct c;
      // a column of elements stacked vertically from the lower block's top to the
      // upper block's bottom (touching: distance exactly d)
      const double d = c.g.d;
      const double ytop = 3 * 0.8660254 * d, ybot = 20 * d;
      c.link_all(); // the blocks; the column is linked by hand below
      const std::size_t n0 = c.s.e.size();
      // from 0.7 d above the lower block's top row to 0.7 d below the upper block's
      // bottom row, spacing just under d (linked, touching both blocks)
      const double y1 = ytop + 0.7 * d, y2 = ybot - 0.7 * d;
      const std::size_t m = static_cast<std::size_t>(std::ceil((y2 - y1) / d)) + 1;
      for (std::size_t q = 0; q < m; ++q)
      {
        const double y = y1 + (y2 - y1) * static_cast<double>(q) / static_cast<double>(m - 1);
        c.s.e.resize(c.s.e.size() + 1);
        const std::size_t k = c.s.e.size() - 1;
        c.s.e.x[k] = 0.25 * d + 10.5 * d, c.s.e.y[k] = y;
        c.s.e.radius[k] = c.g.radius, c.s.e.volume0[k] = c.g.volume, c.s.e.mass[k] = c.g.mass;
        c.s.e.inertia[k] = c.g.inertia, c.s.e.inv_mass[k] = 1 / c.g.mass;
        c.s.e.inv_inertia[k] = 1 / c.g.inertia;
        c.s.e.origin[k] = static_cast<std::uint8_t>(dem::Origin::upper);
      }
      c.s.e.n_local = c.s.e.size();
      for (std::size_t q = n0; q + 1 < c.s.e.size(); ++q)
        c.bond(q, q + 1, 1.0);
      // contacts at both ends: slightly overlapping pairs, unlinked
      auto nearest = [&](std::size_t from, std::size_t to, std::size_t k)
      {
        std::size_t best = from;
        double bd = 1e9;
        for (std::size_t q = from; q < to; ++q)
        {
          const double dd = std::hypot(c.s.e.x[q] - c.s.e.x[k], c.s.e.y[q] - c.s.e.y[k]);
          if (dd < bd)
            bd = dd, best = q;
        }
        return best;
      };
      const std::size_t lo = nearest(0, c.lower_n, n0);
      const std::size_t hi = nearest(c.lower_n, n0, c.s.e.size() - 1);
      for (auto [a, b] : {std::pair<std::size_t, std::size_t>{lo, n0},
                          std::pair<std::size_t, std::size_t>{hi, c.s.e.size() - 1}})
      {
        const double r = std::hypot(c.s.e.x[b] - c.s.e.x[a], c.s.e.y[b] - c.s.e.y[a]);
        c.s.p.add_contact(static_cast<int>(a), static_cast<int>(b), c.g.radius, c.g.radius,
                          c.g.face_area, r);
      }
      const dem::BodyAnalysis a = dem::analyze_fragments(c.s, c.base, c.platen, 0.5, 5.0);
      ASSERT_EQ(a.fragments.size(), 1u) << m << " column elements";
      EXPECT_TRUE(a.fragments[0].load_carrying);
      EXPECT_EQ(a.fragments[0].contacts_lower, 1u);
      EXPECT_EQ(a.fragments[0].contacts_upper, 1u);
      // weld the bottom contact fully: the column joins the lower body
      c.s.p.stage[c.s.p.size() - 2] = static_cast<std::uint8_t>(dem::PairStage::linked);
      c.s.p.k_link[c.s.p.size() - 2] = 1.0;
      const dem::BodyAnalysis b = dem::analyze_fragments(c.s, c.base, c.platen, 0.5, 5.0);
      EXPECT_EQ(b.fragments.size(), 0u);
      EXPECT_EQ(b.upper_in_lower, m);
    }
  }

  dem::SlideRun small_run(dem::PlaneState ps, double distance = 2e-6, double interval = 0.25e-6)
  {
    dem::Material m = test::bronze();
    dem::DEMParameters d;
    d.element_size = 2e-6;
    d.plane_state = ps;
    dem::SlideSceneParameters sp;
    sp.length = 100e-6;
    sp.height = 50e-6;
    dem::SlideRunParameters rp;
    rp.sliding_distance = distance;
    rp.output_interval = interval;
    return dem::SlideRun(m, d, sp, rp);
  }

  TEST(Slide, CofIsThePlatenXReactionOverItsNormalForceAndRunsAreDeterministic)
  {
    for (auto ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
    {
      dem::SlideRun a = small_run(ps), b = small_run(ps);
      while (!a.done())
      {
        a.step_to_next_output();
        b.step_to_next_output();
        const dem::SlideRow &ra = a.observe(), &rb = b.observe();
        const auto &g = a.sys.groups[a.scene.platen];
        // the observer is the platen's reaction (sum of internal forces on its rows)
        double fx = 0, fy = 0;
        for (std::size_t k : g.members)
          fx += a.sys.e.fx[k], fy += a.sys.e.fy[k];
        EXPECT_EQ(ra.fn, g.reaction_y);
        EXPECT_DOUBLE_EQ(ra.ft, fx);
        EXPECT_DOUBLE_EQ(ra.fn, fy);
        if (ra.fn > 0.01 * a.scene_prm.pressure * a.scene.area)
          EXPECT_DOUBLE_EQ(ra.cof, ra.ft / ra.fn);
        // determinism: the same input gives bit-identical rows
        EXPECT_EQ(ra.cof, rb.cof);
        EXPECT_EQ(ra.energy.kinetic, rb.energy.kinetic);
        EXPECT_EQ(ra.pairs.touching, rb.pairs.touching);
      }
      EXPECT_NEAR(a.distance(), 2e-6, 0.01e-6);
      std::printf("%s: %zu elements, slide %.3f um, final COF %.3f, touching pairs %zu\n",
                  ps == dem::PlaneState::plane_stress ? "plane stress" : "plane strain",
                  a.sys.e.size(), a.distance() * 1e6, a.rows.back().cof,
                  a.rows.back().pairs.touching);
    }
  }

  // Energy balance of a sliding scene (issue 4's summary figure, here asserted): the
  // small scene slid 6 um, with welding, fracture and debris. Every booking is per
  // reference volume times the J the forces carry, and the pair springs' plastic
  // dissipation is backward Euler (docs/sliding.md). Before that (J = 1 bookings, the
  // plastic drop in plane stress) the same scene in the app closed to 2.3 % in plane
  // stress, and the quick scene (200 x 100 um, 40 um) to 7.2 % / 4.8 %.
  // (The test fails on both: 3.06 % plane stress before the bookings, 2.06 % plane
  // strain before the P re-anchor.)
  TEST(Slide, EnergyBalanceClosesInASlidingScene)
  {
    for (auto ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
    {
      dem::SlideRun a = small_run(ps, 6e-6, 0.5e-6);
      double worst = 0.0;
      while (!a.done())
      {
        a.step_to_next_output();
        const dem::SlideRow &r = a.observe();
        // rows that have done work: plastic flow under a loaded platen
        if (r.energy.plastic > 0.5 * r.energy.external)
          worst = std::max(worst, std::abs(r.energy.balance()) / r.energy.external);
      }
      const dem::SlideRow &r = a.rows.back();
      const dem::EnergyReport &e = r.energy;
      const double rel = e.balance() / e.external;
      std::printf("%s: slide %.2f um, external %.3e J: plastic %.3f, friction %.3f, fracture "
                  "%.3f, welding %.3f, elastic %.3f, kinetic %.3f of it; welded %.2e m^2, "
                  "broken %.2e m^2; balance %.2e (worst row %.2e), closure work %.2e\n",
                  ps == dem::PlaneState::plane_stress ? "plane stress" : "plane strain",
                  a.distance() * 1e6, e.external, e.plastic / e.external,
                  e.friction / e.external, e.fracture / e.external, e.welding / e.external,
                  e.elastic / e.external, e.kinetic / e.external, r.welded_area,
                  r.broken_area, rel, worst, e.closure / e.external);
      // the scene must exercise what the balance books: plastic flow dominating,
      // friction, and welds made and broken
      EXPECT_GT(e.plastic, 0.5 * e.external);
      EXPECT_GT(e.friction, 0.0);
      EXPECT_GT(r.welded_area, 0.0);
      EXPECT_GT(r.broken_area, 0.0);
      // 1 %, the issue-2 limit for plasticity in a tension test, at every row that has
      // done plastic work. Measured: plane stress worst row 0.62 % (-0.03 % at the
      // end); plane strain 0.31 % (0.17 % at the end) since least-squares elements
      // re-anchor a P that has come loose from the mean stress (System::return_range;
      // 2.06 % before, when P ratcheted on strongly distorted full neighbourhoods)
      EXPECT_LT(worst, 0.01);
    }
  }

  // The interval COF is the ratio of the platen forces averaged over every step of the
  // output interval: a twin run stepped by hand (System::step and the platen group's
  // reaction after each step) gives the same means to round-off, and the window mean
  // averages cof_interval.
  TEST(Slide, IntervalCofAveragesThePlatenForcesOverEveryStep)
  {
    dem::SlideRun a = small_run(dem::PlaneState::plane_stress);
    dem::SlideRun b = small_run(dem::PlaneState::plane_stress);
    const auto &gb = b.sys.groups[b.scene.platen];
    std::size_t rows = 0, checked = 0;
    double spread = 0.0; // how far the point samples stray from the interval means
    while (!a.done())
    {
      a.step_to_next_output();
      double fn = 0, ft = 0;
      std::size_t n = 0;
      while (b.sys.time < a.sys.time - 0.5 * b.sys.dt())
      {
        b.sys.step();
        fn += gb.reaction_y, ft += gb.reaction_x, ++n;
      }
      const dem::SlideRow &r = a.observe();
      ++rows;
      ASSERT_EQ(b.sys.step_count, a.sys.step_count);
      if (n == 0)
        continue;
      // the same additions in the same order: equal to the last bit
      EXPECT_EQ(r.fn_interval, fn / static_cast<double>(n));
      EXPECT_EQ(r.ft_interval, ft / static_cast<double>(n));
      if (r.fn_interval > 0.01 * a.scene_prm.pressure * a.scene.area)
      {
        EXPECT_DOUBLE_EQ(r.cof_interval, r.ft_interval / r.fn_interval);
        spread = std::max(spread, std::abs(r.cof - r.cof_interval));
        ++checked;
      }
      double sum = 0;
      const std::size_t w = std::min<std::size_t>(a.run_prm.cof_window, a.rows.size());
      for (std::size_t k = a.rows.size() - w; k < a.rows.size(); ++k)
        sum += a.rows[k].cof_interval;
      EXPECT_DOUBLE_EQ(r.cof_mean, sum / static_cast<double>(w));
    }
    std::printf("%zu rows, %zu with a loaded platen; largest |point COF - interval COF| %.3f\n",
                rows, checked, spread);
    EXPECT_GT(checked, 3u);
  }

  TEST(Slide, BadSceneInputIsRefusedWithTheParameterName)
  {
    dem::Material m = test::bronze();
    dem::DEMParameters d;
    d.element_size = 2e-6;
    dem::SlideRunParameters rp;
    auto expect = [&](dem::SlideSceneParameters sp, dem::SlideRunParameters r, const char *what)
    {
      try
      {
        dem::SlideRun run(m, d, sp, r);
        ADD_FAILURE() << "no error for " << what;
      }
      catch (const std::invalid_argument &e)
      {
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      }
    };
    dem::SlideSceneParameters sp;
    sp.length = 100e-6;
    sp.height = 50e-6;
    auto big = sp;
    big.rmax = 40e-6;
    expect(big, rp, "Scene/Asperity height");
    auto p0 = sp;
    p0.pressure = 0;
    expect(p0, rp, "Loading/Pressure");
    auto v0 = sp;
    v0.speed = -1;
    expect(v0, rp, "Loading/Sliding speed");
    auto r0 = rp;
    r0.sliding_distance = 0;
    expect(sp, r0, "Run/Sliding distance");
  }
} // namespace

// The fragment size distribution of summary.json (issue 7): nearest-rank
// percentiles and element-count bins of a constructed set, checked by hand.
TEST(Fragments, SizeDistributionPercentilesAndBins)
{
  std::vector<dem::FragmentInfo> f;
  const std::size_t el[10] = {1, 1, 1, 2, 3, 5, 9, 20, 1, 4};
  for (std::size_t k = 0; k < 10; ++k)
  {
    dem::FragmentInfo fi;
    fi.elements = el[k];
    fi.d_eq = 1e-6 * static_cast<double>(10 - k); // 10, 9, ..., 1 um
    f.push_back(fi);
  }
  const dem::FragmentSizes s = dem::fragment_sizes(f);
  // sorted counts 1 1 1 1 2 3 4 5 9 20: the 5th (ceil 0.5 x 10) is 2, the 9th is 9
  EXPECT_EQ(s.elements_p50, 2.0);
  EXPECT_EQ(s.elements_p90, 9.0);
  // diameters 1..10 um: the 5th is 5 um, the 9th 9 um
  EXPECT_DOUBLE_EQ(s.d_eq_p50, 5e-6);
  EXPECT_DOUBLE_EQ(s.d_eq_p90, 9e-6);
  const std::size_t bins[6] = {4, 1, 2, 1, 1, 1}; // 1 | 2 | 3-4 | 5-8 | 9-16 | 17+
  for (int b = 0; b < 6; ++b)
    EXPECT_EQ(s.bins[b], bins[b]) << dem::FragmentSizes::bin_names[b];
  const dem::FragmentSizes none = dem::fragment_sizes({});
  EXPECT_EQ(none.elements_p50, 0.0);
  EXPECT_EQ(none.bins[0], 0u);
}
