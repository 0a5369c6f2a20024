#include "apps/common/picture.h"

#include "dem/io_util.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace app
{
  bool plot_png(const std::string &png, const std::string &title, const std::string &xlabel,
                const std::string &ylabel, const std::string &body)
  {
    if (std::system("command -v gnuplot > /dev/null 2>&1") != 0)
      return false;
    const std::string tmp = png + ".tmp";
    const std::string script = png + ".gp";
    dem::write_file_atomic(script, "set terminal png size 900,600\nset output '" + tmp +
                                       "'\nset datafile separator ','\nset key top left\n"
                                       "set grid\nset title '" +
                                       title + "'\nset xlabel '" + xlabel + "'\nset ylabel '" +
                                       ylabel + "'\n" + body + "\n");
    const int rc = std::system(("gnuplot '" + script + "' > /dev/null 2>&1").c_str());
    std::remove(script.c_str());
    if (rc != 0 || std::rename(tmp.c_str(), png.c_str()) != 0)
    {
      std::remove(tmp.c_str());
      return false;
    }
    return true;
  }

  bool plot_stress_strain(const std::string &csv, const std::string &png, const std::string &title)
  {
    return plot_png(
        png, title, "axial strain (interior, log)", "stress (MPa)",
        "plot '" + csv +
            "' every ::1 using 2:($3/1e6) with lines lw 2 title 'interior axial stress', "
            "'' every ::1 using 2:($9/1e6) with lines lw 1 title 'section force / current area', "
            "'' every ::1 using 2:($7/1e6) with lines dt 2 title 'equivalent stress'");
  }

  bool plot_failure(const std::string &csv, const std::string &png, const std::string &title)
  {
    // columns of dem::specimen_csv: 8 nominal section stress, 18 platen strain,
    // 23 broken pairs
    return plot_png(png, title, "platen strain", "stress (MPa)",
                    "set key bottom left\nset y2label 'broken pairs'\nset y2tics\nset ytics nomirror\n"
                    "plot '" + csv +
                        "' every ::1 using 18:($8/1e6) with lines lw 2 title 'section force / "
                        "initial area', '' every ::1 using 18:23 axes x1y2 with lines dt 2 "
                        "title 'broken pairs'");
  }

  bool plot_press_shear(const std::string &csv, const std::string &png, const std::string &title,
                        double element_size)
  {
    std::ostringstream d;
    d.precision(17);
    d << element_size;
    // columns of dem::press_shear_csv: 2 slide, 3 normal, 4 shear stress, 6 welded fraction
    return plot_png(png, title, "slide of the base (d)", "stress (MPa)",
                    "set y2label 'welded fraction'\nset y2tics\nset ytics nomirror\n"
                    "set y2range [0:1.05]\nplot '" + csv + "' every ::1 using ($2/" + d.str() +
                        "):($4/1e6) with lines lw 2 title 'shear stress', '' every ::1 using ($2/" +
                        d.str() + "):($3/1e6) with lines title 'normal stress', '' every ::1 "
                        "using ($2/" + d.str() + "):6 axes x1y2 with lines dt 2 title 'welded "
                        "fraction'");
  }
} // namespace app
