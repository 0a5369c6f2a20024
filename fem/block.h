// One deal.II elastic-plastic bulk block (DESIGN.md 5): a graded, optionally
// X-periodic mesh on a parallel::distributed::Triangulation<2>, vector Q1
// elements with a lumped (Gauss-Lobatto) mass, explicit central differences
// (velocity-Verlet form), J2 plasticity at the quadrature points (fem/j2.h),
// B-bar (mean dilatation) in plane strain against volumetric locking, loads by
// traction / pressure on boundaries and prescribed velocity components, both
// with time functions (ramps), optional Rayleigh damping (mass and stiffness proportional), and an
// elastic static pre-load solve (Trilinos CG + AMG).
//
// Vectors: the explicit loop uses deal.II's LinearAlgebra::distributed::Vector
// (direct local-element access, one ghost exchange and one compress per step,
// nothing allocated in the loop); the static solve uses Trilinos (matrix, AMG).
// Periodicity is handled by condensing the force and the mass onto the master
// dofs and copying masters to slaves after the ghost exchange (equivalent to
// AffineConstraints::distribute for identity constraints, without its
// temporary vector).
//
// Small strain: the bulk stays at small strains by design (the DEM layer carries
// the large ones). Forces and energies are per unit thickness (N/m, J/m).
#pragma once

#include "dem/checkpoint.h"
#include "fem/j2.h"
#include "fem/parameters.h"

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace fem
{
  using namespace dealii;
  using Vec = LinearAlgebra::distributed::Vector<double>;

  /// Energies per unit thickness (J/m), summed over all ranks.
  struct Energy
  {
    double kinetic = 0, elastic = 0, plastic = 0, damping = 0, external = 0;
    double balance() const { return kinetic + elastic + plastic + damping - external; }
  };

  /// Volume averages over the cells whose centre passes a predicate.
  struct Averages
  {
    double volume = 0;
    double sxx = 0, syy = 0, sxy = 0, szz = 0, seq = 0; ///< stress, Pa
    double exx = 0, eyy = 0, exy = 0;                   ///< total strain (tensor shear)
    double alpha = 0;                                   ///< equivalent plastic strain
    double ux = 0, uy = 0, vx = 0, vy = 0;              ///< mean nodal displacement / velocity
  };

  class Block
  {
  public:
    static constexpr types::boundary_id left = 0, right = 1, bottom = 2, top = 3;

    Block(MPI_Comm comm, const dem::Material &mat, const FEMParameters &fp,
          const MeshParameters &mp);

    /// Velocity component `component` of every node on boundary b follows v(t).
    void prescribe_velocity(types::boundary_id b, unsigned int component,
                            std::function<double(double)> v);
    /// Traction scale(t) * t0 (Pa) on boundary b.
    void apply_traction(types::boundary_id b, const Tensor<1, 2> &t0,
                        std::function<double(double)> scale);
    /// Traction scale(t) * t(x, n) (Pa) on boundary b, varying along it.
    void apply_traction_field(
        types::boundary_id b,
        std::function<Tensor<1, 2>(const Point<2> &, const Tensor<1, 2> &)> traction,
        std::function<double(double)> scale);
    /// Pressure p(t) (Pa, compressive positive): traction -p n on boundary b.
    void apply_pressure(types::boundary_id b, std::function<double(double)> p);
    /// Initial displacement and velocity at the nodes (before initialize()).
    void set_initial(const std::function<Tensor<1, 2>(const Point<2> &)> &u0,
                     const std::function<Tensor<1, 2>(const Point<2> &)> &v0);

    /// Handshake weight w(x) in [0, 1] (coupling, DESIGN.md 6): the internal force,
    /// the damping, the elastic and plastic energies are integrated with w, and the
    /// mass is the row sum of the w-weighted consistent mass (Gauss 2x2), so a node
    /// where w reaches 0 keeps the mass of its neighbourhood. Before initialize().
    void set_weight(std::function<double(const Point<2> &)> w);
    /// Mass, time step and the forces at t = 0; call after the loads.
    void initialize();
    /// Elastic static solve under the loads at the current time (prescribed
    /// components keep their displacement); the result becomes u, v = 0.
    /// Returns the CG iterations. Throws if the solution is not elastic.
    unsigned int static_preload(double tolerance = 1e-12);
    void step();
    /// New partition of the cells over the ranks by the given cell weights (p4est),
    /// carrying u, v, the forces and the quadrature-point history (plastic strain,
    /// hardening, stresses) to the new owners; a run continues as if nothing had
    /// happened (FemMpi test: to rounding). weight: of a cell centre, >= 1.
    void repartition(const std::function<unsigned int(const Point<2> &)> &weight);

    double time() const { return time_; }
    double time_step() const { return dt_; }
    /// 0.9 x min over cells of (smallest vertex distance) / c_p, reduced for the
    /// stiffness damping (FEMParameters::stiffness_damping).
    double stable_time_step() const { return dt_bound_; }
    /// Largest eigenfrequency of M^-1 K (elastic, power iteration; tests).
    double max_frequency(unsigned int iterations = 300);
    std::size_t steps() const { return steps_; }

    Energy energy() const;
    Averages average(const std::function<bool(const Point<2> &)> &in) const;
    /// Sum of the internal forces (N/m) on the nodes of boundary b, component c:
    /// the reaction the block exerts on whatever holds that boundary.
    double boundary_force(types::boundary_id b, unsigned int component) const;
    /// Largest |sigma_zz| over the quadrature points (plane stress check).
    double max_abs_szz() const;
    bool any_plastic() const;
    /// Largest |net force| (f_ext - f_int - damping) on a dof that is neither
    /// prescribed nor a periodic slave: the out-of-balance force, N/m.
    double max_free_force() const;
    /// Stresses {xx, yy, zz, xy} at the quadrature points of this rank's cells.
    const std::vector<std::array<double, 4>> &point_stresses() const { return stress_; }

    /// VTU + PVTU of u, v (nodal) and stress, eps_p (cells) as
    /// directory/fem_NNNN.pvtu (+ one .vtu per rank); the files are written under
    /// temporary names first and renamed, so a crash leaves no half-written
    /// snapshot. Collective. Returns the .pvtu file name (without directory).
    std::string write_output(const std::string &directory, unsigned int index) const;

    /// The block's state for checkpoints (dem/checkpoint.h): displacements,
    /// velocities, forces, the quadrature points' plastic state, time and the
    /// energy counters, of this rank. Load into a block built and initialized
    /// from the same parameters on the same number of ranks; throws
    /// std::runtime_error if its sizes or time step differ.
    void save(dem::CheckpointWriter &w) const;
    void load(dem::CheckpointReader &r);

    // ---- access for the coupling (coupling/) ----
    const DoFHandler<2> &dof_handler() const { return dof_; }
    const Mapping<2> &mapping() const { return mapping_; }
    const parallel::distributed::Triangulation<2> &triangulation() const { return tria_; }
    /// Nodal velocity (owned entries writable; call velocity_changed() after).
    Vec &velocity() { return v_; }
    const Vec &velocity() const { return v_; }
    const Vec &displacement() const { return u_; }
    /// Displacement before the last step (u_n - u_{n-1} = dt v_{n-1/2}).
    const Vec &previous_displacement() const { return u_old_; }
    /// Lumped (weighted) nodal mass; 0 on periodic slaves (their mass is on the master).
    const Vec &lumped_mass() const { return mass_; }
    /// Ghost exchange and periodic slaves after the owned velocities were changed.
    void velocity_changed();
    /// Adds the entries of periodic slaves onto their masters (before a
    /// compress(add)), as the block does with its own forces.
    void condense_vector(Vec &v) const { condense(v); }
    /// Net nodal force f_ext - f_int (- damping) of the last step (condensed).
    const Vec &net_force() const { return force_; }
    /// The local index of the periodic master of local entry i (i itself if i is
    /// not a slave).
    unsigned int master_of(unsigned int i) const
    {
      for (const auto &sm : slaves_)
        if (sm.first == i)
          return sm.second;
      return i;
    }
    /// The periodic master of global dof g (g itself if it is not a slave); g must
    /// be locally relevant here (e.g. a dof of a locally owned cell).
    types::global_dof_index global_master(types::global_dof_index g) const
    {
      const auto *entries = constraints_.get_constraint_entries(g);
      return entries && entries->size() == 1 ? (*entries)[0].first : g;
    }
    /// 1 if the local entry i is a prescribed velocity component.
    bool is_prescribed(unsigned int i) const { return prescribed_[i] != 0; }

    types::global_cell_index n_cells() const { return tria_.n_global_active_cells(); }
    types::global_dof_index n_dofs() const { return dof_.n_dofs(); }
    unsigned int n_local_cells() const { return static_cast<unsigned int>(cells_.size()); }
    const J2Material &material() const { return j2_; }
    const std::vector<double> &row_heights() const { return heights_; }
    MPI_Comm communicator() const { return comm_; }

  private:
    struct VelocityBC
    {
      types::boundary_id boundary;
      unsigned int component;
      std::vector<unsigned int> dofs; ///< local indices, owned, not slaves
      std::function<double(double)> v;
    };
    struct Load
    {
      types::boundary_id boundary;
      std::function<Tensor<1, 2>(const Point<2> &, const Tensor<1, 2> &)> traction; ///< of the normal
      Vec f; ///< nodal forces of the unit load (condensed, owned)
      std::function<double(double)> scale;
    };
    void assemble_mass();
    void collect_prescribed();

    void make_mesh();
    void setup_dofs();
    void compute_cells();
    /// -f_int(u) (and the history update if commit) into force_ (owned, condensed).
    void internal_force(const Vec &u, Vec &out, bool commit, bool elastic_only);
    void condense(Vec &v) const;       ///< slaves' entries onto masters (before compress)
    void copy_to_slaves(Vec &v) const; ///< after update_ghost_values
    void external_force(double t, Vec &out) const;
    void assemble_boundary(types::boundary_id b,
                           const std::function<Tensor<1, 2>(const Point<2> &, const Tensor<1, 2> &)> &traction,
                           Vec &out) const;
    std::vector<unsigned int> boundary_dofs(types::boundary_id b, int component) const;
    /// boundary_force's dof lists (it runs every step of a sliding run); cleared by setup_dofs
    mutable std::map<std::pair<types::boundary_id, int>, std::vector<unsigned int>> bdof_cache_;

    MPI_Comm comm_;
    dem::Material mat_;
    FEMParameters fp_;
    MeshParameters mp_;
    J2Material j2_, j2_elastic_;
    parallel::distributed::Triangulation<2> tria_;
    FESystem<2> fe_;
    DoFHandler<2> dof_;
    MappingQ<2> mapping_;
    AffineConstraints<double> constraints_;
    std::vector<double> heights_;
    bool bbar_ = false;

    // per locally owned cell: local dof indices, shape gradients, JxW, B-bar terms
    struct CellData
    {
      unsigned int dofs[8];
      double grad[4][8][2]; ///< [q][i][d]: gradient of the shape function of local dof i
      double jxw[4];
      double bbar[8];       ///< volume mean of d N_i / d x_{c(i)}
      double volume;
      double wq[4];  ///< handshake weight at the quadrature points (1 without)
      Point<2> qp[4];
      Point<2> center;
      unsigned int active_index;
    };
    std::vector<CellData> cells_;
    unsigned int comp_[8]; ///< component of local dof i
    std::vector<PointState> state_;      ///< 4 per cell
    std::vector<std::array<double, 4>> stress_; ///< 4 per cell
    std::vector<std::array<double, 3>> strain_; ///< 4 per cell (xx, yy, xy)
    std::vector<std::pair<unsigned int, unsigned int>> slaves_; ///< (slave, master) local

    Vec u_, v_, force_, mass_, inv_mass_, fext_, work_force_, u_old_, damp_force_;
    std::vector<Load> loads_;
    std::vector<VelocityBC> vbcs_;
    std::vector<unsigned char> prescribed_; ///< per local entry
    std::function<Tensor<1, 2>(const Point<2> &)> u0_, v0_;
    std::function<double(const Point<2> &)> weight_;

    double time_ = 0, dt_ = 0, dt_bound_ = 0;
    std::size_t steps_ = 0;
    double plastic_ = 0, damping_ = 0, external_ = 0; ///< local (this rank) accumulators
    bool initialized_ = false;
  };
} // namespace fem
