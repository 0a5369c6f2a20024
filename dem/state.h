// DEM state in structure-of-arrays form (DESIGN.md 3.1, 3.2).
//
// Elements: indices [0, n_local) are owned, [n_local, size()) are ghosts (copies
// of elements owned by another rank; filled by a halo exchange once the DEM is
// distributed). Every element carries a global id. Pairs refer to local indices.
#pragma once

#include <cstdint>
#include <vector>

namespace dem
{
  using Vec = std::vector<double>;

  enum class Origin : std::uint8_t
  {
    lower = 0,
    upper = 1
  };

  struct Elements
  {
    std::size_t n_local = 0;
    std::size_t size() const { return x.size(); }

    std::vector<std::int64_t> gid;
    std::vector<std::uint8_t> origin;
    std::vector<std::int32_t> group; // boundary group (-1: none)

    // kinematics
    Vec x, y, vx, vy, theta, omega;
    Vec dx, dy, dtheta; // displacement increment of the last drift
    Vec fx, fy, torque; // total force and torque
    // geometry and inertia (mass and inertia already scaled by the weight)
    Vec radius, volume0, mass, inv_mass, inertia, inv_inertia;
    Vec weight; // handshake weight, 1 outside the overlap zone
    // handshake weight of the element's volumetric energy (and of the forces of
    // its P): 1 - w at the element's centre, where `weight` (its mass) is the
    // mean over its cell (coupling/handshake.h)
    Vec vol_weight;

    // averaged stress sigma_hat = F^-1 S (Eq. 1 with the fabric correction), sigma_zz
    Vec sxx, syy, sxy, szz;
    Vec eps_p;     // equivalent plastic strain
    Vec w_plastic; // plastic work density, J/m^3
    Vec ln_j;      // log of the geometric in-plane area ratio
    Vec eps_zz_p;  // out-of-plane plastic strain (thickness change in plane stress)
    Vec p_side;    // volumetric part P of the side values (sum of D dsm, mapped by returns)
    /// uniform-weight volumetric part U of the side values: the split closure
    /// (VolumeMeasure::split) puts P on the beta weights and U on all sides alike,
    /// a side carries beta P + U; 0 for every other closure
    Vec p_uni;
    std::vector<std::uint8_t> volume_measure; // dem::VolumeMeasure used in the last step
    /// 1: the pairs of this element never start breaking (grips of a specimen; the
    /// handshake zone of the coupling is elastic)
    std::vector<std::uint8_t> no_fracture;
    /// 1: the element stays elastic (no return; the coupling's overlap band)
    std::vector<std::uint8_t> elastic;

    void resize(std::size_t n);
    /// Keeps the elements with keep[k] != 0, in order (before pairs are made;
    /// n_local becomes the new size).
    void compact(const std::vector<char> &keep);

    /// Every array, for checkpoints (dem/checkpoint.h); a new array goes here too.
    template <class Archive>
    void checkpoint(Archive &ar)
    {
      ar(n_local);
      ar(gid), ar(origin), ar(group);
      ar(x), ar(y), ar(vx), ar(vy), ar(theta), ar(omega), ar(dx), ar(dy), ar(dtheta);
      ar(fx), ar(fy), ar(torque);
      ar(radius), ar(volume0), ar(mass), ar(inv_mass), ar(inertia), ar(inv_inertia);
      ar(weight), ar(vol_weight);
      ar(sxx), ar(syy), ar(sxy), ar(szz), ar(eps_p), ar(w_plastic), ar(ln_j), ar(eps_zz_p);
      ar(p_side), ar(p_uni), ar(volume_measure), ar(no_fracture), ar(elastic);
    }
  };

  /// Life of a pair (DESIGN.md 3.2): unlinked -> welding -> linked -> breaking ->
  /// unlinked. Only linked pairs belong to the lattice (the element's linked
  /// neighbourhood: fabric, volume measure, D terms); the others are contacts with
  /// a bonded fraction k_link (0 for unlinked).
  enum class PairStage : std::uint8_t
  {
    linked = 0,
    breaking = 1, ///< k_link falling (Eq. 7); does not weld until fully broken
    welding = 2,  ///< 0 < k_link < 1, growing (Eq. 4)
    unlinked = 3  ///< contact only: compression and Coulomb friction
  };

  inline bool in_lattice(std::uint8_t stage)
  {
    return stage == static_cast<std::uint8_t>(PairStage::linked);
  }

  struct Pairs
  {
    std::size_t size() const { return i.size(); }

    std::vector<std::int32_t> i, j;
    std::vector<std::uint8_t> stage;
    Vec k_link;
    Vec area0;      // S0 of the pair face
    Vec weight;     // handshake weight at the pair midpoint
    Vec q_ij, q_ji; // centre-to-contact distances
    Vec s_ij, s_ji; // specific normal forces per side (tension > 0)
    Vec t_ij, t_ji; // specific shear forces per side (along t = e_z x n)
    Vec w_ij, w_ji; // plastic work of element i in the pair (i(j)) and of j (j(i))
    Vec eps_fract;  // fracture progress: sum of d eps_fract since breaking began (Eq. 7)
    Vec tau_f;      // friction-capped shear of the unbonded part of a partial pair
    Vec w_onset;    // max side plastic work when breaking began (observer)
    Vec r_onset;    // distance when breaking began (observer)
    Vec xref, yref; // reference vector x_j - x_i when the pair became linked
    Vec nx, ny;     // current unit normal (i -> j)
    Vec r;          // current distance

    void resize(std::size_t n);
    /// Appends a linked pair between i and j with reference vector (rx, ry).
    std::size_t add_linked(std::int32_t a, std::int32_t b, double ra, double rb, double s0,
                           double rx, double ry);
    /// Appends an unlinked contact pair (k_link = 0) at distance r; the arms are the
    /// radii (the pair law starts at touching, DESIGN.md 3.7).
    std::size_t add_contact(std::int32_t a, std::int32_t b, double ra, double rb, double s0,
                            double r);
    /// Keeps the pairs with keep[k] != 0, in order.
    void compact(const std::vector<char> &keep);

    /// Every array, for checkpoints (dem/checkpoint.h); a new array goes here too.
    template <class Archive>
    void checkpoint(Archive &ar)
    {
      ar(i), ar(j), ar(stage), ar(k_link), ar(area0), ar(weight), ar(q_ij), ar(q_ji);
      ar(s_ij), ar(s_ji), ar(t_ij), ar(t_ji), ar(w_ij), ar(w_ji), ar(eps_fract), ar(tau_f);
      ar(w_onset), ar(r_onset), ar(xref), ar(yref), ar(nx), ar(ny), ar(r);
    }
  };
} // namespace dem
