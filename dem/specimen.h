// Uniaxial tension / compression of a rectangular DEM specimen (the material
// test of issue 2): two platens (the first and last rows) move apart or together
// at a prescribed velocity that ramps up smoothly; the lateral faces are free.
// Quantities are measured on the interior of the specimen (the middle half in
// both directions) so that the softer free faces (~0.3 d each) and the platens do
// not decide the result.
#pragma once

#include "parameters.h"
#include "system.h"

#include <functional>
#include <string>
#include <vector>

namespace dem
{
  enum class LoadMode
  {
    tension,
    compression
  };

  struct SpecimenParameters
  {
    unsigned int width_elements = 40; // elements per row (X)
    unsigned int height_rows = 80;    // rows (Y, loading direction)
    /// Rows held by each platen. One row: two or more rows moved rigidly in Y fix
    /// eps_yy = 0 inside the platen, and in plane strain (eps_zz = 0, plastic
    /// incompressibility) that forbids lateral contraction there: the grips then
    /// constrain the specimen and the axial hardening slope of a 32 x 64 specimen
    /// came out 1377 instead of 1202 MPa (1 row: 1231).
    unsigned int platen_rows = 1;
    LoadMode mode = LoadMode::tension;
    double final_strain = 0.04;       // nominal axial strain at the end
    double strain_rate = 2e4;         // 1/s, after the ramp
    double ramp_time = 2e-7;          // s, smooth start of the platen velocity
    unsigned int output_points = 400; // rows of stress_strain.csv
    /// Tension to failure: the run stops when the section force has fallen below
    /// failure_force_fraction of its maximum (or at final_strain).
    bool to_failure = false;
    double failure_force_fraction = 0.05;
    /// Rows next to each platen whose pairs never start breaking (grips): without
    /// them the specimen tears off at the platen row, the stiffest transition.
    unsigned int grip_rows = 0;
    /// Elements removed from each free face at mid-height (a notch that places the
    /// failure; a perfect specimen breaks near both grips at once).
    unsigned int notch_depth = 0;
  };

  struct SpecimenRow
  {
    double time, strain, stress, lateral_strain, lateral_stress, eps_p, axial_plastic, szz, seq;
    double section_nominal; ///< section force / (initial width x thickness)
    double section_true;    ///< section force / (current width x current thickness), mid-height
    double platen_strain;   ///< change of the platen separation / initial separation
    std::size_t breaking, broken; ///< pairs breaking now; pairs fully broken so far
    EnergyReport energy;
  };

  struct SpecimenSummary
  {
    double youngs_modulus = 0, plane_strain_modulus = 0, poisson_ratio = 0,
           in_plane_poisson_ratio = 0, yield_stress = 0, hardening_modulus = 0,
           equivalent_hardening_modulus = 0, true_section_hardening_modulus = 0,
           plastic_lateral_ratio = 0, energy_balance_error = 0, max_work = 0;
    /// RMS over the curve's rows of (stress - the analytical J2 curve's) / sigma_y
    /// (dem/j2_curve.h: small strain, uniaxial stress in the plane; compression
    /// mirrored); -1 where that curve does not apply (elastic, tabulated hardening)
    double j2_rms_distance = -1;
    std::size_t elements = 0, pairs = 0, steps = 0;
    double wall_s = 0, element_steps_per_s = 0, time_step = 0, stability_bound = 0;
    // tension to failure
    bool failed = false;
    double failure_strain = 0, ultimate_stress = 0, strain_at_ultimate = 0;
    double plastic_work_at_fracture = 0; ///< mean max side work of the pairs at Eq. 6 onset
    std::size_t breaks_started = 0, breaks_completed = 0;
    int pieces = 0;              ///< bonded pieces with more than one element
    bool platens_separated = false; ///< the two platens lie in different pieces
    double fracture_energy = 0;
  };

  struct SpecimenResult
  {
    std::vector<SpecimenRow> rows;
    SpecimenSummary summary;
    std::vector<BondEvent> events; ///< tension to failure: the fracture events
  };

  /// Runs the test. progress(fraction, row) is called at every output point.
  SpecimenResult
  run_specimen(const Material &mat, const DEMParameters &dem, const SpecimenParameters &sp,
               const std::function<void(double, const SpecimenRow &)> &progress = {});

  /// RMS distance of the rows' stress-strain curve to the analytical J2 curve, in
  /// units of sigma_y (SpecimenSummary::j2_rms_distance; -1 where it does not apply).
  double j2_rms_distance(const std::vector<SpecimenRow> &rows, const Material &mat, PlaneState ps);

  /// Fits E, nu, yield (0.2 % offset) and hardening slopes from the rows, and the
  /// curve's distance to the analytical J2 curve.
  void fit_specimen(const std::vector<SpecimenRow> &rows, const Material &mat, PlaneState ps,
                    SpecimenSummary &s);

  std::string specimen_csv(const std::vector<SpecimenRow> &rows);
  std::string specimen_summary_json(const SpecimenSummary &s, const Material &mat,
                                    const DEMParameters &dem, const SpecimenParameters &sp);
} // namespace dem
