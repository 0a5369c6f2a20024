// Contacts, cold welding and dissipative fracture (DESIGN.md 3.2, 3.7, 3.8; the
// paper's Eqs. 4-7): the pairs that are not plainly linked. The linked pairs take
// the fast path of System::correction_range; everything else comes here.
//
// Choices made here (docs/dem_bonds.md has the reasons and the measurements):
// - Contact face area S0, not the overlap chord of the inscribed disks (DESIGN's
//   proposal). Hexagons meet face to face; the chord vanishes at first touch, so
//   two flat blocks pressed together would meet through a layer far softer than
//   the bulk, and the force S(delta) sigma(delta) is not the gradient of the side
//   spring energy: the observer would miss 1/8 of the contact work (S ~ sqrt(delta),
//   sigma ~ delta). With S0 a contact is a linked pair that carries no tension and
//   slips by Coulomb's law, and welding changes only what it can carry in tension.
// - Contacts carry no D terms and are not part of the element's volume measure
//   (the linked neighbourhood); they enter the element stress (Eq. 1) with the
//   weight R S0 / V0 and their current normal in the fabric, and the element's
//   return map acts on their sides, which gives the pair plastic work of Eq. 4.
// - A partial weld that is pulled open (mean sigma > 0) loses its bonded fraction
//   by the stable-crack-growth law (Eq. 7); it cannot weld further while open.
#include "bond_law.h"
#include "system.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace dem
{
  namespace
  {
    constexpr std::uint8_t stage_of(PairStage s) { return static_cast<std::uint8_t>(s); }

    inline std::uint64_t pair_key(std::int32_t a, std::int32_t b)
    {
      const auto lo = static_cast<std::uint64_t>(std::min(a, b));
      const auto hi = static_cast<std::uint64_t>(std::max(a, b));
      return lo << 32 | hi;
    }

    inline double clamp_abs(double v, double lim) { return std::max(-lim, std::min(lim, v)); }

    // Eq. 7 increment: only opening and sliding count
    inline double fracture_increment(double dr, double du, double r)
    {
      const double o = std::max(dr / r, 0.0), s = du / r;
      return std::sqrt(o * o + s * s);
    }
  } // namespace

  void System::record(BondEvent::Kind kind, std::size_t k, double w, double opening)
  {
    if (!record_events)
      return;
    events.push_back(BondEvent{step_count, p.i[k], p.j[k], kind, w, opening, p.eps_fract[k],
                               0.5 * (p.s_ij[k] + p.s_ji[k])});
  }

  // Elastic energy of one pair (see elastic_energy()): lattice pairs measure their
  // springs from the volumetric part P their sides carry; contacts carry none. A
  // partial pair stores the bonded tension and shear in proportion k and the
  // friction shear of the unbonded part in proportion 1 - k.
  double System::pair_energy(std::size_t k, double sa, double sb, double ta, double tb, double pa,
                             double pb, double ua, double ub, double tauf) const
  {
    const std::uint8_t stage = p.stage[k];
    const double pbar = in_lattice(stage) ? pair_pbar(k, pa, pb, ua, ub) : 0.0;
    const double jk = pair_j(k);
    const double va = e.volume0[p.i[k]] * pw_a_[k] * jk, vb = e.volume0[p.j[k]] * pw_b_[k] * jk;
    const double da = sa - pbar, db = sb - pbar;
    if (stage == stage_of(PairStage::linked) || stage == stage_of(PairStage::unlinked))
      return (va * (da * da + ta * ta) + vb * (db * db + tb * tb)) / (4.0 * mc_.G);
    const double kk = p.k_link[k];
    const double kn = sa + sb > 0.0 ? kk : 1.0;
    return (va * (kn * da * da + kk * ta * ta) + vb * (kn * db * db + kk * tb * tb) +
            (1.0 - kk) * (va + vb) * tauf * tauf) /
           (4.0 * mc_.G);
  }

  void System::pair_force(std::size_t k, double &fx, double &fy) const
  {
    double sa = p.s_ij[k], sb = p.s_ji[k], ta = p.t_ij[k], tb = p.t_ji[k];
    const std::uint8_t stage = p.stage[k];
    if (stage == stage_of(PairStage::welding) || stage == stage_of(PairStage::breaking))
      effective_sides(p.k_link[k], p.tau_f[k], sa, sb, ta, tb);
    const double area = face_area(k, p.weight[k]);
    const double sig = 0.5 * (sa + sb) * area, tau = 0.5 * (ta + tb) * area;
    fx = sig * p.nx[k] - tau * p.ny[k];
    fy = sig * p.ny[k] + tau * p.nx[k];
  }

  // Contact search rebuild: new unlinked pairs for elements that came within the
  // cut-off, unlinked pairs beyond it dropped (they are not touching: their side
  // values are zero). Pairs keep their order; new ones are appended.
  void System::sync_contacts(bool force)
  {
    // the per-element check (with the minimum image) only when the bound of the
    // drifts says an element may have moved half the skin (cost of the check: ~3 %
    // of a linked-lattice step)
    if (!force && disp_bound_ <= 0.5 * search_.skin())
      return;
    const bool rebuilt = search_.update(e, box, force);
    disp_bound_ = search_.max_displacement();
    if (!rebuilt)
      return;
    const auto &cand = search_.candidates();
    const std::size_t np = p.size();
    keys_.resize(np);
    key_index_.resize(np);
    for (std::size_t k = 0; k < np; ++k)
      keys_[k] = pair_key(p.i[k], p.j[k]);
    std::iota(key_index_.begin(), key_index_.end(), std::size_t{0});
    std::sort(key_index_.begin(), key_index_.end(),
              [this](std::size_t u, std::size_t v) { return keys_[u] < keys_[v]; });
    std::vector<char> keep(np, 1);
    std::vector<std::pair<int, int>> add;
    auto absent = [&](std::size_t k)
    {
      if (p.stage[k] == stage_of(PairStage::unlinked))
        keep[k] = 0;
    };
    std::size_t u = 0;
    for (const auto &[a, b] : cand)
    {
      const std::uint64_t c = pair_key(a, b);
      while (u < np && keys_[key_index_[u]] < c)
        absent(key_index_[u++]);
      if (u < np && keys_[key_index_[u]] == c)
      {
        ++u;
        continue;
      }
      add.emplace_back(a, b);
    }
    while (u < np)
      absent(key_index_[u++]);

    if (std::find(keep.begin(), keep.end(), 0) != keep.end())
    {
      p.compact(keep);
      std::size_t m = 0;
      for (std::size_t k = 0; k < np; ++k)
        if (keep[k])
          beta_a_[m] = beta_a_[k], beta_b_[m] = beta_b_[k], ++m;
      // (dvb_a_ / dvb_b_ need no moving: they are zero between steps, split_pairs)
      for (Vec *v : {&beta_a_, &beta_b_, &dvb_a_, &dvb_b_})
        v->resize(m);
    }
    for (const auto &[a, b] : add)
    {
      double rx = e.x[b] - e.x[a], ry = e.y[b] - e.y[a];
      box.minimum_image(rx, ry);
      const double r = std::hypot(rx, ry), rs = e.radius[a] + e.radius[b];
      const double s0 = 2.0 * std::min(e.radius[a], e.radius[b]) / std::sqrt(3.0) *
                        prm.element_size;
      // already overlapping when found: the first step applies dr = r - (R_i + R_j)
      const std::size_t k = p.add_contact(a, b, e.radius[a], e.radius[b], s0, std::max(r, rs));
      p.nx[k] = rx / r;
      p.ny[k] = ry / r;
    }
    update_topology();
  }

  // Contacts and welding pairs after the lattice split: the pair law without D
  // terms (compression only for unlinked pairs, Coulomb's cap), and their share of
  // the element stress (Eq. 1) and fabric.
  void System::contact_pass()
  {
    if (n_contact_pairs_ == 0)
      return;
    const std::size_t n = e.size(), np = p.size();
    std::fill_n(cgxx_.begin(), n, 0.0);
    std::fill_n(cgxy_.begin(), n, 0.0);
    std::fill_n(cgyy_.begin(), n, 0.0);
    const double two_g = 2.0 * mc_.G, mu = prm.interaction.friction;
    for (std::size_t k = 0; k < np; ++k)
    {
      if (in_lattice(p.stage[k]))
        continue;
      const int a = p.i[k], b = p.j[k];
      // a partial pair (welding or breaking) acts through its bond at any distance
      const bool welding = p.stage[k] != stage_of(PairStage::unlinked);
      const double rs = e.radius[a] + e.radius[b], rn = p.r[k], r_old = rn - dr_[k];
      double sa = p.s_ij[k], sb = p.s_ji[k], ta = p.t_ij[k], tb = p.t_ji[k], tf = p.tau_f[k];
      double dr = dr_[k], du = du_[k];
      bool leaving = false;
      if (!welding)
      {
        if (rn >= rs && r_old >= rs)
        {
          if (sa != 0.0 || sb != 0.0 || ta != 0.0 || tb != 0.0)
          {
            energy.friction += pair_energy(k, sa, sb, ta, tb, 0.0, 0.0, 0.0, 0.0, tf);
            p.s_ij[k] = p.s_ji[k] = p.t_ij[k] = p.t_ji[k] = 0.0;
          }
          active_[k] = 0;
          continue;
        }
        // only the part of the step spent touching counts: a contact that opens is
        // unloaded to r = R_i + R_j, where its sides return to ~0 (the potential is a
        // function of r; booking the last step's spring energy as loss instead gave
        // 2.5 % of the kinetic energy of a binary collision)
        if (r_old > rs)
        {
          du *= (rs - rn) / (r_old - rn);
          dr = rn - rs;
        }
        else if (rn > rs)
        {
          du = 0.0; // released: the shear follows the cap to zero
          dr = rs - r_old;
          leaving = true;
        }
      }
      active_[k] = 1;
      const double sa0 = sa, sb0 = sb, ta0 = ta, tb0 = tb, tf0 = tf;
      const double e_old = pair_energy(k, sa, sb, ta, tb, 0.0, 0.0, 0.0, 0.0, tf);
      const double q0a = p.q_ij[k], q0b = p.q_ji[k];
      const double mid = 1.0 + 0.5 * dr / (q0a + q0b);
      const double qa = q0a * mid, qb = q0b * mid, qsum = qa + qb;
      const double inv_den = 1.0 / (two_g * qsum);
      const double de_a = (two_g * dr + qb * (sb - sa)) * inv_den;
      const double de_b = (two_g * dr + qa * (sa - sb)) * inv_den;
      const double dg_a = (two_g * du + qb * (tb - ta)) * inv_den;
      const double dg_b = (two_g * du + qa * (ta - tb)) * inv_den;
      const double dg_f = du / qsum; // the unbonded part of a weld: springs in series
      sa += two_g * de_a, sb += two_g * de_b;
      ta += two_g * dg_a, tb += two_g * dg_b;
      p.q_ij[k] = q0a + qa * de_a;
      p.q_ji[k] = q0b + qb * de_b;
      {
        // keep the contact point between the centres: the Newton split repairs side
        // mismatches left by two very different return maps by moving strain from
        // one side to the other, and under deep compression an arm went negative
        // (q = -2.2e-6 of r = 1.8e-6) and the specific force diverged (plane strain
        // sliding scene). Arms are held in [0.25, 0.75] of the sum.
        const double qs = p.q_ij[k] + p.q_ji[k];
        const double lo = 0.25 * qs, hi = 0.75 * qs;
        if (p.q_ij[k] < lo || p.q_ij[k] > hi)
        {
          p.q_ij[k] = std::clamp(p.q_ij[k], lo, hi);
          p.q_ji[k] = qs - p.q_ij[k];
        }
      }
      if (welding)
        tf += two_g * dg_f;
      if (leaving || (!welding && sa + sb >= 0.0))
        sa = sb = ta = tb = 0.0; // the contact opens (unloaded to touching: ~0 left)
      else if (!welding)
      {
        ta = clamp_abs(ta, mu * std::max(-sa, 0.0));
        tb = clamp_abs(tb, mu * std::max(-sb, 0.0));
      }
      else
        tf = clamp_abs(tf, mu * std::max(-0.5 * (sa + sb), 0.0));
      {
        // dissipation of the step = work of the pair's stresses over its strain
        // increments (trapezoid, as the integrator does it) minus the change of its
        // energy; booking the drop from the elastic trial to the cap instead counts the
        // trial increment's own energy as slip (+2 % of mu sigma at 1 m/s sliding)
        const double jk = pair_j(k);
        const double va = e.volume0[a] * pw_a_[k] * jk, vb = e.volume0[b] * pw_b_[k] * jk;
        const double kk = welding ? p.k_link[k] : 1.0;
        const double kn = welding && sa + sb > 0.0 ? kk : 1.0;
        const double work =
            0.5 * (va * (kn * (sa0 + sa) * de_a + kk * (ta0 + ta) * dg_a) +
                   vb * (kn * (sb0 + sb) * de_b + kk * (tb0 + tb) * dg_b) +
                   (welding ? (1.0 - kk) * (va + vb) * (tf0 + tf) * dg_f : 0.0));
        energy.friction += work - (pair_energy(k, sa, sb, ta, tb, 0.0, 0.0, 0.0, 0.0, tf) - e_old);
      }
      p.s_ij[k] = sa, p.s_ji[k] = sb, p.t_ij[k] = ta, p.t_ji[k] = tb, p.tau_f[k] = tf;
      if (leaving)
      {
        active_[k] = 0;
        continue;
      }

      if (welding)
        effective_sides(p.k_link[k], tf, sa, sb, ta, tb);
      const double nx = p.nx[k], ny = p.ny[k], wa = pw_a_[k], wb = pw_b_[k];
      acc_[a].add_traction(wa, nx, ny, sa, ta);
      acc_[b].add_traction(wb, nx, ny, sb, tb);
      acc_[a].add_fabric(wa, nx, ny);
      acc_[b].add_fabric(wb, nx, ny);
      const double nn_xx = nx * nx, nn_xy = nx * ny, nn_yy = ny * ny;
      cgxx_[a] += wa * nn_xx, cgxy_[a] += wa * nn_xy, cgyy_[a] += wa * nn_yy;
      cgxx_[b] += wb * nn_xx, cgxy_[b] += wb * nn_xy, cgyy_[b] += wb * nn_yy;
    }
  }

  // Return map, pair plastic work, the state machine (Eqs. 4-7) and the forces of
  // a pair that is not plainly linked.
  void System::interaction_pair(std::size_t k)
  {
    // never a linked pair (correction_range takes those): no volumetric parts
    // P, U on the sides
    std::uint8_t stage = p.stage[k];
    if (!active_[k])
      return;
    const InteractionParameters &ip = prm.interaction;
    const int a = p.i[k], b = p.j[k];
    const double nx = p.nx[k], ny = p.ny[k];
    double sa = p.s_ij[k], sb = p.s_ji[k], ta = p.t_ij[k], tb = p.t_ji[k], tf = p.tau_f[k];
    const bool mapped = mapped_[a] | mapped_[b];
    double dwa = 0.0, dwb = 0.0;
    if (mapped)
    {
      const double e0 = pair_energy(k, sa, sb, ta, tb, 0.0, 0.0, 0.0, 0.0, tf);
      const double sa0 = sa, sb0 = sb, ta0 = ta, tb0 = tb;
      // contact and partial sides take the element's deviatoric scaling b but not
      // its shift a = sigma_m (1 - M): they carry no volumetric part P (no D terms),
      // and the shift fed the element's mean stress back into them -- in a
      // plane-strain sliding scene a debris element with two partial pairs went to
      // 1e14 Pa in tension while its pairs were 10-13 % overlapped
      dwa = correct_side(a, nx, ny, sa, ta, false);
      dwb = correct_side(b, nx, ny, sb, tb, false);
      // backward-Euler dissipation, as for linked pairs (System::correction_range;
      // plane stress too since 2026-12-13)
      // the mismatch the next split removes, weighted as the pair stores energy: a
      // partial pair keeps k of its bonded shear (and of its tension); with full
      // weights the uncapped bonded shear of welding pairs booked up to 10 times the
      // work of an output interval of a sliding run as dissipation
      const double jk = pair_j(k);
      const double aa = e.volume0[a] * pw_a_[k] * jk, ab = e.volume0[b] * pw_b_[k] * jk;
      const double ds = sa - sb, dt = ta - tb;
      const bool partial = stage != stage_of(PairStage::unlinked);
      const double kk = partial ? p.k_link[k] : 1.0;
      const double kn = partial && sa + sb > 0.0 ? kk : 1.0;
      energy.plastic += e0 - pair_energy(k, sa, sb, ta, tb, 0.0, 0.0, 0.0, 0.0, tf) -
                        pair_energy(k, sa0 - sa, sb0 - sb, ta0 - ta, tb0 - tb, 0.0,
                                    0.0, 0.0, 0.0, 0.0) + // the map's (as linked pairs)
                        aa * ab / (aa + ab) * (kn * ds * ds + kk * dt * dt) / (4.0 * mc_.G);
      p.w_ij[k] += dwa;
      p.w_ji[k] += dwb;
    }
    auto set_k = [&](double kk, double &sink)
    {
      const double e0 = pair_energy(k, sa, sb, ta, tb, 0.0, 0.0, 0.0, 0.0, tf);
      p.k_link[k] = kk;
      sink += e0 - pair_energy(k, sa, sb, ta, tb, 0.0, 0.0, 0.0, 0.0, tf);
    };
    const double mu = ip.friction;
    {
      // the map may have moved the contact sides: Coulomb and compression again
      const double e0 = pair_energy(k, sa, sb, ta, tb, 0.0, 0.0, 0.0, 0.0, tf);
      if (stage == stage_of(PairStage::unlinked))
      {
        if (sa + sb >= 0.0)
          sa = sb = ta = tb = 0.0;
        else
        {
          ta = clamp_abs(ta, mu * std::max(-sa, 0.0));
          tb = clamp_abs(tb, mu * std::max(-sb, 0.0));
        }
      }
      else
        tf = clamp_abs(tf, mu * std::max(-0.5 * (sa + sb), 0.0));
      energy.friction += e0 - pair_energy(k, sa, sb, ta, tb, 0.0, 0.0, 0.0, 0.0, tf);
      const double sig = 0.5 * (sa + sb);
      if (ip.welding && stage != stage_of(PairStage::breaking) && -sig > ip.weld_p0 &&
          dwa + dwb > 0.0)
      {
        // Eqs. 4, 5: the pair welds in proportion to its plastic work
        if (stage == stage_of(PairStage::unlinked))
        {
          stage = stage_of(PairStage::welding);
          p.stage[k] = stage;
          tf = 0.5 * (ta + tb); // the unbonded part keeps the friction state
          record(BondEvent::weld_started, k, 0.0, 0.0);
        }
        const double k0 = p.k_link[k];
        const double k1 = std::min(1.0, k0 + (dwa + dwb) / ip.weld_work(-sig));
        // The newly bonded area keeps the traction it carried (2026-12-12): the
        // effective shear k t + (1 - k) tau_f is continuous across the increment
        // (weld_increment, bond_law.h). Before, the new area took the bonded
        // part's t: while k is small the element's return limits only k t, t reaches
        // sigma_y / k (up to 4e10 Pa in the quick scene), and an increment of k
        // multiplied the joint's traction and stored energy (one weld completing from
        // k = 0.024 booked 3.9e-8 J, 10 % of the run's work, docs/sliding.md).
        const double e0 = pair_energy(k, sa, sb, ta, tb, 0.0, 0.0, 0.0, 0.0, tf);
        weld_increment(k0, k1, tf, ta, tb);
        p.k_link[k] = k1;
        energy.welding += e0 - pair_energy(k, sa, sb, ta, tb, 0.0, 0.0, 0.0, 0.0, tf);
        bonds.welded_area += (k1 - k0) * p.area0[k];
        if (k1 >= 1.0)
          link_events_.push_back(k);
      }
      else if (stage == stage_of(PairStage::breaking) ||
               (ip.fracture && stage == stage_of(PairStage::welding) && sig > 0.0))
      {
        // Eq. 7: k_link falls with the opening and sliding strain (a partial weld
        // pulled open loses its bonded part the same way)
        const double de = fracture_increment(dr_[k], du_[k], p.r[k]);
        const double k0 = p.k_link[k];
        const double k1 = std::max(0.0, k0 - de / ip.eps_fract_max);
        p.eps_fract[k] += de;
        set_k(k1, energy.fracture);
        bonds.broken_area += (k0 - k1) * p.area0[k];
        if (k1 <= 0.0)
        {
          // fully broken: an unlinked contact; compression kept, the shear is the
          // unbonded part's friction state; the work counters restart
          const double e0u = pair_energy(k, sa, sb, ta, tb, 0.0, 0.0, 0.0, 0.0, tf);
          const bool was_breaking = stage == stage_of(PairStage::breaking);
          p.stage[k] = stage = stage_of(PairStage::unlinked);
          p.k_link[k] = 0.0;
          if (sig >= 0.0)
            sa = sb = ta = tb = 0.0;
          else
          {
            sa = std::min(sa, 0.0), sb = std::min(sb, 0.0);
            ta = tb = clamp_abs(tf, mu * -sig);
          }
          p.w_ij[k] = p.w_ji[k] = 0.0;
          energy.fracture += e0u - pair_energy(k, sa, sb, ta, tb, 0.0, 0.0, 0.0, 0.0, tf);
          if (was_breaking)
          {
            ++bonds.breaks_completed;
            record(BondEvent::break_completed, k, 0.0, std::log(p.r[k] / p.r_onset[k]));
          }
        }
      }
    }
    p.s_ij[k] = sa, p.s_ji[k] = sb, p.t_ij[k] = ta, p.t_ji[k] = tb, p.tau_f[k] = tf;

    if (stage == stage_of(PairStage::welding) || stage == stage_of(PairStage::breaking))
      effective_sides(p.k_link[k], tf, sa, sb, ta, tb);
    const double area = face_area(k, p.weight[k]);
    // a contact damps its normal motion only: tangential damping would act on the
    // slip velocity and add a viscous part to Coulomb's friction (measured: +0.0074
    // on mu = 0.3 at 0.5 m/s with 10 % of critical)
    apply_pair_force(k, 0.5 * (sa + sb) * area, 0.5 * (ta + tb) * area,
                     stage != stage_of(PairStage::unlinked));
  }

  // Changes of the lattice: pairs that begin breaking leave it (Eq. 6), fully
  // welded pairs join it (linked, reference vector = the current one, work counters
  // from zero). The elements' volume measures restart; the elastic energy this
  // re-measures is booked to fracture or welding.
  // Elastic energy of the given elements and of all pairs incident to them (each
  // pair once): what a change of these elements' lattice can re-measure.
  double System::local_energy(const std::vector<std::size_t> &elements)
  {
    pair_mark_.resize(p.size(), 0);
    double u = 0.0;
    for (std::size_t el : elements)
    {
      u += e.volume0[el] * element_j(el) *
           volumetric_energy_density(el, e.p_side[el], e.p_uni[el], e.szz[el]);
      for (std::size_t q = elem_pair_start_[el]; q < elem_pair_start_[el + 1]; ++q)
      {
        const std::size_t k = elem_pairs_[q];
        if (pair_mark_[k])
          continue;
        pair_mark_[k] = 1;
        u += stored_pair_energy(k);
      }
    }
    for (std::size_t el : elements)
      for (std::size_t q = elem_pair_start_[el]; q < elem_pair_start_[el + 1]; ++q)
        pair_mark_[elem_pairs_[q]] = 0;
    return u;
  }

  void System::apply_bond_events()
  {
    auto restart = [this](std::size_t el)
    {
      reset_side_weights(el, false); // inside the measured difference below
      // the sides carry beta P + U; with the weights at 1, P + U
      e.p_side[el] += e.p_uni[el];
      e.p_uni[el] = 0.0;
      e.volume_measure[el] = static_cast<std::uint8_t>(VolumeMeasure::pairs);
    };
    // the energy these changes re-measure is local: the two elements of each pair
    // and the pairs around them (the full elastic_energy() twice per event step
    // cost 2x the step in a sheared interface)
    auto collect = [this](const std::vector<std::size_t> &events)
    {
      affected_.clear();
      for (std::size_t k : events)
        affected_.push_back(static_cast<std::size_t>(p.i[k])),
            affected_.push_back(static_cast<std::size_t>(p.j[k]));
      std::sort(affected_.begin(), affected_.end());
      affected_.erase(std::unique(affected_.begin(), affected_.end()), affected_.end());
    };
    if (!onset_events_.empty())
    {
      collect(onset_events_);
      const double u0 = local_energy(affected_);
      for (std::size_t k : onset_events_)
      {
        // Eq. 6: breaking begins; the pair leaves the lattice with its side values
        // and from the next step transmits k_link of its tension and bonded shear
        // the volumetric part P the sides carry belongs to the elements' lattice: the
        // pair leaves it without (its spring part is what it keeps; with P kept, a pair
        // leaving a highly pressed element carried its pressure as a spring stress and
        // the re-measure swung by 100 times the work of a sliding run)
        const double pbar = pair_pbar(k, e.p_side[p.i[k]], e.p_side[p.j[k]], e.p_uni[p.i[k]],
                                      e.p_uni[p.j[k]]);
        p.s_ij[k] -= pbar;
        p.s_ji[k] -= pbar;
        lattice_add(k, -1);
        ++n_contact_pairs_;
        p.stage[k] = stage_of(PairStage::breaking);
        p.k_link[k] = 1.0;
        p.tau_f[k] = 0.5 * (p.t_ij[k] + p.t_ji[k]);
        p.eps_fract[k] = 0.0;
        p.w_onset[k] = std::max(p.w_ij[k], p.w_ji[k]);
        p.r_onset[k] = p.r[k];
        ++bonds.breaks_started;
        record(BondEvent::break_started, k, p.w_onset[k], 0.0);
      }
      for (std::size_t el : affected_)
        restart(el);
      onset_events_.clear();
      energy.fracture += u0 - local_energy(affected_);
    }
    if (!link_events_.empty())
    {
      collect(link_events_);
      const double u0 = local_energy(affected_);
      for (std::size_t k : link_events_)
      {
        p.stage[k] = stage_of(PairStage::linked);
        p.k_link[k] = 1.0;
        p.w_ij[k] = p.w_ji[k] = 0.0; // Eq. 6 counts from the moment of linking
        p.xref[k] = p.r[k] * p.nx[k];
        p.yref[k] = p.r[k] * p.ny[k];
        lattice_add(k, 1);
        if (--n_contact_pairs_ == 0)
          // the last pair outside the lattice: contact_pass, which renews the contact
          // fabric each step, has nothing to do from now on, so clear it here (until
          // 2026-12-21 the last step's stayed in the returns' fabric until the next
          // contact rebuild; Bonds.ALastWeldCompletingLeavesNoContactFabric)
          for (Vec *v : {&cgxx_, &cgxy_, &cgyy_})
            std::fill(v->begin(), v->end(), 0.0);
        {
          // joining the lattice, the sides take up the elements' volumetric part
          const double pbar = pair_pbar(k, e.p_side[p.i[k]], e.p_side[p.j[k]],
                                        e.p_uni[p.i[k]], e.p_uni[p.j[k]]);
          p.s_ij[k] += pbar;
          p.s_ji[k] += pbar;
        }
        ++bonds.welds_completed;
        record(BondEvent::weld_completed, k, 0.0, 0.0);
      }
      for (std::size_t el : affected_)
        restart(el);
      link_events_.clear();
      energy.welding += u0 - local_energy(affected_);
    }
  }

  PairCounts System::pair_counts() const
  {
    PairCounts c;
    for (std::size_t k = 0; k < p.size(); ++k)
      switch (static_cast<PairStage>(p.stage[k]))
      {
        case PairStage::linked:
          ++c.linked;
          break;
        case PairStage::breaking:
          ++c.breaking;
          break;
        case PairStage::welding:
          ++c.welding;
          break;
        case PairStage::unlinked:
          ++c.unlinked;
          if (p.r[k] < e.radius[p.i[k]] + e.radius[p.j[k]])
            ++c.touching;
          break;
      }
    return c;
  }

  void System::pair_traction(std::size_t k, double &sigma, double &tau) const
  {
    double sa = p.s_ij[k], sb = p.s_ji[k], ta = p.t_ij[k], tb = p.t_ji[k];
    const std::uint8_t st = p.stage[k];
    if (st == stage_of(PairStage::welding) || st == stage_of(PairStage::breaking))
      effective_sides(p.k_link[k], p.tau_f[k], sa, sb, ta, tb);
    sigma = 0.5 * (sa + sb);
    tau = 0.5 * (ta + tb);
  }
} // namespace dem
