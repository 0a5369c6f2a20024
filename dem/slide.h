// The sliding run: the scene of slide_scene.h stepped to a sliding distance, with
// the observers of issue 4 (COF at the platen, window mean, pair counts, fragments,
// energies). The app (apps/coupled_slide.cc) drives it and writes the files.
#pragma once

#include "fragments.h"
#include "slide_scene.h"
#include "system.h"

#include <string>
#include <vector>

namespace dem
{
  struct SlideRunParameters
  {
    double sliding_distance = 900e-6; ///< slide of the base to run, m
    double output_interval = 1e-6;    ///< sliding distance between output points, m
    double fragment_threshold = 0.5;  ///< k_link above which a pair joins a piece
    unsigned int cof_window = 100;    ///< output points of the COF window mean
  };

  struct SlideRow
  {
    double time = 0, distance = 0;  ///< s; slide of the base, m
    double fn = 0, ft = 0;          ///< platen normal and tangential reaction, N
    double cof = 0, cof_mean = 0;   ///< F_t / F_n and its window mean
    std::size_t fragments = 0, load_carrying = 0, rolling = 0, wedges = 0, transfer = 0;
    double mean_fragment_elements = 0;
    std::size_t lower_in_upper = 0, upper_in_lower = 0;
    PairCounts pairs;
    double welded_area = 0, broken_area = 0; ///< cumulative, m^2
    double max_speed = 0;                    ///< fastest element, m/s
    EnergyReport energy;
  };

  class SlideRun
  {
  public:
    SlideRun(const Material &mat, const DEMParameters &dem, const SlideSceneParameters &scene,
             const SlideRunParameters &run);

    System sys;
    SlideScene scene;
    SlideSceneParameters scene_prm;
    SlideRunParameters run_prm;
    std::vector<SlideRow> rows;

    double distance() const { return distance_; }
    double end_time() const { return t_end_; }
    double fraction() const { return sys.time / t_end_; }
    bool done() const { return sys.time >= t_end_ - 0.5 * sys.dt(); }
    /// Steps to the next output time (the last one ends at end_time()).
    void step_to_next_output();
    /// Evaluates the observers now and appends a row (fragments analysed; the
    /// analysis is kept: last_analysis()).
    const SlideRow &observe();
    const BodyAnalysis &last_analysis() const { return last_; }
    /// The body and fragment analysis of the current state.
    BodyAnalysis analysis() const;

  private:
    double distance_ = 0.0, t_end_ = 0.0, dt_out_ = 0.0, next_out_ = 0.0;
    BodyAnalysis last_;
  };
} // namespace dem
