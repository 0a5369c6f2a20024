// Boundary groups of elements (DESIGN.md 3.9): fixed, prescribed velocity (per
// degree of freedom), applied force per element, or a rigid platen that moves as
// one body along Y under a prescribed total force (its X and rotation held).
// Prescribed velocities and forces ramp smoothly from 0 over ramp_time
// (0.5 (1 - cos(pi (t - ramp_start) / ramp_time))).
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace dem
{
  enum class GroupKind
  {
    kinematic, ///< the dofs in fix_x/fix_y/fix_rotation follow (vx, vy, 0)
    force,     ///< (fx, fy) applied on every element, motion free
    platen     ///< rigid in Y under total force fy_total; x and rotation held
  };

  struct BoundaryGroup
  {
    std::string name;
    GroupKind kind = GroupKind::kinematic;
    bool fix_x = true, fix_y = true, fix_rotation = true;
    double vx = 0.0, vy = 0.0;        // m/s (kinematic)
    double fx = 0.0, fy = 0.0;        // N per element (force)
    double fy_total = 0.0;            // N (platen)
    bool hold_x = false;              // force: v_x held at 0 (the rest free)
    double ramp_time = 0.0;           // s
    double ramp_start = 0.0;          // s, the ramp begins here (0 before)
    /// If set, replaces the ramp: the load / velocity factor as a function of time
    /// (evaluated where the integrator needs it, so the work stays consistent).
    std::function<double(double)> schedule;
    std::vector<std::size_t> members; // local element indices
    /// kinematic: if not empty, per-member velocities (vx, vy, omega) instead of
    /// the group's (set from outside before each step, e.g. by the coupling for
    /// the pads that follow the FE); the ramp does not apply to them.
    std::vector<double> member_vx, member_vy, member_omega;

    // state of a platen
    double platen_vy = 0.0;
    double platen_mass = 0.0;

    // observers: reaction (sum of internal forces on the members) of the last step
    double reaction_x = 0.0, reaction_y = 0.0;

    double ramp(double time) const
    {
      if (schedule)
        return schedule(time);
      const double t = time - ramp_start;
      if (t < 0.0)
        return 0.0;
      if (ramp_time <= 0.0 || t >= ramp_time)
        return 1.0;
      return 0.5 * (1.0 - std::cos(M_PI * t / ramp_time));
    }
  };
} // namespace dem
