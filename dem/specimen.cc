#include "specimen.h"

#include "fragments.h"
#include "j2_curve.h"
#include "json.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace dem
{
  namespace
  {
    struct Fit
    {
      double slope = 0, intercept = 0;
      std::size_t n = 0;
    };
    Fit linear_fit(const std::vector<double> &x, const std::vector<double> &y)
    {
      Fit f;
      f.n = x.size();
      if (f.n < 2)
        return f;
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (std::size_t k = 0; k < f.n; ++k)
        sx += x[k], sy += y[k], sxx += x[k] * x[k], sxy += x[k] * y[k];
      const double n = static_cast<double>(f.n);
      const double den = n * sxx - sx * sx;
      if (den == 0)
        return f;
      f.slope = (n * sxy - sx * sy) / den;
      f.intercept = (sy - f.slope * sx) / n;
      return f;
    }
  } // namespace

  SpecimenResult run_specimen(const Material &mat, const DEMParameters &dem_prm,
                              const SpecimenParameters &sp,
                              const std::function<void(double, const SpecimenRow &)> &progress)
  {
    if (sp.width_elements < 4 || sp.height_rows < 2 * sp.platen_rows + 4)
      throw std::invalid_argument("Specimen/Height rows must exceed 2 * Platen rows + 4 and "
                                  "Specimen/Width elements must be >= 4");
    System sys;
    sys.material = mat;
    sys.prm = dem_prm;
    const HexGeometry g(dem_prm.element_size, mat.density);
    const std::size_t nx = sp.width_elements, ny = sp.height_rows;
    if (2 * sp.notch_depth + 2 > nx)
      throw std::invalid_argument("Specimen/Notch depth must leave at least 2 elements of the "
                                  "section (<= (Width elements - 2) / 2)");
    if (sp.to_failure && 2 * (sp.platen_rows + sp.grip_rows) + 4 > ny)
      throw std::invalid_argument("Specimen/Grip rows: 2 * (Platen rows + Grip rows) + 4 must "
                                  "not exceed Height rows");
    add_hex_block(sys.e, nx, ny, 0.0, 0.0, g, Origin::lower);
    // the lattice index (row * nx + col) of every element, kept through the notch
    std::vector<std::size_t> site(sys.e.size());
    for (std::size_t k = 0; k < site.size(); ++k)
      site[k] = k;
    if (sp.notch_depth > 0)
    {
      std::vector<char> keep(sys.e.size(), 1);
      for (std::size_t col = 0; col < nx; ++col)
        if (col < sp.notch_depth || col >= nx - sp.notch_depth)
          keep[(ny / 2) * nx + col] = 0;
      sys.e.compact(keep);
      std::size_t m = 0;
      for (std::size_t k = 0; k < keep.size(); ++k)
        if (keep[k])
          site[m++] = k;
      site.resize(m);
    }
    for (std::size_t k = 0; k < site.size(); ++k)
    {
      const std::size_t row = site[k] / nx;
      if (row < sp.platen_rows + sp.grip_rows || row >= ny - sp.platen_rows - sp.grip_rows)
        sys.e.no_fracture[k] = sp.grip_rows > 0 ? 1 : 0;
    }
    link_neighbours(sys.e, sys.p, sys.box, g);
    std::vector<std::size_t> index_of(nx * ny, SIZE_MAX); // lattice site -> element
    for (std::size_t k = 0; k < site.size(); ++k)
      index_of[site[k]] = k;

    const double h0 = static_cast<double>(ny - 1) * g.d * std::sqrt(3.0) / 2.0;
    const double sign = sp.mode == LoadMode::tension ? 1.0 : -1.0;
    const double v_total = sign * sp.strain_rate * h0; // relative platen speed
    BoundaryGroup bottom, top;
    bottom.name = "bottom platen";
    top.name = "top platen";
    for (BoundaryGroup *b : {&bottom, &top})
    {
      b->kind = GroupKind::kinematic;
      b->fix_x = false;
      b->fix_y = true;
      b->fix_rotation = false;
      b->ramp_time = sp.ramp_time;
    }
    bottom.vy = -0.5 * v_total;
    top.vy = 0.5 * v_total;
    for (std::size_t row = 0; row < ny; ++row)
      for (std::size_t col = 0; col < nx; ++col)
      {
        const std::size_t k = index_of[row * nx + col];
        if (k == SIZE_MAX)
          continue;
        if (row < sp.platen_rows)
          bottom.members.push_back(k);
        else if (row >= ny - sp.platen_rows)
          top.members.push_back(k);
      }
    const std::size_t gb = sys.add_group(bottom), gt = sys.add_group(top);
    sys.record_events = sp.to_failure;
    sys.setup();
    const auto platen_gap = [&]()
    {
      double yt = 0, yb = 0;
      for (auto k : sys.groups[gt].members)
        yt += sys.e.y[k];
      for (auto k : sys.groups[gb].members)
        yb += sys.e.y[k];
      return (yt - yb) / static_cast<double>(sys.groups[gt].members.size());
    };
    const double gap0 = platen_gap();

    // interior: the middle half in X and in Y
    const std::size_t r1 = ny / 4, r2 = ny - 1 - ny / 4, c1 = nx / 4, c2 = nx - 1 - nx / 4;
    std::vector<std::size_t> interior, row_lo, row_hi, col_lo, col_hi, mid_row;
    auto add = [&](std::vector<std::size_t> &v, std::size_t row, std::size_t col)
    {
      const std::size_t k = index_of[row * nx + col];
      if (k != SIZE_MAX)
        v.push_back(k);
    };
    for (std::size_t row = r1; row <= r2; ++row)
      for (std::size_t col = c1; col <= c2; ++col)
        add(interior, row, col);
    for (std::size_t col = c1; col <= c2; ++col)
      add(row_lo, r1, col), add(row_hi, r2, col);
    for (std::size_t row = r1; row <= r2; ++row)
      add(col_lo, row, c1), add(col_hi, row, c2);
    for (std::size_t col = 0; col < nx; ++col)
      add(mid_row, ny / 2, col);
    auto mean = [&](const std::vector<std::size_t> &ids, const Vec &v)
    {
      double s = 0;
      for (auto k : ids)
        s += v[k];
      return s / static_cast<double>(ids.size());
    };
    const double l0 = mean(row_hi, sys.e.y) - mean(row_lo, sys.e.y);
    const double w0 = mean(col_hi, sys.e.x) - mean(col_lo, sys.e.x);
    const double width0 = static_cast<double>(nx) * g.d; // section width (outer faces)
    const double thickness = g.d;

    // the run lasts until the nominal platen strain reaches final_strain
    const double ramp = sp.ramp_time;
    const double target_disp = sp.final_strain * h0; // |platen separation change|
    // displacement after the ramp: |v| (t - ramp/2)
    const double t_end = target_disp / std::abs(v_total) + 0.5 * ramp;
    const auto nsteps = static_cast<std::size_t>(std::ceil(t_end / sys.dt()));
    const std::size_t every = std::max<std::size_t>(1, nsteps / sp.output_points);

    SpecimenResult res;
    auto record = [&]()
    {
      SpecimenRow r{};
      r.time = sys.time;
      const double l = mean(row_hi, sys.e.y) - mean(row_lo, sys.e.y);
      const double w = mean(col_hi, sys.e.x) - mean(col_lo, sys.e.x);
      r.strain = sign * std::log(l / l0);
      r.lateral_strain = sign * std::log(w / w0);
      r.stress = sign * mean(interior, sys.e.syy);
      r.szz = sign * mean(interior, sys.e.szz);
      r.lateral_stress = sign * mean(interior, sys.e.sxx);
      r.eps_p = mean(interior, sys.e.eps_p);
      double seq = 0;
      for (auto k : interior)
      {
        const double m = (sys.e.sxx[k] + sys.e.syy[k] + sys.e.szz[k]) / 3.0;
        const double a = sys.e.sxx[k] - m, b = sys.e.syy[k] - m, z = sys.e.szz[k] - m;
        seq += std::sqrt(1.5 * (a * a + b * b + z * z + 2 * sys.e.sxy[k] * sys.e.sxy[k]));
      }
      r.seq = seq / static_cast<double>(interior.size());
      // section force: mean of the two platens' reactions (internal force on them)
      const double force = 0.5 * (sys.groups[gt].reaction_y - sys.groups[gb].reaction_y);
      double xmin = 1e300, xmax = -1e300;
      for (auto k : mid_row)
        xmin = std::min(xmin, sys.e.x[k]), xmax = std::max(xmax, sys.e.x[k]);
      const double width = xmax - xmin + g.d;
      // current thickness (plane stress: the elements' eps_zz, plastic + elastic)
      double thick = thickness;
      if (dem_prm.plane_state == PlaneState::plane_stress)
      {
        double lz = 0;
        for (auto k : mid_row)
          lz += sys.e.eps_zz_p[k] -
                mat.poisson_ratio / mat.youngs_modulus * (sys.e.sxx[k] + sys.e.syy[k]);
        thick *= std::exp(lz / static_cast<double>(mid_row.size()));
      }
      r.section_nominal = -sign * force / (width0 * thickness);
      r.section_true = -sign * force / (width * thick);
      r.platen_strain = sign * (platen_gap() - gap0) / gap0;
      r.breaking = sys.pair_counts().breaking;
      r.broken = sys.bonds.breaks_completed;
      r.energy = sys.energy_report();
      res.rows.push_back(r);
      if (progress)
        progress(static_cast<double>(sys.step_count) / static_cast<double>(nsteps), r);
    };

    // the platens in different bonded pieces (pairs with k_link > 0.5)
    auto separated = [&]()
    {
      const Components c = bonded_components(sys);
      return c.label[sys.groups[gt].members.front()] != c.label[sys.groups[gb].members.front()];
    };
    const auto t0 = std::chrono::steady_clock::now();
    record();
    SpecimenSummary &sm = res.summary;
    std::size_t steps_done = 0;
    for (std::size_t s = 0; s < nsteps; ++s)
    {
      sys.step();
      steps_done = s + 1;
      if ((s + 1) % every == 0 || s + 1 == nsteps)
      {
        record();
        const SpecimenRow &r = res.rows.back();
        if (!std::isfinite(r.energy.kinetic) || !std::isfinite(r.energy.elastic))
          throw std::runtime_error(
              "specimen_test: the run became unstable (non-finite energy) at step " +
              std::to_string(s + 1));
        if (r.section_nominal > sm.ultimate_stress)
          sm.ultimate_stress = r.section_nominal, sm.strain_at_ultimate = r.platen_strain;
        if (sp.to_failure && r.broken > 0 &&
            r.section_nominal < sp.failure_force_fraction * sm.ultimate_stress &&
            separated())
        {
          sm.failed = true;
          sm.failure_strain = r.platen_strain;
          break;
        }
      }
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    sm.elements = sys.e.size();
    sm.pairs = sys.p.size();
    sm.steps = steps_done;
    sm.wall_s = wall;
    sm.element_steps_per_s =
        static_cast<double>(steps_done) * static_cast<double>(sm.elements) / wall;
    sm.breaks_started = sys.bonds.breaks_started;
    sm.breaks_completed = sys.bonds.breaks_completed;
    sm.fracture_energy = sys.energy.fracture;
    {
      double w = 0;
      std::size_t nw = 0;
      for (const BondEvent &ev : sys.events)
        if (ev.kind == BondEvent::break_started)
          w += ev.w_max, ++nw;
      sm.plastic_work_at_fracture = nw ? w / static_cast<double>(nw) : 0.0;
      const Components c = bonded_components(sys);
      for (std::size_t sz : c.size)
        sm.pieces += sz > 1;
      sm.platens_separated = c.label[sys.groups[gt].members.front()] !=
                             c.label[sys.groups[gb].members.front()];
    }
    res.events = sys.events;
    sm.time_step = sys.dt();
    sm.stability_bound = sys.critical_time_step();
    fit_specimen(res.rows, mat, dem_prm.plane_state, sm);
    return res;
  }

  double j2_rms_distance(const std::vector<SpecimenRow> &rows, const Material &mat, PlaneState ps)
  {
    if (!mat.plasticity || !mat.hardening_table.empty() || rows.size() < 2 ||
        !(mat.yield_stress > 0))
      return -1.0;
    double emax = 0;
    for (const auto &r : rows)
      emax = std::max(emax, std::abs(r.strain));
    if (!(emax > 0))
      return -1.0;
    const std::vector<SpecimenRow> ref = j2_curve(mat, ps == PlaneState::plane_strain, emax);
    const double n = static_cast<double>(ref.size() - 1); // uniform in strain from 0 to emax
    double d2 = 0;
    for (const auto &r : rows)
    {
      const double e = std::abs(r.strain), u = e / emax * n;
      const std::size_t i = std::min(static_cast<std::size_t>(u), ref.size() - 2);
      const double t = u - static_cast<double>(i);
      const double sref = (1 - t) * ref[i].stress + t * ref[i + 1].stress;
      const double d = (r.stress - (r.strain < 0 ? -sref : sref)) / mat.yield_stress;
      d2 += d * d;
    }
    return std::sqrt(d2 / static_cast<double>(rows.size()));
  }

  void fit_specimen(const std::vector<SpecimenRow> &rows, const Material &mat, PlaneState ps,
                    SpecimenSummary &s)
  {
    // elastic range: |stress| below half the initial yield stress, after the first
    // few points (ramp transient)
    std::vector<double> ex, sy, lat;
    for (const auto &r : rows)
      if (r.stress > 0.05 * mat.yield_stress && r.stress < 0.5 * mat.yield_stress && r.eps_p == 0.0)
        ex.push_back(r.strain), sy.push_back(r.stress), lat.push_back(-r.lateral_strain);
    const Fit fe = linear_fit(ex, sy), fn = linear_fit(ex, lat);
    const double e_fit = fe.slope, nu_fit = fn.slope; // in-plane modulus and ratio
    if (ps == PlaneState::plane_strain)
    {
      s.plane_strain_modulus = e_fit;
      s.in_plane_poisson_ratio = nu_fit;
      s.poisson_ratio = nu_fit / (1.0 + nu_fit);
      s.youngs_modulus = e_fit * (1.0 - s.poisson_ratio * s.poisson_ratio);
    }
    else
    {
      s.youngs_modulus = e_fit;
      s.poisson_ratio = nu_fit;
      s.in_plane_poisson_ratio = nu_fit;
    }
    // axial plastic strain: strain - (stress - stress0)/E, with the fit's intercept
    std::vector<double> ep_ax(rows.size()), ep_lat(rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k)
    {
      const double el = (rows[k].stress - fe.intercept) / e_fit;
      ep_ax[k] = rows[k].strain - el;
      ep_lat[k] = -rows[k].lateral_strain - nu_fit * el;
    }
    s.yield_stress = 0;
    for (std::size_t k = 1; k < rows.size(); ++k)
      if (ep_ax[k - 1] < 0.002 && ep_ax[k] >= 0.002)
      {
        const double f = (0.002 - ep_ax[k - 1]) / (ep_ax[k] - ep_ax[k - 1]);
        s.yield_stress = rows[k - 1].stress + f * (rows[k].stress - rows[k - 1].stress);
        break;
      }
    // hardening: stress vs axial plastic strain beyond 0.5 %; the equivalent
    // stress vs equivalent plastic strain; the true section stress likewise
    std::vector<double> px, py, qx, qy, tx, ty, lx, ly;
    for (std::size_t k = 0; k < rows.size(); ++k)
      if (ep_ax[k] > 0.005)
      {
        px.push_back(ep_ax[k]), py.push_back(rows[k].stress);
        qx.push_back(rows[k].eps_p), qy.push_back(rows[k].seq);
        tx.push_back(ep_ax[k]), ty.push_back(rows[k].section_true);
        lx.push_back(ep_ax[k]), ly.push_back(ep_lat[k]);
      }
    s.hardening_modulus = linear_fit(px, py).slope;
    s.equivalent_hardening_modulus = linear_fit(qx, qy).slope;
    s.true_section_hardening_modulus = linear_fit(tx, ty).slope;
    s.plastic_lateral_ratio = linear_fit(lx, ly).slope;
    // energy balance error relative to the external work
    double maxw = 0;
    for (const auto &r : rows)
      maxw = std::max(maxw, std::abs(r.energy.external));
    s.max_work = maxw;
    s.energy_balance_error =
        rows.empty() || maxw == 0 ? 0 : std::abs(rows.back().energy.balance()) / maxw;
    s.j2_rms_distance = j2_rms_distance(rows, mat, ps);
  }

  std::string specimen_csv(const std::vector<SpecimenRow> &rows)
  {
    std::ostringstream os;
    os << std::setprecision(10);
    os << "time_s,strain,stress_Pa,lateral_strain,plastic_strain,sigma_zz_Pa,sigma_eq_Pa,"
          "section_stress_nominal_Pa,section_stress_true_Pa,kinetic_J,elastic_J,plastic_J,"
          "damping_J,external_work_J,energy_balance_J,lateral_stress_Pa,closure_work_J,"
          "platen_strain,fracture_J,friction_J,welding_J,breaking_pairs,broken_pairs\n";
    for (const auto &r : rows)
      os << r.time << ',' << r.strain << ',' << r.stress << ',' << r.lateral_strain << ','
         << r.eps_p << ',' << r.szz << ',' << r.seq << ',' << r.section_nominal << ','
         << r.section_true << ',' << r.energy.kinetic << ',' << r.energy.elastic << ','
         << r.energy.plastic << ',' << r.energy.damping << ',' << r.energy.external << ','
         << r.energy.balance() << ',' << r.lateral_stress << ',' << r.energy.closure << ','
         << r.platen_strain << ',' << r.energy.fracture << ',' << r.energy.friction << ','
         << r.energy.welding << ',' << r.breaking << ',' << r.broken << '\n';
    return os.str();
  }

  std::string specimen_summary_json(const SpecimenSummary &s, const Material &mat,
                                    const DEMParameters &dem, const SpecimenParameters &sp)
  {
    const bool pe = dem.plane_state == PlaneState::plane_strain;
    JsonObject j;
    j.text("model", "DEM")
        .text("plane_state", pe ? "plane strain" : "plane stress")
        .text("load", sp.mode == LoadMode::compression
                          ? "compression"
                          : (sp.to_failure ? "tension to failure" : "tension"))
        .text("face_area", dem.face_area == FaceArea::current ? "current" : "reference")
        .text("measured_on", "interior elements (middle half in X and Y)")
        .num("youngs_modulus_Pa", s.youngs_modulus);
    if (pe)
      j.num("plane_strain_modulus_Pa", s.plane_strain_modulus)
          .num("in_plane_poisson_ratio", s.in_plane_poisson_ratio);
    j.num("poisson_ratio", s.poisson_ratio)
        .num("yield_stress_Pa", s.yield_stress)
        .num("hardening_modulus_Pa", s.hardening_modulus)
        .num("equivalent_hardening_modulus_Pa", s.equivalent_hardening_modulus)
        .num("true_section_hardening_modulus_Pa", s.true_section_hardening_modulus)
        .num("plastic_lateral_ratio", s.plastic_lateral_ratio)
        .num("energy_balance_error", s.energy_balance_error)
        .num("j2_curve_rms_distance", s.j2_rms_distance)
        .num("input_youngs_modulus_Pa", mat.youngs_modulus)
        .num("input_poisson_ratio", mat.poisson_ratio)
        .num("input_yield_stress_Pa", mat.yield_stress)
        .num("input_hardening_modulus_Pa", mat.hardening_modulus);
    if (sp.to_failure)
      j.flag("failed", s.failed)
          .num("failure_strain", s.failure_strain)
          .num("ultimate_stress_Pa", s.ultimate_stress)
          .num("strain_at_ultimate", s.strain_at_ultimate)
          .num("plastic_work_at_fracture_J_per_m3", s.plastic_work_at_fracture)
          .num("breaks_started", static_cast<double>(s.breaks_started))
          .num("breaks_completed", static_cast<double>(s.breaks_completed))
          .num("pieces", s.pieces)
          .flag("platens_separated", s.platens_separated)
          .num("fracture_energy_J", s.fracture_energy)
          .num("grip_rows", sp.grip_rows)
          .num("notch_depth", sp.notch_depth);
    j.interaction(dem.interaction)
        .num("time_step_s", s.time_step)
        .num("stability_bound_s", s.stability_bound)
        .num("pairs", static_cast<double>(s.pairs))
        .run(s.elements, s.steps, s.wall_s, s.element_steps_per_s);
    return j.str();
  }
} // namespace dem
