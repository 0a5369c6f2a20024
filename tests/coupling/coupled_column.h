// The coupled column of the handshake tests lives in coupling/column.h (wave_test
// uses it too); the tests call it test::Column.
#pragma once

#include "coupling/column.h"
#include "fem_helpers.h"

namespace test
{
  using coupling::Column;
  using coupling::for_each_fe_entry;
} // namespace test
