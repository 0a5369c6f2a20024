// A small writer for the flat summary.json files of the apps (one object, keys in
// the order added, numbers with 10 significant digits).
#pragma once

#include "parameters.h"

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace dem
{
  class JsonObject
  {
  public:
    JsonObject &num(const std::string &key, double v)
    {
      std::ostringstream os;
      os.precision(10);
      os << v;
      return add(key, os.str());
    }
    JsonObject &text(const std::string &key, const std::string &v)
    {
      return add(key, "\"" + v + "\"");
    }
    JsonObject &flag(const std::string &key, bool v) { return add(key, v ? "true" : "false"); }
    /// The contact, welding and fracture parameters every output records.
    JsonObject &interaction(const InteractionParameters &ip)
    {
      return flag("contacts", ip.contacts)
          .num("friction_coefficient", ip.friction)
          .flag("welding", ip.welding)
          .num("weld_p0_Pa", ip.weld_p0)
          .num("weld_w0_J_per_m3", ip.weld_w0)
          .num("weld_p1_Pa", ip.weld_p1)
          .num("weld_w1_J_per_m3", ip.weld_w1)
          .flag("fracture", ip.fracture)
          .num("w_fract_J_per_m3", ip.w_fract)
          .num("eps_fract_max", ip.eps_fract_max);
    }
    /// Size and speed of a run.
    JsonObject &run(std::size_t elements, std::size_t steps, double wall_s, double eps)
    {
      return num("elements", static_cast<double>(elements))
          .num("steps", static_cast<double>(steps))
          .num("wall_s", wall_s)
          .num("element_steps_per_s", eps);
    }
    std::string str() const
    {
      std::string s = "{\n";
      for (std::size_t k = 0; k < items_.size(); ++k)
        s += "  " + items_[k] + (k + 1 < items_.size() ? ",\n" : "\n");
      return s + "}\n";
    }

  private:
    JsonObject &add(const std::string &key, const std::string &value)
    {
      items_.push_back("\"" + key + "\": " + value);
      return *this;
    }
    std::vector<std::string> items_;
  };
} // namespace dem
