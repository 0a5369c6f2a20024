// FE nodal fields at arbitrary points and the transpose (issue 6: the weak
// bridging-domain constraint needs N_I(X_k) for the DEM elements k in the
// overlap). Built on Utilities::MPI::RemotePointEvaluation + FEPointEvaluation,
// so each rank passes the points it owns (e.g. its DEM elements) and the cells
// may be owned by any rank. Points on cell edges or vertices are found in
// several cells; their values are averaged (interpolate) and their inputs split
// evenly (distribute), so that the two stay each other's transpose.
// shape_data gives each point the nodes of the cell it lies in (global dof
// indices) with N and grad N there, for the handshake's constraint matrix and
// pads: computed on the cell's rank, returned to the point's.
// Collective: every rank calls every function.
#pragma once

#include "fem/block.h"

#include <deal.II/base/mpi_remote_point_evaluation.h>

#include <string>
#include <vector>

namespace coupling
{
  using namespace dealii;

  /// The FE shape functions of the vector Q1 element at a point: the nodes of
  /// the cell it lies in, their x and y global dof indices, N and grad N there.
  /// Trivially copyable (RemotePointEvaluation sends it bit for bit; serialize is
  /// what its fallback path would compile).
  struct PointShape
  {
    unsigned int n = 0; ///< nodes (4; the cell's)
    types::global_dof_index dof_x[4] = {}, dof_y[4] = {};
    double phi[4] = {}, gx[4] = {}, gy[4] = {};
    double cell_x = 0, cell_y = 0; ///< the cell's centre
    template <class Archive>
    void serialize(Archive &ar, const unsigned int)
    {
      ar &n &dof_x &dof_y &phi &gx &gy &cell_x &cell_y;
    }
  };

  class FEPoints
  {
  public:
    explicit FEPoints(const fem::Block &block);
    /// Points in the block's reference configuration (X periodic blocks: inside
    /// [0, L]). Throws if a point lies outside the mesh (the message names `what`).
    void reinit(const std::vector<Point<2>> &points, const std::string &what = "a point");
    std::size_t size() const { return n_points_; }

    /// Values of the vector field v (the block's layout, ghosted) at the points.
    void interpolate(const fem::Vec &v, std::vector<Tensor<1, 2>> &out) const;
    /// out_I += sum_k N_I(X_k) f_k for the nodes I (condensed onto periodic
    /// masters, compressed). out: the block's layout.
    void distribute(const std::vector<Tensor<1, 2>> &f, fem::Vec &out) const;
    /// The shape functions at each point (one entry per point). A point on a cell
    /// edge or vertex lies in several cells; it takes the one with the lowest
    /// centre (then the leftmost), a choice that does not depend on the
    /// partition: N is the same in all of them, grad N is that cell's.
    /// masters: give the periodic masters' dofs instead of the cell's own (mapped
    /// on the cell's rank, where the constraints are known).
    void shape_data(std::vector<PointShape> &out, bool masters = false) const;

  private:
    const fem::Block &block_;
    Utilities::MPI::RemotePointEvaluation<2> rpe_;
    std::size_t n_points_ = 0;
  };
} // namespace coupling
