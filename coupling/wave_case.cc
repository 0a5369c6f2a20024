#include "coupling/wave_case.h"

#include "coupling/column.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace coupling
{
  namespace
  {
  /// Row-averaged 1-D decomposition of a field on the incident side into the
  /// wave running away from the band: rows (y, mass, u, v) sorted by y; c the
  /// speed; away = +1 (up) or -1 (down). Returns sum over rows of m v_away^2,
  /// v_away = (v -+ c du/dy) / 2 (u = f(y - c t) runs up: v = -c f').
  double outgoing_energy(std::vector<std::array<double, 4>> rows, double c, double away)
  {
    std::sort(rows.begin(), rows.end());
    double e = 0;
    for (std::size_t i = 1; i + 1 < rows.size(); ++i)
    {
      const double dudy = (rows[i + 1][2] - rows[i - 1][2]) / (rows[i + 1][0] - rows[i - 1][0]);
      const double va = 0.5 * (rows[i][3] - away * c * dudy);
      e += rows[i][1] * va * va;
    }
    return e;
  }

  } // namespace

  WaveResult run_wave_case(const WaveCase &wc)
  {
    const WaveType wave = wc.wave;
    const bool dem_to_fem = wc.dem_to_fem;
    const double lambda_over_h = wc.lambda_over_h, angle_deg = wc.angle_deg;
    WaveResult res;
    Column c;
    c.mat = wc.material;
    c.mat.plasticity = false;
    c.ps = wc.plane_state;
    c.d = wc.element_size;
    const double row = c.row(), h = 2 * row, lambda = lambda_over_h * h;
    // periodic length: one X wavelength, an even number of d (FE cells are 2 d)
    if (angle_deg > 0)
    {
      const double lx = lambda / std::sin(angle_deg * M_PI / 180);
      c.nx = 2 * static_cast<std::size_t>(std::lround(lx / (2 * c.d)));
      // two FE cells across at least: a column of 2 d holds no X wave the mesh
      // can see (the packet's energies came out nan)
      if (c.nx < 4)
      {
        std::ostringstream m;
        m.precision(3);
        m << "coupling::run_wave_case: lambda " << lambda_over_h << " h at " << angle_deg
          << " deg has an X wavelength of " << lx / c.d
          << " d; the periodic column needs >= 3 d (4 elements): use a smaller angle";
        throw std::invalid_argument(m.str());
      }
    }
    else
      c.nx = 4;
    const double L = c.nx * c.d;
    const double sn = angle_deg > 0 ? lambda / L : 0.0, cs = std::sqrt(1 - sn * sn);
    res.angle_deg = std::asin(sn) * 180 / M_PI;
    res.lambda_over_h = lambda_over_h;
    const double k = 2 * M_PI / lambda, kx = k * sn, ky = k * cs;
    const double sig = 1.2 * lambda; // envelope width in Y
    // the absorbing layer (Handshake::fine_damping_layer) acts only with the
    // filtered damping (width > 0); a DEM -> FE packet starts beyond it, so that
    // all of it is incident
    // (the layer's thickness in this column's h; on the DEM side beyond the band)
    const double absorbing_h =
        wc.handshake.fine_damping_width > 0.0 ? wc.handshake.fine_damping_layer * h : 0.0;
    const double layer_h = dem_to_fem ? absorbing_h : 0.0;
    const double travel = 6 * sig + 3 * h * static_cast<double>(wc.band_cells) + layer_h;
    c.band_rows = wc.band_cells;
    c.shape = wc.shape;
    c.fe_rows = static_cast<std::size_t>(std::ceil((2.5 * travel + 4 * sig) / h)) + c.band_rows;
    c.dem_rows = static_cast<std::size_t>(std::ceil((2.5 * travel + 4 * sig) / row));
    const double fe_h = c.fe_rows * h, y_b = fe_h, y_a = fe_h - c.band_rows * h;
    const double dir = dem_to_fem ? 1.0 : -1.0; // travelling towards -y (DEM -> FE) or +y
    const double y_c = dem_to_fem ? y_b + layer_h + 3 * sig : y_a - 3 * sig;
    const double M = fem::J2Material(c.mat, c.ps).p_wave_modulus();
    const double cw = std::sqrt((wave == WaveType::P ? M : c.mat.shear_modulus()) / c.mat.density);
    const double A = 1e-11;
    // direction of travel n = (sn, -dir cs); P: p = n, S: p = n rotated by 90 degrees
    const double nx_ = sn, ny_ = -dir * cs;
    const double px = wave == WaveType::P ? nx_ : -ny_, py = wave == WaveType::P ? ny_ : nx_;
    const double w = cw * k;
    auto env = [&](double y) { return std::exp(-0.5 * (y - y_c) * (y - y_c) / (sig * sig)); };
    auto denv = [&](double y) { return -(y - y_c) / (sig * sig) * env(y); };
    auto phase = [&](const dealii::Point<2> &p) { return kx * p[0] - dir * ky * p[1]; };
    auto ufield = [&](const dealii::Point<2> &p)
    {
      dealii::Tensor<1, 2> u;
      const double a = A * env(p[1]) * std::cos(phase(p));
      u[0] = px * a, u[1] = py * a;
      return u;
    };
    // u(x, y, t) = p E(y - ny c t) cos(phase - w t): v = p [-ny c E' cos + w E sin]
    auto vfield = [&](const dealii::Point<2> &p)
    {
      dealii::Tensor<1, 2> v;
      const double a = A * (-ny_ * cw * denv(p[1]) * std::cos(phase(p)) +
                            w * env(p[1]) * std::sin(phase(p)));
      v[0] = px * a, v[1] = py * a;
      return v;
    };
    auto curl = [&](const std::function<dealii::Tensor<1, 2>(const dealii::Point<2> &)> &f,
                    const dealii::Point<2> &p)
    {
      const double e = 1e-3 * lambda;
      const dealii::Point<2> xp(p[0] + e, p[1]), xm(p[0] - e, p[1]), yp(p[0], p[1] + e),
          ym(p[0], p[1] - e);
      return 0.5 * ((f(xp)[1] - f(xm)[1]) - (f(yp)[0] - f(ym)[0])) / (2 * e);
    };
    c.build(ufield, vfield, 0.0, [&](const dealii::Point<2> &p) { return curl(ufield, p); },
            [&](const dealii::Point<2> &p) { return curl(vfield, p); });
    c.hs->set_options(wc.handshake);
    c.hs->correct_velocities();
    auto side_energy = [&]() { return c.side_energy(dem_to_fem); };
    // normal incidence: the wave running away from the band on the incident side,
    // from row averages (u, v of the polarisation component)
    const int comp = wave == WaveType::P ? 1 : 0;
    std::vector<double> x_ref(c.dem.e.size()), y_ref(c.dem.e.size());
    for (std::size_t k2 = 0; k2 < c.dem.e.size(); ++k2)
      x_ref[k2] = c.dem.e.x[k2] - c.dem.e.dx[k2], y_ref[k2] = c.dem.e.y[k2] - c.dem.e.dy[k2];
    auto away_energy = [&]()
    {
      std::map<long, std::array<double, 4>> acc; // y key -> (y, mass, m u, m v)
      if (dem_to_fem)
      {
        for (std::size_t k2 = 0; k2 < c.dem.e.size(); ++k2)
          if (c.dem.e.weight[k2] == 1.0 && c.dem.e.y[k2] > y_b + 2 * row)
          {
            auto &a = acc[std::lround(y_ref[k2] / (0.25 * row))];
            const double m = c.dem.e.mass[k2];
            double ux = c.dem.e.x[k2] - x_ref[k2], uy = c.dem.e.y[k2] - y_ref[k2];
            c.dem.box.nearest_image(ux, uy);
            a[0] = y_ref[k2];
            a[1] += m;
            a[2] += m * (comp == 0 ? ux : uy);
            a[3] += m * (comp == 0 ? c.dem.e.vx[k2] : c.dem.e.vy[k2]);
          }
      }
      else
      {
        const auto &u = c.fe->displacement();
        const auto &v = c.fe->velocity();
        const auto &m = c.fe->lumped_mass();
        for_each_fe_entry(*c.fe,
                                [&](unsigned int li, unsigned int cc, const dealii::Point<2> &x)
                                {
                                  if (cc != static_cast<unsigned int>(comp) || x[1] > y_a - 2 * row)
                                    return;
                                  auto &a = acc[std::lround(x[1] / (0.25 * row))];
                                  const double mm = m.local_element(li) * c.d;
                                  a[0] = x[1];
                                  a[1] += mm;
                                  a[2] += mm * u.local_element(li);
                                  a[3] += mm * v.local_element(li);
                                });
        // the FE block is distributed: merge the ranks' rows (each entry counted
        // once, on its owner)
        if (dealii::Utilities::MPI::n_mpi_processes(c.comm) > 1)
        {
          std::vector<double> mine;
          for (const auto &[key, a] : acc)
            mine.insert(mine.end(), {static_cast<double>(key), a[0], a[1], a[2], a[3]});
          acc.clear();
          for (const auto &theirs : dealii::Utilities::MPI::all_gather(c.comm, mine))
            for (std::size_t i = 0; i + 5 <= theirs.size(); i += 5)
            {
              auto &a = acc[std::lround(theirs[i])];
              a[0] = theirs[i + 1];
              a[1] += theirs[i + 2], a[2] += theirs[i + 3], a[3] += theirs[i + 4];
            }
        }
      }
      std::vector<std::array<double, 4>> rows;
      for (auto &[key, a] : acc)
        if (a[1] > 0)
          rows.push_back({{a[0], a[1], a[2] / a[1], a[3] / a[1]}});
      return outgoing_energy(rows, cw, dem_to_fem ? 1.0 : -1.0);
    };
    const double e0 = side_energy();
    // until the envelope centre is 3 sigma beyond the band (at the Y speed cw cs)
    const double t1 = (6 * sig + (y_b - y_a) + layer_h) / (cw * cs);

    // The reference of the incident side's model alone (wc.reference): DEM -> FE,
    // the same lattice continued down through the band and the FE block (rows on
    // the same positions: the coupled DEM's first pad row lies an even number of
    // rows above y = 0); FE -> DEM, the same uniform mesh continued up through
    // the band and the DEM region (its nodes below the band are the coupled
    // FE's). Same packet, same steps. Whatever the coupled incident side holds
    // beyond the reference is what the band sent back; the incident model's own
    // dispersion (slow short waves, the FE's lagging tail) is in both and cancels.
    std::unique_ptr<dem::System> rdem;
    std::unique_ptr<fem::Block> rfe;
    std::size_t offset = 0; // coupled DEM element k is reference element k + offset
    if (wc.reference && dem_to_fem)
    {
      rdem = std::make_unique<dem::System>();
      dem::System &ref = *rdem;
      ref.material = c.dem.material;
      ref.prm = c.dem.prm;
      const dem::HexGeometry g(c.d, c.mat.density);
      const double y0 = y_a - static_cast<double>(c.pad_rows) * row;
      const auto below = static_cast<std::size_t>(std::lround(y0 / row));
      const std::size_t rows = below + c.dem_rows + c.pad_rows;
      ref.box = dem::periodic_box(c.nx, rows, c.d, true, false);
      dem::add_hex_block(ref.e, c.nx, rows, 0.0, y0 - static_cast<double>(below) * row, g,
                         dem::Origin::lower);
      dem::link_neighbours(ref.e, ref.p, ref.box, g);
      ref.setup();
      if (ref.dt() != c.dem.dt())
        throw std::logic_error("coupling::run_wave_case: the reference DEM's time step differs");
      offset = below * c.nx; // add_hex_block fills row by row from the bottom
      for (std::size_t k = 0; k < c.dem.e.size(); ++k)
      {
        double ex = ref.e.x[k + offset] - x_ref[k], ey = ref.e.y[k + offset] - y_ref[k];
        ref.box.nearest_image(ex, ey);
        if (std::hypot(ex, ey) > 1e-6 * c.d)
          throw std::logic_error("coupling::run_wave_case: the reference lattice does not "
                                 "continue the coupled DEM's");
      }
      for (std::size_t k = 0; k < ref.e.size(); ++k)
      {
        const dealii::Point<2> X(ref.e.x[k], ref.e.y[k]);
        const auto u = ufield(X), v = vfield(X);
        // as Column::build does: the displacement as the last drift's
        ref.e.dx[k] = u[0], ref.e.dy[k] = u[1], ref.e.dtheta[k] = curl(ufield, X);
        ref.e.x[k] += u[0], ref.e.y[k] += u[1], ref.e.theta[k] += ref.e.dtheta[k];
        ref.e.vx[k] = v[0], ref.e.vy[k] = v[1], ref.e.omega[k] = curl(vfield, X);
      }
      ref.compute_forces();
    }
    else if (wc.reference)
    {
      if (c.growth != 1.0)
        throw std::logic_error("coupling::run_wave_case: the FE reference needs a uniform mesh");
      fem::MeshParameters mp;
      const auto up = static_cast<std::size_t>(std::ceil(c.dem_rows * row / h));
      mp.length = c.length(), mp.height = (c.fe_rows + up) * h, mp.face_size = 2 * c.d;
      mp.face_height = h, mp.growth_ratio = 1.0, mp.max_size = 8 * row; // as Column
      mp.fine_face = fem::FineFace::none, mp.periodic = true;
      fem::FEMParameters fp;
      fp.plane_state = c.ps;
      fp.time_step = c.dem.dt();
      // on every rank whole (MPI_COMM_SELF): its entries pair with the coupled
      // block's owned entries on any partition
      rfe = std::make_unique<fem::Block>(MPI_COMM_SELF, c.mat, fp, mp);
      rfe->set_initial(ufield, vfield);
      rfe->initialize();
    }
    // FE -> DEM: the reference's entries by the coupled entries' positions
    std::vector<std::pair<unsigned int, unsigned int>> fe_pairs; // (coupled, reference)
    if (rfe)
    {
      std::map<std::array<long, 3>, unsigned int> at;
      const double key = 1e-3 * c.d;
      auto key_of = [key](const dealii::Point<2> &x, unsigned int cc)
      { return std::array<long, 3>{{std::lround(x[0] / key), std::lround(x[1] / key), long(cc)}}; };
      for_each_fe_entry(*rfe,
                        [&](unsigned int li, unsigned int cc, const dealii::Point<2> &x)
                        {
                          if (x[1] <= y_a - 2 * row)
                            at[key_of(x, cc)] = li;
                        });
      for_each_fe_entry(*c.fe,
                        [&](unsigned int li, unsigned int cc, const dealii::Point<2> &x)
                        {
                          if (x[1] > y_a - 2 * row)
                            return;
                          const auto it = at.find(key_of(x, cc));
                          if (it == at.end())
                            throw std::logic_error("coupling::run_wave_case: an FE node of the "
                                                   "coupled block is not in the reference");
                          fe_pairs.emplace_back(li, it->second);
                        });
    }
    // 2 x kinetic energy on the incident side: of the reference alone, and of
    // the coupled velocities minus the reference's
    // beyond the absorbing layer (Handshake::fine_damping_layer), if there is one:
    // what the layer takes from the slow part of a packet still in it is damped,
    // not sent back, but the difference from the undamped reference would count it
    const double y_meas = y_b + layer_h + 2 * row;
    auto reference_energies = [&](double &ref_side, double &diff)
    {
      double kr = 0, kd = 0;
      if (rdem)
      {
        const auto &e = c.dem.e, &r = rdem->e;
        for (std::size_t k = 0; k < e.size(); ++k)
          if (e.weight[k] == 1.0 && y_ref[k] > y_meas)
          {
            const std::size_t q = k + offset;
            const double dvx = e.vx[k] - r.vx[q], dvy = e.vy[k] - r.vy[q], dom = e.omega[k] - r.omega[q];
            kd += 0.5 * r.mass[q] * (dvx * dvx + dvy * dvy) + 0.5 * r.inertia[q] * dom * dom;
            kr += 0.5 * r.mass[q] * (r.vx[q] * r.vx[q] + r.vy[q] * r.vy[q]) +
                  0.5 * r.inertia[q] * r.omega[q] * r.omega[q];
          }
      }
      else
      {
        const auto &v = c.fe->velocity(), &vr = rfe->velocity(), &m = c.fe->lumped_mass();
        for (const auto &[li, lr] : fe_pairs)
        {
          const double dv = v.local_element(li) - vr.local_element(lr);
          kd += 0.5 * m.local_element(li) * dv * dv * c.d;
          kr += 0.5 * m.local_element(li) * vr.local_element(lr) * vr.local_element(lr) * c.d;
        }
        if (dealii::Utilities::MPI::n_mpi_processes(c.comm) > 1)
          kd = dealii::Utilities::MPI::sum(kd, c.comm), kr = dealii::Utilities::MPI::sum(kr, c.comm);
      }
      ref_side = 2 * kr, diff = 2 * kd;
    };
    auto step_both = [&]()
    {
      c.hs->step();
      if (rdem)
        rdem->step();
      if (rfe)
        rfe->step();
    };
    // The packet's energy: the reference's total (kinetic + elastic) at the start,
    // all of it on the incident side. 2 x kinetic would do for a travelling wave
    // of the continuum only: the packet's velocities follow the continuum's
    // omega = c k, and near the lattice's zone edge (1 h at normal incidence is
    // the Y period of two DEM rows) its kinetic share at the start is not 1/2.
    double e_ref0 = -1;
    if (rdem)
      e_ref0 = rdem->kinetic_energy() + rdem->elastic_energy();
    else if (rfe)
    {
      const auto en = rfe->energy();
      e_ref0 = (en.kinetic + en.elastic) * c.d; // J/m -> J (thickness d)
    }
    // Energies on the incident side as Hann-weighted time averages of 2 x kinetic
    // over a window of 6 carrier periods (lambda / cw): for a linear field the
    // time average of the kinetic energy is half the total whatever the phase (the
    // instantaneous one swings at 2 omega, to 2x the mean for a standing pattern).
    // A swing at 2 omega' makes x = 12 omega' / omega cycles in the window, and
    // the Hann window leaves at most 1 / (pi x (x^2 - 1)) of it: 1.5e-3 at omega'
    // = omega / 2 (the lattice's dispersion at 1 h is less), 1.8e-4 at omega' =
    // omega. The window slides over the last n_w steps, from t1 on.
    const auto n_w = static_cast<std::size_t>(std::ceil(6 * lambda / (cw * c.dem.dt())));
    std::vector<double> hann(n_w), hist_ref(n_w), hist_diff(n_w); // ring buffers
    double wsum = 0;
    for (std::size_t i = 0; i < n_w; ++i)
    {
      const double s = std::sin(M_PI * (static_cast<double>(i) + 0.5) / static_cast<double>(n_w));
      hann[i] = s * s, wsum += hann[i];
    }
    std::size_t recorded = 0;
    auto record = [&]()
    {
      double r = 0, d = 0;
      reference_energies(r, d);
      hist_ref[recorded % n_w] = r, hist_diff[recorded % n_w] = d;
      ++recorded;
    };
    auto averaged = [&](const std::vector<double> &hist)
    {
      double a = 0; // the oldest entry first
      for (std::size_t i = 0; i < n_w; ++i)
        a += hann[i] * hist[(recorded + i) % n_w];
      return a / wsum;
    };
    const bool measure = rdem || rfe;
    const double t_rec = t1 - static_cast<double>(n_w) * c.dem.dt();
    while (c.dem.time < t1)
    {
      step_both();
      if (measure && c.dem.time >= t_rec)
        record();
    }
    res.reflected_split = angle_deg == 0.0 ? away_energy() / e0 : -1.0;
    res.reflected_total = side_energy() / e0;
    if (measure)
    {
      while (recorded < n_w)
        step_both(), record();
      // Short waves travel slower than cw (lattice and mesh dispersion): go on
      // until the reference has carried 99 % of the packet off the incident side
      // (in the window's average), and then until what comes back has settled
      // (the window's average grew by < 0.5 % over the last half window, or by <
      // 1e-7 of the packet), at most to 3 t1 (the far faces' echoes need longer:
      // the faces are 2.5 travel beyond the packet's path, an echo is back after
      // 5 travel / cw >= 5 t1; the figures are the window's, centred 3 periods
      // back). The band keeps sending energy back after the packet has passed: P
      // at 4 h and 29.7 deg through the plain method (1e9 1/s) read 6.9e-3 when the
      // reference had left, 1.04e-2 half a window later and settled at 1.12e-2
      // (2.2 t1).
      // Nothing is read before what the band and the absorbing layer send back can
      // have reached the measured side: the trailing edge of the packet's
      // reflection from the far end (DEM -> FE: the band's FE end, back through the
      // band and the layer; FE -> DEM: the layer's outer edge beyond the band, back
      // through both), at the Y speed of the slower wave type (an oblique P packet's
      // converted S; cos theta_S >= cos theta_P), the window's centre lagging half a
      // window. Without this floor a long layer read too early: the settle rule
      // below saw nothing growing yet and stopped (a 24 h layer: P at 4 h read
      // 9.1e-8 at 596 steps; session 11). The short waves are slower than cw
      // still: for them the settle rule is the backstop.
      const double layer_beyond = dem_to_fem ? 0.0 : absorbing_h;
      const double c_back =
          wave == WaveType::P && angle_deg > 0.0
              ? std::min(cw, std::sqrt(c.mat.shear_modulus() / c.mat.density))
              : cw;
      // (at most the cap of 3 t1 below, which the far faces' echoes keep clear of)
      const double t_back =
          std::min(3.0 * t1, t1 + (layer_h + 2 * layer_beyond + (y_b - y_a) + 2 * row) / (c_back * cs) +
                                 0.5 * static_cast<double>(n_w) * c.dem.dt());
      while (c.dem.time < t_back)
        step_both(), record();
      double ref_side = averaged(hist_ref);
      while (ref_side > 1e-2 * e_ref0 && c.dem.time < 3.0 * t1)
      {
        for (int i = 0; i < 10; ++i)
          step_both(), record();
        ref_side = averaged(hist_ref);
      }
      double diff = averaged(hist_diff);
      while (c.dem.time < 3.0 * t1)
      {
        for (std::size_t i = 0; i < n_w / 2; ++i)
          step_both(), record();
        const double before = diff;
        diff = averaged(hist_diff);
        if (diff - before <= 5e-3 * diff || diff - before <= 1e-7 * e_ref0)
          break;
      }
      ref_side = averaged(hist_ref);
      // What the band was sent: the packet less what the reference still holds on
      // the incident side. A packet near the zone edge is slow: part of it is
      // still on its way (1 h, normal incidence) and is neither incident nor
      // reflected. The reflected fraction is of the energy that arrived.
      const double e_inc = e_ref0 - ref_side;
      res.incident_fraction = e_inc / e_ref0;
      res.reflected_reference = e_inc > 1e-3 * e_ref0 ? diff / e_inc : -1.0;
      res.reference_left = ref_side / e_ref0;
    }
    res.steps = c.dem.step_count;
    return res;
  }
} // namespace coupling
