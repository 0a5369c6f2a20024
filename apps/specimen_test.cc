// specimen_test: material tests of the DEM (plane stress or plane strain):
//  - uniaxial tension or compression of a rectangular specimen: stress_strain.csv,
//    summary.json (E, nu, yield, hardening), stress_strain.png;
//  - tension to failure (dissipative fracture, Eqs. 6-7): the same files with
//    failure_strain, ultimate_stress_Pa, plastic_work_at_fracture_J_per_m3;
//  - press and shear of two unlinked blocks (friction, cold welding, Eqs. 4-5):
//    press_shear.csv, summary.json (welded_fraction, welded_pairs, ...),
//    press_shear.png.
//
//  - Specimen/Model = FEM: the tension / compression test on deal.II Q1 elements
//    with J2 plasticity (fem/specimen_fe.h), serial or under mpirun; the same
//    files and keys, "model": "FEM" in summary.json.
//
//   specimen_test [--print-parameters[=prm|json]] [--set "Sub/Name=value"]... FILE.prm
#include "apps/common/cli.h"
#include "apps/common/parameters_io.h"
#include "apps/common/picture.h"
#include "dem/io_util.h"
#include "dem/press_shear.h"
#include "dem/specimen.h"
#include "fem/specimen_fe.h"

#include <deal.II/base/mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace
{
  /// Prints a progress line at most every 2 s (and at the end).
  class Progress
  {
  public:
    template <typename F>
    void operator()(double f, F &&line)
    {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
      if (wall - last_ < 2.0 && f < 1.0)
        return;
      last_ = wall;
      std::printf("  %5.1f %%  ", 100 * f);
      line();
      std::printf("  wall %6.1f s  ETA %6.1f s\n", wall, f > 0 ? wall * (1 - f) / f : 0.0);
      std::fflush(stdout);
    }

  private:
    std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
    double last_ = -1.0;
  };

  void picture(bool ok, const std::string &png)
  {
    if (ok)
      std::printf("  picture: %s\n", png.c_str());
    else
      std::printf("  (no picture: gnuplot not found)\n");
  }

  int press_and_shear(const dem::Material &mat, const dem::DEMParameters &dem_prm,
                      const dem::PressShearParameters &ps, const app::OutputParameters &out)
  {
    const bool pe = dem_prm.plane_state == dem::PlaneState::plane_strain;
    const auto &ip = dem_prm.interaction;
    std::printf("specimen_test: press and shear, two %u x %u blocks, %s, pressure %.4g MPa "
                "(contact stress %.4g MPa, welding threshold %.4g MPa), slide %.3g d at %.3g "
                "m/s, mu_contact %.3g\n",
                ps.width_elements, ps.block_rows, pe ? "plane strain" : "plane stress",
                ps.pressure / 1e6, std::sqrt(3.0) * ps.pressure / 1e6, ip.weld_p0 / 1e6,
                ps.shear_distance, ps.shear_speed, ip.friction);
    Progress progress;
    const double d = dem_prm.element_size;
    const dem::PressShearResult res = dem::run_press_shear(
        mat, dem_prm, ps,
        [&](double f, const dem::PressShearRow &r)
        {
          progress(f,
                   [&]
                   {
                     std::printf("slide %.4f d  normal %8.2f MPa  shear %8.2f MPa  welded %.3f",
                                 r.slide / d, r.normal_stress / 1e6, r.shear_stress / 1e6,
                                 r.welded_fraction);
                   });
        });
    dem::make_directories(out.directory);
    const std::string csv = out.directory + "/press_shear.csv";
    dem::write_file_atomic(csv, dem::press_shear_csv(res.rows));
    dem::write_file_atomic(out.directory + "/summary.json",
                           dem::press_shear_summary_json(res.summary, mat, dem_prm, ps));
    const auto &s = res.summary;
    std::printf("\nsummary\n  welded fraction %.4f (%zu of %zu interface pairs fully welded, %zu "
                "welding)\n  shear stress %.4g MPa, normal stress %.4g MPa (last fifth of the "
                "slide), ratio %.4f\n  energy balance error %.3g of the work\n"
                "  %zu elements, %zu steps, %.2f s, %.3g element-steps/s\n",
                s.welded_fraction, s.welded_pairs, s.interface_sites, s.welding_pairs,
                s.mean_shear_stress / 1e6, s.mean_normal_stress / 1e6,
                s.mean_normal_stress != 0 ? s.mean_shear_stress / s.mean_normal_stress : 0.0,
                s.energy_balance_error, s.elements, s.steps, s.wall_s, s.element_steps_per_s);
    if (out.picture)
      picture(app::plot_press_shear(csv, out.directory + "/press_shear.png",
                                    std::string("press and shear, ") +
                                        (pe ? "plane strain" : "plane stress"),
                                    d),
              out.directory + "/press_shear.png");
    std::printf("  files: %s, %s/summary.json\n", csv.c_str(), out.directory.c_str());
    return 0;
  }
  /// The fitted material of a tension / compression run (DEM or FEM).
  void print_material_summary(const dem::SpecimenSummary &s, const dem::Material &mat, bool pe,
                              const char *measured_on, const char *unit)
  {
    std::printf("\nsummary (interior %s; input E %.4g GPa, nu %.4g, sigma_y %.4g MPa, H %.4g MPa)\n",
                measured_on, mat.youngs_modulus / 1e9, mat.poisson_ratio, mat.yield_stress / 1e6,
                mat.hardening_modulus / 1e6);
    if (pe)
      std::printf("  plane-strain modulus %.4g GPa, in-plane Poisson ratio %.4f\n",
                  s.plane_strain_modulus / 1e9, s.in_plane_poisson_ratio);
    std::printf("  Young's modulus      %.4g GPa\n  Poisson ratio        %.4f\n"
                "  yield stress (0.2 %%) %.4g MPa\n  hardening modulus    %.4g MPa "
                "(equivalent stress vs eps_p: %.4g MPa)\n  plastic lateral ratio %.4f\n"
                "  energy balance error %.3g of the work\n"
                "  %zu %s, %zu steps, %.2f s, %.3g %s-steps/s\n",
                s.youngs_modulus / 1e9, s.poisson_ratio, s.yield_stress / 1e6,
                s.hardening_modulus / 1e6, s.equivalent_hardening_modulus / 1e6,
                s.plastic_lateral_ratio, s.energy_balance_error, s.elements, measured_on, s.steps,
                s.wall_s, s.element_steps_per_s, unit);
    if (s.j2_rms_distance >= 0)
      std::printf("  stress-strain curve vs the analytical J2 curve: RMS distance %.3g sigma_y "
                  "(j2_curve_rms_distance)\n",
                  s.j2_rms_distance);
  }

  int fe_specimen(const dem::Material &mat, const dem::DEMParameters &dem_prm,
                  const fem::FEMParameters &fp, const fem::FESpecimenParameters &fs,
                  const dem::SpecimenParameters &sp, const app::OutputParameters &out)
  {
    const MPI_Comm comm = MPI_COMM_WORLD;
    const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    const bool pe = fp.plane_state == dem::PlaneState::plane_strain;
    const double cell = fs.cell_size > 0 ? fs.cell_size : 2 * dem_prm.element_size;
    if (root)
      std::printf("specimen_test: FEM specimen %.4g x %.4g um, cells %.3g um (growth %.3g), %s%s, "
                  "%s to %.3g %% strain at %.3g 1/s, %u MPI rank(s)\n",
                  sp.width_elements * dem_prm.element_size * 1e6,
                  sp.height_rows * dem_prm.element_size * std::sqrt(3.0) / 2 * 1e6, cell * 1e6,
                  fs.growth_ratio, pe ? "plane strain" : "plane stress",
                  pe && fp.bbar ? " (B-bar)" : "",
                  sp.mode == dem::LoadMode::compression ? "compression" : "tension",
                  100 * sp.final_strain, sp.strain_rate,
                  dealii::Utilities::MPI::n_mpi_processes(comm));
    Progress progress;
    fem::FESpecimenParameters fso = fs;
    fso.snapshot_directory = out.directory; // created once the run is set up
    const dem::SpecimenResult res = fem::run_fe_specimen(
        comm, mat, dem_prm, fp, fso, sp,
        [&](double f, const dem::SpecimenRow &r)
        {
          if (root)
            progress(f,
                     [&]
                     {
                       std::printf("strain %.4f  stress %8.2f MPa  eps_p %.4f", r.strain,
                                   r.stress / 1e6, r.eps_p);
                     });
        });
    if (!root)
      return 0;
    dem::make_directories(out.directory);
    dem::write_file_atomic(out.directory + "/stress_strain.csv", dem::specimen_csv(res.rows));
    dem::write_file_atomic(out.directory + "/summary.json",
                           fem::fe_specimen_summary_json(res.summary, mat, dem_prm, fp, fs, sp,
                                                         cell));
    print_material_summary(res.summary, mat, pe, "cells", "cell");
    if (out.picture)
    {
      const std::string csv = out.directory + "/stress_strain.csv";
      const std::string png = out.directory + "/stress_strain.png";
      picture(app::plot_stress_strain(csv, png,
                                      std::string("FEM specimen, ") +
                                          (pe ? "plane strain" : "plane stress")),
              png);
    }
    std::printf("  files: %s/stress_strain.csv, %s/summary.json, %s/fem_0000.pvtu and fem_0001.pvtu "
                "(ParaView: u, v, stress, eps_p)\n",
                out.directory.c_str(), out.directory.c_str(), out.directory.c_str());
    return 0;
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
    app::declare_specimen(prm);
    app::declare_press_shear(prm);
    app::declare_fem(prm);
    app::declare_output(prm);
  };
  auto run = [](dealii::ParameterHandler &prm) -> int
  {
    // parse everything first: a bad value stops the program before anything is written
    const dem::Material mat = app::parse_material(prm);
    dem::DEMParameters dem_prm = app::parse_dem(prm);
    app::parse_interaction(prm, dem_prm);
    app::SpecimenTest test;
    const dem::SpecimenParameters sp = app::parse_specimen(prm, test);
    const dem::PressShearParameters ps = app::parse_press_shear(prm);
    const app::OutputParameters out = app::parse_output(prm);
    const app::SpecimenModel model = app::parse_specimen_model(prm);
    fem::FEMParameters fp;
    fem::FESpecimenParameters fs;
    app::parse_fem(prm, fp, fs);
    const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
    if (model == app::SpecimenModel::fem)
    {
      if (test == app::SpecimenTest::press_and_shear || test == app::SpecimenTest::tension_to_failure)
        throw std::invalid_argument("Specimen/Model = FEM supports Load = tension or "
                                    "compression only (the FE bulk has no contact or fracture)");
      fp.plane_state = dem_prm.plane_state;
      return fe_specimen(mat, dem_prm, fp, fs, sp, out);
    }
    if (ranks > 1)
      throw std::invalid_argument("Specimen/Model = DEM runs on one MPI rank (got " +
                                  std::to_string(ranks) + "); use Model = FEM under mpirun");
    if (test == app::SpecimenTest::press_and_shear)
      return press_and_shear(mat, dem_prm, ps, out);
    const bool pe = dem_prm.plane_state == dem::PlaneState::plane_strain;

    std::printf("specimen_test: %u x %u elements, %s, %s to %.3g %% strain at %.3g 1/s\n",
                sp.width_elements, sp.height_rows, pe ? "plane strain" : "plane stress",
                sp.mode == dem::LoadMode::compression
                    ? "compression"
                    : (sp.to_failure ? "tension to failure (at most)" : "tension"),
                100 * sp.final_strain, sp.strain_rate);
    if (sp.to_failure)
      std::printf("  W_fract %.4g MJ/m^3, eps_fract,max %.3g, grips %u rows, notch %u "
                  "elements\n",
                  dem_prm.interaction.w_fract / 1e6, dem_prm.interaction.eps_fract_max,
                  sp.grip_rows, sp.notch_depth);
    Progress progress;
    const dem::SpecimenResult res = dem::run_specimen(
        mat, dem_prm, sp,
        [&](double f, const dem::SpecimenRow &r)
        {
          progress(f,
                   [&]
                   {
                     if (sp.to_failure)
                       std::printf("platen strain %.4f  section %8.2f MPa  broken pairs %zu",
                                   r.platen_strain, r.section_nominal / 1e6, r.broken);
                     else
                       std::printf("strain %.4f  stress %8.2f MPa  eps_p %.4f", r.strain,
                                   r.stress / 1e6, r.eps_p);
                   });
        });

    dem::make_directories(out.directory);
    dem::write_file_atomic(out.directory + "/stress_strain.csv", dem::specimen_csv(res.rows));
    dem::write_file_atomic(out.directory + "/summary.json",
                           dem::specimen_summary_json(res.summary, mat, dem_prm, sp));
    const auto &s = res.summary;
    print_material_summary(s, mat, pe, "elements", "element");
    if (sp.to_failure)
      std::printf("  %s at platen strain %.4f: ultimate stress %.4g MPa at %.4f, %d pieces, "
                  "plastic work at fracture onset %.4g MJ/m^3, pairs broken %zu (started %zu), "
                  "fracture energy %.3g J\n",
                  s.failed ? "failed" : "NOT failed", s.failed ? s.failure_strain : 0.0,
                  s.ultimate_stress / 1e6, s.strain_at_ultimate, s.pieces,
                  s.plastic_work_at_fracture / 1e6, s.breaks_completed, s.breaks_started,
                  s.fracture_energy);
    if (out.picture)
    {
      const std::string csv = out.directory + "/stress_strain.csv";
      const std::string png = out.directory + "/stress_strain.png";
      const std::string title =
          std::string("DEM specimen, ") + (pe ? "plane strain" : "plane stress");
      picture(sp.to_failure ? app::plot_failure(csv, png, title + ", tension to failure")
                            : app::plot_stress_strain(csv, png, title),
              png);
    }
    std::printf("  files: %s/stress_strain.csv, %s/summary.json\n", out.directory.c_str(),
                out.directory.c_str());
    return 0;
  };
  return app::run_app(argc, argv, "specimen_test", declare, run);
}
