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
    unsigned int overlap_cells = 2; ///< FE cell rows in each band (2 DEM rows each)
    WeightShape shape = WeightShape::linear;
    /// Handshake::fine_damping, 1/s. Undamped (0), the sliding scene grew a mode on
    /// the band's FE-end row (DEM weight 0.016): 9 -> 1300 m/s between 4 and 10 um
    /// of slide of the quick scene. 1e9 held it over 40 um of the quick scene
    /// (100 um high) and costs a long wave (9 h) 1.4e-4..6.8e-4 of its energy; at
    /// 220 um height it did not (2 of 3 runs unstable), 1e10 did, at 1.4e-3..6.0e-3
    /// of a long wave (above the 1e-3): no rate meets both (docs/coupling.md).
    double fine_damping = 1e9;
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
