#include "apps/common/picture.h"

#include "dem/io_util.h"

#include <cstdio>
#include <cstdlib>

namespace app
{
  bool plot_stress_strain(const std::string &csv, const std::string &png, const std::string &title)
  {
    if (std::system("command -v gnuplot > /dev/null 2>&1") != 0)
      return false;
    const std::string tmp = png + ".tmp";
    const std::string script = png + ".gp";
    dem::write_file_atomic(
        script,
        "set terminal png size 900,600\nset output '" + tmp +
            "'\nset datafile separator ','\nset key top left\nset grid\n"
            "set title '" +
            title +
            "'\nset xlabel 'axial strain (interior, log)'\n"
            "set ylabel 'stress (MPa)'\n"
            "plot '" +
            csv +
            "' every ::1 using 2:($3/1e6) with lines lw 2 title 'interior axial stress', "
            "'' every ::1 using 2:($9/1e6) with lines lw 1 title 'section force / current area', "
            "'' every ::1 using 2:($7/1e6) with lines dt 2 title 'equivalent stress'\n");
    const int rc = std::system(("gnuplot '" + script + "' > /dev/null 2>&1").c_str());
    std::remove(script.c_str());
    if (rc != 0 || std::rename(tmp.c_str(), png.c_str()) != 0)
    {
      std::remove(tmp.c_str());
      return false;
    }
    return true;
  }
} // namespace app
