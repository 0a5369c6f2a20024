// The handshake's options (coupling::HandshakeOptions) in a ParameterHandler
// subsection, declared and read in one place for coupled_slide (Coupling) and
// wave_test (Waves), and written alike to their summary.json.
#pragma once

#include "coupling/handshake_options.h"
#include "dem/json.h"

#include <deal.II/base/parameter_handler.h>

namespace app
{
  /// Declares Fine damping, Fine damping width, Fine damping layer, Fine damping
  /// ramp power, Fine damping rotations, Constraint wavelength and Multiplier
  /// solve in the current subsection, with `defaults` as their defaults.
  void declare_handshake_options(dealii::ParameterHandler &prm,
                                 const coupling::HandshakeOptions &defaults);
  /// Reads them back (the current subsection).
  coupling::HandshakeOptions parse_handshake_options(dealii::ParameterHandler &prm);
  /// The summary.json keys: fine_damping_per_s, fine_damping_width_h,
  /// fine_damping_layer_h, fine_damping_ramp_power, fine_damping_rotations,
  /// constraint_wavelength_h, multiplier_solve.
  void write_handshake_options(dem::JsonObject &j, const coupling::HandshakeOptions &o);
} // namespace app
