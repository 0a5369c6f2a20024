// The metric fit's rows (System::metric_inverse) live in a table that elements with
// equal rows share (System::shape_offset), and the table starts again when it is full
// (System::metric_table_per_element, metric_table_slack): every element then computes
// its rows anew when it next needs them. Neither may change a result. A free block
// (interior elements on the split closure; faces and corners on the metric of their
// two to five links in plane strain) is driven past yield; with a table that starts
// again at every new block it must end bit for bit (operator== on the bytes: no
// tolerance, the claim is identity) as with the default room.
#include "lattice_helpers.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

namespace
{
  void drive(dem::System &s, dem::PlaneState ps)
  {
    test::make_lattice(s, 24, 20, false, false, test::bronze(), ps);
    // sides prestrained past yield (as bench_dem_lattice) and velocity noise
    test::yield_and_shake(s, 7, 2.0, 300);
  }

} // namespace

TEST(MetricCache, SharedRowsAndTableRestartsChangeNoBit)
{
  for (auto ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
  {
    SCOPED_TRACE(ps == dem::PlaneState::plane_strain ? "plane strain" : "plane stress");
    dem::System roomy, tight;
    tight.metric_table_per_element = 0;
    tight.metric_table_slack = 0; // starts again at every new block
    drive(roomy, ps);
    drive(tight, ps);
    // the case covers what it claims: elements yielded, and in plane strain both the
    // split closure (interior) and the metric one (faces) are in use
    std::size_t plastic = 0, split = 0, metric = 0;
    for (std::size_t k = 0; k < roomy.e.size(); ++k)
    {
      plastic += roomy.e.eps_p[k] > 0.0;
      split += roomy.e.volume_measure[k] == static_cast<std::uint8_t>(dem::VolumeMeasure::split);
      metric += roomy.e.volume_measure[k] == static_cast<std::uint8_t>(dem::VolumeMeasure::metric);
    }
    EXPECT_GT(plastic, roomy.e.size() / 2);
    EXPECT_GT(split, 0u);
    if (ps == dem::PlaneState::plane_strain)
      EXPECT_GT(metric, 0u);
    for (const auto member :
         {&dem::Elements::x, &dem::Elements::y, &dem::Elements::theta, &dem::Elements::vx,
          &dem::Elements::sxx, &dem::Elements::syy, &dem::Elements::sxy, &dem::Elements::szz,
          &dem::Elements::eps_p, &dem::Elements::p_side, &dem::Elements::p_uni,
          &dem::Elements::ln_j})
      EXPECT_TRUE(test::same_bits(roomy.e.*member, tight.e.*member));
    for (const auto member : {&dem::Pairs::s_ij, &dem::Pairs::s_ji, &dem::Pairs::t_ij,
                              &dem::Pairs::t_ji, &dem::Pairs::q_ij, &dem::Pairs::w_ij})
      EXPECT_TRUE(test::same_bits(roomy.p.*member, tight.p.*member));
    const dem::EnergyReport a = roomy.energy_report(), b = tight.energy_report();
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
  }
}
