// coupled_slide: the sliding scene of the paper's Fig. 1 (DESIGN.md 4). Model =
// coupled (default): DEM near-surface layers with contacts, cold welding and
// dissipative fracture on deal.II FE bulk blocks, joined through overlap bands
// (coupling/coupled_slide.h, DESIGN.md 6). Model = pure DEM: both blocks are
// discrete elements down to the base and platen rows. Writes OUTPUT_DIR/timeseries.csv,
// fragments.csv, snapshot_NNNN.h5 + snapshots.xdmf (ParaView), summary.json and PNG
// pictures (scripts/slide_pictures.py).
//
//   coupled_slide [--pilot | --restart] [--print-parameters[=prm|json]] [--set "Sub/Name=value"]... FILE.prm
//   --pilot: a short pure-DEM run (Run/Pilot fraction of the slide) into
//   OUTPUT_DIR/pilot that prints the recommended DEM layer and the full run's cost
//   --restart: continue from OUTPUT_DIR/checkpoint.bin (Output/Checkpoint
//   interval, Run/Wall time limit) bit for bit; the parameters must be those of
//   the run that wrote it, but Output/*, Run/Sliding distance (a longer one
//   continues the run further), Run/Max steps and Run/Wall time limit.
//   Exit codes: 0 done, 1 error, 2 usage error, 3 stopped at Run/Wall time limit
//   or by SIGTERM / SIGINT (at the next output row; a second signal stops at
//   once) with a checkpoint (run again with --restart).
#include "apps/common/cli.h"
#include "apps/common/handshake_parameters.h"
#include "apps/common/parameters_io.h"
#include "apps/common/slide_parameters.h"
#include "coupling/coupled_slide.h"
#include "dem/checkpoint.h"
#include "dem/io_util.h"
#include "dem/json.h"
#include "dem/slide.h"
#include "io/snapshot.h"

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <iostream>
#include <memory>
#include <sstream>
#include <type_traits>

#include <unistd.h>

namespace
{
  /// The parameters a restart must share with the run that wrote the checkpoint,
  /// one "Sub/Name = value" a line, sorted: all but Output/*, Run/Sliding
  /// distance, Run/Max steps, Run/Wall time limit and Run/Pilot fraction.
  std::string restart_settings(const dealii::ParameterHandler &prm)
  {
    std::ostringstream os;
    prm.print_parameters(os, dealii::ParameterHandler::ShortPRM);
    std::istringstream is(os.str());
    std::vector<std::string> path, lines;
    std::string line;
    auto trim = [](std::string s)
    {
      const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
      return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
    };
    while (std::getline(is, line))
    {
      line = trim(line);
      if (line.rfind("subsection ", 0) == 0)
        path.push_back(trim(line.substr(11)));
      else if (line == "end" && !path.empty())
        path.pop_back();
      else if (line.rfind("set ", 0) == 0)
      {
        const auto eq = line.find('=');
        if (eq == std::string::npos)
          continue;
        std::string full;
        for (const auto &s : path)
          full += s + "/";
        full += trim(line.substr(4, eq - 4));
        if (full.rfind("Output/", 0) == 0 || full == "Run/Sliding distance" ||
            full == "Run/Max steps" || full == "Run/Wall time limit" || full == "Run/Pilot fraction")
          continue;
        lines.push_back(full + " = " + trim(line.substr(eq + 1)));
      }
    }
    std::sort(lines.begin(), lines.end());
    std::string out;
    for (const auto &l : lines)
      out += l + "\n";
    return out;
  }

  /// The first line where two settings texts differ, for the error message.
  std::string first_difference(const std::string &saved, const std::string &now)
  {
    std::istringstream a(saved), b(now);
    std::string la, lb;
    while (true)
    {
      const bool ga = static_cast<bool>(std::getline(a, la)), gb = static_cast<bool>(std::getline(b, lb));
      if (!ga && !gb)
        return "";
      if (!ga || !gb || la != lb)
        return "the checkpoint has '" + (ga ? la : std::string("(nothing)")) + "', this run '" +
               (gb ? lb : std::string("(nothing)")) + "'";
    }
  }

  constexpr const char *checkpoint_magic = "coupled_slide checkpoint 1";

  /// SIGTERM (a batch queue's warning) or SIGINT: stop at the next output row with
  /// a checkpoint, as at Run/Wall time limit; a second one stops at once.
  volatile std::sig_atomic_t stop_signal = 0;
  extern "C" void on_stop_signal(int s)
  {
    if (stop_signal)
    {
      std::signal(s, SIG_DFL);
      std::raise(s);
      return;
    }
    stop_signal = s;
    const char msg[] = "\n  signal received: stopping at the next output row with a checkpoint "
                       "(again to stop at once)\n";
    [[maybe_unused]] const auto w = write(2, msg, sizeof msg - 1);
  }

  /// A duration for the progress line: "42.0 s", "12.5 min", "27.3 h".
  std::string duration_text(double s)
  {
    char buf[32];
    if (s < 120)
      std::snprintf(buf, sizeof buf, "%.1f s", s);
    else if (s < 7200)
      std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
    else
      std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
    return buf;
  }
  std::string timeseries_header()
  {
    return "time_s,sliding_distance_m,normal_force_N,tangential_force_N,cof,"
           "normal_force_interval_N,tangential_force_interval_N,cof_interval,cof_window_mean,"
           "fragments,load_carrying,rolling,wedges,transfer,mean_fragment_elements,"
           "lower_in_upper,upper_in_lower,linked_pairs,welding_pairs,breaking_pairs,"
           "unlinked_pairs,touching_pairs,welded_area_m2,broken_area_m2,kinetic_J,elastic_J,"
           "plastic_J,damping_J,fracture_J,friction_J,welding_J,remeasure_J,external_work_J,"
           "energy_balance_J,max_speed_m_per_s,approach_m\n";
  }

  std::string timeseries_row(const dem::SlideRow &r)
  {
    std::ostringstream os;
    os.precision(10);
    const auto &e = r.energy;
    os << r.time << ',' << r.distance << ',' << r.fn << ',' << r.ft << ',' << r.cof << ','
       << r.fn_interval << ',' << r.ft_interval << ',' << r.cof_interval << ',' << r.cof_mean
       << ',' << r.fragments << ',' << r.load_carrying << ',' << r.rolling << ','
       << r.wedges << ',' << r.transfer << ',' << r.mean_fragment_elements << ','
       << r.lower_in_upper << ',' << r.upper_in_lower << ',' << r.pairs.linked << ','
       << r.pairs.welding << ',' << r.pairs.breaking << ',' << r.pairs.unlinked << ','
       << r.pairs.touching << ',' << r.welded_area << ',' << r.broken_area << ',' << e.kinetic
       << ',' << e.elastic << ',' << e.plastic << ',' << e.damping << ',' << e.fracture << ','
       << e.friction << ',' << e.welding << ',' << e.remeasure << ',' << e.external << ','
       << e.balance() << ',' << r.max_speed << ',' << r.approach << '\n';
    return os.str();
  }

  std::string fragments_header()
  {
    return "output,sliding_distance_m,fragment,class,elements,from_lower,from_upper,area_m2,"
           "equivalent_diameter_m,aspect_ratio,omega_rad_per_s,cx_m,cy_m,vx_m_per_s,vy_m_per_s,"
           "bonds_lower,bonds_upper,contacts_lower,contacts_upper,load_carrying\n";
  }

  void fragment_rows(std::ostringstream &os, std::size_t out, double dist,
                     const dem::BodyAnalysis &a)
  {
    os.precision(8);
    for (std::size_t k = 0; k < a.fragments.size(); ++k)
    {
      const auto &f = a.fragments[k];
      os << out << ',' << dist << ',' << k << ',' << dem::fragment_class_name(f.cls) << ','
         << f.elements << ',' << f.from_lower << ',' << f.from_upper << ',' << f.area << ','
         << f.d_eq << ',' << f.aspect << ',' << f.omega << ',' << f.cx << ',' << f.cy << ','
         << f.vx << ',' << f.vy << ',' << f.bonds_lower << ',' << f.bonds_upper << ','
         << f.contacts_lower << ',' << f.contacts_upper << ',' << (f.load_carrying ? 1 : 0)
         << '\n';
    }
  }

  /// The picture script: $FDC_SCRIPTS/slide_pictures.py, else the source tree's.
  std::string pictures_script()
  {
    const char *env = std::getenv("FDC_SCRIPTS");
    if (env)
      return std::string(env) + "/slide_pictures.py";
    return std::string(FDC_SOURCE_DIR) + "/scripts/slide_pictures.py";
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto declare = [](dealii::ParameterHandler &prm)
  {
    app::declare_material(prm);
    app::declare_dem(prm);
    app::declare_interaction(prm);
    app::declare_slide(prm);
    app::declare_output(prm);
  };
  const std::string script = pictures_script();
  bool pilot = false, restart = false;
  auto run = [&](dealii::ParameterHandler &prm) -> int
  {
    // everything is parsed and checked before anything is written
    const dem::Material mat = app::parse_material(prm);
    dem::DEMParameters dem_prm = app::parse_dem(prm);
    app::parse_interaction(prm, dem_prm);
    app::SlideParameters sp = app::parse_slide(prm);
    app::OutputParameters out = app::parse_output(prm);
    const app::SlideParameters full = sp; // the scene the pilot predicts for
    if (pilot && restart)
      throw std::invalid_argument("--pilot and --restart do not go together");
    if (pilot)
    {
      // a short pure-DEM run of the scene: how deep does damage go, what will the
      // full run cost (issue 7's smallest model)
      sp.model = "pure DEM";
      sp.run.sliding_distance = full.run.sliding_distance * sp.pilot_fraction;
      sp.out.output_interval = std::min(sp.out.output_interval, sp.run.sliding_distance / 20);
      sp.run.output_interval = sp.out.output_interval;
      sp.out.snapshots = {0.0, sp.run.sliding_distance};
      out.directory += "/pilot";
    }
    if (!pilot) // from here a signal stops the run at its next output row (the loop)
    {
      std::signal(SIGTERM, on_stop_signal);
      std::signal(SIGINT, on_stop_signal);
    }
    const bool coupled = sp.model == "coupled";
    const bool pe = dem_prm.plane_state == dem::PlaneState::plane_strain;
    // MPI (mpirun -np N coupled_slide ...): the FE blocks are distributed over
    // the ranks, the DEM is replicated (every rank builds and steps the same
    // system, coupling/handshake.h). Rank 0 prints (app::run_app silences the
    // others' standard output) and writes the tables,
    // snapshots, summary and pictures; every rank writes its own checkpoint
    // (its FE part); decisions to stop are taken together.
    const MPI_Comm comm = MPI_COMM_WORLD;
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
    const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
    const bool root = rank == 0;
    auto write_file = [&](const std::string &path, const std::string &data)
    {
      if (root)
        dem::write_file_atomic(path, data);
    };
    // true on every rank if it is on any (collective)
    auto any_rank = [&](bool b)
    { return ranks > 1 ? dealii::Utilities::MPI::max(b ? 1 : 0, comm) != 0 : b; };

    dealii::TimerOutput timer(std::cout, dealii::TimerOutput::never,
                              dealii::TimerOutput::wall_times);
    std::unique_ptr<dem::SlideRun> holder;
    std::unique_ptr<coupling::CoupledSlide> cs;
    {
      dealii::TimerOutput::Scope t(timer, "scene");
      if (coupled)
        cs = std::make_unique<coupling::CoupledSlide>(mat, dem_prm, sp.scene, sp.run, sp.coupling);
      else
        holder = std::make_unique<dem::SlideRun>(mat, dem_prm, sp.scene, sp.run);
    }
    dem::SlideRun &run = cs ? cs->run() : *holder;
    run.reach_plastic_strain = sp.coupling.plastic_strain;
    const double dt = run.sys.dt();
    const double steps_needed = run.end_time() / dt;
    if (steps_needed > static_cast<double>(sp.max_steps))
    {
      std::ostringstream os;
      os << "Run/Sliding distance = " << sp.run.sliding_distance << " m needs "
         << static_cast<unsigned long>(steps_needed) << " time steps of " << dt
         << " s, more than Run/Max steps = " << sp.max_steps
         << ": shorten the slide or raise Run/Max steps";
      throw std::invalid_argument(os.str());
    }
    // the output directory must be writable before hours of work
    dem::make_directories(out.directory);
    {
      const std::string probe = out.directory + "/.write_test" + (root ? "" : "." + std::to_string(rank));
      dem::write_file_atomic(probe, "");
      std::remove(probe.c_str());
    }

    const auto &sc = run.scene;
    std::printf("coupled_slide: Model = %s, %s, %.4g x %.4g um, d = %.3g um: %zu elements "
                "(%zu lower, %zu upper), %zu pairs\n",
                sp.model.c_str(), pe ? "plane strain" : "plane stress", sc.length * 1e6,
                sp.scene.height * 1e6, dem_prm.element_size * 1e6, run.sys.e.size(),
                sc.lower_elements, sc.upper_elements, run.sys.p.size());
    if (cs)
      std::printf("  coupled: DEM layers of %.3g um below / above the valleys, overlap bands "
                  "[%.4g, %.4g] and [%.4g, %.4g] um (%zu + %zu multiplier nodes), FE blocks of "
                  "%zu cells (%zu + %zu pads move with them)%s\n",
                  sp.coupling.dem_layer * 1e6, cs->lower.y_fe * 1e6, cs->lower.y_dem * 1e6,
                  cs->upper.y_dem * 1e6, cs->upper.y_fe * 1e6, cs->lower.hs->n_multipliers(),
                  cs->upper.hs->n_multipliers(), cs->fe_cells(), cs->lower.pads.size(),
                  cs->upper.pads.size(),
                  ranks > 1 ? (", on " + std::to_string(ranks) +
                               " MPI ranks (the FE distributed, the DEM on every rank)")
                                  .c_str()
                            : "");
    std::printf("  surfaces: Sm %.2f / %.2f um (requested %.2f), Rmax %.2f / %.2f um (requested "
                "%.2f), %zu / %zu asperities\n",
                sc.lower.sm * 1e6, sc.upper.sm * 1e6, sp.scene.sm * 1e6, sc.lower.rmax * 1e6,
                sc.upper.rmax * 1e6, sp.scene.rmax * 1e6, sc.lower.asperities,
                sc.upper.asperities);
    std::printf("  pressure %.4g MPa, speed %.3g m/s, slide %.4g um, dt %.3g s, %.0f steps, "
                "mu_contact %.3g, p0 %.4g MPa, W_weld %.4g MJ/m^3, W_fract %.4g MJ/m^3\n",
                sp.scene.pressure / 1e6, sp.scene.speed, sp.run.sliding_distance * 1e6, dt,
                steps_needed, dem_prm.interaction.friction, dem_prm.interaction.weld_p0 / 1e6,
                dem_prm.interaction.weld_w0 / 1e6, dem_prm.interaction.w_fract / 1e6);
    std::fflush(stdout);

    std::string ts = timeseries_header(), fr = fragments_header();
    auto write_tables = [&]()
    {
      write_file(out.directory + "/timeseries.csv", ts);
      write_file(out.directory + "/fragments.csv", fr);
    };
    std::vector<double> snaps = sp.out.snapshots;
    if (snaps.empty())
      snaps = {0.0, sp.run.sliding_distance};
    std::size_t next_snap = 0;
    std::vector<output::SnapshotData> written;
    std::vector<unsigned int> written_idx;
    std::vector<double> snap_distances;
    auto snapshot = [&](const dem::BodyAnalysis &a)
    {
      dealii::TimerOutput::Scope t(timer, "snapshots");
      output::SnapshotData d = output::collect(run.sys, a.components.label, run.distance());
      const auto idx = static_cast<unsigned int>(written.size());
      if (root)
        output::write_snapshot(out.directory, idx, d);
      // the XDMF index needs only sizes and times: keep light copies
      output::SnapshotData light;
      light.time = d.time;
      light.distance = d.distance;
      light.x.resize(d.x.size());
      written.push_back(std::move(light));
      written_idx.push_back(idx);
      snap_distances.push_back(run.distance());
      if (root)
        output::write_xdmf(out.directory, written, written_idx);
    };
    std::size_t out_index = 0;
    double wall_before = 0.0; // wall time of the runs this one continues, s

    // checkpoints (Output/Checkpoint interval, Run/Wall time limit, --restart):
    // the settings a restart must share, the app's own state (tables so far,
    // snapshots written, row counter, wall time), then the model's
    // (on N > 1 ranks each rank has its own file, and a restart needs N ranks)
    const std::string settings =
        restart_settings(prm) + (ranks > 1 ? "MPI ranks = " + std::to_string(ranks) + "\n" : "");
    const std::string ck_path =
        out.directory + "/checkpoint.bin" + (root ? "" : ".rank" + std::to_string(rank));
    auto app_state = [&](auto &ar)
    {
      ar.section("coupled_slide");
      ar(ts), ar(fr), ar(out_index), ar(snap_distances), ar(written_idx);
      std::vector<double> times, dists;
      std::vector<std::size_t> sizes;
      for (const auto &wd : written)
        times.push_back(wd.time), dists.push_back(wd.distance), sizes.push_back(wd.x.size());
      ar(times), ar(dists), ar(sizes);
      if constexpr (std::decay_t<decltype(ar)>::loading)
      {
        written.clear();
        for (std::size_t k = 0; k < times.size(); ++k)
        {
          output::SnapshotData light;
          light.time = times[k], light.distance = dists[k];
          light.x.resize(sizes[k]);
          written.push_back(std::move(light));
        }
      }
    };
    auto save_checkpoint = [&](double wall_now)
    {
      dealii::TimerOutput::Scope t(timer, "checkpoints");
      dem::CheckpointWriter w;
      w(std::string(checkpoint_magic)), w(settings);
      app_state(w);
      w(wall_now);
      if (cs)
        cs->save(w);
      else
        run.save(w);
      write_tables(); // the tables up to this row, as the checkpoint has them
      dem::write_file_atomic(ck_path, w.data());
      std::printf("  checkpoint at slide %.4g um, step %zu: %s (%.1f MB)\n", run.distance() * 1e6,
                  run.sys.step_count, ck_path.c_str(), static_cast<double>(w.data().size()) / 1e6);
      std::fflush(stdout);
    };
    bool resumed = false;
    if (restart)
    {
      dealii::TimerOutput::Scope t(timer, "checkpoints");
      std::ifstream f(ck_path, std::ios::binary);
      if (any_rank(!f))
        throw std::invalid_argument("--restart: no checkpoint " +
                                    (ranks > 1 ? out.directory + "/checkpoint.bin* (one per rank, " +
                                                     std::to_string(ranks) + " ranks)"
                                               : ck_path) +
                                    " (Output/Checkpoint interval or Run/Wall time limit "
                                    "write one; Output/Directory must be the run's)");
      const std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
      dem::CheckpointReader r(data, ck_path);
      std::string magic, saved;
      r(magic);
      if (magic != checkpoint_magic)
        throw std::invalid_argument("--restart: " + ck_path + " is not a checkpoint of this "
                                    "program version");
      r(saved);
      if (saved != settings)
        throw std::invalid_argument("--restart: " + ck_path + " was written with other "
                                    "parameters: " + first_difference(saved, settings) +
                                    " (only Output/*, Run/Sliding distance, Run/Max steps and "
                                    "Run/Wall time limit may change)");
      app_state(r);
      r(wall_before);
      if (cs)
        cs->load(r);
      else
        run.load(r);
      if (!r.at_end())
        throw std::runtime_error(ck_path + ": data after the end of the checkpoint");
      if (ranks > 1 && dealii::Utilities::MPI::min(run.sys.step_count, comm) !=
                           dealii::Utilities::MPI::max(run.sys.step_count, comm))
        throw std::runtime_error("--restart: the ranks' checkpoints (" + out.directory +
                                 "/checkpoint.bin*) are of different steps (a run stopped while "
                                 "writing them?)");
      if (run.rows.empty() || run.distance() > sp.run.sliding_distance + 0.5 * sp.out.output_interval)
        throw std::invalid_argument(
            "--restart: the checkpoint is at a slide of " + std::to_string(run.distance() * 1e6) +
            " um, beyond Run/Sliding distance = " + std::to_string(sp.run.sliding_distance * 1e6) +
            " um");
      // snapshots still to come (a longer slide has other defaults; if Output/Output
      // interval changed, one within a quarter interval of the checkpoint may be
      // skipped or repeated)
      while (next_snap < snaps.size() &&
             snaps[next_snap] < run.distance() + 0.25 * sp.out.output_interval)
        ++next_snap;
      std::printf("  restarted from %s: slide %.4g um, step %zu, %zu rows, %.1f s of wall time "
                  "before\n",
                  ck_path.c_str(), run.distance() * 1e6, run.sys.step_count, run.rows.size(),
                  wall_before);
      std::fflush(stdout);
      resumed = true;
    }
    // the first checkpoint distance not yet taken (a checkpoint is taken up to a
    // quarter output interval early)
    double next_checkpoint = sp.out.checkpoint_interval > 0 ? sp.out.checkpoint_interval : 1e300;
    auto pass_checkpoints = [&]()
    {
      while (next_checkpoint <= run.distance() + 0.25 * sp.out.output_interval)
        next_checkpoint += sp.out.checkpoint_interval;
    };
    if (resumed)
      pass_checkpoints();
    const auto t0 = std::chrono::steady_clock::now();
    double last_print = -10.0;
    std::string step_failure;
    std::size_t steps_at_print = run.sys.step_count;
    double wall_at_print = 0.0;
    while (true)
    {
      // a restart resumes after the row the checkpoint was taken at (observed,
      // written, checked): straight to the next steps
      if (!resumed)
      {
        {
          dealii::TimerOutput::Scope t(timer, "observers");
          run.observe();
          ts += timeseries_row(run.rows.back());
          std::ostringstream fo;
          fragment_rows(fo, out_index, run.distance(), run.last_analysis());
          fr += fo.str();
        }
        const bool at_end = run.done();
        while (next_snap < snaps.size() &&
               (run.distance() >= snaps[next_snap] - 0.25 * sp.out.output_interval || at_end))
        {
          snapshot(run.last_analysis());
          ++next_snap;
        }
      }
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const bool last = run.done();
      if (!resumed && (wall - last_print > 5.0 || last))
      {
        const double f = run.fraction();
        const double sps = (static_cast<double>(run.sys.step_count - steps_at_print)) /
                           std::max(1e-9, wall - wall_at_print);
        const auto &r = run.rows.back();
        std::printf("  %5.1f %%  slide %8.3f um  COF %6.3f (window %6.3f)  fragments %3zu "
                    "(load-carrying %zu)  welding %zu breaking %zu  v_max %.3g m/s  %7.0f steps/s  "
                    "ETA %s\n",
                    100.0 * f, run.distance() * 1e6, r.cof_interval, r.cof_mean, r.fragments,
                    r.load_carrying, r.pairs.welding, r.pairs.breaking, r.max_speed, sps,
                    duration_text(f > 0 ? (wall_before + wall) * (1.0 - f) / f : 0.0).c_str());
        std::fflush(stdout);
        last_print = wall, steps_at_print = run.sys.step_count, wall_at_print = wall;
      }
      // the instability detector (every output): keep what was good, say why
      const std::string bad = resumed ? std::string() : run.instability(step_failure);
      if (!bad.empty())
      {
        write_tables();
        dem::JsonObject j;
        j.text("model", sp.model)
            .flag("stable", false)
            .text("instability", bad)
            .num("sliding_distance_m", run.distance())
            .num("steps", static_cast<double>(run.sys.step_count))
            .num("time_step_s", dt)
            .num("stability_bound_s", run.sys.critical_time_step());
        write_file(out.directory + "/summary.json", j.str());
        throw std::runtime_error("coupled_slide: " + bad + ". The output up to the last row (" +
                                 out.directory +
                                 "/timeseries.csv, summary.json with \"stable\": false) is kept");
      }
      const bool over_time = sp.wall_time_limit > 0 && wall >= sp.wall_time_limit;
      const bool stop = !resumed && !last && !pilot && any_rank(over_time || stop_signal);
      if (!resumed && !pilot &&
          (run.distance() >= next_checkpoint - 0.25 * sp.out.output_interval ||
           (last && sp.out.checkpoint_interval > 0) || stop))
      {
        save_checkpoint(wall_before + wall); // once a row, also when it stops there
        pass_checkpoints();
      }
      if (stop)
      {
        char why[64];
        if (over_time)
          std::snprintf(why, sizeof why, "Run/Wall time limit = %g s", sp.wall_time_limit);
        else if (!stop_signal)
          std::snprintf(why, sizeof why, "a signal or the wall time limit on another MPI rank");
        else
          std::snprintf(why, sizeof why, "%s", stop_signal == SIGTERM ? "SIGTERM" : "SIGINT");
        std::printf("  stopped at %s: slide %.4g um of %.4g, step %zu; checkpoint %s, tables up "
                    "to this row. Continue with: coupled_slide --restart (the same parameters)\n",
                    why, run.distance() * 1e6, sp.run.sliding_distance * 1e6,
                    run.sys.step_count, ck_path.c_str());
        return 3;
      }
      resumed = false;
      if (last)
        break;
      {
        dealii::TimerOutput::Scope t(timer, coupled ? "steps (DEM + FE + coupling)" : "DEM steps");
        // a step that throws (an FE return that cannot converge under a growing
        // strain increment) is an instability too: the detector reports it
        try
        {
          run.step_to_next_output();
        }
        catch (const std::exception &ex)
        {
          step_failure = ex.what();
          // on one rank only (the FE return of its cells) the others would wait
          // for it in the next exchange: stop them all
          if (ranks > 1)
          {
            std::fprintf(stderr, "coupled_slide: error on MPI rank %u: %s\n", rank, ex.what());
            MPI_Abort(comm, 1);
          }
        }
      }
      ++out_index;
    }
    // the whole run's wall time (with the runs this one continues)
    const double wall =
        wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    {
      dealii::TimerOutput::Scope t(timer, "files");
      write_tables();
    }
    // summary: the stages of the COF curve (dem/stages.h) and the mean COF over
    // thirds of the slide, fragments at the end, energy balance
    const auto &rows = run.rows;
    dem::StageSplit stages;
    {
      std::vector<double> sd, cf;
      for (const auto &r : rows)
        sd.push_back(r.distance), cf.push_back(r.cof_interval);
      stages = dem::detect_stages(sd, cf, sp.out.stages);
    }
    double thirds[3] = {0, 0, 0};
    int nthird[3] = {0, 0, 0};
    for (const auto &r : rows)
      if (r.distance > 0)
      {
        const int k = std::min(2, static_cast<int>(3.0 * r.distance / sp.run.sliding_distance));
        thirds[k] += r.cof_interval, ++nthird[k];
      }
    const dem::BodyAnalysis &fin = run.last_analysis(); // the state at the last output
    std::size_t max_el = 0;
    double sum_el = 0, sum_d = 0;
    for (const auto &f : fin.fragments)
      max_el = std::max(max_el, f.elements), sum_el += static_cast<double>(f.elements),
      sum_d += f.d_eq;
    const dem::FragmentSizes sizes = dem::fragment_sizes(fin.fragments);
    const auto &lr = rows.back();
    const double balance_err =
        lr.energy.external != 0 ? std::abs(lr.energy.balance()) / std::abs(lr.energy.external) : 0;
    // what the damping took (all of it: pair and mass damping and, coupled, the FE's
    // and the handshake's band and absorbing layer): it bounds what an absorbing
    // layer's imperfection can change in the scene (the energy it sends back is a
    // fraction of what it takes; docs/coupling.md, "What the absorbing layer changes
    // in the scene")
    const double damping_share =
        lr.energy.external != 0 ? std::abs(lr.energy.damping) / std::abs(lr.energy.external) : 0;
    dem::JsonObject j;
    j.text("model", sp.model)
        .flag("stable", true)
        .text("plane_state", pe ? "plane strain" : "plane stress")
        .num("length_m", sc.length)
        .num("height_m", sp.scene.height)
        .num("element_size_m", dem_prm.element_size)
        .num("lower_elements", static_cast<double>(sc.lower_elements))
        .num("upper_elements", static_cast<double>(sc.upper_elements))
        .num("requested_sm_m", sp.scene.sm)
        .num("lower_sm_m", sc.lower.sm)
        .num("upper_sm_m", sc.upper.sm)
        .num("requested_rmax_m", sp.scene.rmax)
        .num("lower_rmax_m", sc.lower.rmax)
        .num("upper_rmax_m", sc.upper.rmax)
        .num("lower_asperities", static_cast<double>(sc.lower.asperities))
        .num("upper_asperities", static_cast<double>(sc.upper.asperities))
        .num("pressure_Pa", sp.scene.pressure)
        .num("sliding_speed_m_per_s", sp.scene.speed)
        .num("sliding_distance_m", run.distance())
        .num("time_step_s", dt)
        .text("stages", stages.description())
        .num("stage_I_end_m", stages.stage_i_end)
        .num("stage_III_start_m", stages.stage_iii_start)
        .num("mean_cof_stage_I", stages.mean_cof[0])
        .num("mean_cof_stage_II", stages.mean_cof[1])
        .num("mean_cof_stage_III", stages.mean_cof[2])
        .flag("stage_III_reached", stages.steady_found)
        .num("mean_cof_first_third", nthird[0] ? thirds[0] / nthird[0] : 0)
        .num("mean_cof_second_third", nthird[1] ? thirds[1] / nthird[1] : 0)
        .num("mean_cof_last_third", nthird[2] ? thirds[2] / nthird[2] : 0)
        .num("final_cof_window_mean", lr.cof_mean)
        .num("fragments", static_cast<double>(fin.fragments.size()))
        .num("load_carrying_fragments", static_cast<double>(lr.load_carrying))
        .num("rolling_fragments", static_cast<double>(lr.rolling))
        .num("wedge_fragments", static_cast<double>(lr.wedges))
        .num("transfer_fragments", static_cast<double>(lr.transfer))
        .num("mean_fragment_elements",
             fin.fragments.empty() ? 0 : sum_el / static_cast<double>(fin.fragments.size()))
        .num("max_fragment_elements", static_cast<double>(max_el))
        .num("mean_fragment_diameter_m",
             fin.fragments.empty() ? 0 : sum_d / static_cast<double>(fin.fragments.size()))
        .num("fragment_elements_p50", sizes.elements_p50)
        .num("fragment_elements_p90", sizes.elements_p90)
        .num("fragment_diameter_p50_m", sizes.d_eq_p50)
        .num("fragment_diameter_p90_m", sizes.d_eq_p90);
    for (int b = 0; b < 6; ++b)
      j.num(std::string("fragments_with_") + dem::FragmentSizes::bin_names[b] + "_elements",
            static_cast<double>(sizes.bins[b]));
    j.num("lower_material_in_upper_body", static_cast<double>(fin.lower_in_upper))
        .num("upper_material_in_lower_body", static_cast<double>(fin.upper_in_lower))
        .flag("bodies_seized", fin.lower == fin.upper)
        .num("welds_completed", static_cast<double>(run.sys.bonds.welds_completed))
        .num("breaks_completed", static_cast<double>(run.sys.bonds.breaks_completed))
        .num("energy_balance_error", balance_err)
        .num("damping_share_of_work", damping_share)
        .num("fabric_fallback_element_steps", static_cast<double>(run.sys.fabric_fallbacks))
        .interaction(dem_prm.interaction)
        .run(run.sys.e.size(), run.sys.step_count, wall,
             static_cast<double>(run.sys.step_count) * static_cast<double>(run.sys.e.size()) /
                 wall);
    if (run.press_only())
    {
      // the pressed contact (equivalence of coupled and pure DEM): the approach of
      // the top and the contact forces along X in bins of 2 d, averaged over the
      // last tenth of the run (SlideRun)
      const double a = run.mean_approach();
      const std::vector<double> cf = run.mean_contact_forces();
      const std::size_t bins = cf.size();
      std::ostringstream os;
      os.precision(10);
      os << "x_m,contact_force_N\n";
      double total = 0;
      for (std::size_t b = 0; b < bins; ++b)
        os << (static_cast<double>(b) + 0.5) * sc.length / static_cast<double>(bins) << ','
           << cf[b] << '\n', total += cf[b];
      write_file(out.directory + "/contact_forces.csv", os.str());
      j.num("press_hold_time_s", sp.run.press_hold)
          .num("normal_approach_m", a)
          .num("contact_force_total_N", total);
      std::printf("  pressed contact (means over the last tenth): approach %.6g um, contact "
                  "force %.6g N (applied %.6g N)\n",
                  a * 1e6, total, sp.scene.pressure * sc.area);
    }
    // how deep damage reached below (above) each surface's extreme valley: what the
    // DEM layer must hold (negative: only inside the asperities; none: -1)
    // and the smallest model this scene needs (issue 7): the deepest damage below
    // the valleys plus Coupling/Safe distance plus the absorbing layer (Coupling/Fine
    // damping layer, from whose outer edge the margins count; until 2026-12-13 it
    // was left out, and a layer as recommended warned), in whole DEM rows
    const double row = dem_prm.element_size * std::sqrt(3.0) / 2.0;
    double recommended = 0, deepest = 0;
    for (bool lo : {true, false})
    {
      const dem::DamageReach r = run.reach_depth(lo);
      const std::string b = lo ? "lower" : "upper";
      auto depth = [](double v) { return v < -1e299 ? -1.0 : v; };
      j.num(b + "_plastic_depth_m", depth(r.plastic))
          .num(b + "_welding_depth_m", depth(r.welding))
          .num(b + "_fracture_depth_m", depth(r.fracture));
      for (double v : {r.plastic, r.welding, r.fracture})
        deepest = std::max(deepest, v);
    }
    {
      const double rec = std::ceil((deepest + sp.coupling.safe_distance * dem_prm.element_size +
                                    sp.coupling.handshake.absorbing_layer(dem_prm.element_size)) /
                                   row) *
                         row;
      j.num("deepest_damage_m", deepest).num("recommended_dem_layer_m", rec);
      recommended = rec;
      std::printf("  damage reached %.3g um below (above) the valleys: recommended Coupling/DEM "
                  "layer thickness >= %.3g um%s\n",
                  deepest * 1e6, rec * 1e6,
                  cs ? (cs->layer_too_thin() ? " (this run's layer was too thin: a lower bound)"
                                             : "")
                     : " (from this pure-DEM run)");
    }
    std::string thin;
    if (cs)
    {
      const double tw = cs->time_fe + cs->time_dem + cs->time_coupling;
      auto margin = [](double v) { return std::isfinite(v) ? v : -1.0; };
      const auto ml = cs->margins(true), mu = cs->margins(false);
      thin = cs->thin_layer_message();
      j.num("dem_layer_thickness_m", sp.coupling.dem_layer)
          .num("overlap_height_m", cs->lower.w->height())
          .text("weight_function",
                sp.coupling.shape == coupling::WeightShape::linear ? "linear" : "cosine");
      app::write_handshake_options(j, sp.coupling.handshake);
      j.num("fe_cells", static_cast<double>(cs->fe_cells()))
          .num("lower_band_dem_end_m", cs->lower.y_dem)
          .num("upper_band_dem_end_m", cs->upper.y_dem)
          .num("lower_damage_margin_m", margin(ml.min()))
          .num("upper_damage_margin_m", margin(mu.min()))
          .num("safe_distance_m", sp.coupling.safe_distance * dem_prm.element_size)
          .flag("dem_layer_too_thin", cs->layer_too_thin())
          .num("constraint_residual", cs->residual())
          .num("max_constraint_violation", cs->max_violation)
          .num("time_share_dem", tw > 0 ? cs->time_dem / tw : 0)
          .num("time_share_fem", tw > 0 ? cs->time_fe / tw : 0)
          .num("time_share_coupling", tw > 0 ? cs->time_coupling / tw : 0);
    }
    if (pilot)
    {
      // the full run's cost from this one's rate: pure DEM with all the elements,
      // coupled with those within the recommended layers, bands and pads (the DEM
      // was 76.5 % of the coupled step on the quick scene)
      const double extra = recommended + 2.0 * full.coupling.overlap_cells * row + 2.5 * row;
      std::size_t n_coupled = 0;
      for (std::size_t k = 0; k < run.sys.e.size(); ++k)
      {
        const double y = run.sys.e.y[k];
        n_coupled += y >= sc.lower_valley - extra && y <= sc.upper_valley + extra;
      }
      const double steps_full =
          (sc.slide_start + 0.5 * full.scene.speed_ramp + full.run.sliding_distance / full.scene.speed) / dt;
      const double rate = static_cast<double>(run.sys.step_count) *
                          static_cast<double>(run.sys.e.size()) / wall; // element-steps/s
      const double t_pure = steps_full * static_cast<double>(run.sys.e.size()) / rate;
      const double t_coupled = steps_full * static_cast<double>(n_coupled) / rate / 0.765;
      j.flag("pilot", true)
          .num("pilot_distance_m", sp.run.sliding_distance)
          .num("full_distance_m", full.run.sliding_distance)
          .num("predicted_full_wall_pure_dem_s", t_pure)
          .num("predicted_full_wall_coupled_s", t_coupled)
          .num("predicted_coupled_dem_elements", static_cast<double>(n_coupled));
      std::printf("\npilot (pure DEM, %.3g of %.3g um): recommended Coupling/DEM layer thickness "
                  ">= %.3g um (damage grows with sliding: a lower bound for the full run).\n"
                  "  predicted full run: pure DEM %.0f s (%zu elements), coupled with that layer "
                  "%.0f s (%zu DEM elements), %.0f steps, on this machine\n",
                  sp.run.sliding_distance * 1e6, full.run.sliding_distance * 1e6, recommended * 1e6,
                  t_pure, run.sys.e.size(), t_coupled, n_coupled, steps_full);
      if (n_coupled >= run.sys.e.size())
        std::printf("  the damage reaches so deep that the layers would hold every element: run "
                    "Model = pure DEM (or a taller scene)\n");
    }
    write_file(out.directory + "/summary.json", j.str());
    if (cs)
    {
      const double tw = cs->time_fe + cs->time_dem + cs->time_coupling;
      std::printf("  coupled step: DEM %.1f %%, FEM %.1f %%, coupling %.1f %% of %.1f s; "
                  "constraint residual %.2g\n",
                  100 * cs->time_dem / tw, 100 * cs->time_fe / tw, 100 * cs->time_coupling / tw,
                  tw, cs->residual());
      if (!thin.empty())
        std::printf("\n  %s\n  (summary.json: dem_layer_too_thin = true)\n\n", thin.c_str());
    }
    std::printf("\nsummary: slide %.4g um in %zu steps, %.1f s, %.3g element-steps/s\n"
                "  mean COF by thirds of the slide %.3f / %.3f / %.3f, final window mean %.3f\n"
                "  fragments %zu (load-carrying %zu, rolling %zu, wedges %zu, transfer %zu), "
                "largest %zu elements; welds %zu, broken pairs %zu\n"
                "  energy balance error %.3g of the work; the damping took %.3g of it%s\n",
                run.distance() * 1e6, run.sys.step_count, wall,
                static_cast<double>(run.sys.step_count) * static_cast<double>(run.sys.e.size()) /
                    wall,
                nthird[0] ? thirds[0] / nthird[0] : 0, nthird[1] ? thirds[1] / nthird[1] : 0,
                nthird[2] ? thirds[2] / nthird[2] : 0, lr.cof_mean, fin.fragments.size(),
                lr.load_carrying, lr.rolling, lr.wedges, lr.transfer, max_el,
                run.sys.bonds.welds_completed, run.sys.bonds.breaks_completed, balance_err,
                damping_share,
                coupled ? " (all damping: pair and mass, FE, the handshake's band and layer)"
                        : " (pair and mass damping)");
    std::printf("  stages %s: stage I to %.1f um (mean COF %.3f), stage II to %.1f um (%.3f)",
                stages.description().c_str(), stages.stage_i_end * 1e6, stages.mean_cof[0],
                stages.stage_iii_start * 1e6, stages.mean_cof[1]);
    if (stages.steady_found)
      std::printf(", stage III mean COF %.3f\n", stages.mean_cof[2]);
    else
      std::printf("\n");
    timer.print_summary();
    if (out.picture && root)
    {
      dealii::TimerOutput::Scope t(timer, "pictures");
      // Debian's interpreter, which has python3-matplotlib and python3-h5py
      const char *py = std::system("test -x /usr/bin/python3") == 0 ? "/usr/bin/python3" : "python3";
      const std::string cmd = std::string(py) + " '" + script + "' '" + out.directory + "' > '" +
                              out.directory + "/pictures.log' 2>&1";
      if (std::system(cmd.c_str()) == 0)
        std::printf("  pictures: %s/cof.png, %s/zone_*.png\n", out.directory.c_str(),
                    out.directory.c_str());
      else
        std::printf("  (no pictures: %s failed, see %s/pictures.log; python3-matplotlib and "
                    "python3-h5py are installed by scripts/setup.sh)\n",
                    script.c_str(), out.directory.c_str());
    }
    std::printf("  files: %s/{timeseries.csv,fragments.csv,summary.json,snapshots.xdmf,"
                "snapshot_*.h5}\n",
                out.directory.c_str());
    return 0;
  };
  // --pilot (this app's own option): a short pure-DEM pilot of the scene that
  // recommends the DEM layer and predicts the full run's cost
  std::vector<char *> args;
  for (int i = 0; i < argc; ++i)
    if (std::string(argv[i]) == "--pilot")
      pilot = true;
    else if (std::string(argv[i]) == "--restart")
      restart = true;
    else
      args.push_back(argv[i]);
  return app::run_app(static_cast<int>(args.size()), args.data(), "coupled_slide", declare, run);
}
