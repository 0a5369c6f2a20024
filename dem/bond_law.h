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

  /// A welding increment k0 -> k1 of a partial pair (Eqs. 4, 5): the newly bonded
  /// area keeps the traction it carried, so the effective shear of effective_sides
  /// is the same before (at k0) and after (at k1): t <- (k0 t + (k1 - k0) tau_f) / k1
  /// on both sides. (The normal sides are the contact's in compression, where welding
  /// happens, and are not changed.)
  inline void weld_increment(double k0, double k1, double tau_f, double &ta, double &tb)
  {
    if (!(k1 > 0.0))
      return;
    ta = (k0 * ta + (k1 - k0) * tau_f) / k1;
    tb = (k0 * tb + (k1 - k0) * tau_f) / k1;
  }
} // namespace dem
