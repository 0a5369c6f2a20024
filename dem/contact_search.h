// Contact search (issue 3): cell lists with a skin distance, periodic in X (and
// optionally Y). The candidate list holds every pair of elements closer than
// cut = 2 R_max + skin when it was built; it is rebuilt only when some element has
// moved more than skin / 2 since then, so between rebuilds it contains every pair
// that can be in contact (r < R_i + R_j). Debug builds check each rebuild against
// brute force.
#pragma once

#include "box.h"
#include "state.h"

#include <utility>
#include <vector>

namespace dem
{
  class ContactSearch
  {
  public:
    /// skin > 0 in m; max_radius the largest element radius.
    void setup(double max_radius, double skin);

    /// Rebuilds the candidate list if needed (or if force); returns true if it did.
    bool update(const Elements &e, const Box &box, bool force = false);
    /// Largest displacement of an element since the last rebuild, as found by the
    /// last update() that did not rebuild (0 after a rebuild).
    double max_displacement() const { return max_disp_; }
    double skin() const { return skin_; }

    /// Candidate pairs (i < j, local indices), sorted.
    const std::vector<std::pair<int, int>> &candidates() const { return candidates_; }
    double cutoff() const { return cut_; }
    std::size_t rebuilds() const { return rebuilds_; }

    /// All pairs closer than cut (i < j, sorted), by brute force.
    static std::vector<std::pair<int, int>> brute_force(const Elements &e, const Box &box,
                                                        double cut);

    /// The search's state, for checkpoints (dem/checkpoint.h): when it rebuilds
    /// next depends on the positions at the last rebuild.
    template <class Archive>
    void checkpoint(Archive &ar)
    {
      ar(skin_), ar(cut_), ar(rebuilds_), ar(max_disp_), ar(x0_), ar(y0_), ar(candidates_);
      ar(head_), ar(next_);
    }

  private:
    void rebuild(const Elements &e, const Box &box);

    double skin_ = 0.0, cut_ = 0.0;
    std::size_t rebuilds_ = 0;
    double max_disp_ = 0.0;
    Vec x0_, y0_; // positions at the last rebuild
    std::vector<std::pair<int, int>> candidates_;
    std::vector<int> head_, next_; // cell lists (kept to avoid allocation)
  };
} // namespace dem
