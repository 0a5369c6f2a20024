// Press and shear of two initially unlinked blocks (issue 3): normal pressure on
// the top block, then a tangential slide of the base. Shows friction below the
// welding threshold and cold welding above it.
#pragma once

#include "parameters.h"
#include "system.h"

#include <functional>
#include <string>
#include <vector>

namespace dem
{
  /// Two hexagonal blocks, periodic in X, unlinked across a flat interface whose
  /// rows are stacked vertically (each interface element of the top block sits
  /// right above one of the bottom block, at distance d): the contact normals are
  /// vertical, so a slide along X is resisted by friction alone, not by elements
  /// climbing over each other as in a continued hexagonal stacking.
  /// The bottom row of the bottom block is a kinematic group ("base": fixed; set vx
  /// and a ramp or schedule to slide), the top row of the top block a platen under
  /// the total force -pressure * lx * d, ramped over press_time. Calls setup().
  /// link_across: link the interface too (one body; the reference of the benchmark).
  struct TwoBlocks
  {
    std::size_t base = 0, platen = 0;
    std::vector<std::size_t> bottom_face, top_face; // interface rows
    double lx = 0.0, area = 0.0;                    // nominal interface area lx * d
  };
  TwoBlocks make_two_blocks(System &s, std::size_t nx, std::size_t nb, std::size_t nt,
                            double pressure, double press_time, bool link_across = false);

  struct PressShearParameters
  {
    unsigned int width_elements = 24; ///< elements per row (X, periodic)
    unsigned int block_rows = 6;      ///< rows of each block
    double pressure = 400e6;          ///< nominal normal pressure on the interface, Pa
    double press_time = 20e-9;        ///< ramp of the pressure, s
    double hold_time = 10e-9;         ///< pressure held before the slide, s
    double shear_speed = 1.0;         ///< base speed along X, m/s
    double speed_ramp = 10e-9;        ///< ramp of the speed, s
    double shear_distance = 0.2;      ///< slide of the base, in element sizes d
    unsigned int output_points = 400;
  };

  struct PressShearRow
  {
    double time, slide;           ///< s; base displacement, m
    double normal_stress;         ///< platen reaction / (lx d), Pa, compression > 0
    double shear_stress;          ///< platen X reaction / (lx d), Pa
    double welded_fraction;       ///< sum of k_link over interface pairs / interface sites
    std::size_t welded, welding;  ///< interface pairs fully welded / welding
    EnergyReport energy;
  };

  struct PressShearSummary
  {
    double welded_fraction = 0, mean_shear_stress = 0, mean_normal_stress = 0;
    std::size_t welded_pairs = 0, welding_pairs = 0, interface_sites = 0;
    std::size_t elements = 0, steps = 0;
    double wall_s = 0, element_steps_per_s = 0, energy_balance_error = 0;
  };

  struct PressShearResult
  {
    std::vector<PressShearRow> rows;
    PressShearSummary summary;
  };

  PressShearResult
  run_press_shear(const Material &mat, const DEMParameters &dem, const PressShearParameters &sp,
                  const std::function<void(double, const PressShearRow &)> &progress = {});

  std::string press_shear_csv(const std::vector<PressShearRow> &rows);
  std::string press_shear_summary_json(const PressShearSummary &s, const Material &mat,
                                       const DEMParameters &dem, const PressShearParameters &sp);
} // namespace dem
