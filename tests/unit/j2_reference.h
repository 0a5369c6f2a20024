// The analytical J2 reference curve (dem/j2_curve.h) under the tests' name.
#pragma once

#include "dem/j2_curve.h"

namespace test
{
  using dem::j2_curve;
} // namespace test
