// Plain parameters of the coupled sliding scene (no deal.II: the apps'
// ParameterHandler layer reads them; coupled_slide.h uses them).
#pragma once

#include "coupling/weights.h"

namespace coupling
{
  struct CoupledSlideParameters
  {
    /// DEM-only material between each surface's extreme valley and its band, m
    double dem_layer = 20e-6;
    /// FE cell rows in each band (2 DEM rows each). 4: with the fine damping
    /// below, the wave gates hold at 30 deg and 4 h (8.5e-3); 2 cells reflect
    /// 3.5e-2 there (wave_test, docs/coupling.md)
    unsigned int overlap_cells = 4;
    WeightShape shape = WeightShape::linear;
    // The handshake's defaults are the filtered handshake (2026-12-13; the
    // Handshake class keeps DESIGN.md 6's plain method as its own defaults): the
    // nodal constraint with the damping below; the gates at 4 h and more
    // hold at d = 1 um (the settled measure: 1.5 h bursts <= 1.41e-2 at 0-40 deg,
    // 4 h <= 3.6e-3 at 0-30 deg, a long pulse loses <= 5.9e-4; not met: 1 h bursts,
    // S 0.12 at 0 deg, and P at 4 h and 44 deg, 1.58e-2; HandshakeWaves.FilteredHandshakeTakesTheBurstAndSparesLongWaves,
    // docs/coupling.md). The plain method (rate 1e9, width 0, layer 0) returned
    // 0.15-0.42 of a burst.
    /// Handshake::fine_damping, 1/s at the band's FE end (4e9 at d = 1 um; the
    /// waves' frequencies scale as 1 / d, so a scene of d = 2 um takes 2e9). Not
    /// needed for stability (coupled_slide_stable_without_fine_damping).
    double fine_damping = 4e9;
    /// Handshake::fine_damping_width: sigma / h of the degree-2 Gaussian fit the
    /// fine part is measured against (0: against the FE interpolation)
    double fine_damping_width = 0.6;
    /// Handshake::fine_damping_layer: h of DEM beyond each band's DEM end damped
    /// alike (must be thinner than dem_layer; damage is kept Safe distance away
    /// from it too)
    double fine_damping_layer = 4.0;
    /// Handshake::fine_damping_ramp_power and fine_damping_rotations (the 1 h
    /// bursts want 3 and true over a 16 h layer, thicker than the scenes' DEM
    /// layers afford: docs/coupling.md)
    double fine_damping_ramp_power = 1.0;
    bool fine_damping_rotations = false;
    /// The absorbing layer's thickness in m for element size d (0 unless the
    /// filtered damping is on: the layer acts only then)
    double absorbing_layer(double d) const
    {
      return fine_damping_width > 0.0 ? fine_damping_layer * 1.7320508075688772 * d : 0.0;
    }
    /// Handshake::constraint_wavelength (h; 0, the default: the nodal constraint;
    /// 3 with the filtered damping: bursts <= 9.2e-3, but a dense solve on long
    /// rows: the paper's scene 1.63x slower than the nodal one)
    double constraint_wavelength = 0.0;
    /// Handshake::lumped: the lumped multiplier solve instead of the exact one
    bool lumped = false;
    double growth_ratio = 1.2;  ///< FE cell height growth away from the band
    double max_cell = 16e-6;    ///< cap of the FE cell height, m
    /// The too-thin-layer warning: plastic work, welding or fracture within this
    /// many element sizes d of a band's DEM end
    double safe_distance = 4.0;
    /// "Plastic work" for the reach and the warning: equivalent plastic strain
    /// above this (the conventional 0.2 % proof strain by default)
    double plastic_strain = 2e-3;
    bool bbar = true; ///< FE B-bar in plane strain
  };
} // namespace coupling
