// The return maps on the sides of the mapped linked pairs (step 1 of
// System::correction_range) run vectorized over a list of those pairs
// (map_sides: an end whose map is the identity computes its correction too and keeps
// its sides by a select). System::scalar_side_maps runs them by the scalar formulas
// instead, pair by pair (correct_side, pair_spring_energy, pair_j), as the pass did
// until 2026-12-21; the two are separate codings of the same arithmetic (map_side,
// spring_energy against correct_side, pair_spring_energy). A free block driven past
// yield must end bit for bit the same both ways (operator== on the bytes: no
// tolerance, the claim is identity), in both plane states, with the current and the
// reference face areas (the two instances of map_sides), with a tabulated hardening
// curve (map_sides reads the sigma_y the return stored, correct_side evaluates the
// curve), and with a work to fracture low enough that breaking begins (the onset
// test after the maps; breaking pairs take correct_side in interaction.cc).
// Pairs with one mapped end and with two both occur (a review counted about 13,000
// and 5,000 pair-steps of each in such a run).
#include "lattice_helpers.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace
{
  struct Case
  {
    dem::PlaneState plane;
    dem::FaceArea areas;
    bool table;
    double w_fract; // J/m^3 (the bronze's 141e6: no pair starts breaking here)
    double noise;   // m/s, the initial velocities' standard deviation
    double damping; // DEM/Damping ratio
  };

  void drive(dem::System &s, const Case &c, bool scalar)
  {
    s.scalar_side_maps = scalar;
    const dem::Material m = test::yielding_case(s, c.areas, c.w_fract, c.damping, c.table);
    test::make_lattice(s, 24, 20, false, false, m, c.plane);
    // sides prestrained past yield (as bench_dem_lattice) and velocity noise: some
    // elements go on yielding, others unload, so pairs with one mapped end, with
    // two, and with none all occur
    test::yield_and_shake(s, 11, c.noise, 300);
  }

} // namespace

TEST(CorrectionPass, VectorizedSideMapsEqualTheScalarFormulasBitForBit)
{
  using dem::FaceArea;
  using dem::PlaneState;
  // (the last two: 20 m/s of noise and damping, where some sides' corrections raise
  // their sigma_eq and the work's clamp at 0 matters)
  for (const Case c : {Case{PlaneState::plane_stress, FaceArea::current, false, 141e6, 2.0, 0.0},
                       Case{PlaneState::plane_strain, FaceArea::current, false, 141e6, 2.0, 0.0},
                       Case{PlaneState::plane_strain, FaceArea::reference, false, 141e6, 2.0, 0.0},
                       Case{PlaneState::plane_stress, FaceArea::current, true, 141e6, 2.0, 0.0},
                       Case{PlaneState::plane_strain, FaceArea::current, true, 141e6, 2.0, 0.0},
                       Case{PlaneState::plane_stress, FaceArea::current, false, 20e6, 20.0, 0.05},
                       Case{PlaneState::plane_strain, FaceArea::reference, true, 20e6, 20.0, 0.05},
                       Case{PlaneState::plane_stress, FaceArea::current, false, 1e6, 20.0, 0.05},
                       Case{PlaneState::plane_strain, FaceArea::current, false, 1e6, 20.0, 0.05}})
  {
    SCOPED_TRACE(std::string(c.plane == PlaneState::plane_strain ? "plane strain" : "plane stress") +
                 (c.areas == FaceArea::current ? ", current areas" : ", reference areas") +
                 (c.table ? ", hardening table" : "") + ", W_fract " + std::to_string(c.w_fract));
    dem::System vec, ref;
    drive(vec, c, false);
    drive(ref, c, true);
    // the case covers what it claims: many elements yielded (the sides of their pairs
    // went through the maps), and plastic work was booked on the pairs
    std::size_t plastic = 0;
    for (std::size_t k = 0; k < vec.e.size(); ++k)
      plastic += vec.e.eps_p[k] > 0.0;
    EXPECT_GT(plastic, vec.e.size() / 2);
    double w = 0.0;
    for (std::size_t k = 0; k < vec.p.size(); ++k)
      w += vec.p.w_ij[k] + vec.p.w_ji[k];
    EXPECT_GT(w, 0.0);
    EXPECT_GT(vec.energy.plastic, 0.0);
    if (c.w_fract < 2e6)
      EXPECT_GT(vec.bonds.breaks_started, 0u);
    EXPECT_EQ(vec.bonds.breaks_started, ref.bonds.breaks_started);
    for (dem::Vec dem::Elements::*v : {&dem::Elements::x, &dem::Elements::y, &dem::Elements::vx,
                          &dem::Elements::theta, &dem::Elements::sxx, &dem::Elements::sxy,
                          &dem::Elements::eps_p, &dem::Elements::p_side})
      EXPECT_TRUE(test::same_bits(vec.e.*v, ref.e.*v));
    for (dem::Vec dem::Pairs::*v : {&dem::Pairs::s_ij, &dem::Pairs::s_ji, &dem::Pairs::t_ij,
                          &dem::Pairs::t_ji, &dem::Pairs::w_ij, &dem::Pairs::w_ji,
                          &dem::Pairs::q_ij})
      EXPECT_TRUE(test::same_bits(vec.p.*v, ref.p.*v));
    EXPECT_EQ(0, std::memcmp(&vec.energy.plastic, &ref.energy.plastic, sizeof(double)));
  }
}
