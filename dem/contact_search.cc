#include "contact_search.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dem
{
  void ContactSearch::setup(double max_radius, double skin)
  {
    if (!(skin > 0.0) || !(max_radius > 0.0))
      throw std::invalid_argument("DEM/Contact skin and the element radius must be > 0");
    skin_ = skin;
    cut_ = 2.0 * max_radius + skin;
    x0_.clear();
    candidates_.clear();
    rebuilds_ = 0;
  }

  bool ContactSearch::update(const Elements &e, const Box &box, bool force)
  {
    const std::size_t n = e.size();
    bool need = force || x0_.size() != n;
    if (!need)
    {
      const double lim2 = 0.25 * skin_ * skin_;
      double m2 = 0.0;
      for (std::size_t k = 0; k < n && !need; ++k)
      {
        double dx = e.x[k] - x0_[k], dy = e.y[k] - y0_[k];
        box.minimum_image(dx, dy);
        m2 = std::max(m2, dx * dx + dy * dy);
        need = m2 > lim2;
      }
      max_disp_ = std::sqrt(m2);
    }
    if (!need)
      return false;
    max_disp_ = 0.0;
    rebuild(e, box);
#ifndef NDEBUG
    if (candidates_ != brute_force(e, box, cut_))
      throw std::logic_error("ContactSearch: cell-list candidates differ from brute force");
#endif
    return true;
  }

  void ContactSearch::rebuild(const Elements &e, const Box &box)
  {
    const std::size_t n = e.size();
    x0_.assign(e.x.begin(), e.x.end());
    y0_.assign(e.y.begin(), e.y.end());
    candidates_.clear();
    ++rebuilds_;
    if (n == 0)
      return;
    double xmin = e.x[0], xmax = e.x[0], ymin = e.y[0], ymax = e.y[0];
    for (std::size_t k = 1; k < n; ++k)
    {
      xmin = std::min(xmin, e.x[k]), xmax = std::max(xmax, e.x[k]);
      ymin = std::min(ymin, e.y[k]), ymax = std::max(ymax, e.y[k]);
    }
    if (box.periodic_x)
      xmin = 0.0, xmax = box.lx;
    if (box.periodic_y)
      ymin = 0.0, ymax = box.ly;
    else if (box.ly > 0.0)
    {
      // the grid covers at most the box and half its height around it: an element
      // thrown far out would otherwise stretch it to millions of cells (measured: a
      // 90 x 175,000 grid refilled every step). Elements outside are clamped into the
      // edge cells, which keeps every pair within the cut-off in neighbouring cells.
      ymin = std::max(ymin, -0.5 * box.ly);
      ymax = std::min(ymax, 1.5 * box.ly);
    }
    if (!box.periodic_x && box.lx > 0.0)
    {
      xmin = std::max(xmin, -0.5 * box.lx);
      xmax = std::min(xmax, 1.5 * box.lx);
    }
    // cells at least cut wide; periodic directions with fewer than 3 cells would
    // visit a cell twice: the duplicates are removed below
    const long ncx = std::max(1L, static_cast<long>((xmax - xmin) / cut_));
    const long ncy = std::max(1L, static_cast<long>((ymax - ymin) / cut_));
    const double cx = std::max((xmax - xmin) / static_cast<double>(ncx), cut_);
    const double cy = std::max((ymax - ymin) / static_cast<double>(ncy), cut_);
    head_.assign(static_cast<std::size_t>(ncx * ncy), -1);
    next_.assign(n, -1);
    auto cell = [&](std::size_t k, long &ix, long &iy)
    {
      double x = e.x[k], y = e.y[k];
      box.wrap(x, y);
      ix = std::clamp(static_cast<long>(std::floor((x - xmin) / cx)), 0L, ncx - 1);
      iy = std::clamp(static_cast<long>(std::floor((y - ymin) / cy)), 0L, ncy - 1);
    };
    for (std::size_t k = 0; k < n; ++k)
    {
      long ix, iy;
      cell(k, ix, iy);
      const std::size_t c = static_cast<std::size_t>(iy * ncx + ix);
      next_[k] = head_[c];
      head_[c] = static_cast<int>(k);
    }
    const double cut2 = cut_ * cut_;
    for (std::size_t a = 0; a < n; ++a)
    {
      long ix, iy;
      cell(a, ix, iy);
      for (long oy = -1; oy <= 1; ++oy)
        for (long ox = -1; ox <= 1; ++ox)
        {
          long jx = ix + ox, jy = iy + oy;
          if (box.periodic_x)
            jx = (jx + ncx) % ncx;
          if (box.periodic_y)
            jy = (jy + ncy) % ncy;
          if (jx < 0 || jy < 0 || jx >= ncx || jy >= ncy)
            continue;
          for (int b = head_[static_cast<std::size_t>(jy * ncx + jx)]; b >= 0; b = next_[b])
          {
            if (static_cast<std::size_t>(b) <= a)
              continue;
            double dx = e.x[b] - e.x[a], dy = e.y[b] - e.y[a];
            box.minimum_image(dx, dy);
            if (dx * dx + dy * dy < cut2)
              candidates_.emplace_back(static_cast<int>(a), b);
          }
        }
    }
    std::sort(candidates_.begin(), candidates_.end());
    if (ncx < 3 || ncy < 3)
      candidates_.erase(std::unique(candidates_.begin(), candidates_.end()), candidates_.end());
  }

  std::vector<std::pair<int, int>> ContactSearch::brute_force(const Elements &e, const Box &box,
                                                              double cut)
  {
    std::vector<std::pair<int, int>> out;
    const std::size_t n = e.size();
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b)
      {
        double dx = e.x[b] - e.x[a], dy = e.y[b] - e.y[a];
        box.minimum_image(dx, dy);
        if (dx * dx + dy * dy < cut * cut)
          out.emplace_back(static_cast<int>(a), static_cast<int>(b));
      }
    return out;
  }
} // namespace dem
