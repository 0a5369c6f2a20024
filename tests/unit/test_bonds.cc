// Contact, cold welding and fracture (issue 3; DESIGN.md 3.7, 3.8).
#include "bond_helpers.h"
#include "dem/bond_law.h"
#include "lattice_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace
{
  using dem::PairStage;
  using dem::PlaneState;

  const char *name(PlaneState ps)
  {
    return ps == PlaneState::plane_stress ? "plane stress" : "plane strain";
  }

  struct Window
  {
    double sum = 0.0;
    int n = 0;
    void add(double v) { sum += v, ++n; }
    double mean() const { return n ? sum / n : 0.0; }
  };

  class Bonds : public ::testing::TestWithParam<PlaneState>
  {
  };

  // Two unlinked blocks pressed at 0.5 p0 and slid: nothing welds, and the shear
  // resistance is Coulomb's mu p.
  TEST_P(Bonds, NoWeldingBelowThresholdAndFrictionIsMuTimesPressure)
  {
    const PlaneState ps = GetParam();
    dem::System s;
    s.material = test::bronze();
    s.prm.plane_state = ps;
    s.prm.damping_ratio = 0.1;
    const double p0 = s.prm.interaction.weld_p0, mu = s.prm.interaction.friction;
    const double pressure = 0.5 * p0;
    const double press = 20e-9, hold = 10e-9, slide_ramp = 10e-9, v = 0.5;
    test::TwoBlocks t = test::make_two_blocks(s, 12, 4, 4, pressure, press);
    const std::size_t linked0 = s.pair_counts().linked;
    auto &base = s.groups[t.base];
    base.vx = v;
    base.ramp_start = press + hold;
    base.ramp_time = slide_ramp;
    const double d = s.prm.element_size;
    const double t_end = press + hold + slide_ramp + 0.012 * d / v;
    Window cof, fn, tilt;
    double max_k = 0.0;
    while (s.time < t_end)
    {
      s.step();
      for (std::size_t k = 0; k < s.p.size(); ++k)
        max_k = std::max(max_k, s.p.k_link[k] * (s.p.stage[k] != 0));
      if (s.time > t_end - 0.004 * d / v)
      {
        const auto &g = s.groups[t.platen];
        cof.add(std::abs(g.reaction_x) / std::abs(g.fy_total));
        fn.add(std::abs(g.reaction_y) / std::abs(g.fy_total));
        for (std::size_t k = 0; k < s.p.size(); ++k)
          if (s.p.stage[k] == static_cast<std::uint8_t>(PairStage::unlinked) &&
              s.p.r[k] < 2.0 * s.e.radius[s.p.i[k]])
            tilt.add(std::abs(s.p.nx[k]));
      }
    }
    const dem::PairCounts c = s.pair_counts();
    const dem::EnergyReport er = s.energy_report();
    // the inscribed disks form a bumpy surface: past the top of the bump the contact
    // normals lean by theta against the slide and the platen sees
    // (mu cos theta - sin theta) / (cos theta + mu sin theta)
    const double st = tilt.mean(), ct = std::sqrt(1.0 - st * st);
    const double expected = (mu * ct - st) / (ct + mu * st);
    std::printf("%s: pressure %.0f MPa, COF %.4f (mu %.2f; with the mean contact tilt %.4f "
                "rad: %.4f), normal reaction / applied %.4f, touching %zu, welding %zu, "
                "friction energy %.3e J of work %.3e J\n",
                name(ps), pressure / 1e6, cof.mean(), mu, std::asin(st), expected, fn.mean(),
                c.touching, c.welding, er.friction, er.external);
    // below p0 no pair may weld, whatever plastic work it sees
    EXPECT_EQ(c.welding, 0u);
    EXPECT_EQ(c.linked, linked0);
    EXPECT_EQ(max_k, 0.0);
    // every interface element touches the one above it
    EXPECT_EQ(c.touching, t.bottom_face.size());
    // Coulomb at every contact: the platen's ratio equals the tilt-corrected mu to
    // 1 % (what is left: the oscillation after the damped start of the slide), and
    // mu itself to the 5 % (the slide is kept below 0.012 d)
    EXPECT_NEAR(cof.mean(), expected, 0.01 * expected);
    EXPECT_NEAR(cof.mean(), mu, 0.05 * mu);
    EXPECT_GT(er.friction, 0.0);
  }

  double smooth(double t, double t0, double len)
  {
    if (t <= t0)
      return 0.0;
    if (t >= t0 + len)
      return 1.0;
    return 0.5 * (1.0 - std::cos(M_PI * (t - t0) / len));
  }

  // Press at p > p0, shear plastically with sticking contacts (high friction),
  // then pull the blocks apart. Returns the gap growth during the pull.
  struct WeldRun
  {
    double welded_area = 0.0, work_under_pressure = 0.0, s0 = 0.0;
    double gap_growth = 0.0, pull_reaction = 0.0;
    std::size_t welding = 0, welded = 0;
    double side_work = 0.0, element_work = 0.0;
    dem::EnergyReport energy;
  };

  WeldRun press_shear_pull(PlaneState ps, bool welding, double pressure, double pull, double W)
  {
    dem::System s;
    s.material = test::bronze();
    s.prm.plane_state = ps;
    s.prm.damping_ratio = 0.1;
    auto &ip = s.prm.interaction;
    ip.welding = welding;
    ip.friction = 1.0; // the interface sticks: the blocks shear plastically
    ip.weld_w0 = ip.weld_w1 = W; // partial welds: Eq. 4 is not clamped at k = 1
    ip.fracture = false;          // welding alone (the interface rows work-harden far)
    test::TwoBlocks t = test::make_two_blocks(s, 12, 4, 4, pressure, 0.0);
    auto &base = s.groups[t.base];
    auto &top = s.groups[t.platen];
    const double v = 1.0, d = s.prm.element_size;
    const double t_press = 20e-9, t_slide = t_press + 10e-9, slide = 0.15 * d / v;
    const double t_stop = t_slide + 10e-9 + slide, t_pull = t_stop + 20e-9,
                 t_end = t_pull + 40e-9;
    base.vx = v;
    base.schedule = [=](double tm)
    { return smooth(tm, t_slide, 10e-9) - smooth(tm, t_stop - 10e-9, 10e-9); };
    top.fy_total = -pressure * t.area;
    top.schedule = [=](double tm)
    { return smooth(tm, 0.0, t_press) - (1.0 + pull / pressure) * smooth(tm, t_stop, 20e-9); };
    auto gap = [&]()
    {
      double g = 0.0;
      for (std::size_t c = 0; c < t.top_face.size(); ++c)
        g += s.e.y[t.top_face[c]] - s.e.y[t.bottom_face[c]];
      return g / static_cast<double>(t.top_face.size());
    };
    WeldRun w;
    w.s0 = s.p.area0.empty() ? 0.0 : s.p.area0[0];
    double gap0 = 0.0;
    bool pulled = false;
    std::vector<double> wsum(s.p.size(), 0.0);
    while (s.time < t_end)
    {
      const double tm = s.time;
      if (!pulled && tm >= t_stop)
        gap0 = gap(), pulled = true;
      // the pair plastic work that counts for Eq. 4: contact sides under -sigma > p0
      std::vector<double> before(s.p.size());
      for (std::size_t k = 0; k < s.p.size(); ++k)
        before[k] = s.p.w_ij[k] + s.p.w_ji[k];
      const std::size_t np = s.p.size();
      std::vector<std::uint8_t> stage0(s.p.stage.begin(), s.p.stage.end());
      s.step();
      if (s.p.size() == np)
        for (std::size_t k = 0; k < np; ++k)
        {
          if (stage0[k] != static_cast<std::uint8_t>(PairStage::unlinked) &&
              stage0[k] != static_cast<std::uint8_t>(PairStage::welding))
            continue;
          double sig, tau;
          s.pair_traction(k, sig, tau);
          const double dw =
              s.p.stage[k] == static_cast<std::uint8_t>(PairStage::linked)
                  ? 0.0 // completed this step: counters restarted (rare; k clamped at 1)
                  : s.p.w_ij[k] + s.p.w_ji[k] - before[k];
          if (-sig > s.prm.interaction.weld_p0)
            w.work_under_pressure += dw;
        }
    }
    w.gap_growth = (gap() - gap0) / d;
    w.pull_reaction = s.groups[t.platen].reaction_y / (pull * t.area);
    w.welded_area = s.bonds.welded_area;
    const dem::PairCounts c = s.pair_counts();
    w.welding = c.welding;
    w.welded = s.bonds.welds_completed;
    w.energy = s.energy_report();
    for (std::size_t k = 0; k < s.p.size(); ++k)
      if (s.p.stage[k] == static_cast<std::uint8_t>(PairStage::welding))
        w.side_work += 0.5 * (s.p.w_ij[k] + s.p.w_ji[k]);
    for (std::size_t el : t.bottom_face)
      w.element_work += 0.5 * s.e.w_plastic[el];
    for (std::size_t el : t.top_face)
      w.element_work += 0.5 * s.e.w_plastic[el];
    return w;
  }

  TEST_P(Bonds, WeldingAboveThresholdFollowsPlasticWorkAndCarriesTension)
  {
    const PlaneState ps = GetParam();
    const double pressure = 250e6, pull = 20e6; // contact sigma = sqrt(3) p = 433 MPa > p0
    // W_weld chosen so that about half of the interface welds
    const double W = ps == PlaneState::plane_stress ? 120e6 : 150e6;
    const WeldRun w = press_shear_pull(ps, true, pressure, pull, W);
    const WeldRun u = press_shear_pull(ps, false, pressure, pull, W);
    std::printf("%s: welded area %.4e m^2 = %.3f faces; pair work under p > p0 / W_weld %.3f "
                "faces; welding %zu, completed %zu; gap growth under %.0f MPa pull: welded "
                "%.4f d, unwelded %.4f d; platen reaction / pull %.3f; side work %.3e, "
                "element work %.3e J/m^3 (interface rows); energy balance %.2e of the work\n",
                name(ps), w.welded_area, w.welded_area / w.s0, w.work_under_pressure / W,
                w.welding, w.welded, pull / 1e6, w.gap_growth, u.gap_growth, w.pull_reaction,
                w.side_work, w.element_work, w.energy.balance() / w.energy.external);
    // Eq. 4 with a constant W_weld: the welded fraction is the pair plastic work
    // gained under -sigma > p0 over W_weld; 1 % (the issue) -- the two differ only by
    // the clamp at k = 1, and no pair completes with these parameters
    for (const auto *r : {&w.energy, &u.energy})
      std::printf("  energy: kinetic %.3e elastic %.3e plastic %.3e damping %.3e fracture %.3e "
                  "friction %.3e welding %.3e external %.3e (closure diagnostic %.3e, balance %.3e)\n",
                  r->kinetic, r->elastic, r->plastic, r->damping, r->fracture, r->friction,
                  r->welding, r->external, r->closure, r->balance());
    EXPECT_GT(w.welding, 0u);
    EXPECT_EQ(w.welded, 0u);
    EXPECT_NEAR(w.welded_area / w.s0, w.work_under_pressure / W, 0.01 * w.welded_area / w.s0);
    EXPECT_EQ(u.welded_area, 0.0);
    // the joint carries the pull: the platen is in equilibrium with it (5 %: the
    // oscillation left by the damped load reversal) and the gap opens by the
    // elastic stretch of partial welds only (< 0.02 d; the blocks' own elastic
    // stretch at 20 MPa is 0.001 d); unwelded, the top block leaves (> 0.2 d)
    EXPECT_NEAR(w.pull_reaction, -1.0, 0.05);
    EXPECT_LT(w.gap_growth, 0.02);
    EXPECT_GT(u.gap_growth, 0.2);
    // energy balance with welding and friction (the issue: 1 % of the work)
    EXPECT_LT(std::abs(w.energy.balance()), 0.01 * w.energy.external);
    EXPECT_LT(std::abs(u.energy.balance()), 0.01 * u.energy.external);
  }

  // The paper's point (section 2.3): pairs welded under high compressive stress in
  // hardened material sit at a local stress a stress-based criterion calls
  // fracture, but their plastic-work counters start at zero, so the dissipative
  // criterion keeps them. Material pre-hardened to eps_p = 0.25 (sigma_y 585 MPa);
  // the stress criterion equivalent to W_fract = 141 MJ/m^3 is the flow stress at
  // that work: 360 e + 450 e^2 = 141 MJ/m^3 at e = 0.288, sigma_y = 619 MPa, applied to
  // the local tensor at the face (DESIGN.md 3.6), the one the paper's refs. 34, 46
  // use for stress-based criteria.
  TEST_P(Bonds, DissipativeCriterionKeepsFreshWeldsThatAStressCriterionWouldBreak)
  {
    const PlaneState ps = GetParam();
    dem::System s;
    s.material = test::bronze();
    s.prm.plane_state = ps;
    s.prm.damping_ratio = 0.1;
    s.record_events = true;
    auto &ip = s.prm.interaction;
    ip.friction = 1.0;                // sticking interface: the blocks shear plastically
    ip.weld_w0 = ip.weld_w1 = 5e6;    // welds complete within the run
    const double w_fract = ip.w_fract; // the paper's 141 MJ/m^3
    const double pressure = 400e6;    // contact sigma = sqrt(3) p = 693 MPa > p0
    test::TwoBlocks t = test::make_two_blocks(s, 12, 4, 4, pressure, 20e-9);
    for (std::size_t k = 0; k < s.e.size(); ++k)
      s.e.eps_p[k] = 0.25;
    const dem::HardeningCurve &h = s.hardening();
    // eps_s with W(eps_s) = W_fract for linear hardening: 360 e + 450 e^2 = 141 MJ/m^3
    const double sy0 = s.material.yield_stress, H = s.material.hardening_modulus;
    const double eps_s = (-sy0 + std::sqrt(sy0 * sy0 + 2.0 * H * w_fract)) / H;
    const double sigma_crit = h.stress(eps_s);
    auto &base = s.groups[t.base];
    base.vx = 1.0;
    base.ramp_start = 30e-9;
    base.ramp_time = 10e-9;
    const double t_end = 30e-9 + 10e-9 + 0.1 * s.prm.element_size / base.vx;
    std::size_t stress_would_break = 0, welds = 0;
    double min_seq = 1e300, max_w = 0.0;
    std::size_t seen = 0;
    while (s.time < t_end)
    {
      s.step();
      for (; seen < s.events.size(); ++seen)
      {
        const dem::BondEvent &ev = s.events[seen];
        if (ev.kind != dem::BondEvent::weld_completed)
          continue;
        ++welds;
        // the pair at the moment it became linked
        for (std::size_t k = 0; k < s.p.size(); ++k)
          if (s.p.i[k] == ev.i && s.p.j[k] == ev.j)
          {
            const double seq =
                std::max(s.side_equivalent_stress(k, 0), s.side_equivalent_stress(k, 1));
            min_seq = std::min(min_seq, seq);
            stress_would_break += seq >= sigma_crit;
          }
      }
    }
    // every welded pair is still linked at the end, its counters below W_fract
    std::size_t still_linked = 0, broken = 0;
    for (std::size_t k = 0; k < s.p.size(); ++k)
    {
      const bool cross = s.e.origin[s.p.i[k]] != s.e.origin[s.p.j[k]];
      if (!cross)
        continue;
      if (s.p.stage[k] == static_cast<std::uint8_t>(PairStage::linked))
      {
        ++still_linked;
        max_w = std::max(max_w, std::max(s.p.w_ij[k], s.p.w_ji[k]));
      }
      broken += s.p.stage[k] == static_cast<std::uint8_t>(PairStage::breaking);
    }
    std::printf("%s: %zu welds completed; local sigma_eq at linking >= %.1f MPa, stress "
                "criterion %.1f MPa would break %zu of them at once; dissipative: %zu still "
                "linked, %zu breaking, max pair work since linking %.2f MJ/m^3 (W_fract %.0f)\n",
                name(ps), welds, min_seq / 1e6, sigma_crit / 1e6, stress_would_break,
                still_linked, broken, max_w / 1e6, w_fract / 1e6);
    // all 12 interface pairs weld, all at a local stress above the criterion (the
    // compression of the weld itself: sigma_nn ~ -700 MPa), none breaks
    ASSERT_EQ(welds, t.bottom_face.size());
    EXPECT_EQ(stress_would_break, welds);
    EXPECT_EQ(still_linked, welds);
    EXPECT_EQ(broken, 0u);
    EXPECT_LT(max_w, w_fract);
  }

  // Two free blocks collide obliquely hard enough to yield, weld and break, and
  // fly apart: no external force, so momentum is conserved to round-off and the
  // energy (kinetic + elastic + plastic + fracture + friction + welding + damping +
  // re-measure) stays at the initial kinetic energy.
  TEST_P(Bonds, FreeCollisionThatWeldsAndBreaksConservesMomentumAndEnergy)
  {
    const PlaneState ps = GetParam();
    dem::System s;
    s.material = test::bronze();
    s.prm.plane_state = ps;
    s.record_events = true;
    auto &ip = s.prm.interaction;
    ip.weld_w0 = ip.weld_w1 = 2e6; // welds form within the impact
    ip.w_fract = 8e6;             // and the impact breaks bonds
    const dem::HexGeometry g(s.prm.element_size, s.material.density);
    const double d = g.d, dy = d * std::sqrt(3.0) / 2.0;
    s.box.lx = s.box.ly = 1.0; // free space, not periodic
    s.box.periodic_x = s.box.periodic_y = false;
    const std::size_t n = 8;
    dem::add_hex_block(s.e, n, n, 10 * d, 10 * d, g, dem::Origin::lower);
    // the upper block: vertically stacked over the top row, 0.02 d apart
    dem::add_hex_block(s.e, n, n, 10.5 * d + 0.5 * d * ((n - 1) % 2) - 0.5 * d,
                       10 * d + static_cast<double>(n - 1) * dy + 1.02 * d, g,
                       dem::Origin::upper);
    dem::link_neighbours(s.e, s.p, s.box, g, true);
    const double v = 10.0; // each block; sigma ~ rho c_p v = 350 MPa at the impact
    for (std::size_t k = 0; k < s.e.size(); ++k)
    {
      const bool up = s.e.origin[k] == static_cast<std::uint8_t>(dem::Origin::upper);
      s.e.vy[k] = up ? -v : v;
      s.e.vx[k] = up ? -0.3 * v : 0.3 * v;
    }
    s.setup();
    auto momentum = [&](double &px, double &py, double &scale)
    {
      px = py = scale = 0.0;
      for (std::size_t k = 0; k < s.e.size(); ++k)
      {
        px += s.e.mass[k] * s.e.vx[k], py += s.e.mass[k] * s.e.vy[k];
        scale += s.e.mass[k] * std::hypot(s.e.vx[k], s.e.vy[k]);
      }
    };
    double px0, py0, sc0;
    momentum(px0, py0, sc0);
    const double ke0 = s.kinetic_energy();
    double worst_p = 0.0, worst_e = 0.0, worst_ec = 0.0;
    const std::size_t steps = 6000;
    for (std::size_t it = 0; it < steps; ++it)
    {
      s.step();
      double px, py, sc;
      momentum(px, py, sc);
      worst_p = std::max(worst_p, std::hypot(px - px0, py - py0) / sc0);
      const dem::EnergyReport r = s.energy_report();
      worst_e = std::max(worst_e, std::abs(r.balance() - ke0) / ke0);
      worst_ec = std::max(worst_ec, std::abs(r.balance() + r.closure - ke0) / ke0);
    }
    const dem::EnergyReport r = s.energy_report();
    std::size_t welds = 0, breaks = 0;
    for (const auto &ev : s.events)
      welds += ev.kind == dem::BondEvent::weld_started,
          breaks += ev.kind == dem::BondEvent::break_started;
    std::printf("%s: %zu steps, welds started %zu (completed %zu), breaks started %zu "
                "(completed %zu); momentum drift %.2e of sum m|v|; energy: kinetic %.3e -> "
                "%.3e, plastic %.3e, fracture %.3e, friction %.3e, welding %.3e, elastic %.3e, "
                "re-measured %.3e; worst |E - E0| / E0 %.2e (%.2e with the closure work)\n",
                name(ps), steps, welds, s.bonds.welds_completed, breaks,
                s.bonds.breaks_completed, worst_p, ke0, r.kinetic, r.plastic, r.fracture,
                r.friction, r.welding, r.elastic, r.remeasure, worst_e, worst_ec);
    EXPECT_GT(welds, 0u);
    EXPECT_GT(breaks, 0u);
    // forces are applied in equal and opposite pairs: round-off only (1e-12 covers
    // 6000 steps of ~1e-16 relative sums)
    EXPECT_LT(worst_p, 1e-12);
    // the issue: 1 % (of the initial kinetic energy, the work done on the bodies).
    // Measured 2026-12-13 with the split closure in both plane states and the
    // re-anchor kept out of the backward-Euler correction: plane stress 0.57 %, plane
    // strain 0.91 % (before: 1.3 %, a known gap, and 0.84 %, with the trace closure
    // and the kinematic form). At 2 x 30 m/s (by hand, before): plane stress 1.5 %,
    // plane strain 2.2 %.
    EXPECT_LT(worst_e, 0.01);
  }

  // When the last pair outside the lattice joins it (a weld completes and no other
  // contact is left), the contact fabric of the step before must not stay in the
  // elements' stress recovery: contact_pass, which renews it, has nothing to do without
  // contact pairs (found in review, 2026-12-21: it stayed until the next contact
  // rebuild). Two elements collide, weld and link; from then on a step must give the
  // bits of a copy whose topology was rebuilt afresh (update_topology, which clears
  // the contact fabric; with one pair per element every other sum it rebuilds is the
  // same single term). Without the clearing, 20 steps after the weld the elements'
  // sigma_yy was 148 instead of 244 MPa (plane stress) and 331 instead of 144 MPa
  // (plane strain).
  TEST_P(Bonds, ALastWeldCompletingLeavesNoContactFabric)
  {
    dem::System s;
    s.material = test::bronze();
    s.prm.plane_state = GetParam();
    auto &ip = s.prm.interaction;
    ip.weld_w0 = ip.weld_w1 = 2e5; // the weld completes within the impact
    ip.fracture = false;           // and stays
    const dem::HexGeometry g(s.prm.element_size, s.material.density);
    const double d = g.d;
    s.box.lx = s.box.ly = 1.0; // free space
    s.box.periodic_x = s.box.periodic_y = false;
    dem::add_hex_block(s.e, 1, 1, 10 * d, 10 * d, g, dem::Origin::lower);
    dem::add_hex_block(s.e, 1, 1, 10 * d, 11.02 * d, g, dem::Origin::upper);
    dem::link_neighbours(s.e, s.p, s.box, g, true);
    const double v = 20.0; // each element; sigma ~ rho c_p v = 700 MPa at the impact
    s.e.vy[0] = v, s.e.vy[1] = -v;
    s.setup();
    std::size_t it = 0;
    for (; it < 20000 && !(s.pair_counts().linked == 1 && s.p.size() == 1); ++it)
      s.step();
    ASSERT_EQ(s.pair_counts().linked, 1u)
        << "the weld did not complete in " << it << " steps: welding "
        << s.pair_counts().welding << ", k_link " << s.p.k_link[0];
    ASSERT_EQ(s.p.size(), 1u);
    ASSERT_EQ(s.bonds.welds_completed, 1u);
    dem::System fresh = s;
    fresh.update_topology();
    for (int k = 0; k < 20; ++k)
      s.step(), fresh.step();
    for (dem::Vec dem::Elements::*a : {&dem::Elements::sxx, &dem::Elements::syy,
                                       &dem::Elements::sxy, &dem::Elements::y, &dem::Elements::vy})
      EXPECT_TRUE(test::same_bits(s.e.*a, fresh.e.*a));
  }

  INSTANTIATE_TEST_SUITE_P(PlaneState, Bonds,
                           ::testing::Values(PlaneState::plane_stress, PlaneState::plane_strain));
} // namespace

// A welding increment keeps the joint's traction (dem::weld_increment): the effective
// shear k t + (1 - k) tau_f is the same at k0 and at k1, for a bonded shear far above
// the friction state (what small k lets the bonded part reach: t ~ sigma_y / k) and
// for the completing increment k1 = 1. Before this rule the new area took the bonded
// part's t, and one weld completing from k = 0.024 with t = -4.1e10 Pa multiplied the
// joint's shear by 40 and booked 3.9e-8 J (10 % of the quick scene's work) in one step.
TEST(Bonds, WeldingIncrementKeepsTheJointsTraction)
{
  struct Case
  {
    double k0, k1, tau_f, ta, tb;
  };
  for (const Case c : {Case{0.0237, 1.0, -1.5e8, -4.06e10, -4.0e10}, Case{0.0373, 0.0999, 1.94e8, 9.64e9, 1.04e10},
                       Case{0.5, 0.6, 0.0, 3e8, 2e8}, Case{0.0, 0.01, 1e8, 0.0, 0.0}})
  {
    double sa = -5e8, sb = -5e8, ta0 = c.ta, tb0 = c.tb, ta1 = c.ta, tb1 = c.tb;
    dem::weld_increment(c.k0, c.k1, c.tau_f, ta1, tb1);
    double s0a = sa, s0b = sb, s1a = sa, s1b = sb;
    dem::effective_sides(c.k0, c.tau_f, s0a, s0b, ta0, tb0);
    dem::effective_sides(c.k1, c.tau_f, s1a, s1b, ta1, tb1);
    // the same effective shear on both sides to rounding of the largest term
    const double scale = std::abs(c.k0 * c.ta) + std::abs(c.tau_f) + 1.0;
    EXPECT_NEAR(ta1, ta0, 1e-12 * scale);
    EXPECT_NEAR(tb1, tb0, 1e-12 * scale);
    EXPECT_EQ(s1a, s0a); // compression: the contact's normal sides, untouched
    EXPECT_EQ(s1b, s0b);
  }
}
