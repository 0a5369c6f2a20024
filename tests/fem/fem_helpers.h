// Shared set-up of the FEM tests: the paper's aluminium bronze.
#pragma once

#include "fem/block.h"

namespace test
{
  inline dem::Material bronze()
  {
    dem::Material m; // rho 7800, E 118 GPa, nu 0.295, sigma_y 360 MPa, H 900 MPa
    return m;
  }
  inline const char *name(dem::PlaneState ps)
  {
    return ps == dem::PlaneState::plane_strain ? "plane strain" : "plane stress";
  }
} // namespace test
