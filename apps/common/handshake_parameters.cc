#include "apps/common/handshake_parameters.h"

#include "apps/common/parameter_helpers.h"

#include <string>

namespace app
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;
  using detail::num;

  void declare_handshake_options(ParameterHandler &prm, const coupling::HandshakeOptions &c)
  {
    const std::string max_layer = num(coupling::HandshakeOptions::max_fine_damping_layer);
    prm.declare_entry("Fine damping", num(c.fine_damping), Patterns::Double(0, 1e12),
                      "Fine-fluctuation damping rate at the FE end of the bands in 1/s (0..1e12; "
                      "0 = off). It absorbs the fine part of the waves the band would send back; "
                      "with the two defaults below, 4e9 at d = 1 um (scale it as 1 / d) meets every "
                      "wave gate at 4 h and more and the 1.5 h bursts, and costs a long wave < 1e-3 "
                      "of its energy; the coupling is stable without it (docs/coupling.md).");
    prm.declare_entry("Fine damping width", num(c.fine_damping_width), Patterns::Double(0, 4),
                      "> 0 (0..4; default 0.6): the width sigma / h of the degree-2 Gaussian fit of "
                      "the DEM velocities that the fine part is measured against, damped in a "
                      "dissipative form; 0: the fine damping relaxes the band's DEM velocities "
                      "towards the FE velocity (DESIGN.md 6's plain method: a 1.5 h burst returns "
                      "up to 0.42; docs/coupling.md).");
    prm.declare_entry("Fine damping layer", num(c.fine_damping_layer),
                      Patterns::Double(0, coupling::HandshakeOptions::max_fine_damping_layer),
                      "With Fine damping width > 0: an absorbing layer of this many FE cell "
                      "heights h = d sqrt(3) (0.." + max_layer + "; 0 = none) of DEM beyond each "
                      "band's DEM end, damped by the same filter, the rate ramped from 0 at its "
                      "outer edge to Fine damping at the band's FE end (docs/coupling.md). In a "
                      "sliding scene damage must stay Safe distance away from the layer too.");
    prm.declare_entry("Fine damping ramp power", num(c.fine_damping_ramp_power), Patterns::Double(1, 8),
                      "The absorbing ramp's shape, 1..8: the rate rises as t^p, t linear from 0 "
                      "at the layer's outer edge to 1 at the band's FE end (1: linear, the "
                      "default; 3 over 24 h at 1.7e9 1/s takes the 1 h bursts: "
                      "parameters/wave_burst.prm, docs/coupling.md).");
    prm.declare_entry("Fine damping rotations", c.fine_damping_rotations ? "true" : "false",
                      Patterns::Bool(),
                      "With Fine damping width > 0: damp the fine part of the DEM rotations too "
                      "(the element spin against the spin of the fitted velocities); false by "
                      "default (it costs a long S wave 2.8e-4 of its energy at the defaults).");
    prm.declare_entry("Constraint wavelength", num(c.constraint_wavelength), Patterns::Double(0, 64),
                      "0 (default): the velocity constraint on every band node; > 0 (0..64): "
                      "band-limited, kept for the band's node profiles with Y wavelengths of at "
                      "least this many FE cell heights h (discrete prolate spheroidal sequences of "
                      "each node column, and the end rows' profiles along x with X wavelengths "
                      ">= 4 h); use with Fine damping width > 0. 3 halves the worst burst but the "
                      "end rows' modes make the solve dense on long rows (docs/coupling.md).");
    prm.declare_entry("Multiplier solve", c.lumped ? "lumped" : "exact",
                      Patterns::Selection("exact|lumped"),
                      "exact (default): the multipliers of the velocity constraint from one sparse "
                      "LDL^T factorisation; lumped: the multiplier matrix replaced by its row sums "
                      "(one diagonal solve, the constraint met only in part; its error: "
                      "docs/coupling.md).");
  }

  coupling::HandshakeOptions parse_handshake_options(ParameterHandler &prm)
  {
    coupling::HandshakeOptions o;
    o.fine_damping = prm.get_double("Fine damping");
    o.fine_damping_width = prm.get_double("Fine damping width");
    o.fine_damping_layer = prm.get_double("Fine damping layer");
    o.fine_damping_ramp_power = prm.get_double("Fine damping ramp power");
    o.fine_damping_rotations = prm.get_bool("Fine damping rotations");
    o.constraint_wavelength = prm.get_double("Constraint wavelength");
    o.lumped = prm.get("Multiplier solve") == "lumped";
    return o;
  }

  void write_handshake_options(dem::JsonObject &j, const coupling::HandshakeOptions &o)
  {
    j.num("fine_damping_per_s", o.fine_damping)
        .num("fine_damping_width_h", o.fine_damping_width)
        .num("fine_damping_layer_h", o.fine_damping_layer)
        .num("fine_damping_ramp_power", o.fine_damping_ramp_power)
        .flag("fine_damping_rotations", o.fine_damping_rotations)
        .num("constraint_wavelength_h", o.constraint_wavelength)
        .text("multiplier_solve", o.lumped ? "lumped" : "exact");
  }
} // namespace app
