// Stages of a friction run from its COF curve (the source paper, section 3, Fig. 6):
// stage I, the surfaces "match" and the COF rises (above 1 in plane stress); stage II,
// competitive growth of the fragments, the COF falls to the stationary level; stage
// III, steady-state friction, the COF varies about a constant mean.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace dem
{
  struct StageParameters
  {
    /// points of the centred moving mean the rules look at (at most a tenth of the
    /// curve is used, so a short run is not smoothed flat)
    unsigned int window = 100;
    /// stage III: the moving mean stays within this fraction of the stage's mean COF
    double band = 0.15;
    /// stage III must cover at least this fraction of the sliding distance
    double min_stage_iii = 0.25;
  };

  struct StageSplit
  {
    bool peak_found = false;    ///< stage I ends at a distinct peak of the moving mean
    bool steady_found = false;  ///< stage III was reached
    double stage_i_end = 0.0;   ///< sliding distance, m (0 if no distinct peak)
    double stage_iii_start = 0.0; ///< sliding distance, m (the end of the run if not reached)
    double mean_cof[3] = {0.0, 0.0, 0.0}; ///< mean instantaneous COF of stages I-III
    std::size_t points[3] = {0, 0, 0};    ///< output points in each stage
    std::size_t window_used = 0;
    /// stage III could not be called anywhere because three standard errors of the
    /// moving mean exceed the band; window_needed points would resolve it
    bool noise_limited = false;
    std::size_t window_needed = 0;
    /// "I, II, III", "I, II (III not reached)", "II, III (no distinct stage I peak)", ...
    std::string description() const;
  };

  /// Splits the curve (distance s, instantaneous COF c; equal output spacing
  /// assumed) into stages by these rules, on the centred moving mean m of
  /// w = min(window, max(5, n / 10)) points (full windows only):
  ///  - stage III starts at the first point j for which every later full-window m_k
  ///    lies within band x M_j of M_j, the mean of c from j to the end, the
  ///    least-squares line through c from j on changes by no more than that across the
  ///    rest (a slow drift is not steady: a ramp from 0 stays within +-12.5 % of its
  ///    mean over its last quarter), the bound on m widened by three standard errors
  ///    of m (sd / sqrt(w), sd of c from j on; where those exceed the band itself the
  ///    band cannot be resolved and j is not called steady), and the rest of the run
  ///    covers at least min_stage_iii of the slide;
  ///  - stage I ends at the largest m before stage III starts (the first half of the
  ///    run if stage III is not reached), if it exceeds the stationary level
  ///    (M_j, or the last full-window m) by more than the band plus three standard
  ///    errors of m (sd of the whole curve): a distinct peak.
  ///    Otherwise there is no stage I and stage II starts at 0;
  ///  - stage II lies between the two.
  /// Points with s <= 0 (the ramp's first row) are left out.
  StageSplit detect_stages(const std::vector<double> &s, const std::vector<double> &c,
                           const StageParameters &prm = {});
} // namespace dem
