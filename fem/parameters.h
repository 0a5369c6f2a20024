// Plain parameter structs of the FEM bulk (no deal.II types): the
// ParameterHandler declarations live in apps/common/parameters_io.cc.
#pragma once

#include "dem/parameters.h"

#include <string>

namespace fem
{
  enum class FineFace
  {
    top,
    bottom,
    none
  };

  /// The block's mesh: X uniform with cell size `face_size`; Y graded from the
  /// fine face (cell height face_size) by growth_ratio per row up to max_size.
  struct MeshParameters
  {
    double length = 200e-6; ///< X, m
    double height = 100e-6; ///< Y, m
    double y0 = 0.0;        ///< Y of the bottom face, m
    double face_size = 2e-6;   ///< cell size in X, and in Y at the fine face (unless face_height)
    /// Cell height at the fine face if > 0 (else face_size): lets the FE rows
    /// follow the DEM rows (d sqrt(3)/2 apart) in an overlap band.
    double face_height = 0.0;
    double growth_ratio = 1.2; ///< >= 1
    /// Rows of the face height next to the fine face before the grading starts
    /// (an overlap band's rows must follow the DEM rows; 0 and 1 are the same).
    unsigned int uniform_rows = 0;
    double max_size = 16e-6;   ///< cap of the cell height, m (>= face_size)
    FineFace fine_face = FineFace::top;
    bool periodic = true; ///< periodic in X (left and right faces joined)
    /// Pseudo-random interior vertex shift as a fraction of the smallest cell size (0 =
    /// rectangles; the patch test uses it to make general quadrilaterals).
    double distortion = 0.0;
  };

  struct FEMParameters
  {
    dem::PlaneState plane_state = dem::PlaneState::plane_stress;
    double time_step_factor = 0.8; ///< dt = factor x bound (0.9 h_min / c_p; if time_step == 0)
    double time_step = 0.0;        ///< prescribed dt in s (refused above the bound)
    /// alpha in 1/s: damping force -alpha m v. It drags rigid motion too (a
    /// specimen stretched at 2e4 1/s with alpha at 10 % of its lowest mode lost
    /// 13 MPa, 3 %, of axial stress to it): for tests of free vibration only.
    double mass_damping = 0.0;
    /// beta in s: damping force -beta K v (Rayleigh, stiffness-proportional; acts
    /// on deformation rates only, like the DEM's pair damping). Lowers the stable
    /// time step to 2/w_max (sqrt(1 + z^2) - z), z = beta w_max / 2.
    double stiffness_damping = 0.0;
    bool bbar = true;              ///< mean dilatation in plane strain (ignored in plane stress)
  };

  struct FESpecimenParameters
  {
    double cell_size = 0;      ///< 0: 2 d
    double growth_ratio = 1.0; ///< grading from the bottom face (1 = uniform)
    double max_size = 0;       ///< 0: 4 x cell size
    /// If not empty: VTU snapshots fem_0000 (start) and fem_0001 (end) there.
    std::string snapshot_directory;
    double damping_ratio = 0.02; ///< of the lowest axial mode, as stiffness damping (0.05 costs 2.9x the steps for the same fits)
  };

} // namespace fem
