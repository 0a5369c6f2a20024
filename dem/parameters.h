// Plain parameter structs of the DEM core. They hold no deal.II types so that
// dem/ builds without deal.II headers; their ParameterHandler declarations live
// in apps/common/parameters_io.cc.
#pragma once

#include <string>
#include <vector>

namespace dem
{
  enum class PlaneState
  {
    plane_stress, ///< sigma_zz = 0 (no transverse confinement)
    plane_strain  ///< eps_zz = 0 ("rigid" transverse confinement)
  };

  /// How the face area of a linked pair scales with deformation.
  /// reference: S = S0 (side values act as nominal tractions; DESIGN.md 3.3).
  /// current:   S = S0 * J * R / q, which makes the pair forces transmit exactly
  ///            the element's Eq. 1 stress as a Cauchy stress (virial consistency);
  ///            see docs/large_strain.md.
  enum class FaceArea
  {
    reference,
    current
  };

  struct Material
  {
    double density = 7800.0;          // kg/m^3
    double youngs_modulus = 118e9;    // Pa
    double poisson_ratio = 0.295;     // -
    double yield_stress = 360e6;      // Pa
    double hardening_modulus = 900e6; // Pa, linear hardening slope dsigma_y/deps_p
    /// Optional tabulated hardening curve (eps_p, sigma_y) pairs; if non-empty it
    /// replaces sigma_y0 + H eps_p (linear interpolation, constant slope beyond the end).
    std::vector<std::pair<double, double>> hardening_table;
    bool plasticity = true;

    double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
    double bulk_modulus() const { return youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio)); }
    double lame_lambda() const { return bulk_modulus() - 2.0 / 3.0 * shear_modulus(); }
  };

  /// Contact, cold welding and fracture (DESIGN.md 3.7, 3.8; Eqs. 4-7). The
  /// defaults are the paper's values for the aluminium bronze.
  struct InteractionParameters
  {
    bool contacts = true;       ///< contact search and unlinked contacts
    double friction = 0.3;      ///< mu_contact (the paper gives none)
    double skin = 0.1;          ///< contact-search skin, fraction of d
    bool welding = true;        ///< cold welding (Eqs. 4, 5)
    double weld_p0 = 360e6;     ///< p0: pressure threshold, Pa (paper: sigma_y)
    double weld_w0 = 141e6;     ///< W_weld at p0, J/m^3
    double weld_p1 = 720e6;     ///< p1 > p0, Pa
    double weld_w1 = 141e6;     ///< W_weld at p1, J/m^3 (paper: W_weld constant)
    bool fracture = true;       ///< dissipative fracture (Eqs. 6, 7)
    double w_fract = 141e6;     ///< W_fract, J/m^3
    double eps_fract_max = 0.05; ///< opening strain from onset to k_link = 0

    /// W_weld(p) of Eq. 5, clamped to [min(W0, W1), max(W0, W1)].
    double weld_work(double p) const
    {
      const double x = (p - weld_p0) / (weld_p1 - weld_p0);
      const double w = weld_w0 + (weld_w1 - weld_w0) * x;
      const double lo = weld_w0 < weld_w1 ? weld_w0 : weld_w1;
      const double hi = weld_w0 < weld_w1 ? weld_w1 : weld_w0;
      return w < lo ? lo : (w > hi ? hi : w);
    }
  };

  struct DEMParameters
  {
    double element_size = 1e-6; // d, m (hexagon inscribed diameter, = thickness h_z)
    PlaneState plane_state = PlaneState::plane_stress;
    FaceArea face_area = FaceArea::current;
    /// Time step as a fraction of d/c_p; ignored if time_step > 0.
    double time_step_factor = 0.2;
    /// Prescribed time step in s (0: use time_step_factor). Refused above the bound.
    double time_step = 0.0;
    /// Pair damping as a fraction of critical (0: undamped).
    double damping_ratio = 0.0;
    /// Studies only: a time step above the stability bound is taken (with a
    /// warning) instead of refused; the run's instability detector stops it.
    bool allow_unstable_time_step = false;
    /// Mass-proportional damping alpha in 1/s: force -alpha m v (and torque
    /// -alpha I omega) on every element. It drags rigid motion too: for
    /// quasi-static studies (the pressed contact), not for sliding. 0: off.
    double mass_damping = 0.0;
    /// Plane-stress sigma_zz loop: passes and tolerance (relative to sigma_y).
    unsigned int plane_stress_passes = 8;
    double plane_stress_tolerance =
        1e-6; // |sigma_zz| / sigma_y (1e-10 gave the same tension results, 1.38x slower)
    InteractionParameters interaction;
  };
} // namespace dem
