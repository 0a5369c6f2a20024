// The sliding scene (DESIGN.md 4, the paper's Fig. 1): two blocks with rough
// surfaces, periodic in X; the top rows form a rigid platen held in X under the
// normal force, the bottom rows move in X at the sliding speed. Pure DEM here; the
// coupled model replaces the far parts of the blocks by FE later (issue 6).
#pragma once

#include "parameters.h"
#include "surface.h"
#include "system.h"

#include <cstdint>
#include <string>

namespace dem
{
  struct SlideSceneParameters
  {
    double length = 1000e-6;    ///< domain length (X, periodic), m
    double height = 220e-6;     ///< domain height (both blocks), m
    double sm = 23e-6;          ///< requested mean asperity spacing of both surfaces, m
    double rmax = 5e-6;         ///< requested maximum asperity height, m
    std::uint64_t seed = 1;     ///< surfaces: lower uses seed, upper seed + 1
    double gap = 0.5;           ///< closest initial distance of the surfaces, in d
    unsigned int platen_rows = 2, base_rows = 2;
    double pressure = 36e6;     ///< normal pressure on the top, Pa
    double pressure_ramp = 20e-9; ///< s
    double speed = 5.0;         ///< base speed along X, m/s
    double speed_ramp = 20e-9;  ///< s, starts when the pressure ramp ends
  };

  /// What the builder made (the report of the scene).
  struct SlideScene
  {
    std::size_t base = 0, platen = 0; ///< group indices
    std::size_t nx = 0, ny = 0;       ///< lattice columns and rows
    double length = 0.0, area = 0.0;  ///< actual length nx d; nominal area length * d
    ProfileStats lower, upper;        ///< measured profiles
    std::size_t lower_elements = 0, upper_elements = 0;
    double slide_start = 0.0;         ///< time the speed ramp starts, s
  };

  /// Builds the scene into s (s.material and s.prm set by the caller) and calls
  /// setup(). Throws std::invalid_argument naming the parameter (Scene/...) on bad
  /// input: Rmax and the gap must leave each block at least 8 rows above its
  /// boundary rows, the length must hold at least 8 elements and one asperity.
  SlideScene build_slide_scene(System &s, const SlideSceneParameters &sp);
} // namespace dem
