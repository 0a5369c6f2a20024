// Bodies and fragments: connected components of the bonded pairs (DESIGN.md 7;
// issue 4 builds the wear-particle analysis on it). Two elements belong to one
// piece if a chain of pairs with k_link > threshold joins them.
#pragma once

#include "system.h"

#include <vector>

namespace dem
{
  struct Components
  {
    std::vector<int> label;      ///< component of each element, 0 .. count-1
    std::vector<std::size_t> size; ///< elements per component
    int count = 0;
  };

  /// Connected components of the pairs with k_link > threshold (union-find with
  /// path halving; labels numbered by the lowest element index of each piece).
  Components bonded_components(const System &s, double threshold = 0.5);
} // namespace dem

namespace dem
{
  /// Classification of a third-body fragment (rules in analyze_fragments).
  enum class FragmentClass : std::uint8_t
  {
    rolling,  ///< free, near-equiaxed, rotating
    wedge,    ///< bonded to one body or moving with it (a protruding lump)
    transfer, ///< material of one body bonded to the other
    free      ///< none of the above (free, not rolling)
  };
  const char *fragment_class_name(FragmentClass c);

  struct FragmentInfo
  {
    int component = -1;
    std::size_t elements = 0, from_lower = 0, from_upper = 0; ///< count and origins
    double area = 0, d_eq = 0, aspect = 1;  ///< m^2 (in plane), m, sqrt(I_max / I_min)
    double cx = 0, cy = 0, vx = 0, vy = 0;   ///< centroid and its velocity
    double omega = 0;                        ///< rigid-body angular velocity, rad/s
    std::size_t bonds_lower = 0, bonds_upper = 0;       ///< pairs 0 < k_link <= threshold
    std::size_t contacts_lower = 0, contacts_upper = 0; ///< touching unlinked pairs
    bool load_carrying = false; ///< touches (bond or contact) both bodies
    FragmentClass cls = FragmentClass::free;
  };

  struct BodyAnalysis
  {
    Components components;
    int lower = -1, upper = -1; ///< components of the two bodies (equal: seized)
    std::vector<FragmentInfo> fragments;
    std::size_t lower_in_upper = 0, upper_in_lower = 0; ///< transferred elements
  };

  /// Bodies and third-body fragments. The lower body is the component holding
  /// base_member, the upper body the one holding platen_member; every other
  /// component is a fragment. Rules:
  ///  - rolling: no bond (k_link > 0) to either body, aspect ratio <= 2, and
  ///    |omega| >= 0.2 speed / d_eq (rolling between surfaces that slide at
  ///    `speed` turns at about speed / d_eq);
  ///  - transfer: bonded to one body only and mostly made of the other body's
  ///    material;
  ///  - wedge: bonded to one body only, or moving with one body (velocity within
  ///    0.2 speed of it: the lower body moves at speed, the upper one rests);
  ///  - free otherwise.
  BodyAnalysis analyze_fragments(const System &s, std::size_t base_member,
                                 std::size_t platen_member, double threshold, double speed);

  /// The size distribution of a set of fragments (issue 7's accuracy measures:
  /// studies compare these scalars): the median and 90th percentile of the
  /// element count and of the equivalent diameter (nearest rank: the smallest
  /// value with at least that share of the fragments at or below it; 0 for no
  /// fragments), and the counts in element-count bins 1, 2, 3-4, 5-8, 9-16, 17+.
  struct FragmentSizes
  {
    double elements_p50 = 0, elements_p90 = 0, d_eq_p50 = 0, d_eq_p90 = 0;
    std::size_t bins[6] = {0, 0, 0, 0, 0, 0};
    static constexpr const char *bin_names[6] = {"1", "2", "3_4", "5_8", "9_16", "17_up"};
  };
  FragmentSizes fragment_sizes(const std::vector<FragmentInfo> &fragments);
} // namespace dem
