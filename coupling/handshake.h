// The overlap (handshake) zone between one FE block and one DEM system
// (DESIGN.md 6, issue 6): the weak bridging-domain method with multipliers on
// the FE nodes of the overlap band, solved exactly after both trial updates.
//
//   weights:     FE mass, internal force and energies x w(y) (fem::Block::set_weight);
//                DEM masses x the mean of 1 - w over the element's cell, pair
//                forces x (1 - w) at the pair midpoint, the element's volumetric
//                energy and the forces of its P x (1 - w) at its centre
//                (apply_dem_weights; dem::System's mixed pairs): the weighted DEM's
//                forces are the gradient of the energy it books
//   pads:        DEM rows beyond the band's FE end, weight 0, moved with the FE;
//                the forces the band puts on them go to the FE (kick_pad_reactions)
//   constraint:  for every overlap FE node n and component c
//                  g_n = sum_k q_k N_n(X_k) [ (N v_fe)(X_k) - v_k ] = 0,
//                k the DEM elements in the band, X_k their reference positions,
//                q_k their areas times the share of their row cell inside the
//                band (1/2 on the band's end rows): the L2 projection of the DEM
//                velocity equals the FE velocity there. g = B v_fe - C v_dem.
//   correction:  v_fe += M_fe^-1 B^T l, v_dem -= M_dem^-1 C^T l with
//                (B M_fe^-1 B^T + C M_dem^-1 C^T) l = -g(v*), factored once
//                (Eigen sparse LDL^T; the reference positions do not move). Both
//                components share the matrix. Option: the lumped variant (`lumped`). Momentum is conserved exactly: the
//                column sums of B and C are equal.
//
// Units: FE masses and forces are per unit thickness, the DEM's for the
// thickness d; the handshake works with FE masses x d.
//
// DEM rotations in the overlap are left free (the constraint acts on the
// translations; the DEM's own rotational stiffness keeps them). The overlap
// must be elastic: apply_dem_weights marks the band's elements (and pads)
// elastic and no_fracture (welding needs contacts, which the band has none of).
//
// MPI: the FE block may be distributed over any number of ranks; the DEM is
// replicated (every rank holds and steps the same system; the constructor
// checks that it is the same). The overlap nodes are named by their global
// (periodic master) dofs, found through RemotePointEvaluation
// (FEPoints::shape_data) on the cells' ranks. Each step the FE values the
// constraint needs at the band's and the pads' nodes are summed over the ranks
// from their owners (one MPI_Allreduce of 2 x nodes doubles), every rank solves
// the same multiplier system, corrects the same DEM and applies the FE
// corrections to the nodes it owns. Serial runs skip the reductions; the
// arithmetic is the same, so a serial run is what it was before (bit for bit).
#pragma once

#include "coupling/handshake_options.h"
#include "coupling/weights.h"
#include "dem/system.h"
#include "fem/block.h"

#include <Eigen/Sparse>

#include <memory>
#include <vector>

namespace coupling
{
  /// Weights the DEM elements (masses, inertia) and pairs of `s` for the band;
  /// call before s.setup(). row: the element's cell height (d sqrt(3)/2).
  /// Elements wholly on the FE side (weight 0) are pads if `pads` is given (they
  /// complete the neighbourhood of the band's first rows, carry no force and
  /// must move with the FE), an error otherwise. Returns the number of elements
  /// with 0 < weight < 1. Weights multiply (elements and pairs start at 1), so two
  /// bands in one system, each 1 outside itself, may be applied one after the other.
  std::size_t apply_dem_weights(dem::System &s, const OverlapWeights &w, double row,
                                std::vector<std::size_t> *pads = nullptr);

  class Handshake : public HandshakeOptions
  {
  public:
    /// Both models set up (weights applied, fe.initialize() and s.setup() done).
    /// pad_group: the DEM group of the pads (apply_dem_weights), a kinematic group
    /// whose members step() moves with the FE displacement and rotation; -1: none.
    Handshake(fem::Block &fe, dem::System &s, const OverlapWeights &w, int pad_group = -1);
    /// All the options at once (before the first step).
    void set_options(const HandshakeOptions &o) { static_cast<HandshakeOptions &>(*this) = o; }

    /// Corrects both velocity fields (after both have stepped) so that the
    /// constraint holds for the velocities the next drift will use,
    /// v + dt/2 a (a from the current forces), or, with at_half_step = false, for
    /// v itself. Returns the largest |g| before the correction.
    double correct_velocities();
    /// Half-step (default, RATTLE-like: the constraint forces do no work over
    /// a drift) or full-step velocities.
    bool at_half_step = true;
    /// The band-limited constraint's end rows: their node profiles along x with X
    /// wavelengths of at least this many h (the patch test needs the uniform one;
    /// Fourier modes on a periodic row, DPSS otherwise). 4: every X wavelength a
    /// >= 4 h wave has at any incidence. Without the absorbing layer no cut works
    /// (at 8 h, P at 4 h and 35-44 deg returned 1.6-1.8e-2; at 4 h, the bursts at
    /// 15-19 deg up to 0.107); with it, 4 h gives bursts <= 9.2e-3 against the
    /// nodal constraint's 1.25e-2, but the modes' global support makes R A R^T's
    /// factor dense on long rows (docs/coupling.md).
    double constraint_end_wavelength = 4.0;
    /// Energy the fine-fluctuation damping has removed (J, thickness d).
    double damping_work() const { return damping_work_; }
    /// Work of the pads' reactions on the FE (J, thickness d). The DEM books
    /// the pads' work on it as external work of their group; a coupled energy
    /// balance adds this to cancel it (the exchange is internal).
    double pad_work() const { return pad_work_; }
    /// Constrained accelerations of the current forces: the forces the
    /// multipliers add to f_fe and f_dem so that the accelerations satisfy the
    /// constraint (patch test). out_fe: per locally owned FE entry, per unit
    /// thickness (N/m, like the block's forces); out_dem: per element (N,
    /// thickness d), the same on every rank. Collective.
    void constraint_forces(std::vector<double> &out_fe, std::vector<double> &out_dem_x,
                           std::vector<double> &out_dem_y) const;
    /// max |g| / (max |q v|) of the constrained velocities (those of
    /// at_half_step): the relative residual; with the band-limited constraint
    /// of R g, the part the multipliers hold (unit rows). Collective.
    double residual() const;

    /// Constraint quadrature weight q_k of each DEM element (0 outside the band).
    std::vector<double> quadrature_weights() const;
    /// sum_k q_k N_n(X_k) per locally owned FE entry (the FE column sums of B; 0
    /// off the band).
    std::vector<double> column_sums() const;
    std::size_t n_multipliers() const { return nodes_.size(); }
    std::size_t n_band_elements() const { return band_.size(); }
    /// One coupled step: FE trial, DEM trial, multipliers, corrections.
    void step();
    /// Sets the pads' velocities so that the DEM's next drift carries them onto
    /// the FE's current displacement and rotation (after the FE step, before
    /// the DEM's; step() does this).
    void move_pads();
    /// Half a kick of the pads' reactions onto the FE (before the FE step; step()
    /// does this). The pads move with the FE, so the forces the band's elements
    /// put on them are the FE's (N^T f, the torque through the FE rotation):
    /// without them the weighted DEM is not conservative and leaks momentum.
    void kick_pad_reactions();
    /// The DEM's forces were recomputed outside a step (a set-up that moves the
    /// elements after the handshake was built): re-read the pads' reactions.
    void forces_changed();
    /// What the handshake carries between steps (the pads' last reactions, the
    /// damping and pad works), for checkpoints; the rest is built by the
    /// constructor from the reference positions, which a restart rebuilds alike.
    void save(dem::CheckpointWriter &w) const;
    void load(dem::CheckpointReader &r);

  private:
    /// g = B v_fe - C v_dem for one component (vfe: per node and component, as
    /// gather gives them; vdem: per band element, in the order of band_).
    void constraint(const std::vector<double> &vfe, const std::vector<double> &vdem, int c,
                    Eigen::VectorXd &g) const;
    /// The velocities the constraint acts on (v, or v + dt/2 a): FE per node of
    /// nodes_ (x, y), DEM per band element (only those: the band is a thin slice of the
    /// DEM; copying all elements took the quick scene's coupling share from
    /// 10.8 % to 11.6 %, same results).
    void constrained_velocities(std::vector<double> &vfe, std::vector<double> &vdx,
                                std::vector<double> &vdy) const;
    /// v + h a of this rank's FE entry i (a = f / m; v where the mass is 0)
    double fe_trial_velocity(unsigned int i, double h) const;

    fem::Block &fe_;
    dem::System &s_;
    OverlapWeights w_;
    /// An FE node of the band or the pads: its x and y dofs (periodic masters),
    /// their local entries if this rank owns them (-1 otherwise), its lumped
    /// mass for the thickness d and whether a component is prescribed (both from
    /// the owner, the same on every rank).
    struct Node
    {
      dealii::types::global_dof_index dof[2];
      int local[2];
      double mass, inv_mass;
      bool prescribed[2];
    };
    std::vector<Node> nodes_;
    struct BandElement
    {
      std::size_t k;    ///< DEM element
      double q;         ///< its area
      int node[4];      ///< indices into nodes_
      double phi[4];    ///< N_n(X_k)
    };
    std::vector<BandElement> band_;
    std::vector<double> band_x0_, band_y0_; ///< the band elements' reference positions
    /// the DEM elements beyond the band's DEM end within max_fine_damping_layer h
    /// (reference positions, distance from the band's DEM end)
    std::vector<std::size_t> near_k_;
    std::vector<double> near_x0_, near_y0_, near_dist_;
    /// pads: FE interpolation of displacement and rotation at their reference
    /// positions (nodes, N, dN/dx, dN/dy)
    struct Pad
    {
      std::size_t k;
      double x0, y0, theta0;
      int node[4];
      double phi[4], gx[4], gy[4];
    };
    std::vector<Pad> pads_;
    int pad_group_ = -1;
    std::vector<Node> pad_nodes_;
    std::vector<int> pad_band_node_; ///< per pad node: the same node in nodes_, or -1
    MPI_Comm comm_;
    bool parallel_ = false; ///< more than one rank: values are summed over them
    /// out[2 n + c] = value(local entry of component c of node n) from its owner,
    /// the same on every rank afterwards (collective)
    template <typename Value>
    void gather(const std::vector<Node> &nodes, Value &&value, std::vector<double> &out) const;
    /// the masses and prescribed flags of new nodes (collective)
    void complete_nodes(std::vector<Node> &nodes) const;
    void damp_fluctuations(std::vector<double> &vfe, std::vector<double> &vdx,
                           std::vector<double> &vdy);
    std::vector<double> fe_dv_; ///< per node and component (damp_fluctuations)
    /// the pads' reactions of the last DEM forces on the pads' FE nodes, x and y
    /// per entry of pad_nodes_ (N, thickness d)
    std::vector<double> pad_force_;
    /// add(pad node, component, scale x the reaction's acceleration) for every
    /// pad node component that is not prescribed
    template <typename Add>
    void add_pad_accelerations(double scale, Add &&add) const;
    /// the same onto band-node values (out as gather gives them)
    void add_pad_accelerations_at_band(double scale, std::vector<double> &out) const;
    std::vector<double> pad_fx_, pad_fy_; ///< per pad, for the work
    double pad_work_ = 0.0;
    std::size_t pad_step_ = 0; ///< the DEM step of pad_force_
    void gather_pad_forces(bool book_work);
    /// bt = B^T lam per multiplier node; dem(k, (C^T lam)_k) per band element
    template <typename DemShare>
    void transpose(const Eigen::VectorXd &lam, std::vector<double> &bt, DemShare &&dem) const;
    // scratch of correct_velocities (kept: no allocation in the time loop)
    std::vector<double> vfe_, vdx_, vdy_, bt_, pu_;
    Eigen::VectorXd g_, lam_;
    double damping_work_ = 0.0;
    Eigen::SparseMatrix<double> a_;
    Eigen::VectorXd inv_lumped_; ///< 1 / row sums of a_ (the lumped variant)
    std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> solver_;
    /// the nodes' positions (FE support points, from their owners)
    std::vector<double> node_x_, node_y_;
    /// the band-limited constraint space, built for constraint_wavelength
    /// (limited_for_; built when first needed, from local data only)
    mutable double limited_for_ = -1.0;
    mutable Eigen::SparseMatrix<double> r_;
    mutable std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> solver_r_;
    void prepare_constraint() const;
    /// lam = the multipliers of constraint residual g (exact or band-limited)
    void solve_multipliers(const Eigen::VectorXd &minus_g, Eigen::VectorXd &lam) const;
    /// the Gaussian filter of the fine damping, built for fine_damping_width
    double filter_for_ = -1.0, filter_layer_for_ = -1.0, filter_power_for_ = -1.0;
    bool filter_spin_for_ = false; ///< the spin weights are built (only when asked for)
    /// the filtered elements (the band's first, in band_ order, then the layer's):
    /// DEM index, the rate's ramp (0..1)
    std::vector<std::size_t> filt_k_;
    std::vector<double> filt_ramp_;
    std::vector<std::size_t> filter_start_, filter_j_;
    std::vector<double> filter_w_;
    /// the fit's spin at each filtered element, spin_i = sum_q (filter_sy_ v_y -
    /// filter_sx_ v_x): half its curl, the gradient weights / 2 (0 where the fit
    /// fell below degree 1, filt_spin_[i] = false there; built with
    /// fine_damping_rotations only)
    std::vector<double> filter_sx_, filter_sy_;
    std::vector<char> filt_spin_;
    /// scratch, x and y interleaved: the velocities, f m (I - G) v, (I - G)^T of it
    std::vector<double> filt_v_, fine_z_, filter_y_;
    std::vector<double> filt_f_; ///< per filtered element, 1 - exp(-rate ramp dt)
    double filt_f_for_[2] = {-1.0, -1.0}; ///< the rate and dt of filt_f_
    void prepare_filter();
  };
} // namespace coupling
