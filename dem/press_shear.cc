#include "press_shear.h"

#include "json.h"
#include "packing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace dem
{
  TwoBlocks make_two_blocks(System &s, std::size_t nx, std::size_t nb, std::size_t nt,
                            double pressure, double press_time, bool link_across)
  {
    const HexGeometry g(s.prm.element_size, s.material.density);
    const double d = g.d, dy = d * std::sqrt(3.0) / 2.0;
    s.box = periodic_box(nx, nb + nt + 2, d, true, false);
    const double x0 = 0.25 * d, y0 = 0.25 * d;
    add_hex_block(s.e, nx, nb, x0, y0, g, Origin::lower);
    const double shift = (nb - 1) % 2 ? 0.5 * d : 0.0;
    const double ytop = y0 + static_cast<double>(nb - 1) * dy + d;
    add_hex_block(s.e, nx, nt, x0 + shift, ytop, g, Origin::upper);
    link_neighbours(s.e, s.p, s.box, g, !link_across);
    TwoBlocks t;
    t.lx = s.box.lx;
    t.area = t.lx * d;
    BoundaryGroup base;
    base.name = "base";
    BoundaryGroup top;
    top.name = "platen";
    top.kind = GroupKind::platen;
    top.fy_total = -pressure * t.area;
    top.ramp_time = press_time;
    for (std::size_t c = 0; c < nx; ++c)
    {
      base.members.push_back(c);
      t.bottom_face.push_back((nb - 1) * nx + c);
      t.top_face.push_back(nb * nx + c);
      top.members.push_back((nb + nt - 1) * nx + c);
    }
    t.base = s.add_group(base);
    t.platen = s.add_group(top);
    s.setup();
    return t;
  }

  PressShearResult run_press_shear(const Material &mat, const DEMParameters &dem_prm,
                                   const PressShearParameters &sp,
                                   const std::function<void(double, const PressShearRow &)> &progress)
  {
    if (sp.width_elements < 4 || sp.block_rows < 3)
      throw std::invalid_argument("Press and shear/Width elements must be >= 4 and Press and "
                                  "shear/Block rows >= 3");
    if (!dem_prm.interaction.contacts)
      throw std::invalid_argument("Press and shear needs Contact/Enable = true: the blocks "
                                  "meet through contacts");
    System sys;
    sys.material = mat;
    sys.prm = dem_prm;
    TwoBlocks t =
        make_two_blocks(sys, sp.width_elements, sp.block_rows, sp.block_rows, sp.pressure,
                        sp.press_time);
    BoundaryGroup &base = sys.groups[t.base];
    const double t_slide = sp.press_time + sp.hold_time;
    base.vx = sp.shear_speed;
    base.ramp_start = t_slide;
    base.ramp_time = sp.speed_ramp;
    const double d = dem_prm.element_size;
    // slide after the ramp: v (t - ramp/2)
    const double t_end = t_slide + sp.shear_distance * d / sp.shear_speed + 0.5 * sp.speed_ramp;
    const auto nsteps = static_cast<std::size_t>(std::ceil(t_end / sys.dt()));
    const std::size_t every = std::max<std::size_t>(1, nsteps / sp.output_points);

    PressShearResult res;
    double slide = 0.0;
    auto record = [&]()
    {
      PressShearRow r{};
      r.time = sys.time;
      r.slide = slide;
      const BoundaryGroup &g = sys.groups[t.platen];
      r.normal_stress = g.reaction_y / t.area; // compression > 0
      r.shear_stress = std::abs(g.reaction_x) / t.area;
      double k = 0.0;
      for (std::size_t q = 0; q < sys.p.size(); ++q)
      {
        if (sys.e.origin[sys.p.i[q]] == sys.e.origin[sys.p.j[q]])
          continue;
        const auto st = static_cast<PairStage>(sys.p.stage[q]);
        if (st == PairStage::linked)
          ++r.welded, k += 1.0;
        else if (st == PairStage::welding)
          ++r.welding, k += sys.p.k_link[q];
        else if (st == PairStage::breaking)
          k += sys.p.k_link[q];
      }
      r.welded_fraction = k / static_cast<double>(t.bottom_face.size());
      r.energy = sys.energy_report();
      res.rows.push_back(r);
      if (progress)
        progress(static_cast<double>(sys.step_count) / static_cast<double>(nsteps), r);
    };
    const auto t0 = std::chrono::steady_clock::now();
    record();
    for (std::size_t s = 0; s < nsteps; ++s)
    {
      sys.step();
      slide += sys.e.dx[sys.groups[t.base].members.front()];
      if ((s + 1) % every == 0 || s + 1 == nsteps)
      {
        record();
        if (!std::isfinite(res.rows.back().energy.kinetic))
          throw std::runtime_error("press and shear: the run became unstable (non-finite "
                                   "energy) at step " +
                                   std::to_string(s + 1));
      }
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    PressShearSummary &sm = res.summary;
    const PressShearRow &last = res.rows.back();
    sm.welded_fraction = last.welded_fraction;
    sm.welded_pairs = last.welded;
    sm.welding_pairs = last.welding;
    sm.interface_sites = t.bottom_face.size();
    // means over the last fifth of the slide
    double ss = 0, sn = 0;
    std::size_t n = 0;
    for (const auto &r : res.rows)
      if (r.slide >= 0.8 * last.slide && last.slide > 0)
        ss += r.shear_stress, sn += r.normal_stress, ++n;
    sm.mean_shear_stress = n ? ss / static_cast<double>(n) : 0.0;
    sm.mean_normal_stress = n ? sn / static_cast<double>(n) : 0.0;
    sm.elements = sys.e.size();
    sm.steps = nsteps;
    sm.wall_s = wall;
    sm.element_steps_per_s =
        static_cast<double>(nsteps) * static_cast<double>(sm.elements) / wall;
    sm.energy_balance_error = last.energy.external != 0.0
                                  ? std::abs(last.energy.balance()) / std::abs(last.energy.external)
                                  : 0.0;
    return res;
  }

  std::string press_shear_csv(const std::vector<PressShearRow> &rows)
  {
    std::ostringstream os;
    os << std::setprecision(10);
    os << "time_s,slide_m,normal_stress_Pa,shear_stress_Pa,friction_ratio,welded_fraction,"
          "welded_pairs,welding_pairs,kinetic_J,elastic_J,plastic_J,damping_J,fracture_J,"
          "friction_J,welding_J,external_work_J,energy_balance_J\n";
    for (const auto &r : rows)
      os << r.time << ',' << r.slide << ',' << r.normal_stress << ',' << r.shear_stress << ','
         << (r.normal_stress != 0.0 ? r.shear_stress / r.normal_stress : 0.0) << ','
         << r.welded_fraction << ',' << r.welded << ',' << r.welding << ',' << r.energy.kinetic
         << ',' << r.energy.elastic << ',' << r.energy.plastic << ',' << r.energy.damping << ','
         << r.energy.fracture << ',' << r.energy.friction << ',' << r.energy.welding << ','
         << r.energy.external << ',' << r.energy.balance() << '\n';
    return os.str();
  }

  std::string press_shear_summary_json(const PressShearSummary &s, const Material &mat,
                                       const DEMParameters &dem, const PressShearParameters &sp)
  {
    JsonObject j;
    j.text("test", "press and shear")
        .text("plane_state",
              dem.plane_state == PlaneState::plane_strain ? "plane strain" : "plane stress")
        .text("shear_stress_Pa", "over time in press_shear.csv (column shear_stress_Pa)")
        .num("welded_fraction", s.welded_fraction)
        .num("welded_pairs", static_cast<double>(s.welded_pairs))
        .num("welding_pairs", static_cast<double>(s.welding_pairs))
        .num("interface_sites", static_cast<double>(s.interface_sites))
        .num("mean_shear_stress_Pa", s.mean_shear_stress)
        .num("mean_normal_stress_Pa", s.mean_normal_stress)
        .num("friction_ratio",
             s.mean_normal_stress != 0 ? s.mean_shear_stress / s.mean_normal_stress : 0)
        .num("pressure_Pa", sp.pressure)
        .num("shear_speed_m_per_s", sp.shear_speed)
        .num("shear_distance_d", sp.shear_distance)
        .interaction(dem.interaction)
        .num("yield_stress_Pa", mat.yield_stress)
        .num("energy_balance_error", s.energy_balance_error)
        .run(s.elements, s.steps, s.wall_s, s.element_steps_per_s);
    return j.str();
  }
} // namespace dem
