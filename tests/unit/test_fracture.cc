// Tension to failure: dissipative fracture (Eq. 6) with stable crack growth
// (Eq. 7), issue 3 test 1.
#include "dem/specimen.h"
#include "lattice_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace
{
  using dem::PlaneState;

  class Fracture : public ::testing::TestWithParam<PlaneState>
  {
  };

  TEST_P(Fracture, TensionToFailureBreaksAtWfractAndSoftens)
  {
    const PlaneState ps = GetParam();
    dem::Material m = test::bronze();
    dem::DEMParameters prm;
    prm.plane_state = ps;
    prm.damping_ratio = 0.1;
    // W_fract lowered from the paper's 141 MJ/m^3 so the test fails the specimen
    // at ~10 % strain instead of ~30 % (the criterion is the same)
    prm.interaction.w_fract = 40e6;
    dem::SpecimenParameters sp;
    sp.width_elements = 12;
    sp.height_rows = 24;
    sp.final_strain = 0.3;
    sp.strain_rate = 5e4;
    sp.output_points = 2000;
    sp.to_failure = true;
    sp.grip_rows = 2;
    sp.notch_depth = 1;
    const dem::SpecimenResult r = dem::run_specimen(m, prm, sp);
    const dem::SpecimenSummary &s = r.summary;
    const double w_fract = prm.interaction.w_fract, eps_max = prm.interaction.eps_fract_max;
    // onset: the side work when breaking began, relative to W_fract
    double onset_max = 0.0;
    std::size_t onsets = 0;
    for (const dem::BondEvent &ev : r.events)
    {
      if (ev.kind == dem::BondEvent::break_started)
        onset_max = std::max(onset_max, ev.w_max / w_fract - 1.0), ++onsets;
    }
    // Eq. 7 integrated: k_link = 0 after sum(d eps_fract) = eps_fract,max; the
    // opening part ln(r / r_onset) alone is reported (pairs at 60 degrees to the
    // load also slide)
    double eps_dev = 0.0, open_sum = 0.0;
    std::size_t completed = 0;
    for (const dem::BondEvent &ev : r.events)
      if (ev.kind == dem::BondEvent::break_completed)
      {
        eps_dev = std::max(eps_dev, std::abs(ev.eps_fract / eps_max - 1.0));
        open_sum += ev.opening;
        ++completed;
      }
    // softening: output rows after the peak while the stress falls from 90 % to 10 %
    std::size_t softening_rows = 0;
    for (const auto &row : r.rows)
      if (row.platen_strain > s.strain_at_ultimate && row.section_nominal < 0.9 * s.ultimate_stress &&
          row.section_nominal > 0.1 * s.ultimate_stress)
        ++softening_rows;
    const double final_stress = r.rows.back().section_nominal;
    std::printf("%s: failed %d at platen strain %.4f, ultimate %.1f MPa at %.4f, final %.1f MPa, "
                "softening rows %zu, breaks started %zu completed %zu, onset work overshoot max "
                "%.2e of W_fract, sum d eps_fract at k = 0 within %.2e of eps_max (mean normal "
                "opening %.4f), pieces %d, platens separated %d, fracture energy %.3e J, "
                "re-measured %.3e J, energy balance %.2e of the work (closure diagnostic %.2e)\n",
                ps == PlaneState::plane_stress ? "plane stress" : "plane strain", s.failed,
                s.failure_strain, s.ultimate_stress / 1e6, s.strain_at_ultimate,
                final_stress / 1e6, softening_rows, s.breaks_started, s.breaks_completed,
                onset_max, eps_dev, completed ? open_sum / completed : 0.0, s.pieces,
                s.platens_separated, s.fracture_energy, r.rows.back().energy.remeasure,
                r.rows.back().energy.balance() / s.max_work, r.rows.back().energy.closure / s.max_work);
    ASSERT_TRUE(s.failed);
    // two pieces, each holding one platen
    EXPECT_EQ(s.pieces, 2);
    EXPECT_TRUE(s.platens_separated);
    // Eq. 6: breaking begins when the side work reaches W_fract; 2 % (the issue) is
    // the largest one-step increment of side work at a running crack tip
    ASSERT_GT(onsets, 0u);
    EXPECT_LT(onset_max, 0.02);
    EXPECT_GE(onset_max, 0.0);
    // Eq. 7: 10 % (the issue) covers the last step's increment
    ASSERT_GT(completed, 0u);
    EXPECT_LT(eps_dev, 0.1);
    // a softening branch, not a sudden drop: the stress falls over many output rows
    EXPECT_GT(s.failure_strain, s.strain_at_ultimate);
    EXPECT_GE(softening_rows, 20u);
    EXPECT_LT(final_stress, 0.05 * s.ultimate_stress);
    // the balance with fracture (the issue: 1 % of the work). Measured 2026-12-13
    // with the split closure: plane stress -0.17 %, plane strain -0.64 % (before,
    // with the kinematic form and the trace closure: -1.34 %, a known gap, and
    // -0.56 %). The closure diagnostic (what the remaining non-conservative closure
    // terms do: 0 in plane stress, the split's U repair 0.81 % in plane strain) with
    // the balance closes within 1 % too
    const double bal = r.rows.back().energy.balance() / s.max_work;
    const double clo = r.rows.back().energy.closure / s.max_work;
    EXPECT_LT(std::abs(bal + clo), 0.01);
    EXPECT_LT(std::abs(bal), 0.01);
    EXPECT_GT(s.fracture_energy, 0.0);
  }

  INSTANTIATE_TEST_SUITE_P(PlaneState, Fracture,
                           ::testing::Values(PlaneState::plane_stress, PlaneState::plane_strain));
} // namespace
