#include "fragments.h"

#include <numeric>

namespace dem
{
  Components bonded_components(const System &s, double threshold)
  {
    const std::size_t n = s.e.size();
    std::vector<std::size_t> parent(n);
    std::iota(parent.begin(), parent.end(), std::size_t{0});
    auto find = [&](std::size_t a)
    {
      while (parent[a] != a)
        a = parent[a] = parent[parent[a]];
      return a;
    };
    for (std::size_t k = 0; k < s.p.size(); ++k)
    {
      const double kl =
          s.p.stage[k] == static_cast<std::uint8_t>(PairStage::linked) ? 1.0 : s.p.k_link[k];
      if (!(kl > threshold))
        continue;
      const std::size_t a = find(static_cast<std::size_t>(s.p.i[k]));
      const std::size_t b = find(static_cast<std::size_t>(s.p.j[k]));
      if (a != b)
        parent[a < b ? b : a] = a < b ? a : b; // the lower index is the root
    }
    Components c;
    c.label.assign(n, -1);
    std::vector<int> id(n, -1);
    for (std::size_t k = 0; k < n; ++k)
    {
      const std::size_t r = find(k);
      if (id[r] < 0)
      {
        id[r] = c.count++;
        c.size.push_back(0);
      }
      c.label[k] = id[r];
      ++c.size[static_cast<std::size_t>(id[r])];
    }
    return c;
  }
} // namespace dem
