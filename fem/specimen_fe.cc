#include "fem/specimen_fe.h"

#include "dem/io_util.h"
#include "dem/json.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace fem
{
  namespace
  {
    double cell_size_of(const FESpecimenParameters &fs, const dem::DEMParameters &dem)
    {
      return fs.cell_size > 0 ? fs.cell_size : 2.0 * dem.element_size;
    }
  } // namespace

  dem::SpecimenResult
  run_fe_specimen(MPI_Comm comm, const dem::Material &mat, const dem::DEMParameters &dem,
                  const FEMParameters &fp, const FESpecimenParameters &fs,
                  const dem::SpecimenParameters &sp,
                  const std::function<void(double, const dem::SpecimenRow &)> &progress,
                  double *max_abs_szz)
  {
    if (sp.to_failure)
      throw std::invalid_argument("Specimen/Load = tension to failure needs Model = DEM "
                                  "(the FE bulk has no fracture)");
    const auto t0 = std::chrono::steady_clock::now();
    const double d = dem.element_size;
    const double width = sp.width_elements * d;
    const double height = sp.height_rows * d * std::sqrt(3.0) / 2.0;
    MeshParameters mp;
    mp.length = width, mp.height = height, mp.y0 = 0;
    mp.face_size = cell_size_of(fs, dem);
    mp.growth_ratio = fs.growth_ratio;
    mp.max_size = fs.max_size > 0 ? fs.max_size : 4 * mp.face_size;
    mp.fine_face = fs.growth_ratio > 1 ? FineFace::bottom : FineFace::none;
    mp.periodic = false;
    if (mp.face_size > 0.25 * std::min(width, height))
      throw std::invalid_argument("FEM/Cell size: at least 4 cells across the specimen are "
                                  "needed (cell size <= " +
                                  std::to_string(0.25 * std::min(width, height)) + " m)");
    FEMParameters f = fp;
    // stiffness damping at damping_ratio of the lowest axial mode (fixed-fixed
    // bar, w1 = pi c0 / H): beta = 2 zeta / w1. Not mass damping: that drags the
    // stretching motion itself (3 % of the axial stress here; fem/parameters.h).
    const double c0 = std::sqrt(mat.youngs_modulus / mat.density);
    f.stiffness_damping = 2.0 * fs.damping_ratio / (M_PI * c0 / height);
    Block block(comm, mat, f, mp);

    const double sign = sp.mode == dem::LoadMode::tension ? 1.0 : -1.0;
    const double v_top = sign * sp.strain_rate * height;
    const double ramp = sp.ramp_time;
    auto rampf = [ramp](double t)
    { return ramp <= 0 || t >= ramp ? 1.0 : 0.5 * (1.0 - std::cos(M_PI * t / ramp)); };
    block.prescribe_velocity(Block::bottom, 1, [](double) { return 0.0; });
    block.prescribe_velocity(Block::top, 1, [=](double t) { return v_top * rampf(t); });
    block.initialize();

    const double t_end = sp.final_strain * height / std::abs(v_top) + 0.5 * ramp;
    const auto nsteps = static_cast<std::size_t>(std::ceil(t_end / block.time_step()));
    const std::size_t every = std::max<std::size_t>(1, nsteps / sp.output_points);
    auto interior = [=](const Point<2> &p)
    {
      return p[0] >= 0.25 * width && p[0] <= 0.75 * width && p[1] >= 0.25 * height &&
             p[1] <= 0.75 * height;
    };
    auto mid_row = [=](const Point<2> &p)
    { return std::abs(p[1] - 0.5 * height) <= 0.5 * mp.max_size + 1e-12; };

    dem::SpecimenResult res;
    if (max_abs_szz)
      *max_abs_szz = 0;
    auto record = [&]()
    {
      const Averages a = block.average(interior);
      dem::SpecimenRow r{};
      r.time = block.time();
      r.strain = sign * a.eyy;
      r.lateral_strain = sign * a.exx;
      r.stress = sign * a.syy;
      r.szz = sign * a.szz;
      r.lateral_stress = sign * a.sxx;
      r.seq = a.seq;
      r.eps_p = a.alpha;
      const double force = block.boundary_force(Block::top, 1); // per unit thickness
      const Averages m = block.average(mid_row);
      r.section_nominal = sign * force / width;
      double thick = 1.0;
      if (fp.plane_state == dem::PlaneState::plane_stress)
      {
        // eps_zz = eps_p,zz + elastic part: from incompressible flow, -(exx+eyy)_p
        const double ezz_el = -mat.poisson_ratio / mat.youngs_modulus * (m.sxx + m.syy);
        const double ep_in = (m.exx + m.eyy) - (1 - 2 * mat.poisson_ratio) /
                                                   mat.youngs_modulus * (m.sxx + m.syy);
        thick = 1.0 + ezz_el - ep_in;
      }
      r.section_true = sign * force / (width * (1.0 + m.exx) * thick);
      {
        // the top face's displacement: the integral of v_top x ramp
        const double t = block.time();
        const double disp = t < ramp ? v_top * (0.5 * t - 0.5 * ramp / M_PI * std::sin(M_PI * t / ramp))
                                     : v_top * (t - 0.5 * ramp);
        r.platen_strain = sign * disp / height;
      }
      if (max_abs_szz)
        *max_abs_szz = std::max(*max_abs_szz, block.max_abs_szz());
      const Energy e = block.energy();
      r.energy.kinetic = e.kinetic * d, r.energy.elastic = e.elastic * d;
      r.energy.plastic = e.plastic * d, r.energy.damping = e.damping * d;
      r.energy.external = e.external * d;
      res.rows.push_back(r);
      if (progress)
        progress(static_cast<double>(block.steps()) / static_cast<double>(nsteps), r);
    };
    record();
    if (!fs.snapshot_directory.empty())
    {
      // the run is set up (a bad time step has been refused): now the directory
      if (Utilities::MPI::this_mpi_process(comm) == 0)
        dem::make_directories(fs.snapshot_directory);
      MPI_Barrier(comm);
      block.write_output(fs.snapshot_directory, 0);
    }
    for (std::size_t n = 1; n <= nsteps; ++n)
    {
      block.step();
      if (n % every == 0 || n == nsteps)
        record();
    }
    if (!fs.snapshot_directory.empty())
      block.write_output(fs.snapshot_directory, 1);
    auto &sm = res.summary;
    dem::fit_specimen(res.rows, mat, fp.plane_state, sm);
    sm.elements = block.n_cells();
    sm.pairs = 0;
    sm.steps = block.steps();
    sm.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sm.element_steps_per_s = sm.wall_s > 0 ? sm.elements * sm.steps / sm.wall_s : 0;
    sm.time_step = block.time_step();
    sm.stability_bound = block.stable_time_step();
    return res;
  }

  std::string fe_specimen_summary_json(const dem::SpecimenSummary &s, const dem::Material &mat,
                                       const dem::DEMParameters &dem, const FEMParameters &fp,
                                       const FESpecimenParameters &fs,
                                       const dem::SpecimenParameters &sp, double cell_size)
  {
    dem::DEMParameters d = dem;
    d.plane_state = fp.plane_state;
    std::string j = dem::specimen_summary_json(s, mat, d, sp);
    const std::string key = "\"model\": \"DEM\"";
    const auto at = j.find(key);
    if (at != std::string::npos)
      j.replace(at, key.size(), "\"model\": \"FEM\"");
    dem::JsonObject extra;
    extra.num("fe_cell_size_m", cell_size)
        .num("fe_growth_ratio", fs.growth_ratio)
        .num("fe_damping_ratio", fs.damping_ratio)
        .flag("fe_bbar", fp.bbar && fp.plane_state == dem::PlaneState::plane_strain)
        .text("fe_strain_measure", "small strain");
    std::string e = extra.str(); // "{\n  ...\n}\n"
    e = e.substr(2, e.size() - 4); // the key lines
    j.insert(2, e + ",\n");
    return j;
  }
} // namespace fem
