// Pictures through gnuplot (Debian's gnuplot-nox, installed by scripts/setup.sh).
#pragma once

#include <string>

namespace app
{
  /// Plots stress (column 3, MPa) against strain (column 2) of a specimen CSV
  /// into a PNG (written to a temporary name, then renamed). Returns false if
  /// gnuplot is not available or failed.
  bool plot_stress_strain(const std::string &csv, const std::string &png, const std::string &title);
} // namespace app
