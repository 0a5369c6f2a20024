// What a partially bonded pair transmits (DESIGN.md 3.7): the bonded part carries
// compression in full and tension and shear in proportion k_link; the unbonded
// part (1 - k_link) carries the friction-capped shear tau_f of the contact.
#pragma once

namespace dem
{
  /// Replaces the bonded side values (sa, sb, ta, tb) by what the pair transmits.
  /// The tension test uses the pair mean, so both sides switch together.
  inline void effective_sides(double k, double tau_f, double &sa, double &sb, double &ta,
                              double &tb)
  {
    if (sa + sb > 0.0)
      sa *= k, sb *= k;
    ta = k * ta + (1.0 - k) * tau_f;
    tb = k * tb + (1.0 - k) * tau_f;
  }
} // namespace dem
