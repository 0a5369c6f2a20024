// One wave-transmission case through the handshake (issue 6, test 2; the
// wave_test app and tests/coupling/test_handshake_waves.cc): a narrow-band packet
// u = p E(y) cos(kx x - ky y) in a periodic coupled column (coupling/column.h),
// E a Gaussian envelope 1.2 lambda wide in Y, kx fitted to the column (the angle
// follows from its length and lambda: 29.7 deg for 30), p along k (P) or across
// it (S); DEM elements turned with the material rotation. Started 3 envelope
// widths from the band (DEM side: from the absorbing layer's outer edge, if
// there is one) on the DEM side (dem_to_fem) or the FE side, run until the
// envelope centre is as far beyond the band.
//   reflected_total: the energy left on the incident side (2 x kinetic) against
//                    that side's energy at the start; it includes the FE's own
//                    dispersive tail, which lags behind (a pure FE column leaves
//                    1.4e-2 at lambda = 4 h);
//   reflected_split: normal incidence only, the wave running away from the band,
//                    from a 1-D split of the row-averaged field into up- and
//                    down-going waves, (v -+ c du/dy) / 2 (-1 when not computed);
//   reflected_reference: any incidence and wavelength: the energy of the
//                    coupled velocities minus those of a reference of the
//                    incident side's model alone (DEM -> FE: the same lattice
//                    continued through band and FE; FE -> DEM: the same uniform
//                    mesh continued through band and DEM), same packet, same
//                    steps, on the incident side (beyond the absorbing layer),
//                    against the energy the reference carried off that side,
//                    i.e. sent to the band (-1 when not run, or when that is
//                    below 1e-3 of the packet). Taken once the reference has
//                    carried 99 % of the packet off that side and what came
//                    back has settled (at most at 3 x the continuum transit
//                    time; reference_left says what remained, incident_fraction
//                    what was sent). Energies there are 2 x kinetic averaged over
//                    6 carrier periods (a Hann window), the packet's the
//                    reference's kinetic + elastic at the start. The reference's
//                    own dispersion is in both runs and cancels. A DEM -> FE
//                    packet starts 3 envelope widths beyond the absorbing layer,
//                    when there is one.
// h is the FE cell height in the band (d sqrt(3)).
#pragma once

#include "coupling/handshake_options.h"
#include "coupling/weights.h"
#include "dem/parameters.h"

#include <cstddef>

namespace coupling
{
  enum class WaveType
  {
    P,
    S
  };

  struct WaveCase
  {
    WaveType wave = WaveType::P;
    bool dem_to_fem = true;
    double lambda_over_h = 8;
    double angle_deg = 0; ///< requested incidence (the result says the one used)
    dem::PlaneState plane_state = dem::PlaneState::plane_strain;
    dem::Material material;
    double element_size = 1e-6; ///< d
    /// the handshake's options (HandshakeOptions' defaults: the plain method, all off)
    HandshakeOptions handshake;
    std::size_t band_cells = 4; ///< overlap band height in FE cell rows (h each)
    WeightShape shape = WeightShape::linear;
    /// also run the pure-DEM (DEM -> FE) or pure-FE (FE -> DEM) reference
    /// (reflected_reference)
    bool reference = true;
  };

  struct WaveResult
  {
    double angle_deg = 0, lambda_over_h = 0;
    double reflected_total = 0, reflected_split = -1;
    double reflected_reference = -1; ///< against the reference of the incident model
    /// the reference's own energy still on the incident side when
    /// reflected_reference was taken (<= 1e-2 unless the packet is too slow)
    double reference_left = -1;
    /// the share of the packet's energy the reference carried off the incident
    /// side, i.e. sent to the band (reflected_reference is a fraction of it)
    double incident_fraction = -1;
    std::size_t steps = 0;
  };

  /// Runs the case (serial).
  WaveResult run_wave_case(const WaveCase &wc);
} // namespace coupling
