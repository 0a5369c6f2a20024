// The coupled column of the handshake tests lives in coupling/column.h (wave_test
// uses it too); the tests call it test::Column.
#pragma once

#include "coupling/column.h"
#include "fem_helpers.h"

namespace test
{
  using coupling::Column;
  using coupling::for_each_fe_entry;

  /// The initial velocity of the coupled vibration tests (amplitude a, m/s):
  /// v_x = a sin(pi y / top) cos(2 pi x / L), v_y = a sin(pi y / (2 top)), top
  /// the DEM's top row.
  inline std::function<dealii::Tensor<1, 2>(const dealii::Point<2> &)>
  vibration_velocity(const Column &c, double a)
  {
    const double top = c.y_a() + c.dem_rows * c.row(), L = c.length();
    return [=](const dealii::Point<2> &p)
    {
      dealii::Tensor<1, 2> v;
      v[0] = a * std::sin(M_PI * p[1] / top) * std::cos(2 * M_PI * p[0] / L);
      v[1] = a * std::sin(0.5 * M_PI * p[1] / top);
      return v;
    };
  }
} // namespace test
