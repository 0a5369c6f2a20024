// The options of the overlap handshake (coupling/handshake.h), apart so that the
// scene's parameters and the wave cases can hold them without the handshake's
// deal.II and Eigen headers.
#pragma once

namespace coupling
{
  /// The handshake's options: the multiplier solve, the fine-fluctuation damping
  /// and its absorbing layer, the constraint space. One struct, so that the scene
  /// (CoupledSlideParameters), the wave cases (WaveCase) and the apps' parameter
  /// files hand them on whole (apps/common/handshake_parameters.h declares and
  /// reads them). The defaults here are the plain method's (everything off);
  /// the scenes' are filtered_handshake() below.
  struct HandshakeOptions
  {
    /// The lumped variant (an option; the exact solve is the default): the
    /// multiplier matrix A replaced by the diagonal of its row sums (A has no
    /// negative entry, so they are positive and diag(A 1) - A is positive
    /// semi-definite). One diagonal solve a step: the constraint is met only in
    /// part, the rest carried to the next step; momentum is still conserved
    /// exactly (equal column sums of B and C). Its error is measured in
    /// Handshake.LumpedMultipliersHaveAMeasuredError (docs/coupling.md).
    /// Applies to correct_velocities; constraint_forces always solves exactly.
    bool lumped = false;
    /// Fine-fluctuation damping (DESIGN.md 6), rate in 1/s at the FE end of the
    /// band, ramped by the FE weight: the fine part of the DEM band velocities
    /// decays as exp(-rate w dt) before the constraint. 0: off.
    double fine_damping = 0.0;
    /// What the fine part is measured against (2026-12-13, an option): 0 (default):
    /// the FE velocity at the element (the DEM relaxes towards it, the momentum it
    /// loses goes to the cell's FE nodes); > 0: the width sigma / h of a Gaussian
    /// moving least-squares fit (degree 2, mass-weighted, over the band's elements
    /// and those of the absorbing layer below) of the DEM velocities themselves,
    /// damped in the dissipative form -(I - G)^T M F (I - G) v (at sigma = 0.6 h a
    /// 1.5 h burst is 82 % fine, a 4 h wave 7 %, a 9 h wave 0.4 %). With
    /// the band-limited constraint below the FE interpolation is no longer the DEM's
    /// coarse motion, so the two options belong together (docs/coupling.md,
    /// "High-frequency burst").
    double fine_damping_width = 0.0;
    /// With the filtered fine damping (fine_damping_width > 0): an absorbing layer
    /// of this many h of DEM beyond the band's DEM end (0 .. max_fine_damping_layer,
    /// 0 = none, the default) where the same filtered damping acts on the full DEM,
    /// the rate ramped from 0 at the layer's outer edge to fine_damping at the
    /// band's FE end as t^fine_damping_ramp_power, t linear in y (docs/coupling.md,
    /// "High-frequency burst").
    double fine_damping_layer = 0.0;
    /// 48 h: room for the graded absorbers measured (24 and 32 h; session 11,
    /// docs/coupling.md "The 1 h burst"); it was 16 until then.
    static constexpr double max_fine_damping_layer = 48.0;
    /// The ramp's power p >= 1 (1, linear, the default). A graded absorber: a
    /// damping that rises steeply sends back the slow waves near the lattice's
    /// zone edge (1 h), which need a long layer with a gentle onset (p = 3 over
    /// 24 h at 1.7e9 1/s with the rotations damped, parameters/wave_burst.prm:
    /// every 1-1.5 h burst at 0-40 deg returns <= 1.19e-2 of what reached the band,
    /// S at 1 h and normal incidence the most; with 4 h and p = 1 up to 0.12).
    double fine_damping_ramp_power = 1.0;
    /// With the filtered fine damping: damp the rotations' fine part too, the
    /// element's spin omega against the fit's (half the curl of the fitted
    /// velocities, from a degree-3 fit), at the same ramped rate. Off by default.
    /// The zone-edge S wave carries half its energy in rotation; a long S wave's
    /// rotation is "fine" by ~(k d)^2 too, so it costs the long S pulse 2.8e-4 of
    /// its energy at 4e9 1/s over 4 h (docs/coupling.md).
    bool fine_damping_rotations = false;
    /// The constraint space (2026-12-13, an option; DESIGN.md 6 puts a multiplier
    /// on every overlap FE node): 0 (default): every node (g = 0 exactly); > 0:
    /// band-limited, g = 0 kept for the node profiles of each band column with Y
    /// wavelengths of at least this many h (the leading discrete prolate spheroidal
    /// sequences of the column, half-bandwidth 1 / value) and for the end rows'
    /// profiles along x (constraint_end_wavelength; the patch test needs them),
    /// lambda = R^T (R A R^T)^-1 R (-g), still an exact projection. The nodal
    /// constraint makes the FE follow the mesh-scale alias of a burst the mesh
    /// cannot carry and reflects it (S at 26 deg, 1.5 h: 0.42 of its energy); the
    /// band-limited one leaves that part to the fine damping.
    double constraint_wavelength = 0.0;

    /// The absorbing layer's thickness in m for element size d (h = d sqrt(3);
    /// 0 unless the filtered damping is on: the layer acts only then)
    double absorbing_layer(double d) const
    {
      return fine_damping_width > 0.0 ? fine_damping_layer * 1.7320508075688772 * d : 0.0;
    }
  };

  /// The scenes' handshake (2026-12-13; HandshakeOptions' own defaults are
  /// DESIGN.md 6's plain method): the nodal constraint, the filtered fine damping
  /// at 4e9 1/s (d = 1 um; scale as 1 / d) against a degree-2 fit of width 0.6 h,
  /// a 4 h linear absorbing layer. The gates at 4 h and more hold at d = 1
  /// um (the settled measure: 1.5 h bursts <= 1.41e-2 at 0-40 deg, 4 h <= 3.6e-3
  /// at 0-30 deg, a long pulse loses <= 5.9e-4; not met: 1 h bursts, S 0.12 at 0
  /// deg (the 24 h graded layer of parameters/wave_burst.prm meets it; in the
  /// sliding scene the damping takes 0.4-0.8 % of the work, so this return is
  /// about 0.1 % of it, and no layer, this one and an 8 h graded one show no
  /// effect beyond the scene's run-to-run spread: scripts/absorber_scene.sh,
  /// session 12), and P at 4 h and 44 deg, 1.58e-2;
  /// HandshakeWaves.FilteredHandshakeTakesTheBurstAndSparesLongWaves,
  /// docs/coupling.md). The plain method (rate 1e9, width 0, layer 0) returned
  /// 0.15-0.42 of a burst. The fine damping is not needed for stability
  /// (coupled_slide_stable_without_fine_damping).
  inline HandshakeOptions filtered_handshake()
  {
    HandshakeOptions o;
    o.fine_damping = 4e9, o.fine_damping_width = 0.6, o.fine_damping_layer = 4.0;
    return o;
  }


} // namespace coupling
