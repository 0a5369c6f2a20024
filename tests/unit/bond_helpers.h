// Two-block scenes for the contact, welding and fracture tests: the builder lives
// in dem/press_shear.h (the press-and-shear test of specimen_test uses it too).
#pragma once

#include "dem/press_shear.h"

namespace test
{
  using dem::make_two_blocks;
  using dem::TwoBlocks;
} // namespace test
