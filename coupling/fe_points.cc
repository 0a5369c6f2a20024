#include "coupling/fe_points.h"

#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/matrix_free/fe_point_evaluation.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace coupling
{
  FEPoints::FEPoints(const fem::Block &block)
      : block_(block)
      , rpe_(1e-10)
  {
  }

  void FEPoints::reinit(const std::vector<Point<2>> &points, const std::string &what)
  {
    n_points_ = points.size();
    rpe_.reinit(points, block_.triangulation(), block_.mapping());
    // collective: a point another rank could not place fails every rank
    const unsigned int lost =
        Utilities::MPI::max(rpe_.all_points_found() ? 0u : 1u, block_.communicator());
    if (lost)
      throw std::invalid_argument("coupling: " + what + " lies outside the FE mesh (the "
                                  "overlap band must lie inside the FE block)");
  }

  namespace
  {
    using CellIt = typename DoFHandler<2>::active_cell_iterator;
    CellIt dof_cell(const fem::Block &b, const std::pair<int, int> &c)
    {
      return CellIt(&b.triangulation(), c.first, c.second, &b.dof_handler());
    }

    /// For each cell of the RemotePointEvaluation's cell data: the local vector
    /// entries of its dofs and an FEPointEvaluation set up on its points, handed
    /// to work(entries, eval, first point, number of points).
    template <typename Work>
    void for_each_point_cell(const fem::Block &b, const fem::Vec &layout,
                             const typename Utilities::MPI::RemotePointEvaluation<2>::CellData &cd,
                             Work &&work)
    {
      const auto &fe = b.dof_handler().get_fe();
      const auto &part = *layout.get_partitioner();
      FEPointEvaluation<2, 2> eval(b.mapping(), fe, update_values);
      std::vector<types::global_dof_index> g(fe.dofs_per_cell);
      std::vector<unsigned int> entries(fe.dofs_per_cell);
      for (unsigned int c = 0; c < cd.cells.size(); ++c)
      {
        const CellIt cell = dof_cell(b, cd.cells[c]);
        cell->get_dof_indices(g);
        for (unsigned int i = 0; i < g.size(); ++i)
          entries[i] = part.global_to_local(g[i]);
        const unsigned int first = cd.reference_point_ptrs[c];
        const unsigned int n = cd.reference_point_ptrs[c + 1] - first;
        eval.reinit(cell, ArrayView<const Point<2>>(cd.reference_point_values.data() + first, n));
        work(entries, eval, first, n);
      }
    }
  } // namespace

  void FEPoints::interpolate(const fem::Vec &v, std::vector<Tensor<1, 2>> &out) const
  {
    std::vector<Tensor<1, 2>> values, buffer;
    std::vector<double> local(block_.dof_handler().get_fe().dofs_per_cell);
    rpe_.evaluate_and_process<Tensor<1, 2>>(
        values, buffer,
        [&](const ArrayView<Tensor<1, 2>> &vals,
            const typename Utilities::MPI::RemotePointEvaluation<2>::CellData &cd)
        {
          for_each_point_cell(block_, v, cd,
                              [&](const std::vector<unsigned int> &entries,
                                  FEPointEvaluation<2, 2> &eval, unsigned int first, unsigned int n)
                              {
                                for (unsigned int i = 0; i < entries.size(); ++i)
                                  local[i] = v.local_element(entries[i]);
                                eval.evaluate(local, EvaluationFlags::values);
                                for (unsigned int q = 0; q < n; ++q)
                                  vals[first + q] = eval.get_value(q);
                              });
        });
    const auto &ptr = rpe_.get_point_ptrs();
    out.assign(n_points_, Tensor<1, 2>());
    for (std::size_t k = 0; k < n_points_; ++k)
    {
      const unsigned int n = ptr[k + 1] - ptr[k];
      for (unsigned int j = ptr[k]; j < ptr[k + 1]; ++j)
        out[k] += values[j] / static_cast<double>(n);
    }
  }

  void FEPoints::distribute(const std::vector<Tensor<1, 2>> &f, fem::Vec &out) const
  {
    if (f.size() != n_points_)
      throw std::invalid_argument("coupling::FEPoints::distribute: one value per point expected");
    // one input per point; process_and_evaluate hands it to each of the point's
    // cells, so a point found in n cells passes f / n to each
    const auto &ptr = rpe_.get_point_ptrs();
    std::vector<Tensor<1, 2>> input(n_points_), buffer;
    for (std::size_t k = 0; k < n_points_; ++k)
      input[k] = f[k] / static_cast<double>(ptr[k + 1] - ptr[k]);
    std::vector<double> local(block_.dof_handler().get_fe().dofs_per_cell);
    out.zero_out_ghost_values();
    rpe_.process_and_evaluate<Tensor<1, 2>>(
        input, buffer,
        [&](const ArrayView<const Tensor<1, 2>> &vals,
            const typename Utilities::MPI::RemotePointEvaluation<2>::CellData &cd)
        {
          for_each_point_cell(block_, out, cd,
                              [&](const std::vector<unsigned int> &entries,
                                  FEPointEvaluation<2, 2> &eval, unsigned int first, unsigned int n)
                              {
                                for (unsigned int q = 0; q < n; ++q)
                                  eval.submit_value(vals[first + q], q);
                                eval.integrate(local, EvaluationFlags::values);
                                for (unsigned int i = 0; i < entries.size(); ++i)
                                  out.local_element(entries[i]) += local[i];
                              });
        });
    block_.condense_vector(out);
    out.compress(VectorOperation::add);
  }

  void FEPoints::shape_data(std::vector<PointShape> &out, bool masters) const
  {
    const auto &fe = block_.dof_handler().get_fe();
    if (fe.n_components() != 2 || fe.dofs_per_cell != 8)
      throw std::logic_error("coupling::FEPoints::shape_data: a vector Q1 element expected");
    std::vector<PointShape> values, buffer;
    std::vector<types::global_dof_index> g(fe.dofs_per_cell);
    rpe_.evaluate_and_process<PointShape>(
        values, buffer,
        [&](const ArrayView<PointShape> &vals,
            const typename Utilities::MPI::RemotePointEvaluation<2>::CellData &cd)
        {
          for (unsigned int c = 0; c < cd.cells.size(); ++c)
          {
            const CellIt cell = dof_cell(block_, cd.cells[c]);
            cell->get_dof_indices(g);
            if (masters)
              for (auto &gi : g)
                gi = block_.global_master(gi);
            const unsigned int first = cd.reference_point_ptrs[c];
            const unsigned int n = cd.reference_point_ptrs[c + 1] - first;
            const std::vector<Point<2>> ref(cd.reference_point_values.begin() + first,
                                            cd.reference_point_values.begin() + first + n);
            // set-up only (once per coupled run): an FEValues per cell is cheap enough
            FEValues<2> fv(block_.mapping(), fe, Quadrature<2>(ref),
                           update_values | update_gradients);
            fv.reinit(cell);
            const Point<2> centre = cell->center();
            for (unsigned int q = 0; q < n; ++q)
            {
              PointShape &ps = vals[first + q];
              ps = PointShape();
              ps.cell_x = centre[0], ps.cell_y = centre[1];
              for (unsigned int i = 0; i < fe.dofs_per_cell; ++i)
              {
                const auto ci = fe.system_to_component_index(i);
                if (ci.first != 0)
                  continue;
                for (unsigned int j = 0; j < fe.dofs_per_cell; ++j)
                  if (fe.system_to_component_index(j) == std::make_pair(1u, ci.second))
                    ps.dof_y[ps.n] = g[j];
                ps.dof_x[ps.n] = g[i];
                ps.phi[ps.n] = fv.shape_value(i, q);
                ps.gx[ps.n] = fv.shape_grad(i, q)[0];
                ps.gy[ps.n] = fv.shape_grad(i, q)[1];
                ++ps.n;
              }
            }
          }
        });
    const auto &ptr = rpe_.get_point_ptrs();
    out.resize(n_points_);
    for (std::size_t k = 0; k < n_points_; ++k)
    {
      unsigned int best = ptr[k];
      for (unsigned int j = ptr[k] + 1; j < ptr[k + 1]; ++j)
        if (std::make_pair(values[j].cell_y, values[j].cell_x) <
            std::make_pair(values[best].cell_y, values[best].cell_x))
          best = j;
      out[k] = values[best];
    }
  }
} // namespace coupling
