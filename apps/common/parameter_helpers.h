// Small helpers shared by the ParameterHandler declarations of the apps.
#pragma once

#include <deal.II/base/parameter_handler.h>

#include <charconv>
#include <sstream>
#include <stdexcept>
#include <string>

namespace app::detail
{
  /// Shortest decimal text that reads back as exactly v (7800, 1.18e+11, 0.295):
  /// the defaults shown by --print-parameters are the struct defaults.
  inline std::string num(double v)
  {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof(buf), v);
    return std::string(buf, r.ptr);
  }

  inline std::string num(unsigned int v) { return std::to_string(v); }

  /// Enters a subsection and leaves it again on scope exit (also on throw), so
  /// that a failed parse does not leave the handler inside the subsection.
  class Subsection
  {
  public:
    Subsection(dealii::ParameterHandler &prm, const std::string &name)
        : prm_(prm)
    {
      prm_.enter_subsection(name);
    }
    ~Subsection() { prm_.leave_subsection(); }
    Subsection(const Subsection &) = delete;
    Subsection &operator=(const Subsection &) = delete;

  private:
    dealii::ParameterHandler &prm_;
  };

  [[noreturn]] inline void fail(const std::string &msg) { throw std::invalid_argument(msg); }

  /// A strictly positive double entry (a closed Patterns::Double range cannot say
  /// "> 0"); the message names Subsection/Entry, the value and the unit.
  inline double positive(dealii::ParameterHandler &prm, const std::string &section,
                         const std::string &name, const std::string &unit)
  {
    const double v = prm.get_double(name);
    if (!(v > 0.0))
    {
      std::ostringstream os;
      os << section << "/" << name << " = " << prm.get(name) << (unit.empty() ? "" : " ") << unit
         << " is invalid: it must be > 0";
      fail(os.str());
    }
    return v;
  }
} // namespace app::detail
