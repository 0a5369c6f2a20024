// wave_test: wave transmission through the DEM-FE handshake zone (issue 6,
// test 2). For every combination of the Waves subsection's lists (wave type,
// direction, incidence angle, wavelength / h) it runs a narrow-band packet
// through the overlap band of a periodic coupled column (coupling/wave_case.h)
// and writes
//   waves.csv     one row per case: wave, incidence_deg, direction,
//                 wavelength_over_h, reflected_energy_fraction (against the
//                 reference of the incident side's model, a fraction of the
//                 energy that reached the band: coupling/wave_case.h), the total,
//                 the measure used, steps, the other measures, and
//                 incident_fraction (the share of the packet that reached the
//                 band; nan as the fraction when it is below 1e-3);
//   waves.png     reflected energy against wavelength / h, one curve per case;
//   summary.json  the cases, the gates of DESIGN.md 6 and issue 6 (< 1 % at >= 4 h,
//                 < 0.1 % at >= 8 h, < 2 % for a DEM burst of <= 1.5 h) and how
//                 many cases meet them.
//
//   wave_test [--print-parameters[=prm|json]] [--set "Sub/Name=value"]... FILE.prm
#include "apps/common/cli.h"
#include "apps/common/handshake_parameters.h"
#include "apps/common/parameter_helpers.h"
#include "apps/common/parameters_io.h"
#include "apps/common/picture.h"
#include "coupling/wave_case.h"
#include "dem/io_util.h"
#include "dem/json.h"

#include <deal.II/base/mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  struct WaveList
  {
    std::vector<coupling::WaveType> waves;
    std::vector<bool> directions; ///< dem_to_fem
    std::vector<double> angles, lambdas;
    coupling::HandshakeOptions handshake;
    std::size_t band_cells = 4;
    coupling::WeightShape shape = coupling::WeightShape::linear;
  };

  void declare_waves(ParameterHandler &prm)
  {
    app::detail::Subsection s(prm, "Waves");
    prm.declare_entry("Wave types", "P, S", Patterns::List(Patterns::Selection("P|S"), 1),
                      "Wave types to run, a list of P and S.");
    prm.declare_entry("Directions", "dem_to_fem, fem_to_dem",
                      Patterns::List(Patterns::Selection("dem_to_fem|fem_to_dem"), 1),
                      "Directions to run: dem_to_fem (packet starts in the DEM) and/or "
                      "fem_to_dem.");
    prm.declare_entry("Incidence angles", "0", Patterns::List(Patterns::Double(0, 60), 1),
                      "Angles of incidence in degrees from the band's normal, 0 <= angle <= 60 "
                      "(the column's periodic length is fitted to the wave, so the angle used "
                      "is reported: 29.7 for 30).");
    prm.declare_entry("Wavelengths over h", "4, 8", Patterns::List(Patterns::Double(1, 64), 1),
                      "Wavelengths in FE cell heights of the band (h = d sqrt(3)), 1 <= "
                      "lambda / h <= 64 (below 2: waves the mesh cannot carry).");
    // the defaults: the filtered handshake, as coupled_slide's
    // (coupling::filtered_handshake(), coupling/handshake_options.h)
    app::declare_handshake_options(prm, coupling::filtered_handshake());
    prm.declare_entry("Overlap cells", "4", Patterns::Integer(1, 32),
                      "Height of the overlap band in FE cell rows (h = d sqrt(3) each), 1..32.");
    prm.declare_entry("Weight function", "linear", Patterns::Selection("linear|cosine"),
                      "FE weight across the band: linear (default) or cosine.");
  }

  WaveList parse_waves(ParameterHandler &prm)
  {
    app::detail::Subsection s(prm, "Waves");
    WaveList l;
    for (const auto &w : dealii::Utilities::split_string_list(prm.get("Wave types")))
      l.waves.push_back(w == "P" ? coupling::WaveType::P : coupling::WaveType::S);
    for (const auto &d : dealii::Utilities::split_string_list(prm.get("Directions")))
      l.directions.push_back(d == "dem_to_fem");
    for (const auto &a : dealii::Utilities::split_string_list(prm.get("Incidence angles")))
      l.angles.push_back(std::stod(a));
    for (const auto &a : dealii::Utilities::split_string_list(prm.get("Wavelengths over h")))
      l.lambdas.push_back(std::stod(a));
    l.handshake = app::parse_handshake_options(prm);
    l.band_cells = static_cast<std::size_t>(prm.get_integer("Overlap cells"));
    l.shape = prm.get("Weight function") == "cosine" ? coupling::WeightShape::cosine
                                                     : coupling::WeightShape::linear;
    return l;
  }

  std::string plot_data(const std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>> &series)
  {
    std::ostringstream os;
    os.precision(10);
    for (const auto &[title, pts] : series)
    {
      os << title << ",\n"; // picture.cc sets a comma separator
      for (const auto &p : pts)
        os << p.first << ',' << p.second << '\n';
      os << "\n\n";
    }
    return os.str();
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto declare = [](ParameterHandler &prm)
  {
    app::declare_material(prm);
    app::declare_dem(prm);
    declare_waves(prm);
    app::declare_output(prm);
  };
  auto run = [](ParameterHandler &prm) -> int
  {
    const dem::Material mat = app::parse_material(prm);
    const dem::DEMParameters dem_prm = app::parse_dem(prm);
    const WaveList list = parse_waves(prm);
    const app::OutputParameters out = app::parse_output(prm);
    // MPI (mpirun -np N wave_test ...): the coupled column's FE block is
    // distributed, its DEM and the reference models are on every rank; rank 0
    // prints (app::run_app silences the others) and writes the files
    const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t n = list.waves.size() * list.directions.size() * list.angles.size() *
                          list.lambdas.size();
    std::printf("wave_test: %zu cases, %s, d = %.3g um\n", n,
                dem_prm.plane_state == dem::PlaneState::plane_strain ? "plane strain" : "plane stress",
                dem_prm.element_size * 1e6);
    std::ostringstream csv;
    csv << "wave,incidence_deg,direction,wavelength_over_h,reflected_energy_fraction,"
           "reflected_total_fraction,measure,requested_incidence_deg,steps,"
           "reflected_outgoing_fraction,reflected_reference_fraction,reference_left_fraction,"
           "incident_fraction\n";
    csv.precision(10);
    std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>> series;
    std::size_t k = 0, meets = 0, gated = 0;
    double worst4 = 0, worst8 = 0, worst_any = 0, worst_burst = 0;
    std::size_t bursts = 0, bursts_meet = 0;
    for (auto w : list.waves)
      for (bool down : list.directions)
        for (double ang : list.angles)
        {
          std::ostringstream title;
          title << (w == coupling::WaveType::P ? "P" : "S") << ' '
                << (down ? "DEM -> FE" : "FE -> DEM") << ' ' << ang << " deg";
          series.push_back({title.str(), {}});
          for (double lh : list.lambdas)
          {
            coupling::WaveCase wc;
            wc.wave = w, wc.dem_to_fem = down, wc.lambda_over_h = lh, wc.angle_deg = ang;
            wc.plane_state = dem_prm.plane_state, wc.material = mat;
            wc.element_size = dem_prm.element_size;
            wc.handshake = list.handshake;
            wc.band_cells = list.band_cells, wc.shape = list.shape;
            coupling::WaveResult r;
            try
            {
              r = coupling::run_wave_case(wc);
            }
            catch (const std::invalid_argument &e) // a case the column cannot hold
            {
              ++k;
              std::printf("  [%zu/%zu] %s, lambda %.3g h: skipped (%s)\n", k, n,
                          title.str().c_str(), lh, e.what());
              continue;
            }
            // the measure: against the pure-DEM reference (DEM -> FE, any angle and
            // wavelength), else the 1-D split (FE -> DEM, normal), else the total left
            // (the reference's fraction is of the energy that reached the band; when
            // almost none did, < 1e-3 of the packet, there is no figure: nan)
            const bool ran = r.reference_left >= 0, refm = r.reflected_reference >= 0,
                       split = r.reflected_split >= 0;
            const double refl = ran ? (refm ? r.reflected_reference : std::nan(""))
                                    : (split ? r.reflected_split : r.reflected_total);
            const char *measure = ran ? (refm ? "reference" : "none_arrived")
                                      : (split ? "outgoing" : "total");
            ++k;
            std::printf("  [%zu/%zu] %s, lambda %.3g h, %.1f deg: reflected %.3g (%s), %zu steps",
                        k, n, title.str().c_str(), lh, r.angle_deg, refl,
                        ran ? (down ? "against the pure-DEM reference" : "against the pure-FE reference")
                            : (split ? "outgoing wave" : "total left"),
                        r.steps);
            if (ran && r.reference_left > 1e-2)
              std::printf(" (of the %.3g of the packet that reached the band; the rest is "
                          "still on its way: too slow)",
                          r.incident_fraction);
            std::printf("\n");
            std::fflush(stdout);
            csv << (w == coupling::WaveType::P ? "P" : "S") << ',' << r.angle_deg << ','
                << (down ? "dem_to_fem" : "fem_to_dem") << ',' << lh << ',' << refl << ','
                << r.reflected_total << ',' << measure << ',' << ang << ',' << r.steps << ','
                << r.reflected_split << ',' << r.reflected_reference << ',' << r.reference_left
                << ',' << r.incident_fraction << '\n';
            series.back().second.push_back({lh, refl});
            worst_any = std::max(worst_any, refl);
            if (lh >= 4)
            {
              const double gate = lh >= 8 ? 1e-3 : 1e-2;
              ++gated;
              meets += refl < gate ? 1 : 0;
              (lh >= 8 ? worst8 : worst4) = std::max(lh >= 8 ? worst8 : worst4, refl);
            }
            if (lh <= 1.5 && down) // the burst gate: a DEM burst returns < 2 %
            {
              ++bursts;
              bursts_meet += refl < 2e-2 ? 1 : 0; // nan (none arrived) does not meet it
              worst_burst = std::max(worst_burst, refl);
            }
          }
        }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!root)
      return 0;
    dem::make_directories(out.directory);
    dem::write_file_atomic(out.directory + "/waves.csv", csv.str());
    dem::JsonObject j;
    j.text("plane_state",
           dem_prm.plane_state == dem::PlaneState::plane_strain ? "plane strain" : "plane stress")
        .num("element_size_m", dem_prm.element_size);
    app::write_handshake_options(j, list.handshake);
    j.num("cases", static_cast<double>(n))
        .num("cases_with_lambda_at_least_4h", static_cast<double>(gated))
        .num("cases_meeting_gates", static_cast<double>(meets))
        .num("worst_reflection_lambda_4h_to_8h", worst4)
        .num("worst_reflection_lambda_8h_and_more", worst8)
        .num("max_reflected_energy_fraction", worst_any)
        .num("burst_cases", static_cast<double>(bursts))
        .num("burst_cases_meeting_gate", static_cast<double>(bursts_meet))
        .num("worst_burst_reflection", worst_burst)
        .num("overlap_cells", static_cast<double>(list.band_cells))
        .text("weight_function", list.shape == coupling::WeightShape::linear ? "linear" : "cosine")
        .text("gates", "reflected < 1e-2 at lambda >= 4 h, < 1e-3 at lambda >= 8 h; a DEM "
                       "burst (lambda <= 1.5 h, dem_to_fem) < 2e-2")
        .num("wall_s", wall);
    dem::write_file_atomic(out.directory + "/summary.json", j.str());
    std::printf("\nsummary: %zu of %zu cases with lambda >= 4 h meet the gates; worst %.3g (4-8 h), "
                "%.3g (>= 8 h); %.1f s\n",
                meets, gated, worst4, worst8, wall);
    if (bursts > 0)
      std::printf("         %zu of %zu DEM bursts (lambda <= 1.5 h) return < 2e-2; worst %.3g\n",
                  bursts_meet, bursts, worst_burst);
    if (out.picture)
    {
      const std::string dat = out.directory + "/waves_plot.dat";
      dem::write_file_atomic(dat, plot_data(series));
      const std::string png = out.directory + "/waves.png";
      const bool ok = app::plot_png(
          png, "reflection at the DEM-FE handshake", "wavelength / h (FE cell height)",
          "reflected energy fraction",
          "set logscale y\nset format y '%.0e'\nset key outside right\n"
          "plot for [i=0:" + std::to_string(series.size() - 1) + "] '" + dat +
              "' index i using 1:2 with linespoints title columnheader(1), 1e-2 with lines dt 2 "
              "lc 'gray' title '1 % gate (>= 4 h)', 1e-3 with lines dt 3 lc 'gray' title '0.1 % "
              "gate (>= 8 h)'" +
              std::string(bursts > 0 ? ", 2e-2 with lines dt 4 lc 'black' title '2 % burst gate "
                                       "(<= 1.5 h)'"
                                     : ""));
      std::printf(ok ? "  picture: %s\n" : "  (no picture: gnuplot failed or missing: %s)\n",
                  png.c_str());
    }
    std::printf("  files: %s/waves.csv, %s/summary.json\n", out.directory.c_str(),
                out.directory.c_str());
    return 0;
  };
  return app::run_app(argc, argv, "wave_test", declare, run);
}
