// FE nodal fields at arbitrary points and the transpose (issue 6: the weak
// bridging-domain constraint needs N_I(X_k) for the DEM elements k in the
// overlap). Built on Utilities::MPI::RemotePointEvaluation + FEPointEvaluation,
// so each rank passes the points it owns (e.g. its DEM elements) and the cells
// may be owned by any rank. Points on cell edges or vertices are found in
// several cells; their values are averaged (interpolate) and their inputs split
// evenly (distribute), so that the two stay each other's transpose.
// Collective: every rank calls every function.
#pragma once

#include "fem/block.h"

#include <deal.II/base/mpi_remote_point_evaluation.h>

#include <vector>

namespace coupling
{
  using namespace dealii;

  class FEPoints
  {
  public:
    explicit FEPoints(const fem::Block &block);
    /// Points in the block's reference configuration (X periodic blocks: inside
    /// [0, L]). Throws if a point lies outside the mesh.
    void reinit(const std::vector<Point<2>> &points);
    std::size_t size() const { return n_points_; }

    /// Values of the vector field v (the block's layout, ghosted) at the points.
    void interpolate(const fem::Vec &v, std::vector<Tensor<1, 2>> &out) const;
    /// out_I += sum_k N_I(X_k) f_k for the nodes I (condensed onto periodic
    /// masters, compressed). out: the block's layout.
    void distribute(const std::vector<Tensor<1, 2>> &f, fem::Vec &out) const;

  private:
    const fem::Block &block_;
    Utilities::MPI::RemotePointEvaluation<2> rpe_;
    std::size_t n_points_ = 0;
  };
} // namespace coupling
