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
