// The sliding scene (DESIGN.md 4, the paper's Fig. 1): two blocks with rough
// surfaces, periodic in X; the top rows form a rigid platen held in X under the
// normal force, the bottom rows move in X at the sliding speed. The coupled model
// (coupling/coupled_slide.h) cuts the far parts of the blocks away (SlideCut) and
// carries them by FE.
#pragma once

#include "parameters.h"
#include "surface.h"
#include "system.h"

#include <cstdint>
#include <functional>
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
    /// The top: false = a rigid platen (platen_rows, held in X, rigid in Y under
    /// the normal force); true = the pressure as equal forces on the top row (the
    /// coupled model's FE top carries a pressure)
    bool top_pressure = false;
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
    /// the lower surface's lowest valley and the upper surface's highest, m
    double lower_valley = 0.0, upper_valley = 0.0;
  };

  /// Where the surfaces lie (one hexagonal lattice over [0, h_total], rows
  /// row = d sqrt(3)/2 apart from y = 0): the lower surface is y0 + z_l(x), its
  /// lowest valley at y0; the upper one y0 + c - z_u(x), its highest valley at y0 + c.
  struct SlideGeometry
  {
    std::size_t nx = 0, ny = 0;
    double length = 0, area = 0, h_total = 0, row = 0, y0 = 0, c = 0;
    SurfaceProfile lower, upper;
  };
  /// Checks the scene's parameters (Scene/..., Loading/...) and places the surfaces.
  /// Throws std::invalid_argument naming the parameter.
  SlideGeometry slide_geometry(double d, const SlideSceneParameters &sp);

  /// A scene whose far parts another model carries (the coupled model, issue 6):
  /// lower-body elements below y = lower and upper-body elements above y = upper
  /// are left out, no base or platen groups are made, and prepare(s, scene) runs
  /// before s.setup(): it must add the groups and set scene.base and scene.platen
  /// to groups of the lower and the upper body (the fragment analysis names the
  /// bodies by their first members).
  struct SlideCut
  {
    double lower = -1e300, upper = 1e300;
    std::function<void(System &, SlideScene &)> prepare;
  };

  /// Builds the scene into s (s.material and s.prm set by the caller) and calls
  /// setup(). Throws std::invalid_argument naming the parameter (Scene/...) on bad
  /// input: Rmax and the gap must leave each block at least 8 rows above its
  /// boundary rows (pure DEM), the length must hold at least 8 elements and one
  /// asperity.
  SlideScene build_slide_scene(System &s, const SlideSceneParameters &sp,
                               const SlideCut *cut = nullptr);
} // namespace dem
