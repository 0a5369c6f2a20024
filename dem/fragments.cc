#include "fragments.h"

#include <algorithm>
#include <cmath>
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

#include <cmath>

namespace dem
{
  const char *fragment_class_name(FragmentClass c)
  {
    switch (c)
    {
      case FragmentClass::rolling:
        return "rolling";
      case FragmentClass::wedge:
        return "wedge";
      case FragmentClass::transfer:
        return "transfer";
      default:
        return "free";
    }
  }

  BodyAnalysis analyze_fragments(const System &s, std::size_t base_member,
                                 std::size_t platen_member, double threshold, double speed)
  {
    BodyAnalysis b;
    b.components = bonded_components(s, threshold);
    const Components &c = b.components;
    b.lower = c.label[base_member];
    b.upper = c.label[platen_member];
    // fragment index of each component (-1: a body)
    std::vector<int> frag(static_cast<std::size_t>(c.count), -1);
    for (int k = 0; k < c.count; ++k)
      if (k != b.lower && k != b.upper)
      {
        frag[static_cast<std::size_t>(k)] = static_cast<int>(b.fragments.size());
        FragmentInfo f;
        f.component = k;
        b.fragments.push_back(f);
      }
    const double lx = s.box.lx;
    // centroids with periodic unwrapping about the first element of each fragment
    std::vector<double> ref_x(b.fragments.size(), 0.0);
    std::vector<char> has_ref(b.fragments.size(), 0);
    std::vector<double> mass(b.fragments.size(), 0.0);
    for (std::size_t e = 0; e < s.e.size(); ++e)
    {
      const int lab = c.label[e];
      const bool lower_origin = s.e.origin[e] == static_cast<std::uint8_t>(Origin::lower);
      if (lab == b.upper && lower_origin)
        ++b.lower_in_upper;
      if (lab == b.lower && !lower_origin)
        ++b.upper_in_lower;
      const int fi = frag[static_cast<std::size_t>(lab)];
      if (fi < 0)
        continue;
      FragmentInfo &f = b.fragments[static_cast<std::size_t>(fi)];
      double x = s.e.x[e];
      if (!has_ref[fi])
        ref_x[fi] = x, has_ref[fi] = 1;
      if (s.box.periodic_x)
        x = ref_x[fi] + (x - ref_x[fi]) - lx * std::round((x - ref_x[fi]) / lx);
      const double m = s.e.mass[e];
      ++f.elements;
      (lower_origin ? f.from_lower : f.from_upper) += 1;
      f.area += s.e.volume0[e] / s.prm.element_size;
      f.cx += m * x, f.cy += m * s.e.y[e];
      f.vx += m * s.e.vx[e], f.vy += m * s.e.vy[e];
      mass[fi] += m;
    }
    for (std::size_t fi = 0; fi < b.fragments.size(); ++fi)
    {
      FragmentInfo &f = b.fragments[fi];
      f.cx /= mass[fi], f.cy /= mass[fi], f.vx /= mass[fi], f.vy /= mass[fi];
      f.d_eq = std::sqrt(4.0 * f.area / M_PI);
    }
    // inertia tensor and angular momentum about the centroids
    std::vector<double> ixx(b.fragments.size(), 0.0), iyy(ixx), ixy(ixx), lz(ixx), i0(ixx);
    for (std::size_t e = 0; e < s.e.size(); ++e)
    {
      const int fi = frag[static_cast<std::size_t>(c.label[e])];
      if (fi < 0)
        continue;
      const FragmentInfo &f = b.fragments[static_cast<std::size_t>(fi)];
      double rx = s.e.x[e] - f.cx, ry = s.e.y[e] - f.cy;
      if (s.box.periodic_x)
        rx -= lx * std::round(rx / lx);
      const double m = s.e.mass[e];
      ixx[fi] += m * rx * rx, iyy[fi] += m * ry * ry, ixy[fi] += m * rx * ry;
      lz[fi] += m * (rx * (s.e.vy[e] - f.vy) - ry * (s.e.vx[e] - f.vx)) +
                s.e.inertia[e] * s.e.omega[e];
      i0[fi] += m * (rx * rx + ry * ry) + s.e.inertia[e];
    }
    for (std::size_t fi = 0; fi < b.fragments.size(); ++fi)
    {
      FragmentInfo &f = b.fragments[fi];
      f.omega = lz[fi] / i0[fi];
      // second moments of the element positions plus each element's own, 5/18 m R^2
      // per axis (so a single element is round)
      const double a = ixx[fi], cc = iyy[fi], bb = ixy[fi];
      const double tr = 0.5 * (a + cc), df = std::sqrt(0.25 * (a - cc) * (a - cc) + bb * bb);
      const double r = s.e.radius[static_cast<std::size_t>(0)];
      const double own = 5.0 / 18.0 * mass[fi] * r * r;
      const double l1 = tr + df + own, l2 = tr - df + own;
      f.aspect = l2 > 0.0 ? std::sqrt(l1 / l2) : 1e9;
    }
    // bonds and contacts to the bodies
    for (std::size_t k = 0; k < s.p.size(); ++k)
    {
      const int la = c.label[static_cast<std::size_t>(s.p.i[k])];
      const int lb = c.label[static_cast<std::size_t>(s.p.j[k])];
      if (la == lb)
        continue;
      const int fa = frag[static_cast<std::size_t>(la)], fb = frag[static_cast<std::size_t>(lb)];
      const bool touching = s.p.r[k] < s.e.radius[s.p.i[k]] + s.e.radius[s.p.j[k]];
      const double kl = s.p.k_link[k];
      const bool bond = s.p.stage[k] != static_cast<std::uint8_t>(PairStage::unlinked) && kl > 0;
      auto add = [&](int fi, int other)
      {
        if (fi < 0 || (other != b.lower && other != b.upper))
          return;
        FragmentInfo &f = b.fragments[static_cast<std::size_t>(fi)];
        const bool low = other == b.lower;
        if (bond)
          ++(low ? f.bonds_lower : f.bonds_upper);
        else if (touching)
          ++(low ? f.contacts_lower : f.contacts_upper);
      };
      add(fa, lb);
      add(fb, la);
    }
    for (FragmentInfo &f : b.fragments)
    {
      const bool touch_l = f.bonds_lower + f.contacts_lower > 0;
      const bool touch_u = f.bonds_upper + f.contacts_upper > 0;
      f.load_carrying = touch_l && touch_u;
      const bool bl = f.bonds_lower > 0, bu = f.bonds_upper > 0;
      const double vrel_lower = std::hypot(f.vx - speed, f.vy), vrel_upper = std::hypot(f.vx, f.vy);
      if (!bl && !bu && f.aspect <= 2.0 && std::abs(f.omega) >= 0.2 * speed / f.d_eq)
        f.cls = FragmentClass::rolling;
      else if (bl != bu &&
               ((bl && f.from_upper > f.from_lower) || (bu && f.from_lower > f.from_upper)))
        f.cls = FragmentClass::transfer;
      else if (bl != bu || vrel_lower < 0.2 * speed || vrel_upper < 0.2 * speed)
        f.cls = FragmentClass::wedge;
      else
        f.cls = FragmentClass::free;
    }
    return b;
  }

  FragmentSizes fragment_sizes(const std::vector<FragmentInfo> &fragments)
  {
    FragmentSizes out;
    const std::size_t n = fragments.size();
    if (n == 0)
      return out;
    std::vector<double> el, d;
    for (const auto &f : fragments)
    {
      el.push_back(static_cast<double>(f.elements)), d.push_back(f.d_eq);
      const std::size_t m = f.elements;
      const int b = m <= 1 ? 0 : m == 2 ? 1 : m <= 4 ? 2 : m <= 8 ? 3 : m <= 16 ? 4 : 5;
      ++out.bins[b];
    }
    std::sort(el.begin(), el.end());
    std::sort(d.begin(), d.end());
    // nearest rank: the ceil(q n)-th smallest value
    auto rank = [n](double q)
    { return static_cast<std::size_t>(std::max(1.0, std::ceil(q * static_cast<double>(n)))) - 1; };
    out.elements_p50 = el[rank(0.5)], out.elements_p90 = el[rank(0.9)];
    out.d_eq_p50 = d[rank(0.5)], out.d_eq_p90 = d[rank(0.9)];
    return out;
  }
} // namespace dem
