// Plain parameters of the coupled sliding scene (no deal.II: the apps'
// ParameterHandler layer reads them; coupled_slide.h uses them).
#pragma once

#include "coupling/handshake_options.h"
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
    /// The handshake's options (HandshakeOptions; the scenes' defaults are the
    /// filtered handshake: fine damping 4e9 1/s at d = 1 um, so a scene of d = 2
    /// um takes 2e9; the fit's width 0.6 h; a 4 h linear absorbing layer, which
    /// must be thinner than dem_layer, damage kept Safe distance away from it too;
    /// the 1 h bursts want a 16-24 h layer rising as t^3, thicker than the scenes'
    /// DEM layers afford: docs/coupling.md). The band-limited constraint
    /// (constraint_wavelength 3) takes the bursts to <= 9.2e-3 but makes the solve
    /// dense on long rows: the paper's scene 1.63x slower than the nodal one.
    HandshakeOptions handshake = filtered_handshake();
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
