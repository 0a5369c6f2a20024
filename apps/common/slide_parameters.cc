#include "apps/common/slide_parameters.h"

#include "apps/common/handshake_parameters.h"
#include "apps/common/parameter_helpers.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace app
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  using detail::fail;
  using detail::num;
  using detail::positive;
  using detail::Subsection;

  void declare_slide(ParameterHandler &prm)
  {
    const dem::SlideSceneParameters s;
    const dem::SlideRunParameters r;
    {
      Subsection sub(prm, "Model");
      prm.declare_entry("Model", "coupled", Patterns::Selection("pure DEM|coupled"),
                        "coupled: DEM near-surface layers (Coupling/DEM layer thickness) on "
                        "deal.II FE bulk blocks, joined through overlap bands; the FE carries "
                        "the base speed and the pressure. pure DEM: both blocks are discrete "
                        "elements to the base and platen rows (the same scene, for comparison).");
    }
    {
      const coupling::CoupledSlideParameters c;
      Subsection sub(prm, "Coupling");
      prm.declare_entry("DEM layer thickness", num(c.dem_layer), Patterns::Double(0),
                        "DEM-only material between each surface's extreme valley and its overlap "
                        "band, in m (>= 0; rounded down to DEM rows). Damage must stay "
                        "Safe distance away from the band.");
      prm.declare_entry("Overlap cells", num(c.overlap_cells), Patterns::Integer(1, 64),
                        "Height of each overlap band in FE cell rows (each 2 DEM rows = d sqrt(3) "
                        "high), count 1..64.");
      prm.declare_entry("Weight function", "linear", Patterns::Selection("linear|cosine"),
                        "FE weight across the band: linear (default) or cosine. Linear passes the "
                        "patch test exactly and reflects less (docs/coupling.md).");
      declare_handshake_options(prm, c.handshake);
      prm.declare_entry("FE growth ratio", num(c.growth_ratio), Patterns::Double(1, 4),
                        "Ratio of successive FE cell heights away from the band, 1..4.");
      prm.declare_entry("FE max cell size", num(c.max_cell), Patterns::Double(0),
                        "Cap of the FE cell height in m (>= 2 DEM/Element size).");
      prm.declare_entry("Safe distance", num(c.safe_distance), Patterns::Double(0, 1000),
                        "The thin-layer warning fires when plastic work, welding or fracture "
                        "comes within this many element sizes d of an overlap band (0..1000).");
      prm.declare_entry("Plastic strain threshold", num(c.plastic_strain), Patterns::Double(0, 1),
                        "An element counts as plastically worked (damage reach, thin-layer "
                        "warning; both models) above this equivalent plastic strain, 0..1 "
                        "(default: the conventional 0.2 % proof strain).");
      prm.declare_entry("B-bar", c.bbar ? "true" : "false", Patterns::Bool(),
                        "Mean dilatation (B-bar) in the FE blocks in plane strain.");
    }
    {
      Subsection sub(prm, "Scene");
      prm.declare_entry("Length", num(s.length), Patterns::Double(0),
                        "Domain length along X (periodic) in m (> 0; rounded to whole elements).");
      prm.declare_entry("Height", num(s.height), Patterns::Double(0),
                        "Domain height along Y in m (> 0): both blocks.");
      prm.declare_entry("Asperity spacing", num(s.sm), Patterns::Double(0),
                        "Requested mean asperity spacing Sm of both surfaces in m (paper: "
                        "23e-6); the generator reports the Sm it produced.");
      prm.declare_entry("Asperity height", num(s.rmax), Patterns::Double(0),
                        "Requested maximum asperity height Rmax in m (paper: 5e-6); it must leave "
                        "each block at least 8 rows above its boundary rows.");
      prm.declare_entry("Seed", "1", Patterns::Integer(0),
                        "Random seed of the surfaces (lower: seed, upper: seed + 1).");
      prm.declare_entry("Initial gap", num(s.gap), Patterns::Double(0, 100),
                        "Closest initial distance of the two surfaces, in element sizes d.");
      prm.declare_entry("Platen rows", "2", Patterns::Integer(1, 100),
                        "Top rows of the upper block that form the rigid platen, count.");
      prm.declare_entry("Base rows", "2", Patterns::Integer(1, 100),
                        "Bottom rows of the lower block that move at the sliding speed, count.");
    }
    {
      Subsection sub(prm, "Loading");
      prm.declare_entry("Pressure", num(s.pressure), Patterns::Double(),
                        "Normal pressure on the top of the upper block in Pa (> 0; paper: "
                        "36e6 = 10 % sigma_y).");
      prm.declare_entry("Pressure ramp", num(s.pressure_ramp), Patterns::Double(0),
                        "Duration of the smooth pressure ramp in s (>= 0).");
      prm.declare_entry("Top boundary", "platen", Patterns::Selection("platen|pressure"),
                        "Model = pure DEM: platen = the top rows (Scene/Platen rows) are a rigid "
                        "platen, held in X, rigid in Y under the normal force; pressure = equal "
                        "forces on the top row, v_x held, the rest free (as the coupled model's "
                        "FE top, which carries a pressure with v_x held).");
      prm.declare_entry("Sliding speed", num(s.speed), Patterns::Double(),
                        "Speed of the base along X in m/s (> 0; paper: 5).");
      prm.declare_entry("Speed ramp", num(s.speed_ramp), Patterns::Double(0),
                        "Duration of the smooth speed ramp in s (>= 0); it starts when the "
                        "pressure ramp ends.");
    }
    {
      Subsection sub(prm, "Run");
      prm.declare_entry("Sliding distance", num(r.sliding_distance), Patterns::Double(),
                        "Slide of the base to run, in m (> 0; paper: up to 900e-6).");
      prm.declare_entry("Press hold time", "0", Patterns::Double(0),
                        "> 0: press only (no sliding; the equivalence test of coupled and pure "
                        "DEM): the run lasts Loading/Pressure ramp plus this hold, in s, and "
                        "writes contact_forces.csv and the normal approach (>= 0; 0 = slide).");
      prm.declare_entry("Pilot fraction", "0.1", Patterns::Double(0.001, 1),
                        "coupled_slide --pilot: the share of Sliding distance the pilot runs "
                        "(pure DEM), 0.001..1.");
      prm.declare_entry("Wall time limit", "0", Patterns::Double(0),
                        "> 0: at the first output row after this many seconds of wall time "
                        "the run writes a checkpoint (OUTPUT_DIR/checkpoint.bin) and its "
                        "tables and stops with exit code 3; coupled_slide --restart FILE.prm "
                        "continues it exactly (for batch queues; >= 0 s, 0 = no limit).");
      prm.declare_entry("Max steps", "1000000000", Patterns::Integer(1),
                        "Upper limit on time steps: a sliding distance that needs more is refused "
                        "before the run starts (count).");
    }
    {
      Subsection sub(prm, "Output");
      prm.declare_entry("Output interval", num(1e-6), Patterns::Double(0),
                        "Sliding distance between rows of timeseries.csv and fragments.csv in m "
                        "(> 0).");
      prm.declare_entry("Snapshots", "", Patterns::List(Patterns::Double(0)),
                        "Sliding distances in m of the HDF5/XDMF snapshots and contact-zone "
                        "pictures (comma-separated; empty: start and end only).");
      prm.declare_entry("Checkpoint interval", "0", Patterns::Double(0),
                        "Sliding distance between checkpoints in m, taken at output rows: "
                        "OUTPUT_DIR/checkpoint.bin (replaced atomically, with timeseries.csv and "
                        "fragments.csv up to that row; one at the end of the run too). "
                        "coupled_slide --restart FILE.prm continues from it bit for bit, also "
                        "with a longer Run/Sliding distance (>= 0; 0 = none, but at a "
                        "Run/Wall time limit stop).");
      prm.declare_entry("Fragment threshold", "0.5", Patterns::Double(0, 1),
                        "k_link above which a pair joins two elements into one piece.");
      prm.declare_entry("Stage band", "0.15", Patterns::Double(0.01, 1),
                        "Stage detection (dem/stages.h): stage III (steady friction) starts "
                        "where the COF's moving mean stays within this fraction of the stage's "
                        "mean COF (plus three standard errors of the moving mean) and its trend "
                        "within the fraction itself, to the end of the run (0.01..1).");
      prm.declare_entry("Stage III minimum share", "0.25", Patterns::Double(0.05, 0.9),
                        "Stage detection: stage III must cover at least this share of the "
                        "sliding distance, else it is reported as not reached (0.05..0.9).");
    }
  }

  SlideParameters parse_slide(ParameterHandler &prm)
  {
    SlideParameters p;
    {
      Subsection sub(prm, "Model");
      p.model = prm.get("Model");
    }
    {
      Subsection sub(prm, "Coupling");
      coupling::CoupledSlideParameters &c = p.coupling;
      c.dem_layer = prm.get_double("DEM layer thickness");
      c.overlap_cells = static_cast<unsigned int>(prm.get_integer("Overlap cells"));
      c.shape = prm.get("Weight function") == "cosine" ? coupling::WeightShape::cosine
                                                       : coupling::WeightShape::linear;
      c.handshake = parse_handshake_options(prm);
      c.growth_ratio = prm.get_double("FE growth ratio");
      c.max_cell = prm.get_double("FE max cell size");
      c.safe_distance = prm.get_double("Safe distance");
      c.bbar = prm.get_bool("B-bar");
      c.plastic_strain = prm.get_double("Plastic strain threshold");
    }
    dem::SlideSceneParameters &s = p.scene;
    {
      Subsection sub(prm, "Scene");
      s.length = positive(prm, "Scene", "Length", "m");
      s.height = positive(prm, "Scene", "Height", "m");
      s.sm = positive(prm, "Scene", "Asperity spacing", "m");
      s.rmax = positive(prm, "Scene", "Asperity height", "m");
      s.seed = static_cast<std::uint64_t>(prm.get_integer("Seed"));
      s.gap = prm.get_double("Initial gap");
      s.platen_rows = static_cast<unsigned int>(prm.get_integer("Platen rows"));
      s.base_rows = static_cast<unsigned int>(prm.get_integer("Base rows"));
    }
    {
      Subsection sub(prm, "Loading");
      s.pressure = positive(prm, "Loading", "Pressure", "Pa");
      s.pressure_ramp = prm.get_double("Pressure ramp");
      s.top_pressure = prm.get("Top boundary") == "pressure";
      s.speed = positive(prm, "Loading", "Sliding speed", "m/s");
      s.speed_ramp = prm.get_double("Speed ramp");
    }
    {
      Subsection sub(prm, "Run");
      p.run.sliding_distance = positive(prm, "Run", "Sliding distance", "m");
      p.max_steps = static_cast<unsigned long>(prm.get_integer("Max steps"));
      p.run.press_hold = prm.get_double("Press hold time");
      p.pilot_fraction = prm.get_double("Pilot fraction");
      p.wall_time_limit = prm.get_double("Wall time limit");
    }
    {
      Subsection sub(prm, "Output");
      p.out.output_interval = positive(prm, "Output", "Output interval", "m");
      for (const std::string &t : dealii::Utilities::split_string_list(prm.get("Snapshots"), ','))
        p.out.snapshots.push_back(dealii::Utilities::string_to_double(t));
      std::sort(p.out.snapshots.begin(), p.out.snapshots.end());
      p.out.fragment_threshold = prm.get_double("Fragment threshold");
      p.out.checkpoint_interval = prm.get_double("Checkpoint interval");
      p.out.stages.band = prm.get_double("Stage band");
      p.out.stages.min_stage_iii = prm.get_double("Stage III minimum share");
    }
    p.out.stages.window = p.run.cof_window;
    p.run.output_interval = p.out.output_interval;
    p.run.fragment_threshold = p.out.fragment_threshold;
    if (p.out.output_interval > p.run.sliding_distance)
      fail("Output/Output interval = " + num(p.out.output_interval) +
           " m is invalid: it must not exceed Run/Sliding distance = " +
           num(p.run.sliding_distance) + " m");
    for (double d : p.out.snapshots)
      if (d > p.run.sliding_distance)
        fail("Output/Snapshots: " + num(d) +
             " m lies beyond Run/Sliding distance = " + num(p.run.sliding_distance) + " m");
    return p;
  }
} // namespace app
