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
    /// Handshake::fine_damping, 1/s: takes the fine part of the waves the band
    /// would send back (P at 30 deg, 4 h: 1.3e-2 -> 8.5e-3) and costs a long
    /// wave (9 h) 1.4e-4..6.8e-4 of its energy. Not needed for stability any more:
    /// until the band's volumetric forces carried the element weights, a mode of
    /// the band's FE-end row grew without it (docs/coupling.md).
    double fine_damping = 1e9;
    /// Handshake::fine_damping_width (sigma / h of the Gaussian filter; 0, the
    /// default: against the FE interpolation)
    double fine_damping_width = 0.0;
    /// Handshake::fine_damping_layer (h of DEM beyond each band's DEM end damped
    /// alike; 0, the default: none)
    double fine_damping_layer = 0.0;
    /// Handshake::constraint_wavelength (h; 0, the default: the nodal constraint)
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
