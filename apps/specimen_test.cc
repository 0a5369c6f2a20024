// specimen_test: uniaxial tension or compression of a rectangular DEM specimen
// (plane stress or plane strain). Writes OUTPUT_DIR/stress_strain.csv,
// OUTPUT_DIR/summary.json and, with gnuplot installed, OUTPUT_DIR/stress_strain.png.
//
//   specimen_test [--print-parameters[=prm|json]] [--set "Sub/Name=value"]... FILE.prm
#include "apps/common/cli.h"
#include "apps/common/parameters_io.h"
#include "apps/common/picture.h"
#include "dem/io_util.h"
#include "dem/specimen.h"

#include <chrono>
#include <cstdio>
#include <iostream>

int main(int argc, char **argv)
{
  auto declare = [](dealii::ParameterHandler &prm)
  {
    app::declare_material(prm);
    app::declare_dem(prm);
    app::declare_specimen(prm);
    app::declare_output(prm);
  };
  auto run = [](dealii::ParameterHandler &prm) -> int
  {
    // parse everything first: a bad value stops the program before anything is written
    const dem::Material mat = app::parse_material(prm);
    const dem::DEMParameters dem_prm = app::parse_dem(prm);
    const dem::SpecimenParameters sp = app::parse_specimen(prm);
    const app::OutputParameters out = app::parse_output(prm);
    const bool pe = dem_prm.plane_state == dem::PlaneState::plane_strain;

    std::printf("specimen_test: %u x %u elements, %s, %s to %.3g %% strain at %.3g 1/s\n",
                sp.width_elements, sp.height_rows, pe ? "plane strain" : "plane stress",
                sp.mode == dem::LoadMode::tension ? "tension" : "compression",
                100 * sp.final_strain, sp.strain_rate);
    const auto t0 = std::chrono::steady_clock::now();
    double last_print = -1.0;
    auto progress = [&](double f, const dem::SpecimenRow &r)
    {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (wall - last_print < 2.0 && f < 1.0)
        return;
      last_print = wall;
      const double eta = f > 0 ? wall * (1 - f) / f : 0;
      std::printf(
          "  %5.1f %%  strain %.4f  stress %8.2f MPa  eps_p %.4f  wall %6.1f s  ETA %6.1f s\n",
          100 * f, r.strain, r.stress / 1e6, r.eps_p, wall, eta);
      std::fflush(stdout);
    };
    const dem::SpecimenResult res = dem::run_specimen(mat, dem_prm, sp, progress);

    dem::make_directories(out.directory);
    dem::write_file_atomic(out.directory + "/stress_strain.csv", dem::specimen_csv(res.rows));
    dem::write_file_atomic(out.directory + "/summary.json",
                           dem::specimen_summary_json(res.summary, mat, dem_prm, sp));
    const auto &s = res.summary;
    std::printf(
        "\nsummary (interior elements; input E %.4g GPa, nu %.4g, sigma_y %.4g MPa, H %.4g MPa)\n",
        mat.youngs_modulus / 1e9, mat.poisson_ratio, mat.yield_stress / 1e6,
        mat.hardening_modulus / 1e6);
    if (pe)
      std::printf("  plane-strain modulus %.4g GPa, in-plane Poisson ratio %.4f\n",
                  s.plane_strain_modulus / 1e9, s.in_plane_poisson_ratio);
    std::printf("  Young's modulus      %.4g GPa\n  Poisson ratio        %.4f\n"
                "  yield stress (0.2 %%) %.4g MPa\n  hardening modulus    %.4g MPa "
                "(equivalent stress vs eps_p: %.4g MPa)\n  plastic lateral ratio %.4f\n"
                "  energy balance error %.3g of the work\n"
                "  %zu elements, %zu steps, %.2f s, %.3g element-steps/s\n",
                s.youngs_modulus / 1e9, s.poisson_ratio, s.yield_stress / 1e6,
                s.hardening_modulus / 1e6, s.equivalent_hardening_modulus / 1e6,
                s.plastic_lateral_ratio, s.energy_balance_error, s.elements, s.steps, s.wall_s,
                s.element_steps_per_s);
    if (out.picture)
    {
      const std::string png = out.directory + "/stress_strain.png";
      if (app::plot_stress_strain(out.directory + "/stress_strain.csv", png,
                                  std::string("DEM specimen, ") +
                                      (pe ? "plane strain" : "plane stress")))
        std::printf("  picture: %s\n", png.c_str());
      else
        std::printf("  (no picture: gnuplot not found)\n");
    }
    std::printf("  files: %s/stress_strain.csv, %s/summary.json\n", out.directory.c_str(),
                out.directory.c_str());
    return 0;
  };
  return app::run_app(argc, argv, "specimen_test", declare, run);
}
