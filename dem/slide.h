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
    /// > 0: press only (issue 6's equivalence test): the base does not slide, the
    /// run lasts the pressure ramp plus this hold time (s), 200 output rows
    double press_hold = 0.0;
  };

  struct SlideRow
  {
    double time = 0, distance = 0;  ///< s; slide of the base, m
    double fn = 0, ft = 0;          ///< platen normal and tangential reaction, N
    double approach = 0;            ///< downward displacement of the top, m
    double cof = 0;                 ///< F_t / F_n at the output step (the paper's instantaneous COF)
    /// the platen forces averaged over every step of the output interval (a force
    /// sensor's reading), and their ratio: the COF that the window mean, the stages,
    /// the thirds and the studies use (the point sample aliases the blocks' elastic
    /// oscillation: +-1 about a mean of 0.5 on the quick scene)
    double fn_interval = 0, ft_interval = 0, cof_interval = 0;
    double cof_mean = 0;            ///< window mean of cof_interval over cof_window rows
    std::size_t fragments = 0, load_carrying = 0, rolling = 0, wedges = 0, transfer = 0;
    double mean_fragment_elements = 0;
    std::size_t lower_in_upper = 0, upper_in_lower = 0;
    PairCounts pairs;
    double welded_area = 0, broken_area = 0; ///< cumulative, m^2
    double max_speed = 0;                    ///< fastest element, m/s
    EnergyReport energy;
  };

  /// What another model adds to a sliding run (the coupled model,
  /// coupling/coupled_slide.h): it steps everything, holds the base and carries
  /// the normal load.
  class SlideCoupling
  {
  public:
    virtual ~SlideCoupling() = default;
    /// One time step of everything (it must step the DEM system once).
    virtual void step() = 0;
    /// X displacement of the base so far, m.
    virtual double base_displacement() const = 0;
    /// Normal and tangential force on the top (N, thickness d), as the platen's.
    virtual void platen_forces(double &fn, double &ft) const = 0;
    /// Downward displacement of the top so far, m.
    virtual double top_approach() const = 0;
    /// Adds the other model's energies (J, thickness d) to the DEM's.
    virtual void add_energies(EnergyReport &r) const = 0;
    /// If DEM element k lies in or next to an overlap band: where (for the
    /// instability detector's message); else empty.
    virtual std::string near_overlap(std::size_t k) const = 0;
  };

  /// How far damage reached into one body so far (issue 6's thin-layer check,
  /// issue 7's smallest model): the extreme Y of an element with plastic strain
  /// above SlideRun::reach_plastic_strain, and of the pairs that welded or broke
  /// (midpoints): the lowest Y in the lower body, the highest in the upper one.
  /// +-1e300: nothing yet.
  struct DamageReach
  {
    double plastic, welding, fracture;
  };

  class SlideRun
  {
  public:
    /// cut: the coupled model's (slide_scene.h); then set `coupling` before stepping.
    SlideRun(const Material &mat, const DEMParameters &dem, const SlideSceneParameters &scene,
             const SlideRunParameters &run, const SlideCut *cut = nullptr);
    SlideCoupling *coupling = nullptr;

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
    /// Updated by observe() (from the plastic strains and the bond events since
    /// the last call); the bodies are split at the middle between the valleys.
    DamageReach reach_lower{1e300, 1e300, 1e300}, reach_upper{-1e300, -1e300, -1e300};
    double reach_plastic_strain = 1e-4;
    /// Depth of the reach below the lower surface's lowest valley (lower) or above
    /// the upper one's highest (upper), m; negative: only inside the asperities;
    /// -1e300 if none.
    DamageReach reach_depth(bool lower) const;
    /// The body and fragment analysis of the current state.
    BodyAnalysis analysis() const;
    /// Downward force (N) the upper body's material exerts on the lower body's
    /// through their contacts (pairs between the two that are not plainly
    /// linked), summed over `bins` equal bins along X of the contact point.
    std::vector<double> contact_forces(std::size_t bins) const;
    bool press_only() const { return run_prm.press_hold > 0; }
    /// The instability detector (after observe()): empty while the run looks
    /// stable; otherwise what grew and the likely cause (time step, overlap,
    /// damping). Unstable: a non-finite energy or speed, an element faster than
    /// instability_speed, or more kinetic energy than all the work done on the
    /// system (once that work exceeds 1 % of the pressure's work over one d).
    /// failure: what a step that threw said (an instability too).
    std::string instability(const std::string &failure = "") const;
    /// m/s; 0: 50 x the sliding speed (sliding runs reach 2-6 x it), at least 10
    /// sigma_y / (rho c_p)
    double instability_speed = 0.0;
    /// Press only: contact_forces() in bins of 2 d and the approach, averaged over
    /// the output rows of the last tenth of the run.
    std::vector<double> mean_contact_forces() const;
    /// The run's state (the system's and the observers': rows, reach, interval
    /// sums), for checkpoints. Load into a run built from the same parameters;
    /// Run/Sliding distance may differ (a continued run may go further).
    void save(CheckpointWriter &w) const;
    void load(CheckpointReader &r);
    double mean_approach() const
    {
      return cf_samples_ ? approach_sum_ / static_cast<double>(cf_samples_) : 0.0;
    }

  private:
    template <class Archive>
    void checkpoint(Archive &ar);
    void update_reach();
    double distance_ = 0.0, t_end_ = 0.0, dt_out_ = 0.0, next_out_ = 0.0;
    double platen_y0_ = 0.0;
    std::size_t fastest_ = 0;  ///< observe(): the fastest (or first non-finite) element
    bool finite_state_ = true; ///< observe(): positions and speeds finite
    std::vector<double> cf_sum_;
    std::size_t cf_samples_ = 0;
    double fn_sum_ = 0.0, ft_sum_ = 0.0; ///< platen forces summed over the steps since the last row
    std::size_t f_steps_ = 0;
    void sample_platen();
    double approach_sum_ = 0.0;
    BodyAnalysis last_;
  };
} // namespace dem
