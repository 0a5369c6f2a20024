// The uniaxial tension / compression test of issue 5 on an FE specimen
// (specimen_test with Model = FEM): the same physical specimen as the DEM one
// (width = Width elements x d, height = Height rows x d sqrt(3)/2), the bottom
// face held in Y, the top face moved in Y at the DEM specimen's platen speed
// (same ramp), both faces free in X, the lateral faces free: a homogeneous
// uniaxial stress state. Rows and summary are the DEM specimen's structures
// (dem::SpecimenRow / SpecimenSummary, fitted by dem::fit_specimen), so
// stress_strain.csv and summary.json carry the same columns and keys.
//
// Differences from the DEM rows, by design: `strain` is the small strain
// eps_yy of the interior cells (the DEM writes log strain; at 5 % the two differ
// by 0.13 % strain, 0.3 % stress on the hardening slope); energies are per unit
// thickness times d (J), as the DEM's (thickness d).
#pragma once

#include "dem/specimen.h"
#include "fem/block.h"

namespace fem
{
  /// Runs the test (collective on comm). max_abs_szz (if given) receives the
  /// largest |sigma_zz| over all quadrature points and output rows.
  dem::SpecimenResult
  run_fe_specimen(MPI_Comm comm, const dem::Material &mat, const dem::DEMParameters &dem,
                  const FEMParameters &fp, const FESpecimenParameters &fs,
                  const dem::SpecimenParameters &sp,
                  const std::function<void(double, const dem::SpecimenRow &)> &progress = {},
                  double *max_abs_szz = nullptr);

  std::string fe_specimen_summary_json(const dem::SpecimenSummary &s, const dem::Material &mat,
                                       const dem::DEMParameters &dem, const FEMParameters &fp,
                                       const FESpecimenParameters &fs,
                                       const dem::SpecimenParameters &sp, double cell_size);
} // namespace fem
