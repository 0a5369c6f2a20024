// The DEM system: state, material constants, boundary groups, and the one
// function that orders the stages of a time step (DESIGN.md 3.5):
//   half kick -> drift (boundary kinematics) -> pair kinematics -> element volume
//   closure -> pair split (Eq. 2) -> element stress (Eq. 1) and return (Eq. 3)
//   -> pair correction, forces -> half kick -> energy counters.
#pragma once

#include "boundary.h"
#include "box.h"
#include "checkpoint.h"
#include "contact_search.h"
#include "hardening.h"
#include "packing.h"
#include "parameters.h"
#include "pass_schedule.h"
#include "state.h"

#include <string>
#include <unordered_map>
#include <vector>

namespace dem
{
  /// Energy counters in J (DESIGN.md 3.9). Elastic and kinetic are state
  /// functions evaluated on demand; the others accumulate.
  struct EnergyCounters
  {
    double plastic = 0.0;  // dissipated by plastic flow
    double damping = 0.0;  // dissipated by pair damping
    double external = 0.0; // work done on the system by boundary groups
    /// Diagnostic, not in the balance: work of the geometric mean-stress closure's D
    /// terms not stored in the volumetric energy (docs/dem_pair_law.md, item 6)
    double closure = 0.0;
    double fracture = 0.0; // released by bonds breaking (Eq. 7 and the unlinking step)
    double friction = 0.0; // dissipated by Coulomb slip and contact opening
    double welding = 0.0;  // released (> 0) or stored (< 0) when bonds form (Eq. 4)
    /// Elastic energy re-measured when an element's volume measure changes (after
    /// its linked neighbourhood lost or gained a pair): the measures are different
    /// potentials, the change is booked here (> 0: released)
    double remeasure = 0.0;
  };

  struct EnergyReport
  {
    double kinetic = 0, elastic = 0, plastic = 0, damping = 0, external = 0, closure = 0;
    double fracture = 0, friction = 0, welding = 0, remeasure = 0;
    double balance() const
    {
      return kinetic + elastic + plastic + damping + fracture + friction + welding + remeasure -
             external;
    }
  };

  /// Pairs by stage (DESIGN.md 3.2) and the bonded area history.
  struct PairCounts
  {
    std::size_t linked = 0, breaking = 0, welding = 0, unlinked = 0, touching = 0;
  };

  struct BondCounters
  {
    double welded_area = 0.0; ///< cumulative face area k_link S0 gained by welding, m^2
    double broken_area = 0.0; ///< cumulative face area k_link S0 lost by fracture, m^2
    std::size_t welds_completed = 0, breaks_started = 0, breaks_completed = 0;
  };

  /// One event of the pair state machine (recorded if System::record_events).
  struct BondEvent
  {
    enum Kind : std::uint8_t
    {
      weld_started,
      weld_completed,
      break_started,
      break_completed
    };
    std::size_t step;
    std::int32_t i, j;
    Kind kind;
    double w_max;   ///< max side plastic work (break_started), J/m^3
    double opening; ///< ln(r / r_onset) (break_completed)
    double eps_fract; ///< sum of the Eq. 7 increments since the onset (break_completed)
    double sigma;   ///< mean normal specific force of the pair, Pa
  };

  /// The mean of both sides' J R / q: what the face area S0 of a pair carries with
  /// FaceArea::current (System::face_area)
  inline double face_area_factor(double jr_i, double q_ij, double jr_j, double q_ji)
  {
    return 0.5 * (jr_i / q_ij + jr_j / q_ji);
  }

  /// Constants of one material in the pair law and the return.
  struct MaterialConstants
  {
    double G, K, lambda, D, E, nu;
    double lambda_plane; // lambda of the in-plane law (plane stress: 2 G lambda / (lambda + 2G))
    double target_3sm;   // 3 d(sigma_m)/d(eps_vol) of the volumetric target
    double dszz_coef;    // d(sigma_zz)/d(eps_vol) (plane strain lambda, plane stress 0)
    double c_zz;         // 1 in plane strain (sigma_zz acts as a zero-strain side), else 0
    double c_p;          // P-wave speed of the in-plane continuum law
    double c_s;
  };

  MaterialConstants material_constants(const Material &m, PlaneState ps);

  /// How an element's volume change is measured (stored per element).
  enum class VolumeMeasure : std::uint8_t
  {
    pairs = 0,         ///< pair-based (kinematic closure)
    least_squares = 1, ///< LS deformation gradient of a full neighbourhood
    metric = 2,        ///< metric fitted to own pair lengths (free faces, plane strain)
    split = 3          ///< full neighbourhood with an isotropic reference fabric: metric
                       ///< volume on beta weights, the springs' trace on uniform weights
                       ///< (docs/dem_pair_law.md)
  };

  /// The closures whose D terms act on the per-side weights beta (metric_ln_j)
  inline bool beta_weighted(std::uint8_t m)
  {
    return m == static_cast<std::uint8_t>(VolumeMeasure::metric) ||
           m == static_cast<std::uint8_t>(VolumeMeasure::split);
  }

  class System
  {
  public:
    Box box;
    Elements e;
    Pairs p;
    Material material;
    DEMParameters prm;
    std::vector<BoundaryGroup> groups;
    EnergyCounters energy;
    BondCounters bonds;
    /// The force (N, thickness d; damping left out) element j of pair k exerted on
    /// element i in the last force computation: the pair law's normal and shear
    /// parts on the face (partial pairs with their effective sides).
    void pair_force(std::size_t k, double &fx, double &fy) const;
    bool record_events = false;
    /// element-steps whose stress recovery fell back to the current fabric (the
    /// reference fabric would have amplified a uniform side shift; return_range)
    std::size_t fabric_fallbacks = 0;
    std::vector<BondEvent> events;
    double time = 0.0;
    std::size_t step_count = 0;

    /// Call after elements, pairs and groups are set: checks input, computes the
    /// constants and the time step, sizes the scratch arrays. Throws
    /// std::invalid_argument with a message naming the parameter on bad input.
    void setup();

    double dt() const { return dt_; }
    /// Rotational-mode stability bound 2 sqrt(I / (6 d G S0)) (DESIGN.md 3.9), lowered
    /// by pair damping as (sqrt(1 + z^2) - z).
    double critical_time_step() const;
    const MaterialConstants &constants() const { return mc_; }
    const HardeningCurve &hardening() const { return curve_; }

    /// Recomputes what depends on the set of linked pairs (weights, fabric,
    /// reference least-squares matrices). Called by setup(); call it again
    /// whenever pairs are added, removed, linked or unlinked.
    void update_topology();

    /// One velocity-Verlet step.
    void step();
    /// Room of the table of metric-fit rows that equal elements share (shape_offset),
    /// in doubles per element plus a constant: past it the table starts again and the
    /// elements compute their rows anew, to the same bits. Tests set both to 0.
    std::size_t metric_table_per_element = 48, metric_table_slack = 4096;
    /// Test switch: the return maps on the mapped linked pairs' sides (step 1 of
    /// correction_range) by the scalar formulas, pair by pair (correct_side,
    /// pair_spring_energy, pair_j), instead of the vectorized map_sides; the same bits
    /// (CorrectionPass.* tests).
    bool scalar_side_maps = false;
    /// Test switch: the passes of a force computation one after the other, never
    /// interleaved (compute_forces, pass_schedule.h); the same bits (Pipeline.* tests).
    bool sequential_passes = false;
    /// The passes' interleaving in the last force computation: the largest number of
    /// elements the first pass ran ahead of the last one's finished elements (0 if
    /// the passes ran in sequence).
    std::size_t pass_window() const { return n_contact_pairs_ == 0 && !sequential_passes ? schedule_.window() : 0; }
    /// Force computations whose passes ran interleaved (a diagnostic, not archived)
    std::size_t interleaved_force_computations = 0;
    /// Pairs the ring of scratch by pair holds while the passes run interleaved
    /// (0 before the first such force computation)
    std::size_t pass_ring() const { return pipeline_ring_; }
    /// Rebuilds the contact list now: call it after moving elements other than by
    /// step() (step() bounds the displacements by the drifts it makes).
    void refresh_contacts()
    {
      if (prm.interaction.contacts)
        sync_contacts(true);
    }
    /// Recomputes forces and stresses for the current positions without moving
    /// (uses the displacement increments stored in e.dx, e.dy, e.dtheta).
    void compute_forces();

    /// Assigns a group to its members (sets e.group) and returns its index.
    std::size_t add_group(const BoundaryGroup &g);

    /// The whole state (checkpoint.h): elements, pairs, groups' motion, counters,
    /// the contact search and every array a step carries over to the next. Load
    /// into a system set up from the same scene (setup() done); the run then
    /// continues exactly as the saved one would have. Throws std::runtime_error
    /// if the checkpoint is of another scene (its element count or time step).
    void save(CheckpointWriter &w) const;
    void load(CheckpointReader &r);

    EnergyReport energy_report() const;
    double kinetic_energy() const;
    double elastic_energy() const;
    /// Number of linked pairs of element k (from the last force computation).
    int linked_neighbours(std::size_t k) const { return nlinked_[k]; }
    /// Pairs by stage; touching: unlinked pairs closer than R_i + R_j.
    PairCounts pair_counts() const;
    const ContactSearch &contact_search() const { return search_; }
    /// Effective specific forces (sigma, tau) the pair transmits (mean of the sides).
    void pair_traction(std::size_t k, double &sigma, double &tau) const;
    /// Von Mises stress of the local tensor of element `side` (0: i, 1: j) at the
    /// face of pair k (DESIGN.md 3.6: sigma_nn, sigma_nt from the side, sigma_tt
    /// from the element stress, sigma_zz): what a stress-based criterion would use.
    double side_equivalent_stress(std::size_t k, int side) const;

  private:
    template <class Archive>
    void checkpoint(Archive &ar);
    void reference_fabric(std::size_t k, double &ga, double &gb, double &gc) const;
    void least_squares_sums(std::size_t k, double &bxx, double &bxy, double &byx, double &byy) const;
    void lattice_add(std::size_t k, int sign);
    double local_energy(const std::vector<std::size_t> &elements);
    // the passes of compute_forces, each over a range of its items (elements or pairs)
    void reset_range(std::size_t k0, std::size_t k1);
    void kinematics_range(std::size_t first, std::size_t last);
    void closure_range(std::size_t k0, std::size_t k1);
    bool metric_ln_j(std::size_t k, double &lnj);
    /// metric_ln_j for N slots (0: metric_n_[k])
    template <std::size_t N> bool metric_fit(std::size_t k, double &lnj);
    void set_metric_weights(std::size_t k, std::size_t nb, const double *betas);
    void metric_inverse(std::size_t k);
    double trial_trace_change(std::size_t k, double *cd = nullptr) const;
    void reset_side_weights(std::size_t k, bool book);
    void split_range(std::size_t first, std::size_t last);
    void traces_range(std::size_t k0, std::size_t k1);
    void return_range(std::size_t first, std::size_t last);
    void traces_return_range(std::size_t k0, std::size_t k1);
    bool return_trial_slow(std::size_t k, double &Pxx, double &Pyy, double &Pxy);
    void return_element(std::size_t k, double Pxx, double Pyy, double Pxy, double seq0);
    void correction_range(std::size_t first, std::size_t last);
    void mixed_pair_forces();
    void apply_pair_force(std::size_t k, double sig, double tau, bool tangential_damping);
    /// FaceArea::current and the J R of the elements computed (the return pass)
    bool current_areas() const
    {
      return prm.face_area == FaceArea::current && jr_.size() == e.size();
    }
    /// Face area of pair k for its forces: S0 x weight, times the mean of both sides'
    /// J R / q with FaceArea::current (virial consistency; J includes the plane-stress
    /// thickness change)
    double face_area(std::size_t k, double weight) const
    {
      double area = p.area0[k] * weight;
      if (current_areas())
        area *= face_area_factor(jr_[p.i[k]], p.q_ij[k], jr_[p.j[k]], p.q_ji[k]);
      return area;
    }
    /// Volume ratio the forces of pair k carry: face_area() over its value at J = 1 (1
    /// with FaceArea::reference). Every energy of the pair (springs, slip work, the
    /// side-mismatch loss) is booked per reference volume times this factor, and an
    /// element's own terms times element_j(), so that the energies stay the potential of
    /// the forces where J departs from 1 (surface and debris elements, whose pair-based
    /// ln J drifts under plastic flow: docs/sliding.md, "What carries the balance error").
    double pair_j(std::size_t k) const
    {
      if (!current_areas())
        return 1.0;
      const int a = p.i[k], b = p.j[k];
      const double qa = p.q_ij[k], qb = p.q_ji[k];
      // (jr_a / qa + jr_b / qb) / (R_a / qa + R_b / qb) with one division
      return (jr_[a] * qb + jr_[b] * qa) / (e.radius[a] * qb + e.radius[b] * qa);
    }
    double element_j(std::size_t el) const
    {
      return current_areas() ? jr_[el] / e.radius[el] : 1.0;
    }
    /// Spring energy of linked pair k per reference volume (times pair_j(k) it is
    /// the pair's share of elastic_energy())
    /// pa, pb: the ends' beta-weighted volumetric parts P, ua, ub their uniform parts U
    double pair_spring_energy(std::size_t k, double sa, double sb, double ta, double tb, double pa,
                              double pb, double ua, double ub) const;
    double volumetric_energy_density(std::size_t k, double P, double U, double szz) const;
    /// dP / dlnJ of the split closure: (3 dsigma_m - dsigma_zz) / dlnJ over the trace
    /// tr(G^-1 sum w beta n (x) n) = 2 the beta-weighted D terms add (lambda + G)
    double split_kj() const { return 0.5 * (mc_.target_3sm - mc_.dszz_coef); }
    /// the volumetric part the sides of linked pair k carry after Newton's third law:
    /// the arm-weighted mean of both ends' beta P + U
    double pair_pbar(std::size_t k, double pa, double pb, double ua, double ub) const
    {
      const double qa = p.q_ij[k], qb = p.q_ji[k];
      // (U added last: with U = 0, as everywhere in plane stress, the sum rounds as
      // it did before U existed)
      return (qa * beta_a_[k] * pa + qb * beta_b_[k] * pb + (qa * ua + qb * ub)) / (qa + qb);
    }
    double correct_side(int el, double nx, double ny, double &sig, double &tau,
                        bool shift = true) const;
    /// Step 1 of correction_range for the linked pair k by the scalar formulas
    /// (scalar_side_maps): the sides under the maps, their plastic work, the energy plc
    void scalar_side_map(std::size_t k, double &sa, double &sb, double &ta, double &tb,
                         double &dwa, double &dwb, double &plc) const;
    // contacts, welding and fracture (interaction.cc)
    void sync_contacts(bool force);
    void contact_pass();
    void interaction_pair(std::size_t k);
    void apply_bond_events();
    double pair_energy(std::size_t k, double sa, double sb, double ta, double tb, double pa,
                       double pb, double ua, double ub, double tauf) const;
    /// pair_energy of pair k in its stored state (any stage)
    double stored_pair_energy(std::size_t k) const
    {
      const int a = p.i[k], b = p.j[k];
      return pair_energy(k, p.s_ij[k], p.s_ji[k], p.t_ij[k], p.t_ji[k], e.p_side[a], e.p_side[b],
                         e.p_uni[a], e.p_uni[b], p.tau_f[k]);
    }
    void record(BondEvent::Kind kind, std::size_t k, double w, double opening);
    void apply_boundary_velocities(double t);
    void half_kick(double h);
    void drift();

    MaterialConstants mc_{};
    HardeningCurve curve_;
    double dt_ = 0.0;

    // scratch per pair
    Vec dr_, du_; // this step's length change and shear displacement of each pair (pair_ring_)
    // scratch per element
    // per-element accumulators of the pair passes, together so that a pair's
    // scatter touches one or two cache lines per element (measured +3 % plane stress, +7 % plane
    // strain)
    // (one cache line per element; the least-squares sums were apart, 12 doubles being
    // a stride GCC 12 does not vectorize the return pass's trial over, 2026-12-13, and
    // are computed where read since 2026-12-21: least_squares_sums)
    struct alignas(64) ElementAccumulators
    {
      double a = 0, fxx = 0, fxy = 0, fyy = 0;   // pair-based trace A, current fabric F
      double sxx = 0, sxy = 0, syx = 0, syy = 0; // Eq. 1 tensor S (trial, then final)
      /// w n (x) T of one side, T = sigma n + tau t, t = (-ny, nx) (Eq. 1)
      void add_traction(double w, double nx, double ny, double sig, double tau)
      {
        const double tx = sig * nx - tau * ny, ty = sig * ny + tau * nx;
        sxx += w * nx * tx, sxy += w * nx * ty, syx += w * ny * tx, syy += w * ny * ty;
      }
      /// w n (x) n of one side (current fabric F)
      void add_fabric(double w, double nx, double ny)
      {
        fxx += w * (nx * nx), fxy += w * (nx * ny), fyy += w * (ny * ny);
      }
    };
    std::vector<ElementAccumulators> acc_;
    Vec fab_f_, rxx_, rxy_, ryy_;
    Vec gxx_, gxy_, gyy_;
    Vec dsm_, dpu_, map_a_, map_b_, jr_; // dpu_: this step's change of p_uni
    /// this step's map of element k is not the identity (map_a_ != 0 or map_b_ != 1;
    /// set by return_range, read by the correction: two byte loads a pair, not four doubles)
    std::vector<std::uint8_t> mapped_;
    Vec p_trial_, u_trial_, p_map_;      // P and U before the return, P after the map (of mapped_ elements only)
    /// sigma_y at the element's eps_p after its return (of mapped_ elements only; the
    /// correction's plastic work of the sides, map_sides in correction_range)
    Vec sy_map_;
    Vec lat_tr_, lat_f_, lat_trace_; // lattice-only traces of the trace closure
    Vec pw_a_, pw_b_;     // Eq. 1 weights of the two ends of each pair
    Vec pc_;              // critical damping coefficient of each pair
    Vec beta_a_, beta_b_; // per-side weights of the D terms (1 but on metric and split elements)
    Vec dvb_a_, dvb_b_;   // this step's P dbeta of each side (metric_ln_j; pair_ring_)
    /// One lattice pair of an element's metric fit (metric_ln_j): the pair and which
    /// end the element is. Its rows (metric_shapes_): psi = M^-1 phi, the pair's row
    /// of the fit's pseudo-inverse (phi = (X^2, 2XY, Y^2) of its reference vector),
    /// and 1 / w of the element's side (Eq. 1 weight)
    struct MetricSlot
    {
      std::uint32_t pair = 0, second = 0;
    };
    std::vector<MetricSlot> metric_slots_; // laid out as elem_pairs_ (the first metric_n_)
    /// the rows psi0, psi1, psi2 and 1 / w of each element's slots: blocks shared by
    /// the elements whose blocks are equal bit for bit (shape_offset)
    std::vector<double> metric_shapes_;
    std::vector<std::uint32_t> metric_shape_; // each element's block in metric_shapes_
    std::unordered_multimap<std::uint64_t, std::uint32_t> shape_index_; // hash -> block
    std::uint32_t shape_offset(const double *shape, std::size_t len);
    void clear_metric_cache();
    std::vector<std::uint8_t> metric_n_;   // lattice pairs of each element's fit
    std::vector<std::uint8_t> metric_ok_; // 0: metric_slots_ to compute, 1: valid, 2: degenerate
    Vec r_edge_; // trace the repair moves across pairs to non-split elements (kinematics_range)
    std::vector<std::size_t> elem_pair_start_, elem_pairs_; // pairs of each element (CSR)
    std::vector<std::size_t> mixed_pairs_; // linked pairs whose weight differs from an end's
    Vec tsxx_, tsyy_, tsxy_, tszz_;                         // trial stress of the return
    std::vector<int> nlinked_;
    /// per element, from its lattice sums (lattice_add): bit 0 det(rxx_ ...) > 0, bit 1
    /// isotropic_fabric(gxx_ ...); one byte the closure reads instead of six doubles
    std::vector<std::uint8_t> fabric_class_;
    std::vector<std::uint8_t> fresh_metric_; // metric weights not yet live (book their start)
    // contacts
    ContactSearch search_;
    std::size_t n_contact_pairs_ = 0;           // pairs not in the lattice
    double disp_bound_ = 0.0; // bound of the displacements since the search looked
    Vec cgxx_, cgxy_, cgyy_;                    // contact fabric of the step
    std::vector<char> active_;                  // contact pair touching this step
    std::vector<std::size_t> link_events_, onset_events_;
    // interleaved passes (compute_forces): the schedule (built for the pairs' ends,
    // cleared by update_topology and load), and the correction's plastic terms that
    // wait for the last return
    PassSchedule schedule_;
    /// The scratch by pair that one pass writes and a later one reads (dr_, du_,
    /// dvb_a_, dvb_b_) is used as a ring while the passes run interleaved: pair k at
    /// k & pair_ring_ (all ones in sequence). The ring holds pipeline_ring_ pairs, a
    /// power of two at least twice the schedule's pair_span() and a chunk, so a pair's
    /// entry is read before a later pair's overwrites it, and the entries stay in
    /// cache instead of going to memory and back each step (2026-12-21).
    std::size_t pair_ring_ = ~std::size_t(0), pipeline_ring_ = 0;
    std::vector<double> deferred_plastic_;
    bool defer_plastic_ = false;
    std::vector<std::uint64_t> keys_;           // scratch of sync_contacts
    std::vector<std::size_t> key_index_;
    std::vector<std::size_t> affected_; // elements touched by the bond events of a step
    std::vector<char> pair_mark_;
  };
} // namespace dem
