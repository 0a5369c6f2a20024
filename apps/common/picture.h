// Pictures through gnuplot (Debian's gnuplot-nox, installed by scripts/setup.sh).
#pragma once

#include <string>

namespace app
{
  /// Runs gnuplot on `body` (the plot commands; the CSV path is in it) with a PNG
  /// terminal, axis labels and a title; the PNG is written to a temporary name,
  /// then renamed. Returns false if gnuplot is not available or failed.
  bool plot_png(const std::string &png, const std::string &title, const std::string &xlabel,
                const std::string &ylabel, const std::string &body);

  /// Specimen CSV: interior stress, true section stress and equivalent stress (MPa)
  /// against the interior axial strain.
  bool plot_stress_strain(const std::string &csv, const std::string &png, const std::string &title);

  /// Tension to failure: nominal section stress (MPa) against the platen strain.
  bool plot_failure(const std::string &csv, const std::string &png, const std::string &title);

  /// Press and shear: shear and normal stress (MPa) and the welded fraction against
  /// the slide in element sizes d.
  bool plot_press_shear(const std::string &csv, const std::string &png, const std::string &title,
                        double element_size);
} // namespace app
