#include "coupling/coupled_slide.h"

#include "coupling/column.h" // for_each_fe_entry

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace coupling
{
  namespace
  {
    std::string num(double x)
    {
      std::ostringstream os;
      os.precision(6);
      os << x;
      return os.str();
    }
    using clock = std::chrono::steady_clock;
    double seconds(clock::time_point a, clock::time_point b)
    {
      return std::chrono::duration<double>(b - a).count();
    }
  } // namespace

  CoupledSlide::CoupledSlide(const dem::Material &mat, const dem::DEMParameters &dem_prm,
                             const dem::SlideSceneParameters &sp,
                             const dem::SlideRunParameters &rp, const CoupledSlideParameters &cp, MPI_Comm comm)
      : cp_(cp)
  {
    const double d = dem_prm.element_size;
    if (!(cp.dem_layer >= 0))
      throw std::invalid_argument("Coupling/DEM layer thickness must be >= 0 m");
    if (cp.overlap_cells < 1)
      throw std::invalid_argument("Coupling/Overlap cells must be >= 1");
    // the absorbing layer damps the DEM beyond the band: it must stay inside the
    // DEM layer (below the surface's valleys), or it would damp the contact zone
    if (cp.handshake.absorbing_layer(d) > 0.0 && cp.handshake.absorbing_layer(d) >= cp.dem_layer)
      throw std::invalid_argument(
          "Coupling/Fine damping layer = " + num(cp.handshake.fine_damping_layer) + " h (" + num(cp.handshake.absorbing_layer(d)) +
          " m, h = DEM/Element size x sqrt(3)) must be thinner than Coupling/DEM layer thickness = " +
          num(cp.dem_layer) + " m: lower it (0 = none) or raise the layer");
    if (!(cp.growth_ratio >= 1.0))
      throw std::invalid_argument("Coupling/FE growth ratio must be >= 1");
    if (!(cp.max_cell >= 2 * d))
      throw std::invalid_argument("Coupling/FE max cell size = " + num(cp.max_cell) +
                                  " m is invalid: it must be >= 2 DEM/Element size = " +
                                  num(2 * d) + " m");
    const dem::SlideGeometry geo = dem::slide_geometry(d, sp);
    if (geo.nx % 2 != 0)
      throw std::invalid_argument(
          "Scene/Length: the coupled model needs an even number of elements along X (FE cells "
          "are 2 elements wide); Scene/Length / DEM/Element size rounds to " +
          std::to_string(geo.nx));
    const double row = geo.row;
    const long nb = 2 * static_cast<long>(cp.overlap_cells); // DEM rows in a band
    const long pad_rows = 2;
    // bands on DEM rows: the lower band's DEM end at or below y0 - layer, the
    // upper's at or above y0 + c + layer
    const long jb = static_cast<long>(std::floor((geo.y0 - cp.dem_layer) / row + 1e-9));
    const long jt = static_cast<long>(std::ceil((geo.y0 + geo.c + cp.dem_layer) / row - 1e-9));
    const long ny = static_cast<long>(geo.ny);
    if (jb - nb - pad_rows < 1 || jt + nb + pad_rows > ny - 2)
    {
      std::ostringstream os;
      os << "Coupling/DEM layer thickness = " << cp.dem_layer << " m with Coupling/Overlap cells = "
         << cp.overlap_cells << " and Scene/Asperity height = " << sp.rmax
         << " m does not fit Scene/Height = " << sp.height
         << " m: each block needs the layer, a band of " << nb << " rows (" << nb * row
         << " m), " << pad_rows << " pad rows and at least one FE row below (above) them; "
         << "the surfaces leave " << geo.y0 << " m under the lower one";
      throw std::invalid_argument(os.str());
    }
    lower.y_dem = static_cast<double>(jb) * row;
    lower.y_fe = static_cast<double>(jb - nb) * row;
    upper.y_dem = static_cast<double>(jt) * row;
    upper.y_fe = static_cast<double>(jt + nb) * row;
    lower.w = std::make_unique<OverlapWeights>(lower.y_fe, lower.y_dem, cp.shape);
    upper.w = std::make_unique<OverlapWeights>(upper.y_fe, upper.y_dem, cp.shape);

    dem::SlideCut cut;
    cut.lower = lower.y_fe - (pad_rows + 0.5) * row;
    cut.upper = upper.y_fe + (pad_rows + 0.5) * row;
    cut.prepare = [&](dem::System &s, dem::SlideScene &sc)
    {
      // the overlap must be elastic and carry no contact (DESIGN.md 6)
      apply_dem_weights(s, *lower.w, row, &lower.pads);
      apply_dem_weights(s, *upper.w, row, &upper.pads);
      dem::BoundaryGroup gl, gu; // kinematic: the Handshakes move them with the FE
      gl.name = "pads (lower)", gl.members = lower.pads;
      gu.name = "pads (upper)", gu.members = upper.pads;
      lower.pad_group = sc.base = s.add_group(gl);
      upper.pad_group = sc.platen = s.add_group(gu);
    };
    run_ = std::make_unique<dem::SlideRun>(mat, dem_prm, sp, rp, &cut);
    run_->reach_plastic_strain = cp.plastic_strain;
    dem::System &s = run_->sys;

    // the FE blocks: same material extent as the pure-DEM blocks (half a row
    // beyond the outermost rows); the band's rows at the fine face
    fem::FEMParameters fp;
    fp.plane_state = dem_prm.plane_state;
    fp.time_step = s.dt();
    fp.bbar = cp.bbar;
    fp.mass_damping = dem_prm.mass_damping; // the same alpha as the DEM's
    // the DEM's pair damping (a fraction of critical at the lattice scale) as
    // stiffness-proportional FE damping of the same fraction at the band's cell
    // scale: beta = zeta h / c_p with h = d sqrt(3) (w_max ~ 2 c_p / h)
    if (dem_prm.damping_ratio > 0)
    {
      const double E = mat.youngs_modulus, nu = mat.poisson_ratio;
      const double M = dem_prm.plane_state == dem::PlaneState::plane_strain
                           ? E * (1 - nu) / ((1 + nu) * (1 - 2 * nu))
                           : E / (1 - nu * nu);
      fp.stiffness_damping = dem_prm.damping_ratio * 2 * row / std::sqrt(M / mat.density);
    }
    fem::MeshParameters mp;
    mp.length = geo.length;
    mp.face_size = 2 * d;
    mp.face_height = 2 * row;
    mp.uniform_rows = cp.overlap_cells;
    mp.growth_ratio = cp.growth_ratio;
    mp.max_size = cp.max_cell;
    mp.periodic = true;
    fem::MeshParameters ml = mp, mu = mp;
    ml.y0 = -0.5 * row;
    ml.height = lower.y_dem - ml.y0;
    ml.fine_face = fem::FineFace::top;
    mu.y0 = upper.y_dem;
    mu.height = geo.h_total + 0.5 * row - mu.y0;
    mu.fine_face = fem::FineFace::bottom;
    lower.fe = std::make_unique<fem::Block>(comm, mat, fp, ml);
    upper.fe = std::make_unique<fem::Block>(comm, mat, fp, mu);
    // the same ramps as the pure-DEM base and platen
    dem::BoundaryGroup base_ramp, press_ramp;
    base_ramp.ramp_start = sp.pressure_ramp, base_ramp.ramp_time = sp.speed_ramp;
    press_ramp.ramp_time = sp.pressure_ramp;
    const double v = rp.press_hold > 0 ? 0.0 : sp.speed, p = sp.pressure;
    lower.fe->prescribe_velocity(fem::Block::bottom, 0,
                                 [=](double t) { return v * base_ramp.ramp(t); });
    lower.fe->prescribe_velocity(fem::Block::bottom, 1, [](double) { return 0.0; });
    upper.fe->prescribe_velocity(fem::Block::top, 0, [](double) { return 0.0; });
    upper.fe->apply_pressure(fem::Block::top, [=](double t) { return p * press_ramp.ramp(t); });
    for (Body *b : {&lower, &upper})
    {
      const OverlapWeights ww = *b->w;
      b->fe->set_weight([ww](const dealii::Point<2> &x) { return ww.fe_weight(x[1]); });
      b->fe->initialize();
      b->hs = std::make_unique<Handshake>(*b->fe, s, *b->w, static_cast<int>(b->pad_group));
      b->hs->set_options(cp.handshake);
    }
    // the FE entries the observers read: the base's x, the top's y, each at its
    // leftmost node (the choice does not depend on the partition); the rank
    // that owns it keeps its local entry, the others -1
    auto entry_at = [&](const fem::Block &blk, unsigned int comp, double y, const char *what)
    {
      int found = -1;
      double x_found = std::numeric_limits<double>::infinity();
      for_each_fe_entry(blk,
                        [&](unsigned int li, unsigned int c, const dealii::Point<2> &x)
                        {
                          if (c == comp && std::abs(x[1] - y) < 1e-3 * row && x[0] < x_found)
                            found = static_cast<int>(li), x_found = x[0];
                        });
      const double x_min = dealii::Utilities::MPI::min(x_found, blk.communicator());
      if (!(x_min < std::numeric_limits<double>::infinity()))
        throw std::logic_error(std::string("CoupledSlide: no FE node on ") + what);
      return x_found == x_min ? found : -1;
    };
    base_entry_ = entry_at(*lower.fe, 0, ml.y0, "the lower block's bottom");
    top_entry_ = entry_at(*upper.fe, 1, mu.y0 + mu.height, "the upper block's top");
    run_->coupling = this;
  }

  void CoupledSlide::step()
  {
    const auto t0 = clock::now();
    lower.hs->kick_pad_reactions();
    upper.hs->kick_pad_reactions();
    lower.fe->step();
    upper.fe->step();
    const auto t1 = clock::now();
    lower.hs->move_pads();
    upper.hs->move_pads();
    const auto t2 = clock::now();
    run_->sys.step();
    const auto t3 = clock::now();
    max_violation = std::max(max_violation, lower.hs->correct_velocities());
    max_violation = std::max(max_violation, upper.hs->correct_velocities());
    const auto t4 = clock::now();
    time_fe += seconds(t0, t1);
    time_coupling += seconds(t1, t2) + seconds(t3, t4);
    time_dem += seconds(t2, t3);
  }

  namespace
  {
    /// The value of one FE entry, read on the rank that owns it (entry >= 0
    /// there, -1 elsewhere) and the same on every rank (collective).
    double owned_value(const fem::Block &b, int entry)
    {
      const double v = entry >= 0 ? b.displacement().local_element(static_cast<unsigned int>(entry)) : 0.0;
      return dealii::Utilities::MPI::n_mpi_processes(b.communicator()) > 1
                 ? dealii::Utilities::MPI::sum(v, b.communicator())
                 : v;
    }
  } // namespace

  double CoupledSlide::base_displacement() const { return owned_value(*lower.fe, base_entry_); }

  std::string CoupledSlide::near_overlap(std::size_t k) const
  {
    const double y = run_->sys.e.y[k], row = run_->sys.prm.element_size * std::sqrt(3.0) / 2.0;
    for (const Body *b : {&lower, &upper})
    {
      const double lo = std::min(b->y_fe, b->y_dem) - 3 * row,
                   hi = std::max(b->y_fe, b->y_dem) + 2 * row;
      if (y >= lo && y <= hi)
      {
        std::ostringstream os;
        os.precision(3);
        os << "y = " << y * 1e6 << " um, in the " << (b == &lower ? "lower" : "upper")
           << " body's band [" << std::min(b->y_fe, b->y_dem) * 1e6 << ", "
           << std::max(b->y_fe, b->y_dem) * 1e6 << "] um or its pads; Coupling/Fine damping = "
           << cp_.handshake.fine_damping << " 1/s";
        return os.str();
      }
    }
    return "";
  }

  double CoupledSlide::top_approach() const
  {
    return -owned_value(*upper.fe, top_entry_);
  }

  void CoupledSlide::platen_forces(double &fn, double &ft) const
  {
    // the force of the block on its top nodes (minus their internal forces), per
    // unit thickness; the DEM's forces are for the thickness d
    const double t = run_->sys.prm.element_size;
    fn = -upper.fe->boundary_force(fem::Block::top, 1) * t;
    ft = -upper.fe->boundary_force(fem::Block::top, 0) * t;
  }

  void CoupledSlide::add_energies(dem::EnergyReport &r) const
  {
    const double t = run_->sys.prm.element_size;
    for (const Body *b : {&lower, &upper})
    {
      const fem::Energy e = b->fe->energy();
      r.kinetic += e.kinetic * t;
      r.elastic += e.elastic * t;
      r.plastic += e.plastic * t;
      r.damping += e.damping * t + b->hs->damping_work();
      r.external += e.external * t + b->hs->pad_work();
    }
  }

  double CoupledSlide::residual() const
  {
    return std::max(lower.hs->residual(), upper.hs->residual());
  }

  std::size_t CoupledSlide::fe_cells() const
  {
    return static_cast<std::size_t>(lower.fe->n_cells() + upper.fe->n_cells());
  }

  double CoupledSlide::Margins::min() const { return std::min({plastic, welding, fracture}); }

  CoupledSlide::Margins CoupledSlide::margins(bool lower_body) const
  {
    const double inf = std::numeric_limits<double>::infinity();
    const dem::DamageReach &r = lower_body ? run_->reach_lower : run_->reach_upper;
    const double yb = lower_body ? lower.y_dem : upper.y_dem;
    // from the outer edge of the absorbing layer, if there is one (its DEM is
    // damped: Handshake::fine_damping_layer)
    const double layer = cp_.handshake.absorbing_layer(run_->sys.prm.element_size);
    auto m = [&](double y)
    {
      if (std::abs(y) > 1e299)
        return inf;
      return (lower_body ? y - yb : yb - y) - layer;
    };
    return Margins{m(r.plastic), m(r.welding), m(r.fracture)};
  }

  bool CoupledSlide::layer_too_thin() const
  {
    const double lim = cp_.safe_distance * run_->sys.prm.element_size;
    return margins(true).min() < lim || margins(false).min() < lim;
  }

  std::string CoupledSlide::thin_layer_message() const
  {
    if (!layer_too_thin())
      return "";
    const double d = run_->sys.prm.element_size;
    std::ostringstream os;
    os.precision(3);
    os << "WARNING: the DEM layer is too thin for this scene: ";
    const char *sep = "";
    for (bool lo : {true, false})
    {
      const Margins m = margins(lo);
      const char *body = lo ? "lower" : "upper";
      auto item = [&](double v, const char *what)
      {
        if (v < cp_.safe_distance * d)
        {
          os << sep << what << " within " << v / d << " d of the " << body << " overlap band"
             << (cp_.handshake.absorbing_layer(d) > 0.0 ? "'s absorbing layer" : "");
          sep = "; ";
        }
      };
      item(m.plastic, "plastic work");
      item(m.welding, "welding");
      item(m.fracture, "fracture");
    }
    os << " (Coupling/Safe distance = " << cp_.safe_distance
       << " d). The overlap is elastic and carries no contacts, so what happens there is not "
          "modelled: raise Coupling/DEM layer thickness (now "
       << cp_.dem_layer * 1e6 << " um).";
    return os.str();
  }

  void CoupledSlide::save(dem::CheckpointWriter &w) const
  {
    run_->save(w);
    w.section("coupling::CoupledSlide");
    for (const Body *b : {&lower, &upper})
    {
      b->fe->save(w);
      b->hs->save(w);
    }
    w(max_violation), w(time_fe), w(time_dem), w(time_coupling);
  }

  void CoupledSlide::load(dem::CheckpointReader &r)
  {
    run_->load(r);
    r.section("coupling::CoupledSlide");
    for (Body *b : {&lower, &upper})
    {
      b->fe->load(r);
      b->hs->load(r);
    }
    r(max_violation), r(time_fe), r(time_dem), r(time_coupling);
  }
} // namespace coupling
