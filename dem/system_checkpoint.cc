// System::save / load (checkpoint.h): everything a step reads that an earlier
// step wrote. The scratch arrays that every step overwrites before reading are
// saved too: cheaper to keep than to prove each one dead, and a restart then
// starts from the very bytes the uninterrupted run had (Restart.* tests). Not
// saved: the metric fits' cached slots and rows, computed again to the same bits
// (load), and mapped_ and sy_map_, which every step's returns set before the
// correction reads them.
#include "system.h"

#include <sstream>

namespace dem
{
  template <class Archive>
  void System::checkpoint(Archive &ar)
  {
    ar.section("dem::System");
    {
      // the scene must be the same: the element count and the time step
      std::size_t n = e.size();
      double dt = dt_;
      ar(n), ar(dt);
      if (Archive::loading && (n != e.size() || dt != dt_))
      {
        std::ostringstream os;
        os << "the checkpoint's DEM has " << n << " elements and dt " << dt
           << " s, this scene " << e.size() << " and " << dt_
           << " s: restart with the parameters of the run that wrote it";
        throw std::runtime_error(os.str());
      }
    }
    ar.section("elements");
    e.checkpoint(ar);
    ar.section("pairs");
    p.checkpoint(ar);
    ar.section("groups");
    std::size_t ng = groups.size();
    ar(ng);
    if (Archive::loading && ng != groups.size())
      throw std::runtime_error("the checkpoint's DEM has another number of boundary groups");
    for (auto &g : groups)
    {
      ar(g.kind), ar(g.fix_x), ar(g.fix_y), ar(g.fix_rotation), ar(g.vx), ar(g.vy), ar(g.fx);
      ar(g.fy), ar(g.fy_total), ar(g.hold_x), ar(g.ramp_time), ar(g.ramp_start);
      ar(g.members), ar(g.member_vx), ar(g.member_vy), ar(g.member_omega);
      ar(g.platen_vy), ar(g.platen_mass), ar(g.reaction_x), ar(g.reaction_y);
    }
    ar.section("counters");
    ar(energy), ar(bonds), ar(record_events), ar(fabric_fallbacks), ar(events), ar(time);
    ar(step_count);
    // (the section's name changes with its contents, so that a checkpoint of an
    // older layout stops with the message of another version: 2026-12-21, the
    // least-squares sums left the arrays)
    ar.section("arrays 2026-12-21");
    ar(dr_), ar(du_), ar(acc_);
    ar(fab_f_), ar(rxx_), ar(rxy_), ar(ryy_), ar(gxx_), ar(gxy_), ar(gyy_);
    ar(dsm_), ar(dpu_), ar(map_a_), ar(map_b_), ar(jr_), ar(p_trial_), ar(u_trial_), ar(p_map_);
    ar(lat_tr_), ar(lat_f_), ar(lat_trace_), ar(pw_a_), ar(pw_b_), ar(pc_), ar(beta_a_), ar(beta_b_);
    ar(dvb_a_), ar(dvb_b_), ar(r_edge_);
    ar(elem_pair_start_), ar(elem_pairs_), ar(mixed_pairs_);
    ar(tsxx_), ar(tsyy_), ar(tsxy_), ar(tszz_), ar(nlinked_), ar(fresh_metric_);
    ar(fabric_class_);
    ar.section("contacts");
    search_.checkpoint(ar);
    ar(n_contact_pairs_), ar(disp_bound_), ar(cgxx_), ar(cgxy_), ar(cgyy_), ar(active_);
    ar(link_events_), ar(onset_events_), ar(keys_), ar(key_index_), ar(affected_), ar(pair_mark_);
    ar.section("dem::System end");
  }

  void System::save(CheckpointWriter &w) const { const_cast<System *>(this)->checkpoint(w); }
  void System::load(CheckpointReader &r)
  {
    checkpoint(r);
    // the metric fits' slots and rows are not archived: computed again when first
    // needed, to the same bits (clear_metric_cache)
    metric_slots_.assign(elem_pair_start_.empty() ? 0 : elem_pair_start_.back(), MetricSlot{});
    clear_metric_cache();
    schedule_.clear(); // (the pairs may be others than at setup)
    deferred_plastic_.reserve(p.size());
    // scratch of one step (set by the returns, read by the correction), not archived
    sy_map_.assign(e.size(), 0.0);
  }
} // namespace dem
