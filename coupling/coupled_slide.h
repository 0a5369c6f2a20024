// The coupled sliding scene (issue 6, DESIGN.md 4 and 6): the scene of
// dem/slide_scene.h with the far parts of both blocks carried by deal.II FE
// blocks, each joined to its DEM layer through an overlap band (handshake.h).
//
//   y (up)                                   material
//   h_total + row/2 ... y_hi_a   FE upper block (top: v_x = 0, pressure)
//   y_hi_a ... y_hi_b            overlap band of the upper body (FE weight 1 -> 0)
//   y_hi_b ... upper surface     DEM only (>= DEM layer thickness above the
//                                upper surface's highest valley y0 + c)
//   lower surface ... y_lo_b     DEM only (>= DEM layer thickness below the lower
//                                surface's lowest valley y0)
//   y_lo_b ... y_lo_a            overlap band of the lower body (FE weight 0 -> 1)
//   y_lo_a ... -row/2            FE lower block (bottom: v_x = sliding speed, v_y = 0)
//
// The FE blocks cover the same material as the pure-DEM scene's blocks (to half a
// row beyond the outermost DEM rows). The DEM's base and platen rows are replaced
// by the FE boundary conditions: the base's speed becomes the lower FE block's
// prescribed bottom velocity, the platen's normal force a pressure on the upper
// block's top, whose v_x is held (the pure-DEM platen also keeps v_y uniform; the
// pressure keeps the normal stress uniform instead: a stated difference).
// Band and pad rows follow the DEM rows (cells 2 d wide and 2 rows high in the
// band; the grading starts beyond it), which the patch test needs.
//
// One coupled step (step()): both FE trial steps, the pads moved with the FE, the
// DEM trial step, then each band's multipliers and velocity corrections. The FE
// uses the DEM's time step. MPI: the FE blocks are distributed, the DEM is
// replicated on every rank (Handshake).
#pragma once

#include "coupling/handshake.h"
#include "coupling/parameters.h"
#include "dem/slide.h"

#include <memory>
#include <string>

namespace coupling
{
  class CoupledSlide : public dem::SlideCoupling
  {
  public:
    /// Throws std::invalid_argument naming the parameter on bad input. comm: the
    /// FE blocks' ranks (every rank builds and steps the same DEM).
    CoupledSlide(const dem::Material &mat, const dem::DEMParameters &dem,
                 const dem::SlideSceneParameters &scene, const dem::SlideRunParameters &run,
                 const CoupledSlideParameters &cp, MPI_Comm comm = MPI_COMM_WORLD);

    dem::SlideRun &run() { return *run_; }
    const dem::SlideRun &run() const { return *run_; }

    void step() override;
    double base_displacement() const override;
    void platen_forces(double &fn, double &ft) const override;
    double top_approach() const override;
    std::string near_overlap(std::size_t k) const override;
    void add_energies(dem::EnergyReport &r) const override;

    struct Body
    {
      std::unique_ptr<OverlapWeights> w;
      std::unique_ptr<fem::Block> fe;
      std::unique_ptr<Handshake> hs;
      std::vector<std::size_t> pads;
      std::size_t pad_group = 0;
      double y_fe = 0, y_dem = 0; ///< the band's FE end (FE weight 1) and DEM end
    };
    Body lower, upper;

    /// Wall time spent in the FE steps, the DEM step and the coupling (pads,
    /// multipliers, corrections) so far, s.
    double time_fe = 0, time_dem = 0, time_coupling = 0;
    /// Largest constraint violation |g| before a correction seen so far, and the
    /// relative residual after the last correction (Handshake::residual).
    double max_violation = 0;
    double residual() const;
    std::size_t fe_cells() const;

    /// Distance from a band's DEM end to the nearest plastic work, weld or
    /// fracture seen so far in that body (the SlideRun's reach), m; +inf: none.
    struct Margins
    {
      double plastic = 0, welding = 0, fracture = 0;
      double min() const;
    };
    Margins margins(bool lower_body) const;
    /// True if any margin of either body is below safe_distance d.
    bool layer_too_thin() const;
    /// The warning's text (empty if the layer is thick enough).
    std::string thin_layer_message() const;

    const CoupledSlideParameters &parameters() const { return cp_; }

    /// Everything (the DEM run, both FE blocks, both handshakes, the largest
    /// violation and the time shares so far), for checkpoints: load into a
    /// CoupledSlide built from the same parameters.
    void save(dem::CheckpointWriter &w) const;
    void load(dem::CheckpointReader &r);

  private:
    CoupledSlideParameters cp_;
    std::unique_ptr<dem::SlideRun> run_;
    /// the FE x entry of the lower block's bottom-left node and the y entry of the
    /// upper block's top-left node, on the rank that owns them (-1 elsewhere)
    int base_entry_ = -1;
    int top_entry_ = -1;
  };
} // namespace coupling
