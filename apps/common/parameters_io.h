// ParameterHandler declarations and parsers for the plain parameter structs of
// dem/ (dem/parameters.h, dem/specimen.h). dem/ itself stays free of deal.II.
//
// Usage (all functions expect the handler at the top level of its subsection
// tree and leave it there, also when they throw):
//   declare_material(prm); declare_dem(prm); ...      // before parsing
//   prm.parse_input(file);                             // (app::run_app does this)
//   const dem::Material m = parse_material(prm);       // after parsing
//
// Out-of-range values are rejected by ParameterHandler itself (the patterns
// carry the ranges). The parse_* functions additionally reject what a closed
// Patterns::Double range cannot express (strict bounds such as "> 0" or
// -1 < nu < 0.5) by throwing std::invalid_argument whose message starts with
// "Subsection/Entry".
#pragma once

#include "dem/parameters.h"
#include "dem/press_shear.h"
#include "dem/specimen.h"
#include "fem/parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <utility>
#include <vector>

namespace app
{
  /// subsection Output (shared by all apps).
  struct OutputParameters
  {
    std::string directory = "output"; ///< directory for all files of a run
    bool picture = true;              ///< write a PNG plot via gnuplot if available
  };

  /// subsection Material: Density, Youngs modulus, Poisson ratio, Yield stress,
  /// Hardening modulus, Hardening table, Plasticity.
  void declare_material(dealii::ParameterHandler &prm);
  dem::Material parse_material(dealii::ParameterHandler &prm);

  /// subsection DEM: Element size, Plane state, Face area, Time step factor,
  /// Time step, Damping ratio, Plane stress passes, Plane stress tolerance.
  void declare_dem(dealii::ParameterHandler &prm);
  dem::DEMParameters parse_dem(dealii::ParameterHandler &prm);

  /// subsections Contact (Enable, Friction coefficient, Skin), Cold welding (Enable,
  /// Pressure threshold p0, Work at p0, Pressure p1, Work at p1) and Fracture
  /// (Enable, Work to fracture, Fracture strain): dem::InteractionParameters, put into
  /// the DEM parameters by parse_interaction.
  void declare_interaction(dealii::ParameterHandler &prm);
  void parse_interaction(dealii::ParameterHandler &prm, dem::DEMParameters &dem);

  /// The load of specimen_test (subsection Specimen, entry Load).
  enum class SpecimenTest
  {
    tension,
    compression,
    tension_to_failure,
    press_and_shear
  };

  /// subsection Specimen: Width elements, Height rows, Platen rows, Load,
  /// Final strain, Strain rate, Ramp time, Output points, Grip rows, Notch depth.
  void declare_specimen(dealii::ParameterHandler &prm);
  dem::SpecimenParameters parse_specimen(dealii::ParameterHandler &prm, SpecimenTest &test);

  /// Specimen/Model: which model specimen_test runs.
  enum class SpecimenModel
  {
    dem,
    fem
  };
  SpecimenModel parse_specimen_model(dealii::ParameterHandler &prm);

  /// subsection FEM: Cell size, Growth ratio, Max cell size, Time step factor,
  /// Time step, Damping ratio, B-bar (the FE specimen and, later, the bulk blocks).
  void declare_fem(dealii::ParameterHandler &prm);
  void parse_fem(dealii::ParameterHandler &prm, fem::FEMParameters &fp,
                 fem::FESpecimenParameters &fs);

  /// subsection Press and shear: Width elements, Block rows, Pressure, Press time,
  /// Hold time, Shear speed, Speed ramp, Shear distance, Output points.
  void declare_press_shear(dealii::ParameterHandler &prm);
  dem::PressShearParameters parse_press_shear(dealii::ParameterHandler &prm);

  /// subsection Output: Directory, Picture.
  void declare_output(dealii::ParameterHandler &prm);
  OutputParameters parse_output(dealii::ParameterHandler &prm);

  /// Parses "eps:sigma, eps:sigma, ..." (empty or blank: empty table). Throws
  /// std::invalid_argument naming "Material/Hardening table" if malformed.
  /// Monotonicity of eps is checked by dem::HardeningCurve.
  std::vector<std::pair<double, double>> parse_hardening_table(const std::string &text);
} // namespace app
