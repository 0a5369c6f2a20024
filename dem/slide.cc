#include "slide.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dem
{
  SlideRun::SlideRun(const Material &mat, const DEMParameters &dem,
                     const SlideSceneParameters &sp, const SlideRunParameters &rp)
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
    scene = build_slide_scene(sys, sp);
    // the base reaches the sliding distance after the speed ramp (which moves it by
    // speed * ramp / 2) plus the rest at full speed
    t_end_ = scene.slide_start + 0.5 * sp.speed_ramp + rp.sliding_distance / sp.speed;
    dt_out_ = rp.output_interval / sp.speed;
    next_out_ = dt_out_;
  }

  void SlideRun::step_to_next_output()
  {
    const double target = std::min(next_out_, t_end_);
    const std::size_t b0 = sys.groups[scene.base].members.front();
    while (sys.time < target - 0.5 * sys.dt())
    {
      sys.step();
      distance_ += sys.e.dx[b0];
    }
    next_out_ += dt_out_;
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
    // COF only once the platen carries a load (1 % of the requested force)
    const double target = scene_prm.pressure * scene.area;
    r.cof = r.fn > 0.01 * target ? r.ft / r.fn : 0.0;
    const std::size_t w = std::min<std::size_t>(run_prm.cof_window, rows.size() + 1);
    double sum = r.cof;
    for (std::size_t k = rows.size() + 1 - w; k < rows.size(); ++k)
      sum += rows[k].cof;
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
    for (std::size_t k = 0; k < sys.e.n_local; ++k)
      r.max_speed = std::max(r.max_speed, std::hypot(sys.e.vx[k], sys.e.vy[k]));
    r.energy = sys.energy_report();
    rows.push_back(r);
    return rows.back();
  }
} // namespace dem
