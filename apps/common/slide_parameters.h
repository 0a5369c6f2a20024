// ParameterHandler declarations of the sliding scene (coupled_slide): subsections
// Model, Scene, Loading, Run, Coupling, and Output's sliding entries.
#pragma once

#include "coupling/parameters.h"
#include "dem/slide.h"
#include "dem/stages.h"

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace app
{
  struct SlideOutputParameters
  {
    double output_interval = 1e-6;    ///< sliding distance between output rows, m
    std::vector<double> snapshots;    ///< sliding distances of snapshots and pictures, m
    double fragment_threshold = 0.5;  ///< k_link above which a pair joins a piece
    dem::StageParameters stages;      ///< stage detection of the COF curve
    /// sliding distance between checkpoints, m (0: none but at a wall-time stop)
    double checkpoint_interval = 0.0;
  };

  struct SlideParameters
  {
    std::string model = "coupled";
    coupling::CoupledSlideParameters coupling; ///< subsection Coupling (Model = coupled)
    dem::SlideSceneParameters scene;
    dem::SlideRunParameters run;
    SlideOutputParameters out;
    unsigned long max_steps = 0;
    double pilot_fraction = 0.1; ///< coupled_slide --pilot: share of the slide it runs
    /// wall time after which the run stops with a checkpoint, s (0: none)
    double wall_time_limit = 0.0;
  };

  void declare_slide(dealii::ParameterHandler &prm);
  /// Throws std::invalid_argument naming Subsection/Entry on bad input; dt is the
  /// DEM time step (for the Run/Max steps check).
  SlideParameters parse_slide(dealii::ParameterHandler &prm);
} // namespace app
