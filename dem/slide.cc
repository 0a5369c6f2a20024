#include "slide.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dem
{
  SlideRun::SlideRun(const Material &mat, const DEMParameters &dem,
                     const SlideSceneParameters &sp, const SlideRunParameters &rp,
                     const SlideCut *cut)
      : scene_prm(sp)
      , run_prm(rp)
  {
    if (!(rp.sliding_distance > 0))
      throw std::invalid_argument("Run/Sliding distance must be > 0 m");
    if (!(rp.output_interval > 0) || rp.output_interval > rp.sliding_distance)
      throw std::invalid_argument(
          "Output/Output interval must lie in (0, Run/Sliding distance]");
    sys.material = mat;
    sys.prm = dem;
    scene = build_slide_scene(sys, sp, cut);
    sys.record_events = true; // the damage reach (observe() clears them)
    // the base reaches the sliding distance after the speed ramp (which moves it by
    // speed * ramp / 2) plus the rest at full speed
    t_end_ = scene.slide_start + 0.5 * sp.speed_ramp + rp.sliding_distance / sp.speed;
    dt_out_ = rp.output_interval / sp.speed;
    if (rp.press_hold > 0)
    {
      // press only: the base holds still (the coupled model prescribes 0 itself)
      t_end_ = sp.pressure_ramp + rp.press_hold;
      dt_out_ = t_end_ / 200.0;
      if (!cut)
        sys.groups[scene.base].vx = 0.0;
    }
    else if (!(rp.press_hold >= 0))
      throw std::invalid_argument("Run/Press hold time must be >= 0 s");
    next_out_ = dt_out_;
    if (!cut)
      platen_y0_ = sys.e.y[sys.groups[scene.platen].members.front()];
  }

  void SlideRun::step_to_next_output()
  {
    const double target = std::min(next_out_, t_end_);
    if (coupling)
    {
      while (sys.time < target - 0.5 * sys.dt())
      {
        coupling->step();
        sample_platen();
      }
      distance_ = coupling->base_displacement();
      next_out_ += dt_out_;
      return;
    }
    const std::size_t b0 = sys.groups[scene.base].members.front();
    while (sys.time < target - 0.5 * sys.dt())
    {
      sys.step();
      distance_ += sys.e.dx[b0];
      sample_platen();
    }
    next_out_ += dt_out_;
  }

  // the platen's reaction after a step, summed for the interval means of observe()
  void SlideRun::sample_platen()
  {
    double fn, ft;
    if (coupling)
      coupling->platen_forces(fn, ft);
    else
    {
      const BoundaryGroup &g = sys.groups[scene.platen];
      fn = g.reaction_y, ft = g.reaction_x;
    }
    fn_sum_ += fn, ft_sum_ += ft;
    ++f_steps_;
  }

  void SlideRun::update_reach()
  {
    const double ymid = 0.5 * (scene.lower_valley + scene.upper_valley);
    auto mark = [&](double y, double DamageReach::*what)
    {
      if (y < ymid)
        reach_lower.*what = std::min(reach_lower.*what, y);
      else
        reach_upper.*what = std::max(reach_upper.*what, y);
    };
    for (std::size_t k = 0; k < sys.e.n_local; ++k)
      if (sys.e.eps_p[k] > reach_plastic_strain)
        mark(sys.e.y[k], &DamageReach::plastic);
    for (const BondEvent &ev : sys.events)
    {
      const double y = 0.5 * (sys.e.y[static_cast<std::size_t>(ev.i)] +
                              sys.e.y[static_cast<std::size_t>(ev.j)]);
      const bool weld = ev.kind == BondEvent::weld_started || ev.kind == BondEvent::weld_completed;
      mark(y, weld ? &DamageReach::welding : &DamageReach::fracture);
    }
    sys.events.clear();
  }

  std::vector<double> SlideRun::contact_forces(std::size_t bins) const
  {
    // the downward force the upper body's material exerts on the lower body's
    // through their contacts (all pairs between the two materials that are not
    // plainly linked), by the contact point's X
    std::vector<double> f(bins, 0.0);
    const double L = scene.length;
    const auto lower = static_cast<std::uint8_t>(Origin::lower);
    for (std::size_t k = 0; k < sys.p.size(); ++k)
    {
      const std::size_t a = static_cast<std::size_t>(sys.p.i[k]),
                        b = static_cast<std::size_t>(sys.p.j[k]);
      if (sys.p.stage[k] == static_cast<std::uint8_t>(PairStage::linked) ||
          sys.e.origin[a] == sys.e.origin[b])
        continue;
      double fx, fy; // on a, from b
      sys.pair_force(k, fx, fy);
      const double down_on_lower = sys.e.origin[a] == lower ? -fy : fy;
      double dx = sys.e.x[b] - sys.e.x[a], dy = sys.e.y[b] - sys.e.y[a];
      sys.box.nearest_image(dx, dy);
      double x = sys.e.x[a] + sys.p.q_ij[k] / std::hypot(dx, dy) * dx;
      x -= L * std::floor(x / L);
      const auto bin =
          std::min(bins - 1, static_cast<std::size_t>(x / L * static_cast<double>(bins)));
      f[bin] += down_on_lower;
    }
    return f;
  }

  std::vector<double> SlideRun::mean_contact_forces() const
  {
    std::vector<double> m = cf_sum_;
    for (double &x : m)
      x /= static_cast<double>(std::max<std::size_t>(1, cf_samples_));
    return m;
  }

  std::string SlideRun::instability(const std::string &failure) const
  {
    if (rows.empty())
      return "";
    const SlideRow &r = rows.back(); // observe() found the fastest element
    const std::size_t fast = fastest_;
    const double vmax = r.max_speed;
    const bool finite =
        finite_state_ && std::isfinite(r.energy.kinetic) && std::isfinite(r.energy.elastic);
    // 50 x the sliding speed, but not below 10 x the particle speed of a yield-stress
    // wave, sigma_y / (rho c_p) (11.5 m/s for the bronze; snapping bonds reach it
    // whatever the sliding speed)
    const double v_yield = sys.material.yield_stress / (sys.material.density * sys.constants().c_p);
    const double vlim = instability_speed > 0 ? instability_speed
                                              : std::max(50.0 * scene_prm.speed, 10.0 * v_yield);
    const double w_ref = 0.01 * scene_prm.pressure * scene.area * sys.prm.element_size;
    const bool energy_from_nothing =
        std::abs(r.energy.external) > w_ref && r.energy.kinetic > std::abs(r.energy.external);
    if (finite && vmax <= vlim && !energy_from_nothing && failure.empty())
      return "";
    std::ostringstream os;
    os.precision(3);
    os << "the run became unstable at step " << sys.step_count << " (t = " << sys.time
       << " s, slide " << distance_ * 1e6 << " um): ";
    if (!failure.empty())
      os << "a step failed (" << failure << ")";
    else if (!finite)
      os << "a non-finite energy, speed or position";
    else if (vmax > vlim)
      os << "an element moves at " << vmax << " m/s (limit " << vlim << " m/s)";
    else
      os << "the kinetic energy " << r.energy.kinetic << " J exceeds all the work done, "
         << r.energy.external << " J";
    os << ". Fastest element at (" << sys.e.x[fast] * 1e6 << ", " << sys.e.y[fast] * 1e6
       << ") um. Likely cause: ";
    const std::string band = coupling ? coupling->near_overlap(fast) : std::string();
    if (sys.dt() > sys.critical_time_step())
      os << "the time step: dt = " << sys.dt() << " s is above the stability bound "
         << sys.critical_time_step() << " s (DEM/Allow unstable time step is on)";
    else if (!band.empty())
      os << "the overlap (" << band
         << "): raise Coupling/Fine damping or Coupling/Overlap cells";
    else
      os << "the time step or the damping: lower DEM/Time step factor or raise DEM/Damping "
            "ratio";
    return os.str();
  }

  DamageReach SlideRun::reach_depth(bool lower) const
  {
    auto depth = [&](double y)
    {
      if (std::abs(y) > 1e299)
        return -1e300;
      return lower ? scene.lower_valley - y : y - scene.upper_valley;
    };
    const DamageReach &r = lower ? reach_lower : reach_upper;
    return DamageReach{depth(r.plastic), depth(r.welding), depth(r.fracture)};
  }

  BodyAnalysis SlideRun::analysis() const
  {
    return analyze_fragments(sys, sys.groups[scene.base].members.front(),
                             sys.groups[scene.platen].members.front(), run_prm.fragment_threshold,
                             scene_prm.speed);
  }

  const SlideRow &SlideRun::observe()
  {
    SlideRow r;
    r.time = sys.time;
    r.distance = distance_;
    const BoundaryGroup &g = sys.groups[scene.platen];
    r.fn = g.reaction_y;
    r.ft = g.reaction_x;
    r.approach = platen_y0_ - sys.e.y[g.members.front()];
    if (coupling)
    {
      coupling->platen_forces(r.fn, r.ft);
      r.approach = coupling->top_approach();
    }
    // COF only once the platen carries a load (1 % of the requested force)
    const double target = scene_prm.pressure * scene.area;
    r.cof = r.fn > 0.01 * target ? r.ft / r.fn : 0.0;
    if (f_steps_ > 0)
      r.fn_interval = fn_sum_ / static_cast<double>(f_steps_),
      r.ft_interval = ft_sum_ / static_cast<double>(f_steps_);
    else // no step since the last row (the first row): the point values
      r.fn_interval = r.fn, r.ft_interval = r.ft;
    fn_sum_ = ft_sum_ = 0.0;
    f_steps_ = 0;
    r.cof_interval = r.fn_interval > 0.01 * target ? r.ft_interval / r.fn_interval : 0.0;
    const std::size_t w = std::min<std::size_t>(run_prm.cof_window, rows.size() + 1);
    double sum = r.cof_interval;
    for (std::size_t k = rows.size() + 1 - w; k < rows.size(); ++k)
      sum += rows[k].cof_interval;
    r.cof_mean = sum / static_cast<double>(w);
    last_ = analysis();
    const BodyAnalysis &a = last_;
    r.fragments = a.fragments.size();
    double el = 0;
    for (const FragmentInfo &f : a.fragments)
    {
      r.load_carrying += f.load_carrying;
      r.rolling += f.cls == FragmentClass::rolling;
      r.wedges += f.cls == FragmentClass::wedge;
      r.transfer += f.cls == FragmentClass::transfer;
      el += static_cast<double>(f.elements);
    }
    r.mean_fragment_elements = r.fragments ? el / static_cast<double>(r.fragments) : 0.0;
    r.lower_in_upper = a.lower_in_upper;
    r.upper_in_lower = a.upper_in_lower;
    r.pairs = sys.pair_counts();
    r.welded_area = sys.bonds.welded_area;
    r.broken_area = sys.bonds.broken_area;
    // the fastest element, and whether the state is finite (the instability
    // detector reads both)
    fastest_ = 0, finite_state_ = true;
    for (std::size_t k = 0; k < sys.e.n_local; ++k)
    {
      const double v = std::hypot(sys.e.vx[k], sys.e.vy[k]);
      if (!std::isfinite(v) || !std::isfinite(sys.e.x[k]) || !std::isfinite(sys.e.y[k]))
      {
        if (finite_state_)
          fastest_ = k;
        finite_state_ = false;
      }
      else if (v > r.max_speed)
      {
        r.max_speed = v;
        if (finite_state_)
          fastest_ = k;
      }
    }
    update_reach();
    if (press_only() && sys.time >= 0.9 * t_end_ - 0.5 * sys.dt())
    {
      // the pressed state: mean over the last tenth of the run (the upper body
      // still rocks on its contacts with a period of tens of ns)
      const std::vector<double> cf = contact_forces(std::max<std::size_t>(1, scene.nx / 2));
      cf_sum_.resize(cf.size(), 0.0);
      for (std::size_t b = 0; b < cf.size(); ++b)
        cf_sum_[b] += cf[b];
      ++cf_samples_;
      approach_sum_ += r.approach;
    }
    r.energy = sys.energy_report();
    if (coupling)
      coupling->add_energies(r.energy);
    rows.push_back(r);
    return rows.back();
  }

  template <class Archive>
  void SlideRun::checkpoint(Archive &ar)
  {
    ar.section("dem::SlideRun");
    ar(rows), ar(reach_lower), ar(reach_upper), ar(distance_), ar(next_out_), ar(platen_y0_);
    ar(fastest_), ar(finite_state_), ar(cf_sum_), ar(cf_samples_), ar(fn_sum_), ar(ft_sum_);
    ar(f_steps_), ar(approach_sum_);
  }

  void SlideRun::save(CheckpointWriter &w) const
  {
    sys.save(w);
    const_cast<SlideRun *>(this)->checkpoint(w);
  }

  void SlideRun::load(CheckpointReader &r)
  {
    sys.load(r);
    checkpoint(r);
    // the analysis of the checkpoint's row (what observe() left): a restart from the
    // end of a run goes straight to the summary, which reads it
    last_ = analysis();
  }
} // namespace dem
