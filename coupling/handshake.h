// The overlap (handshake) zone between one FE block and one DEM system
// (DESIGN.md 6, issue 6): the weak bridging-domain method with multipliers on
// the FE nodes of the overlap band, solved exactly after both trial updates.
//
//   weights:     FE mass, internal force and energies x w(y) (fem::Block::set_weight);
//                DEM masses x the mean of 1 - w over the element's cell, pair
//                forces x (1 - w) at the pair midpoint (apply_dem_weights)
//   constraint:  for every overlap FE node n and component c
//                  g_n = sum_k q_k N_n(X_k) [ (N v_fe)(X_k) - v_k ] = 0,
//                k the DEM elements in the band, X_k their reference positions,
//                q_k their areas: the L2 projection of the DEM velocity equals
//                the FE velocity there. g = B v_fe - C v_dem.
//   correction:  v_fe += M_fe^-1 B^T l, v_dem -= M_dem^-1 C^T l with
//                (B M_fe^-1 B^T + C M_dem^-1 C^T) l = -g(v*), factored once
//                (Eigen sparse LDL^T; the reference positions do not move). Both
//                components share the matrix. Momentum is conserved exactly: the
//                column sums of B and C are equal.
//
// Units: FE masses and forces are per unit thickness, the DEM's for the
// thickness d; the handshake works with FE masses x d.
//
// DEM rotations in the overlap are left free (the constraint acts on the
// translations; the DEM's own rotational stiffness keeps them). The overlap
// must be elastic (no welding or fracture there: apply_dem_weights marks the
// band's elements no_fracture).
//
// Serial for now: the FE block on one rank (the DEM is not distributed yet);
// the constructor refuses more ranks. fe_points.h has the parallel point
// evaluation the distributed version will use.
#pragma once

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
  /// Throws if an element lies wholly on the FE side (weight 0: no mass).
  /// Returns the number of elements in the band (weight < 1).
  std::size_t apply_dem_weights(dem::System &s, const OverlapWeights &w, double row);

  class Handshake
  {
  public:
    /// Both models set up (weights applied, fe.initialize() and s.setup() done).
    Handshake(fem::Block &fe, dem::System &s, const OverlapWeights &w);

    /// Corrects both velocity fields so that the constraint holds (after both
    /// have stepped). Returns the largest |g| before the correction.
    double correct_velocities();
    /// Constrained accelerations of the current forces: the forces the
    /// multipliers add to f_fe and f_dem so that the accelerations satisfy the
    /// constraint (patch test). out_fe: per FE local entry, per unit thickness
    /// (N/m, like the block's forces); out_dem: per element (N, thickness d).
    void constraint_forces(std::vector<double> &out_fe, std::vector<double> &out_dem_x,
                           std::vector<double> &out_dem_y) const;
    /// max |g| / (max |q v|) of the current velocities (relative residual).
    double residual() const;

    std::size_t n_multipliers() const { return nodes_.size(); }
    std::size_t n_band_elements() const { return band_.size(); }
    /// One coupled step: FE trial, DEM trial, multipliers, corrections.
    void step();

  private:
    /// g = B v_fe - C v_dem for one component (vfe: per FE local entry).
    void constraint(const std::vector<double> &vfe, const std::vector<double> &vdem, int c,
                    Eigen::VectorXd &g) const;

    fem::Block &fe_;
    dem::System &s_;
    OverlapWeights w_;
    struct Node
    {
      unsigned int dof[2]; ///< local FE entries of the x and y components (masters)
      double inv_mass;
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
    Eigen::SparseMatrix<double> a_;
    std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> solver_;
  };
} // namespace coupling
