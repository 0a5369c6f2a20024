#include "system.h"

#include "bond_law.h"
#include "fabric.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace dem
{
  MaterialConstants material_constants(const Material &m, PlaneState ps)
  {
    MaterialConstants c{};
    c.E = m.youngs_modulus;
    c.nu = m.poisson_ratio;
    c.G = m.shear_modulus();
    c.K = m.bulk_modulus();
    c.lambda = m.lame_lambda();
    c.D = 1.0 - 2.0 * c.G / (3.0 * c.K);
    c.c_s = std::sqrt(c.G / m.density);
    if (ps == PlaneState::plane_strain)
    {
      c.lambda_plane = c.lambda;
      c.target_3sm = 3.0 * c.K;
      c.dszz_coef = c.lambda;
      c.c_zz = 1.0;
    }
    else
    {
      // in-plane law of plane stress: sigma = 2G eps + lambda* tr(eps) I
      c.lambda_plane = 2.0 * c.G * c.lambda / (c.lambda + 2.0 * c.G);
      c.target_3sm = 2.0 * (c.lambda_plane + c.G);
      c.dszz_coef = 0.0;
      c.c_zz = 0.0;
    }
    c.c_p = std::sqrt((c.lambda_plane + 2.0 * c.G) / m.density);
    return c;
  }

  namespace
  {
    inline double det3(const double A[3][3])
    {
      return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
             A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
             A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    }

    inline double von_mises(double sxx, double syy, double sxy, double szz)
    {
      const double m = (sxx + syy + szz) / 3.0;
      const double a = sxx - m, b = syy - m, z = szz - m;
      return std::sqrt(1.5 * (a * a + b * b + z * z + 2.0 * sxy * sxy));
    }

    /// System::pair_spring_energy from its operands (the same operations in the same
    /// order): va, vb the ends' reference volumes, ba, bb the beta weights
    inline double spring_energy(double qa, double qb, double ba, double bb, double va, double vb,
                                double pwa, double pwb, double G, double sa, double sb, double ta,
                                double tb, double pa, double pb, double ua, double ub)
    {
      const double pbar = (qa * ba * pa + qb * bb * pb + (qa * ua + qb * ub)) / (qa + qb);
      const double da = sa - pbar, db = sb - pbar;
      return (va * pwa * (da * da + ta * ta) + vb * pwb * (db * db + tb * tb)) / (4.0 * G);
    }

    /// x where the mask m is all ones, y where it is 0: a select by bits, exact, which
    /// GCC 12 vectorizes for AVX2 and SSE2 (a ?: of doubles there is control flow)
    inline double pick(std::uint64_t m, double x, double y)
    {
      std::uint64_t bx, by;
      std::memcpy(&bx, &x, sizeof x);
      std::memcpy(&by, &y, sizeof y);
      const std::uint64_t r = (bx & m) | (by & ~m);
      double v;
      std::memcpy(&v, &r, sizeof v);
      return v;
    }
    /// the mask of pick: all ones where c holds
    inline std::uint64_t mask_of(bool c) { return -static_cast<std::uint64_t>(c); }

    /// The sides of one end under its return map and their plastic work: the
    /// arithmetic of System::correct_side (shift on) for a mapped end; sig, tau and
    /// dw stay (dw 0) where the mask m is 0
    inline void map_side(std::uint64_t m, double A, double B, double nx, double ny, double tsxx,
                         double tsxy, double tsyy, double tszz, double sxx, double sxy,
                         double syy, double szz, double sy, double G, double &sig, double &tau,
                         double &dw)
    {
      const double ttt = tsxx * ny * ny - 2.0 * tsxy * nx * ny + tsyy * nx * nx;
      const double tc = sxx * ny * ny - 2.0 * sxy * nx * ny + syy * nx * nx;
      const double s1 = A + B * sig, t1 = B * tau;
      const double dep = (von_mises(sig, ttt, tau, tszz) - von_mises(s1, tc, t1, szz)) / (3.0 * G);
      const double w = sy * pick(mask_of(dep < 0.0), 0.0, dep); // std::max(dep, 0.0)
      dw = pick(m, w, 0.0);
      sig = pick(m, s1, sig);
      tau = pick(m, t1, tau);
    }

    /// Force sigma n + tau t of a pair (areas included; on its j end, the opposite on
    /// its i end), its torque factor tq (the ends' torques are q tq), and with damping
    /// the pair damping at cd on the relative velocity rv (the tangential part, rv_t
    /// minus the ends' spin, only if asked) and its work over dt. One form for
    /// System::apply_pair_force and the vector loop pair_forces.
    template <bool damping>
    inline void pair_force_terms(double nx, double ny, double sig, double tau, double cd,
                                 double rvx, double rvy, double spin, bool tangential, double dt,
                                 double &fx, double &fy, double &tq, double &work)
    {
      fx = sig * nx - tau * ny, fy = sig * ny + tau * nx;
      tq = tau;
      if constexpr (damping)
      {
        const double vn = rvx * nx + rvy * ny;
        const double vt = tangential ? -rvx * ny + rvy * nx - spin : 0.0;
        fx += cd * (vn * nx - vt * ny);
        fy += cd * (vn * ny + vt * nx);
        tq += cd * vt;
        work = cd * (vn * vn + vt * vt) * dt;
      }
    }
  } // namespace

  std::size_t System::add_group(const BoundaryGroup &g)
  {
    groups.push_back(g);
    const std::size_t id = groups.size() - 1;
    for (std::size_t k : g.members)
    {
      if (k >= e.size())
        throw std::invalid_argument("boundary group '" + g.name + "': member index out of range");
      e.group[k] = static_cast<std::int32_t>(id);
    }
    return id;
  }

  double System::critical_time_step() const
  {
    // Rotational mode: I theta'' + 6 R d c theta' + 6 d G S0 theta = 0 per element
    // (all elements rotating in phase; DESIGN.md 3.9).
    double bound = 1e300;
    for (std::size_t k = 0; k < e.n_local; ++k)
    {
      const double r = e.radius[k], d = 2.0 * r;
      const double s0 = 2.0 * r / std::sqrt(3.0) * prm.element_size;
      const double inertia = e.inertia[k] / e.weight[k];
      const double krot = 6.0 * d * mc_.G * s0;
      const double omega = std::sqrt(krot / inertia);
      double z = 0.0;
      if (prm.damping_ratio > 0.0)
      {
        const double kpair = 2.0 * mc_.G * s0 / d;
        const double m = e.mass[k] / e.weight[k];
        const double c = 2.0 * prm.damping_ratio * std::sqrt(kpair * 0.5 * m);
        z = 6.0 * r * d * c / (2.0 * std::sqrt(krot * inertia));
      }
      bound = std::min(bound, 2.0 / omega * (std::sqrt(1.0 + z * z) - z));
    }
    return bound;
  }

  void System::setup()
  {
    const Material &m = material;
    auto fail = [](const std::string &s)
    {
      throw std::invalid_argument(s);
    };
    if (!(m.density > 0))
      fail("Material/Density must be > 0");
    if (!(m.youngs_modulus > 0))
      fail("Material/Youngs modulus must be > 0");
    if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
      fail("Material/Poisson ratio must lie in (-1, 0.5)");
    if (!(m.yield_stress > 0))
      fail("Material/Yield stress must be > 0");
    if (!(prm.element_size > 0))
      fail("DEM/Element size must be > 0");
    mc_ = material_constants(m, prm.plane_state);
    curve_ = HardeningCurve(m);

    const double bound = critical_time_step();
    if (prm.time_step > 0.0)
    {
      if (prm.time_step > bound)
      {
        std::ostringstream os;
        os << "DEM/Time step = " << prm.time_step << " s exceeds the stability bound " << bound
           << " s (" << bound * mc_.c_p / prm.element_size
           << " d/c_p: rotational mode, 2 sqrt(I/(6 d G S0))"
           << (prm.damping_ratio > 0 ? ", lowered by pair damping" : "") << ")";
        if (!prm.allow_unstable_time_step)
          fail(os.str());
        std::fprintf(stderr, "warning (DEM/Allow unstable time step): %s\n", os.str().c_str());
      }
      dt_ = prm.time_step;
    }
    else
    {
      if (!(prm.time_step_factor > 0))
        fail("DEM/Time step factor must be > 0");
      dt_ = prm.time_step_factor * prm.element_size / mc_.c_p;
      if (dt_ > bound)
      {
        std::ostringstream os;
        os << "DEM/Time step factor = " << prm.time_step_factor << " gives dt = " << dt_
           << " s above the stability bound " << bound << " s ("
           << bound * mc_.c_p / prm.element_size << " d/c_p)";
        if (!prm.allow_unstable_time_step)
          fail(os.str());
        std::fprintf(stderr, "warning (DEM/Allow unstable time step): %s\n", os.str().c_str());
      }
    }

    const std::size_t n = e.size(), np = p.size();
    for (Vec *v : {&dr_, &du_})
      v->assign(np, 0.0);
    acc_.assign(n, ElementAccumulators{});
    for (Vec *v : {&jr_, &p_trial_, &u_trial_, &p_map_, &sy_map_, &dsm_, &dpu_, &map_a_, &map_b_, &tsxx_, &tsyy_, &tsxy_, &tszz_,
                   &lat_tr_, &lat_f_, &lat_trace_})
      v->assign(n, 0.0);
    mapped_.assign(n, 0);
    update_topology();
    if (prm.interaction.contacts)
    {
      if (!(prm.interaction.skin > 0.0))
        fail("Contact/Skin must be > 0");
      double rmax = 0.0;
      for (std::size_t k = 0; k < e.size(); ++k)
        rmax = std::max(rmax, e.radius[k]);
      search_.setup(rmax, prm.interaction.skin * prm.element_size);
      sync_contacts(true);
    }
    for (auto &g : groups)
      if (g.kind == GroupKind::platen)
      {
        g.platen_mass = 0.0;
        for (std::size_t k : g.members)
          g.platen_mass += e.mass[k];
      }
    // velocity Verlet needs the forces of the initial state (applied loads, reactions)
    std::fill(e.dx.begin(), e.dx.end(), 0.0);
    std::fill(e.dy.begin(), e.dy.end(), 0.0);
    std::fill(e.dtheta.begin(), e.dtheta.end(), 0.0);
    compute_forces();
  }

  // ---------------------------------------------------------------- pair passes

  // What depends only on which pairs are linked and on their reference vectors:
  // per-pair Eq. 1 weights w = R S0 / V0 of both ends; per element the number of
  // linked pairs, the fabric sum f = sum w, the reference least-squares matrix
  // sum X (x) X and the reference fabric G = sum w X^ (x) X^.
  void System::update_topology()
  {
    const std::size_t n = e.size(), np = p.size();
    pw_a_.assign(np, 0.0);
    pw_b_.assign(np, 0.0);
    pc_.assign(np, 0.0);
    // the D-term weights of metric elements persist (sync_contacts keeps them with
    // their pairs); new pairs start at 1
    beta_a_.resize(np, 1.0);
    beta_b_.resize(np, 1.0);
    dvb_a_.resize(np, 0.0);
    dvb_b_.resize(np, 0.0);
    active_.assign(np, 0);
    for (Vec *v : {&cgxx_, &cgxy_, &cgyy_})
      v->assign(n, 0.0);
    for (Vec *v : {&dr_, &du_})
      v->resize(np, 0.0);
    n_contact_pairs_ = 0;
    for (Vec *v : {&fab_f_, &rxx_, &rxy_, &ryy_, &gxx_, &gxy_, &gyy_})
      v->assign(n, 0.0);
    nlinked_.assign(n, 0);
    fabric_class_.assign(n, 0);
    fresh_metric_.resize(n, 0);
    elem_pair_start_.assign(n + 1, 0);
    for (std::size_t k = 0; k < np; ++k)
      ++elem_pair_start_[p.i[k] + 1], ++elem_pair_start_[p.j[k] + 1];
    for (std::size_t k = 0; k < n; ++k)
      elem_pair_start_[k + 1] += elem_pair_start_[k];
    elem_pairs_.assign(elem_pair_start_[n], 0);
    metric_slots_.assign(elem_pair_start_[n], MetricSlot{});
    clear_metric_cache();
    {
      std::vector<std::size_t> fill(elem_pair_start_.begin(), elem_pair_start_.end() - 1);
      for (std::size_t k = 0; k < np; ++k)
        elem_pairs_[fill[p.i[k]]++] = k, elem_pairs_[fill[p.j[k]]++] = k;
    }
    schedule_.clear();
    deferred_plastic_.reserve(np); // (at most one term a pair: no allocation in a step)
    mixed_pairs_.clear();
    for (std::size_t k = 0; k < np; ++k)
    {
      const int a = p.i[k], b = p.j[k];
      if (p.weight[k] != e.vol_weight[a] || p.weight[k] != e.vol_weight[b])
        mixed_pairs_.push_back(k);
      const double wa = e.radius[a] * p.area0[k] / e.volume0[a];
      const double wb = e.radius[b] * p.area0[k] / e.volume0[b];
      pw_a_[k] = wa, pw_b_[k] = wb;
      // critical pair damping 2 sqrt(k m_eff), k = 2G S0 / (q_ij + q_ji) at linking
      const double kp = 2.0 * mc_.G * p.area0[k] / (p.q_ij[k] + p.q_ji[k]);
      pc_[k] = 2.0 * std::sqrt(kp / (e.inv_mass[a] + e.inv_mass[b])) * p.weight[k];
      if (!in_lattice(p.stage[k]))
      {
        ++n_contact_pairs_;
        continue;
      }
      lattice_add(k, 1);
    }
  }

  // A linked pair's share of its elements' lattice sums (sign +1: add, -1: remove);
  // an element left without linked pairs gets exact zeros.
  void System::lattice_add(std::size_t k, int sign)
  {
    const int a = p.i[k], b = p.j[k];
    const double sg = sign, wa = pw_a_[k], wb = pw_b_[k];
    fab_f_[a] += sg * wa, fab_f_[b] += sg * wb;
    nlinked_[a] += sign, nlinked_[b] += sign;
    metric_ok_[a] = metric_ok_[b] = 0;
    const double X = p.xref[k], Y = p.yref[k];
    const double rxx = X * X, rxy = X * Y, ryy = Y * Y, il2 = 1.0 / (rxx + ryy);
    for (const int el : {a, b})
    {
      const double w = el == a ? wa : wb;
      rxx_[el] += sg * rxx, rxy_[el] += sg * rxy, ryy_[el] += sg * ryy;
      gxx_[el] += sg * w * rxx * il2, gxy_[el] += sg * w * rxy * il2,
          gyy_[el] += sg * w * ryy * il2;
      if (nlinked_[el] == 0)
        fab_f_[el] = rxx_[el] = rxy_[el] = ryy_[el] = gxx_[el] = gxy_[el] = gyy_[el] = 0.0;
      // what closure_range asks of these sums every step, in one byte
      fabric_class_[el] =
          static_cast<std::uint8_t>((rxx_[el] * ryy_[el] - rxy_[el] * rxy_[el] > 0.0 ? 1 : 0) |
                                    (isotropic_fabric(gxx_[el], gxy_[el], gyy_[el]) ? 2 : 0));
    }
  }

  namespace
  {
// Loops written to vectorize get AVX-512 and AVX2 clones, chosen at run time by the CPU
// (the build stays portable: the default clone is plain x86-64). dem/ is compiled with
// -ffp-contract=off (AVX-512F has fused multiply-adds), so every clone rounds alike:
// results do not depend on the CPU (bench_dem_lattice's state hash). Scalar member
// passes get them too where the three-operand VEX code does measurably less
// (2026-12-21, cachegrind per element-step of the 224 strip: closure_range 445 -> 383
// instructions, return_element 155 -> 150, traces_range, half_kick and drift 4-6 each;
// correction_range and return_range gained nothing and stay plain).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(DEM_NO_CLONES)
#define DEM_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define DEM_VECTOR_CLONES
#endif
    /// Whether asin(s) by the series of pair_geometry gives a pair's rotation atan2(s, c)
    /// in one step (relative error < 1e-21 below |s| = 1e-2)
    inline bool series_turn(double s, double c)
    {
      return (c > 0.0) & (std::abs(s) < 1e-2);
    }

    /// The shear part of the split without the D terms: dg of the i side and the
    /// closed form for the j side (same denominator: no division by q_ji)
    inline void shear_split(double two_g, double du, double qa, double qb, double ta, double tb,
                            double inv_den, double &dg_a, double &dg_b)
    {
      dg_a = (two_g * du + qb * (tb - ta)) * inv_den;
      dg_b = (two_g * du + qa * (ta - tb)) * inv_den;
    }

    /// The midpoint arms of a pair and the split's denominator, from the arms q0a, q0b
    /// and this step's length change dr. pair_geometry, its atan2 path and split_pairs
    /// each compute them (the same operations, so the same bits; no contraction in
    /// dem/): until 2026-12-13 they went through two pair arrays, and de0 and dg0
    /// through two more, written by the kinematics and read by the split (8 streams
    /// of the pairs a step)
    inline void midpoint_arms(double two_g, double dr, double q0a, double q0b, double &qa,
                              double &qb, double &qsum, double &inv_den)
    {
      const double mid = 1.0 + 0.5 * dr / (q0a + q0b);
      qa = q0a * mid, qb = q0b * mid, qsum = qa + qb;
      inv_den = 1.0 / (two_g * qsum);
    }

    /// The periods of a box, 0 in a direction that is not periodic
    inline void periods(const Box &b, double &lx, double &ly)
    {
      lx = b.periodic_x ? b.lx : 0.0, ly = b.periodic_y ? b.ly : 0.0;
    }
    /// Half a period, infinite where there is none (l = 0: the image shift is then 0)
    inline double half_period(double l) { return l > 0.0 ? 0.5 * l : HUGE_VAL; }
    /// Box::nearest_image in a form the vectorizer takes (the same sums), for the
    /// periods lx, ly and their halves hx, hy
    inline void image_shift(double &rx, double &ry, double lx, double ly, double hx, double hy)
    {
      rx += (rx > hx ? -lx : 0.0) + (rx < -hx ? lx : 0.0);
      ry += (ry > hy ? -ly : 0.0) + (ry < -hy ? ly : 0.0);
    }

    /// Inputs and outputs of pair_geometry: per-pair arrays from the chunk's first pair
    /// (x, y, dtheta by element)
    struct PairGeometryArrays
    {
      const std::int32_t *i, *j;
      const double *x, *y, *dtheta;  // element positions and rotation increments
      double *nx, *ny; // in: the normals of the last step, out: the current ones
      const double *q_ij, *q_ji, *s_ij, *s_ji, *t_ij, *t_ji;
      double *r;                 // in: last distance, out: current distance
      double *nx_old, *ny_old;   // out: the normals of the last step (for atan2)
      double *dr, *du, *eps;
      double *s1, *t1, *s2, *t2; // trial side values of the trace closure (plane strain)
    };

    /// The arithmetic of kinematics_range for np pairs of any stage (what only
    /// lattice pairs use is computed for all and ignored for the others): no scatter
    /// and no branch, so that the compiler vectorizes it. Returns the number of pairs
    /// whose rotation left the series (kinematics_range gives them atan2).
    /// Periodic lengths lx, ly are 0 in a direction that is not periodic.
    template <bool trace_closure>
    DEM_VECTOR_CLONES std::size_t pair_geometry(const PairGeometryArrays &a, std::size_t np,
                                                double lx, double ly, double two_g)
    {
      const std::int32_t *__restrict pi = a.i, *__restrict pj = a.j;
      const double *__restrict x = a.x, *__restrict y = a.y, *__restrict dth = a.dtheta;
      const double *__restrict qij = a.q_ij, *__restrict qji = a.q_ji;
      const double *__restrict sij = a.s_ij, *__restrict sji = a.s_ji;
      const double *__restrict tij = a.t_ij, *__restrict tji = a.t_ji;
      double *__restrict r = a.r, *__restrict nx = a.nx, *__restrict ny = a.ny;
      double *__restrict nxo = a.nx_old, *__restrict nyo = a.ny_old;
      double *__restrict dro = a.dr;
      double *__restrict duo = a.du, *__restrict epso = a.eps;
      double *__restrict s1o = a.s1, *__restrict t1o = a.t1, *__restrict s2o = a.s2,
                         *__restrict t2o = a.t2;
      const double hx = half_period(lx), hy = half_period(ly);
      std::size_t outside = 0;
      // no store aliases a load (GCC ignores __restrict on these locals)
#pragma GCC ivdep
      for (std::size_t k = 0; k < np; ++k)
      {
        const int ea = pi[k], eb = pj[k];
        double rx = x[eb] - x[ea], ry = y[eb] - y[ea];
        image_shift(rx, ry, lx, ly, hx, hy);
        const double rn = std::sqrt(rx * rx + ry * ry);
        const double inv = 1.0 / rn;
        const double nxn = rx * inv, nyn = ry * inv;
        const double nx0 = nx[k], ny0 = ny[k];
        const double s = nx0 * nyn - ny0 * nxn;
        const double c = nx0 * nxn + ny0 * nyn;
        // the pair's rotation atan2(s, c) in one step: asin(s) by its series to s^9
        // without a division, atan2 outside its range (series_turn)
        outside += !series_turn(s, c);
        const double s2 = s * s;
        const double dphi =
            s * (1.0 +
                 s2 * (1.0 / 6.0 + s2 * (3.0 / 40.0 + s2 * (5.0 / 112.0 + s2 * (35.0 / 1152.0)))));
        // midpoint arms: the normal strain increment dr / (r_old + dr/2) sums to
        // ln(r/r0) to third order, so a closed cycle of r leaves no strain (with
        // dr / r_old each cycle of amplitude eps ratchets the strain by ~eps^2)
        const double dr = rn - r[k];
        double qa, qb, qsum, inv_den;
        midpoint_arms(two_g, dr, qij[k], qji[k], qa, qb, qsum, inv_den);
        const double du = qsum * dphi - (qa * dth[ea] + qb * dth[eb]);
        dro[k] = dr, duo[k] = du;
        nxo[k] = nx0, nyo[k] = ny0;
        nx[k] = nxn, ny[k] = nyn, r[k] = rn;
        // the split without the D terms (the D terms are added in split_range)
        epso[k] = two_g * dr / qsum;
        if constexpr (trace_closure)
        {
          const double sa = sij[k], sb = sji[k], ta = tij[k], tb = tji[k];
          const double de_a = (two_g * dr + qb * (sb - sa)) * inv_den;
          double dg_a, dg_b;
          shear_split(two_g, du, qa, qb, ta, tb, inv_den, dg_a, dg_b);
          // the closed form for the j side (same denominator: no division by q_ji)
          const double de_b = (two_g * dr + qa * (sa - sb)) * inv_den;
          s1o[k] = sa + two_g * de_a, s2o[k] = sb + two_g * de_b;
          t1o[k] = ta + two_g * dg_a, t2o[k] = tb + two_g * dg_b;
        }
      }
      return outside;
    }

    // The element sums of the pair passes, four at a time (2026-12-21): the fields an
    // end's terms go to are contiguous (ElementAccumulators: a, fxx, fxy, fyy | sxx,
    // sxy, syx, syy), so each block of four
    // terms is one or two vector multiplies and one vector add into the element. Every
    // lane does the scalar operations of add_traction / add_fabric (products commute
    // bit for bit) and each field gets its terms in pair order, so bit for bit; the
    // scalar loops took 13 % of a lattice element-step's instructions (kinematics 365
    // -> 253 of 2,319, cachegrind, RESULTS.md 2026-12-21).
    typedef double v4d __attribute__((vector_size(32)));
    inline void add_block(double *to, v4d v) __attribute__((always_inline));
    inline void add_block(double *to, v4d v)
    {
      v4d t;
      std::memcpy(&t, to, sizeof t);
      t += v;
      std::memcpy(to, &t, sizeof t);
    }

    /// Inputs of lattice_sums and traction_sums: per-pair arrays from the chunk's first
    /// pair, per-element arrays whole
    struct PairSumArrays
    {
      const std::uint8_t *stage;
      const std::int32_t *i, *j;
      const double *nx, *ny, *wa, *wb;
      const double *s1, *t1, *s2, *t2; // side values (kinematics: the trial's)
      // the kinematics only:
      const double *eps, *sij, *sji;
      const std::uint8_t *measure; // elements' VolumeMeasure
      double *acc;                 // ElementAccumulators as doubles, stride 8
      double *r_edge;
    };

    /// The pair arrays both sums read, from pair k0 (the rest null)
    PairSumArrays pair_sum_arrays(const Pairs &p, const std::vector<double> &pw_a,
                                  const std::vector<double> &pw_b, std::size_t k0)
    {
      PairSumArrays a{};
      a.stage = p.stage.data() + k0, a.i = p.i.data() + k0, a.j = p.j.data() + k0;
      a.nx = p.nx.data() + k0, a.ny = p.ny.data() + k0;
      a.wa = pw_a.data() + k0, a.wb = pw_b.data() + k0;
      return a;
    }

    /// The Eq. 1 terms w n (x) T of both sides (ElementAccumulators::add_traction)
    DEM_VECTOR_CLONES void traction_sums(const PairSumArrays &a, std::size_t m)
    {
      for (std::size_t k = 0; k < m; ++k)
      {
        if (!in_lattice(a.stage[k]))
          continue;
        const double nx = a.nx[k], ny = a.ny[k];
        const v4d n2 = {nx, nx, ny, ny};
        {
          const double sig = a.s1[k], tau = a.t1[k];
          const double tx = sig * nx - tau * ny, ty = sig * ny + tau * nx;
          add_block(a.acc + 8 * static_cast<std::size_t>(a.i[k]) + 4,
                    a.wa[k] * n2 * v4d{tx, ty, tx, ty});
        }
        {
          const double sig = a.s2[k], tau = a.t2[k];
          const double tx = sig * nx - tau * ny, ty = sig * ny + tau * nx;
          add_block(a.acc + 8 * static_cast<std::size_t>(a.j[k]) + 4,
                    a.wb[k] * n2 * v4d{tx, ty, tx, ty});
        }
      }
    }

    /// The sums of kinematics_range over each element's lattice pairs: the trace and
    /// fabric terms, the pair-based trace A (the least-squares sums B = sum r (x) X
    /// until 2026-12-21; least_squares_sums now, for the elements that read them),
    /// and (trace closure) the trial tractions and r_edge
    template <bool trace_closure>
    DEM_VECTOR_CLONES void lattice_sums(const PairSumArrays &a, std::size_t m, std::uint8_t split)
    {
      for (std::size_t k = 0; k < m; ++k)
      {
        if (!in_lattice(a.stage[k]))
          continue;
        const std::size_t ea = static_cast<std::size_t>(a.i[k]), eb = static_cast<std::size_t>(a.j[k]);
        const double nx = a.nx[k], ny = a.ny[k], wa = a.wa[k], wb = a.wb[k], eps = a.eps[k];
        if constexpr (trace_closure)
        {
          const v4d n2 = {nx, nx, ny, ny};
          double tx = a.s1[k] * nx - a.t1[k] * ny, ty = a.s1[k] * ny + a.t1[k] * nx;
          add_block(a.acc + 8 * ea + 4, wa * n2 * v4d{tx, ty, tx, ty});
          tx = a.s2[k] * nx - a.t2[k] * ny, ty = a.s2[k] * ny + a.t2[k] * nx;
          add_block(a.acc + 8 * eb + 4, wb * n2 * v4d{tx, ty, tx, ty});
          // the trace the split's repair of side mismatch moves across a pair whose
          // other end is not a split element (closure_range)
          if (a.measure[eb] != split)
            a.r_edge[ea] += wa * (a.s1[k] - a.sij[k] - eps);
          if (a.measure[ea] != split)
            a.r_edge[eb] += wb * (a.s2[k] - a.sji[k] - eps);
        }
        const v4d nn = {eps, nx * nx, nx * ny, ny * ny}; // A, then the fabric F
        add_block(a.acc + 8 * ea, wa * nn);
        add_block(a.acc + 8 * eb, wb * nn);
      }
    }
  } // namespace

  // What the passes of elements [k0, k1) add to: the forces, the accumulators of the
  // pair sums (and r_edge_ in plane strain, sized by compute_forces)
  void System::reset_range(std::size_t k0, std::size_t k1)
  {
    const std::size_t m = k1 - k0;
    std::fill_n(e.fx.begin() + k0, m, 0.0);
    std::fill_n(e.fy.begin() + k0, m, 0.0);
    std::fill_n(e.torque.begin() + k0, m, 0.0);
    std::fill_n(acc_.begin() + k0, m, ElementAccumulators{});
    if (prm.plane_state == PlaneState::plane_strain)
      std::fill_n(r_edge_.begin() + k0, m, 0.0);
  }

  // The traces (plane strain) and the returns of elements [k0, k1): one piece of the
  // interleaved passes (contact_pass, between them in the sequence, has no contact
  // pairs to see there)
  void System::traces_return_range(std::size_t k0, std::size_t k1)
  {
    if (prm.plane_state == PlaneState::plane_strain)
      traces_range(k0, k1);
    return_range(k0, k1);
  }

  // The pair kinematics of pairs [first, last) (first a multiple of the chunk)
  void System::kinematics_range(std::size_t first, std::size_t last)
  {
    const double two_g = 2.0 * mc_.G;
    const bool trace_closure = prm.plane_state == PlaneState::plane_strain;
    double lx, ly;
    periods(box, lx, ly);
    // chunks of pairs: what stays within the pass (the old normals for the atan2
    // pairs, eps, the trial side values) lives in L1 between the vector loop and the
    // sums (14 kB on the stack). The new normals go to the pairs
    // directly (until 2026-12-13 into the chunk and copied after the atan2 pairs)
    constexpr std::size_t chunk = 256;
    double nxc[chunk], nyc[chunk], epsc[chunk];
    double s1c[chunk], t1c[chunk], s2c[chunk], t2c[chunk];
    for (std::size_t k0 = first; k0 < last; k0 += chunk)
    {
      const std::size_t m = std::min(chunk, last - k0);
      // 1. the arithmetic of the chunk's pairs, vectorized (pair_geometry)
      const PairGeometryArrays g{p.i.data() + k0,
                                 p.j.data() + k0,
                                 e.x.data(),
                                 e.y.data(),
                                 e.dtheta.data(),
                                 p.nx.data() + k0,
                                 p.ny.data() + k0,
                                 p.q_ij.data() + k0,
                                 p.q_ji.data() + k0,
                                 p.s_ij.data() + k0,
                                 p.s_ji.data() + k0,
                                 p.t_ij.data() + k0,
                                 p.t_ji.data() + k0,
                                 p.r.data() + k0,
                                 nxc,
                                 nyc,
                                 dr_.data() + (k0 & pair_ring_),
                                 du_.data() + (k0 & pair_ring_),
                                 epsc,
                                 s1c,
                                 t1c,
                                 s2c,
                                 t2c};
      const std::size_t outside = trace_closure ? pair_geometry<true>(g, m, lx, ly, two_g)
                                                : pair_geometry<false>(g, m, lx, ly, two_g);
      // 2. the rare pairs that turned too far for the series: atan2, and what depends
      //    on du (Fabric.TurnedDebrisClusterKeepsItsStress takes this path 720 times)
      if (outside > 0)
        for (std::size_t o = 0; o < m; ++o)
        {
          const std::size_t k = k0 + o;
          const double nxn = p.nx[k], nyn = p.ny[k];
          const double s = nxc[o] * nyn - nyc[o] * nxn;
          const double c = nxc[o] * nxn + nyc[o] * nyn;
          if (series_turn(s, c))
            continue;
          const int a = p.i[k], b = p.j[k];
          double qa, qb, qsum, inv_den;
          double &du = du_[k & pair_ring_];
          midpoint_arms(two_g, dr_[k & pair_ring_], p.q_ij[k], p.q_ji[k], qa, qb, qsum, inv_den);
          du = qsum * std::atan2(s, c) - (qa * e.dtheta[a] + qb * e.dtheta[b]);
          const double ta = p.t_ij[k], tb = p.t_ji[k];
          double dg_a, dg_b;
          shear_split(two_g, du, qa, qb, ta, tb, inv_den, dg_a, dg_b);
          if (trace_closure)
            t1c[o] = ta + two_g * dg_a, t2c[o] = tb + two_g * dg_b;
        }
      // 3. the sums over each element's lattice pairs, in pair order (as one loop did)
      PairSumArrays sums = pair_sum_arrays(p, pw_a_, pw_b_, k0);
      sums.s1 = s1c, sums.t1 = t1c, sums.s2 = s2c, sums.t2 = t2c;
      sums.eps = epsc;
      sums.sij = p.s_ij.data() + k0, sums.sji = p.s_ji.data() + k0;
      sums.measure = e.volume_measure.data();
      sums.acc = reinterpret_cast<double *>(acc_.data());
      sums.r_edge = r_edge_.data();
      static_assert(offsetof(ElementAccumulators, a) == 0,
                    "lattice_sums adds to the sums as blocks of four doubles");
      const std::uint8_t split = static_cast<std::uint8_t>(VolumeMeasure::split);
      if (trace_closure)
        lattice_sums<true>(sums, m, split);
      else
        lattice_sums<false>(sums, m, split);
    }
  }

  // The rows psi_j = M^-1 phi_j of element k's metric fit (metric_ln_j), M = sum phi
  // phi^T, phi = (X^2, 2XY, Y^2) of its lattice pairs' reference vectors: cached, since
  // they change only with the lattice (lattice_add, update_topology and a checkpoint's
  // load clear the cache), in blocks shared by the elements whose rows are equal bit
  // for bit (shape_offset; the fit reads them from the caches).
  // (Until 2026-12-13 the cache held M^-1 and the fit gathered each pair's reference
  // vector every step: ~560 instructions per element and step. The sums now run as
  // sum psi_j r_j^2 instead of M^-1 sum phi_j r_j^2, equal but for rounding.)
  void System::metric_inverse(std::size_t k)
  {
    double M[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    // the element's lattice pairs into its slots (room for all its pairs), phi first
    MetricSlot *slot = &metric_slots_[elem_pair_start_[k]];
    constexpr std::size_t max_slots = 32; // (a fit with more is not attempted)
    // psi0, psi1, psi2, 1 / w of each slot; for six slots then the same by rows
    // (metric_fit<6>)
    double shape[4 * max_slots + 24];
    std::size_t count = 0;
    for (std::size_t q = elem_pair_start_[k]; q < elem_pair_start_[k + 1]; ++q)
    {
      const std::size_t pk = elem_pairs_[q];
      if (!in_lattice(p.stage[pk]))
        continue;
      const double X = p.xref[pk], Y = p.yref[pk];
      const double phi[3] = {X * X, 2 * X * Y, Y * Y};
      for (int u = 0; u < 3; ++u)
        for (int v = 0; v < 3; ++v)
          M[u][v] += phi[u] * phi[v];
      MetricSlot &s = slot[count];
      s.pair = static_cast<std::uint32_t>(pk);
      s.second = static_cast<std::size_t>(p.i[pk]) == k ? 0u : 1u;
      if (count < max_slots)
      {
        double *h = shape + 4 * count;
        h[0] = phi[0], h[1] = phi[1], h[2] = phi[2];
        h[3] = 1.0 / (s.second ? pw_b_ : pw_a_)[pk];
      }
      ++count;
    }
    metric_ok_[k] = 2;
    metric_n_[k] = 0;
    if (count < 3 || count > max_slots)
      return;
    const double det = det3(M);
    const double scale = M[0][0] + M[1][1] + M[2][2];
    if (std::abs(det) < 1e-6 * scale * scale * scale)
      return;
    // the symmetric inverse by cofactors: (0,0) (0,1) (0,2) (1,1) (1,2) (2,2)
    double mi[6];
    mi[0] = (M[1][1] * M[2][2] - M[1][2] * M[2][1]) / det;
    mi[1] = (M[0][2] * M[2][1] - M[0][1] * M[2][2]) / det;
    mi[2] = (M[0][1] * M[1][2] - M[0][2] * M[1][1]) / det;
    mi[3] = (M[0][0] * M[2][2] - M[0][2] * M[2][0]) / det;
    mi[4] = (M[0][2] * M[1][0] - M[0][0] * M[1][2]) / det;
    mi[5] = (M[0][0] * M[1][1] - M[0][1] * M[1][0]) / det;
    for (std::size_t o = 0; o < count; ++o)
    {
      double *h = shape + 4 * o;
      const double b[3] = {h[0], h[1], h[2]};
      h[0] = mi[0] * b[0] + mi[1] * b[1] + mi[2] * b[2];
      h[1] = mi[1] * b[0] + mi[3] * b[1] + mi[4] * b[2];
      h[2] = mi[2] * b[0] + mi[4] * b[1] + mi[5] * b[2];
    }
    std::size_t len = 4 * count;
    if (count == 6)
    {
      double *rows = shape + 24;
      for (std::size_t o = 0; o < 6; ++o)
        for (std::size_t u = 0; u < 4; ++u)
          rows[6 * u + o] = shape[4 * o + u];
      len += 24;
    }
    metric_shape_[k] = shape_offset(shape, len);
    metric_n_[k] = static_cast<std::uint8_t>(count);
    metric_ok_[k] = 1;
  }

  // The offset of a block of psi rows equal to this one bit for bit in
  // metric_shapes_, appended if there is none (2026-12-21). Elements of one lattice
  // share a few blocks (every interior element of a regular one the same), so the
  // fit reads its rows from the caches: until then each element held its own copy,
  // 192 of the 2,354 bytes a lattice element-step moved from memory (cachegrind,
  // tests/bench/RESULTS.md).
  std::uint32_t System::shape_offset(const double *shape, std::size_t len)
  {
    std::uint64_t h = 14695981039346656037ull;
    for (std::size_t q = 0; q < len; ++q)
    {
      std::uint64_t bits;
      std::memcpy(&bits, &shape[q], sizeof bits);
      h = (h ^ bits) * 1099511628211ull;
    }
    h ^= len;
    const auto [first, last] = shape_index_.equal_range(h);
    for (auto it = first; it != last; ++it)
      if (it->second + len <= metric_shapes_.size() &&
          std::memcmp(&metric_shapes_[it->second], shape, len * sizeof(double)) == 0)
        return it->second;
    // Links made and broken (welds carry their own reference vectors) add blocks that
    // update_topology would drop only at the next contact rebuild: past the room of
    // one six-slot block per element the table starts again (metric_inverse sets
    // element k's flags after this)
    if (metric_shapes_.size() + len >
        metric_table_per_element * metric_shape_.size() + metric_table_slack)
      clear_metric_cache();
    const auto offset = static_cast<std::uint32_t>(metric_shapes_.size());
    metric_shapes_.insert(metric_shapes_.end(), shape, shape + len);
    shape_index_.emplace(h, offset);
    return offset;
  }

  // Drops the metric fits' cached rows (every element's flags and the shared table):
  // each element computes its rows again when it next needs them (metric_inverse),
  // from the same reference vectors, to the same bits. metric_slots_ keeps its size.
  void System::clear_metric_cache()
  {
    const std::size_t n = e.size();
    metric_ok_.assign(n, 0);
    metric_n_.assign(n, 0);
    metric_shape_.assign(n, 0);
    metric_shapes_.clear();
    shape_index_.clear();
  }

  // Volume ratio of element k from its own linked pair lengths: the metric C of an
  // affine map fitted by least squares to r_j^2 = X_j . C . X_j (exact for affine
  // motion; a function of pair lengths only). False if fewer than 3 pairs or the
  // fit is degenerate.
  bool System::metric_ln_j(std::size_t k, double &lnj)
  {
    if (metric_ok_[k] == 0)
      metric_inverse(k);
    if (metric_ok_[k] != 1)
      return false;
    // a full hexagon (six slots) with the loops unrolled: the same operations in the
    // same order, so bit for bit; c and the lengths stay in registers (callgrind, see
    // tests/bench/RESULTS.md)
    return metric_n_[k] == 6 ? metric_fit<6>(k, lnj) : metric_fit<0>(k, lnj);
  }

  template <std::size_t N> bool System::metric_fit(std::size_t k, double &lnj)
  {
    const MetricSlot *slot = &metric_slots_[elem_pair_start_[k]];
    const double *shape = &metric_shapes_[metric_shape_[k]];
    const std::size_t nb = N != 0 ? N : metric_n_[k];
    // C = sum psi_j r_j^2
    double r2s[32];
    double c[3] = {0, 0, 0};
    // six slots (2026-12-21): the three sums in the lanes of one vector, the
    // weights of four slots in one and of two in another, from the rows of the shape
    // block (GCC vector extensions; closure_range, which inlines this, has AVX-512 and
    // AVX2 clones; every lane does the scalar operations in the scalar order, so bit
    // for bit; cachegrind, RESULTS.md)
    typedef double v2d __attribute__((vector_size(16)));
    typedef long long v2l __attribute__((vector_size(16)));
    typedef long long v4l __attribute__((vector_size(32)));
    auto load = [](v2d &v, const double *a) { std::memcpy(&v, a, sizeof v); };
    if constexpr (N == 6)
    {
      // (c0, c1, c2, unused) in one four-lane vector: (psi0, psi1, psi2, 1 / w) of a
      // slot is one load (2026-12-21; AVX2 and AVX-512 in closure_range's clones, two
      // SSE2 halves in its default)
      v4d c4 = {0.0, 0.0, 0.0, 0.0};
      for (std::size_t o = 0; o < 6; ++o)
      {
        const double r = p.r[slot[o].pair], r2 = r * r;
        r2s[o] = r2;
        v4d a;
        std::memcpy(&a, shape + 4 * o, sizeof a);
        c4 += a * r2;
      }
      c[0] = c4[0], c[1] = c4[1], c[2] = c4[2];
    }
    else
      for (std::size_t o = 0; o < nb; ++o)
      {
        const double r = p.r[slot[o].pair], r2 = r * r;
        const double *psi = shape + 4 * o;
        r2s[o] = r2;
        c[0] += psi[0] * r2, c[1] += psi[1] * r2, c[2] += psi[2] * r2;
      }
    const double detc = c[0] * c[2] - c[1] * c[1];
    if (!(detc > 0))
      return false;
    lnj = 0.5 * std::log(detc);
    const double g[3] = {c[2] / detc, -2.0 * c[1] / detc, c[0] / detc};
    // per-side weights beta_j = (d lnJ / d ln r_j) / w_j of the D terms, so that the
    // volumetric pair forces are the gradient of a function of lnJ (1 for the full
    // reference hexagon); d lnJ / d ln r_j = r_j^2 g . psi_j. A fit whose weights
    // leave [0, 4] is too ill-conditioned to carry the D terms (three nearly collinear
    // links gave weights that put 1e15 Pa into the sides of a debris element when a
    // pair left the lattice): the pair-based closure then.
    double betas[32];
    if constexpr (N == 6)
    {
      // slots 0-3 in four lanes, 4-5 in two
      const double *rows = shape + 24;
      v4d q4, p04, p14, p24, iw4;
      std::memcpy(&q4, r2s, sizeof q4), std::memcpy(&p04, rows, sizeof p04);
      std::memcpy(&p14, rows + 6, sizeof p14), std::memcpy(&p24, rows + 12, sizeof p24);
      std::memcpy(&iw4, rows + 18, sizeof iw4);
      const v4d b4 = q4 * ((g[0] * p04 + g[1] * p14) + g[2] * p24) * iw4;
      v2d r2, p0, p1, p2, iw;
      load(r2, r2s + 4), load(p0, rows + 4), load(p1, rows + 10);
      load(p2, rows + 16), load(iw, rows + 22);
      const v2d b2 = r2 * ((g[0] * p0 + g[1] * p1) + g[2] * p2) * iw;
      std::memcpy(betas, &b4, sizeof b4);
      std::memcpy(betas + 4, &b2, sizeof b2);
      const v4l ok4 = (b4 >= 0.0) & (b4 <= 4.0);
      const v2l ok2 = (b2 >= 0.0) & (b2 <= 4.0);
      if (!((ok4[0] & ok4[1]) & (ok4[2] & ok4[3]) & (ok2[0] & ok2[1])))
        return false;
    }
    else
      for (std::size_t o = 0; o < nb; ++o)
      {
        const double *psi = shape + 4 * o;
        const double dl = r2s[o] * (g[0] * psi[0] + g[1] * psi[1] + g[2] * psi[2]);
        const double beta = dl * psi[3];
        if (!(beta >= 0.0 && beta <= 4.0))
          return false;
        betas[o] = beta;
      }
    set_metric_weights(k, nb, betas);
    return true;
  }

  // The fit's weights beta of element k's nb slots go to its sides, with P dbeta
  // (dvb_a_, dvb_b_) for split_pairs; where they go live (fresh_metric_), the
  // re-measured spring energy is booked instead.
  void System::set_metric_weights(std::size_t k, std::size_t nb, const double *betas)
  {
    const MetricSlot *slot = &metric_slots_[elem_pair_start_[k]];
    double *const ba = beta_a_.data(), *const bb = beta_b_.data();
    double *const da = dvb_a_.data(), *const db = dvb_b_.data();
    if (fresh_metric_[k])
    {
      // the weights go live: book the re-measured spring energy
      for (std::size_t o = 0; o < nb; ++o)
      {
        const std::size_t pk = slot[o].pair;
        const double e0 = stored_pair_energy(pk);
        (slot[o].second ? bb : ba)[pk] = betas[o];
        energy.remeasure += e0 - stored_pair_energy(pk);
        (slot[o].second ? db : da)[pk & pair_ring_] = 0.0;
      }
      return;
    }
    // the side keeps carrying beta P (total form, 2026-12-13): the D terms of a side
    // are then P dlnJ/d eps_j, the gradient of the potential in lnJ. With beta dP
    // alone the springs took -P dbeta without strain (the weighted lattice, elastic,
    // drifted 1.9e-3 of its energy in 8000 steps)
    const double P = e.p_side[k];
    // the side's arrays by an index into two-pointer tables: no branch on the side
    // (2026-12-21; the branches on slot[o].second took 13 instructions a slot)
    double *const beta_of[2] = {ba, bb}, *const dvb_of[2] = {da, db};
    for (std::size_t o = 0; o < nb; ++o)
    {
      const std::size_t pk = slot[o].pair;
      double *const beta = beta_of[slot[o].second] + pk;
      dvb_of[slot[o].second][pk & pair_ring_] = P * (betas[o] - *beta);
      *beta = betas[o];
    }
  }

  // Mean-stress increment of the pair law (DESIGN.md 3.3, "geomF" family; what
  // changed and why: docs/dem_pair_law.md). The volume change comes from geometry:
  //  - full linked neighbourhood with an isotropic reference fabric: the split
  //    closure (metric volume on the beta weights, the springs' trace change on
  //    uniform weights; 2026-12-13; plane stress since the same day);
  //  - other full linked neighbourhoods: least-squares deformation gradient against
  //    the reference vectors (total form), with the trace closure (plane strain:
  //    a welded seventh pair, or a failed metric fit) or the kinematic form (plane
  //    stress);
  //  - partial neighbourhood in plane strain (free faces): the metric fitted to the
  //    element's own pair lengths, dsm = 2G dlnJ / (3 - D (2 + c)), with the D terms
  //    of its sides weighted by beta_j = (d lnJ / d ln r_j) / w_j so that they are
  //    the gradient of a potential in lnJ (stable at free faces; the trace closure
  //    or the least-squares volume there pump energy);
  //  - otherwise, and on the step the measure changes: the pair-based closure
  //    A / (3 - D (f + c)), which has an energy potential.
  DEM_VECTOR_CLONES __attribute__((flatten)) void System::closure_range(std::size_t k0, std::size_t k1)
  {
    const double D = mc_.D, two_g = 2.0 * mc_.G;
    const bool no_d = std::abs(D) < 1e-12;
    const bool plane_strain = prm.plane_state == PlaneState::plane_strain;
    // P dbeta of this step's beta-weighted sides: metric_ln_j writes them, split_pairs
    // reads them and leaves zeros (so every other side reads 0; until 2026-12-13 a
    // fill of both arrays here, a pass over the pairs of its own). A step that resets
    // the weights of an element keeps what metric_ln_j wrote: zeroing it there took
    // the plane-strain free collision from 0.58 % to 1.11 % (Bonds.FreeCollision*,
    // 2026-12-13) -- measured, not understood (docs/dem_pair_law.md)
    for (std::size_t k = k0; k < k1; ++k)
    {
      const double f = fab_f_[k], A = acc_[k].a;
      const std::uint8_t previous = e.volume_measure[k];
      const std::uint8_t fabric = fabric_class_[k]; // bit 0: det R > 0, bit 1: G isotropic
      VolumeMeasure measure = VolumeMeasure::pairs;
      double lnj = 0.0;
      // the kinematic form (plane stress) assumes G = I, a full hexagon: an element
      // with a welded seventh pair keeps the pair-based closure there
      if ((plane_strain ? nlinked_[k] >= 6 : nlinked_[k] == 6) && (fabric & 1))
      {
        // isotropic reference fabric (a full hexagon): the split closure with the
        // metric volume; where the metric fit or its weights fail, or a welded
        // seventh pair makes G anisotropic, the trace closure (plane strain) or the
        // kinematic form (plane stress)
        if ((fabric & 2) && metric_ln_j(k, lnj))
          measure = VolumeMeasure::split;
        else
        {
          double bxx, bxy, byx, byy;
          least_squares_sums(k, bxx, bxy, byx, byy);
          const double det_b = bxx * byy - bxy * byx;
          const double det_r = rxx_[k] * ryy_[k] - rxy_[k] * rxy_[k];
          lnj = std::log(det_b / det_r);
          measure = VolumeMeasure::least_squares;
        }
      }
      else if (plane_strain && nlinked_[k] >= 3 && metric_ln_j(k, lnj))
        measure = VolumeMeasure::metric;
      fresh_metric_[k] = 0;
      const std::uint8_t now = static_cast<std::uint8_t>(measure);
      // the energy the change of measure re-measures (booked below)
      const double e_prev = previous != now ? volumetric_energy_density(k, e.p_side[k], e.p_uni[k], e.szz[k]) : 0.0;
      // leaving a beta-weighted closure: the weights back at 1, the spring energy
      // that re-measures booked; a split element's sides carry beta P + U, with the
      // weights at 1 that is P + U (the fold comes after the reset, which measures
      // the springs with U still apart)
      if (beta_weighted(previous) && previous != now)
      {
        reset_side_weights(k, true);
        if (previous == static_cast<std::uint8_t>(VolumeMeasure::split))
        {
          e.p_side[k] += e.p_uni[k];
          e.p_uni[k] = 0.0;
        }
      }
      double dpu = 0.0;

      double dsm, dszz;
      if (measure != VolumeMeasure::pairs && previous == static_cast<std::uint8_t>(measure))
      {
        const double dvol = lnj - e.ln_j[k];
        if (measure == VolumeMeasure::metric)
        {
          dsm = two_g * dvol / (3.0 - D * (2.0 + mc_.c_zz));
          dszz = mc_.c_zz * D * dsm;
        }
        else if (measure == VolumeMeasure::split)
        {
          // Split closure (2026-12-13; docs/dem_pair_law.md): the trace closure's
          // two terms each on the weights that make them a gradient. The volume
          // term on the beta weights of the metric fit, P += k_J dlnJ (potential
          // P^2 / 2 k_J in lnJ); the springs' trace change dtr taken out on uniform
          // weights, U -= dtr / 2 (potential -U^2 / 2G in the pair-based volume:
          // dtr = A for equal sides). For an isotropic G both add trace 2 per unit
          // (sum w beta = 2: lnJ is homogeneous of degree 2 in the lengths), so the
          // element's trace follows the trace closure's target step by step; only
          // how the volume term is shared among the sides changes. The trace
          // closure put both on uniform weights: its volume term has no potential,
          // the 1.05 % of the work the plane-strain tension test lost.
          // The trace the split's repair of side mismatch (left by the returns)
          // moves across a pair to a non-split neighbour (r_edge_) stays in the
          // trace: the neighbour's closure does not answer it, and cancelling it
          // on one side only did work no energy stores (4.2 % of the work in the
          // sliding test, 1.2 % in the weld shear). Between split elements the
          // repair is cancelled as in the trace closure; leaving it everywhere
          // (dU = -A/2, exactly conservative) let the isochoric shear of the free
          // block build 5.6 % (simple) and 19 % (pure) sigma_y of mean stress.
          dszz = mc_.dszz_coef * dvol;
          dsm = no_d ? 0.0 : split_kj() * dvol / D;
          if (plane_strain)
          {
            const double dtr = trial_trace_change(k);
            dpu = no_d ? 0.0 : -0.5 * (dtr - r_edge_[k]);
          }
          else
            // plane stress: the kinematic form's spring term (A, not the trial
            // trace, which would cancel the repair of the mismatch the sigma_zz = 0
            // correction leaves: the ratchet described below)
            dpu = no_d ? 0.0 : -0.5 * A;
        }
        else if (plane_strain)
        {
          // Trace closure: the trace of the trial sigma_hat = G^-1 S0 (new normals,
          // no D terms; G the reference fabric) against the trace the last step
          // left; the D terms add D dsm tr(G^-1 F). Consistent with the return,
          // which keeps tr(sigma_hat) + sigma_zz: isochoric shear to gamma = 0.5
          // keeps |sigma_m| < 1 % sigma_y (the kinematic form below: 40 %).
          dszz = mc_.dszz_coef * dvol;
          double cd;
          const double dtr = trial_trace_change(k, &cd);
          dsm = no_d ? 0.0 : ((mc_.target_3sm * dvol - dszz - dtr) / (cd * D));
        }
        else
        {
          // Kinematic form: A is the trace the pair kinematics add (G = I for a
          // full neighbourhood, so tr(sigma_hat) = sum_j w_ij sigma_ij), f D dsm
          // what the D terms add. In plane stress the trace closure above would
          // also cancel the Newton's-third-law repair of the side mismatch that
          // the sigma_zz = 0 correction leaves, and ratchets (hardening 290
          // instead of 900 MPa in tension); this form passes tension and shear.
          dszz = mc_.dszz_coef * dvol;
          dsm = no_d ? 0.0 : ((mc_.target_3sm * dvol - dszz - A) / (f * D));
        }
      }
      else
      {
        if (beta_weighted(now))
        {
          // the pair-based closure acts with uniform weights; weights written by
          // metric_ln_j this step were never live (a beta-weighted previous closure
          // was reset above)
          reset_side_weights(k, false);
          fresh_metric_[k] = 1;
        }
        dsm = A / (3.0 - D * (f + mc_.c_zz));
        dszz = mc_.c_zz * D * dsm;
      }
      if (measure != VolumeMeasure::pairs)
        e.ln_j[k] = lnj;
      else if (f > 0.0)
        e.ln_j[k] += 2.0 / f * A / two_g;
      // a metric or split element whose weights were just reset keeps the
      // pair-based step; next step it continues with its own closure
      if (previous != now)
      {
        e.volume_measure[k] = now;
        energy.remeasure +=
            e.volume0[k] * element_j(k) *
            (e_prev - volumetric_energy_density(k, e.p_side[k], e.p_uni[k], e.szz[k]));
      }
      dsm_[k] = no_d ? 0.0 : dsm;
      dpu_[k] = dpu;
      const double p_old = e.p_side[k], u_old = e.p_uni[k];
      e.p_side[k] += D * dsm_[k];
      e.p_uni[k] += dpu;
      if (measure == VolumeMeasure::split)
        // diagnostic: the uniform part's work on the pair-based volume minus the
        // change of its potential, U (A - dtr) / 2G (the repair of side mismatch the
        // returns leave); the volume part has its potential
        energy.closure += e.volume0[k] * element_j(k) *
                          (0.5 * (u_old + e.p_uni[k]) * A + (e.p_uni[k] * e.p_uni[k] - u_old * u_old)) / two_g;
      if (measure == VolumeMeasure::least_squares && !no_d)
      {
        // diagnostic: work the D terms do on the pair-based volume (A / 2G) minus the
        // change of the volumetric energy they are booked under; zero for the
        // pair-based and metric closures, which have a potential
        const double pm = 0.5 * (p_old + e.p_side[k]);
        const double cv = (3.0 - D * (2.0 + mc_.c_zz)) / (4.0 * mc_.G * D);
        energy.closure += e.volume0[k] * element_j(k) *
                          (pm * A / two_g - cv * (e.p_side[k] * e.p_side[k] - p_old * p_old));
      }
      e.szz[k] += dszz;
    }
    // the Eq. 1 tensors S, which the split's sums give anew (the closure read the
    // trial's; until 2026-12-21 a fill at the start of split_range)
    for (std::size_t k = k0; k < k1; ++k)
      acc_[k].sxx = acc_[k].sxy = acc_[k].syx = acc_[k].syy = 0.0;
  }

  // The trace closures' measure (plane strain): the trace of the trial sigma_hat =
  // G^-1 S0 of element k (new normals, no D terms; G the reference fabric) minus the
  // trace the lattice pairs left last step, and (if asked) cd = tr(G^-1 F), the trace a unit D
  // term adds on uniform weights. Contacts are excluded (tr0 has none: the closure
  // would otherwise cancel the contact pressure through the D terms every step -- an
  // energy pump that threw debris out of a plane-strain sliding scene).
  double System::trial_trace_change(std::size_t k, double *cd) const
  {
    double ga, gb, gc;
    reference_fabric(k, ga, gb, gc);
    const double det = ga * gc - gb * gb;
    const double tr0 =
        (gc * acc_[k].sxx - gb * acc_[k].syx - gb * acc_[k].sxy + ga * acc_[k].syy) / det;
    if (cd)
      *cd = (gc * acc_[k].fxx - 2.0 * gb * acc_[k].fxy + ga * acc_[k].fyy) / det;
    return tr0 - lat_trace_[k];
  }

  void System::reset_side_weights(std::size_t k, bool book)
  {
    for (std::size_t q = elem_pair_start_[k]; q < elem_pair_start_[k + 1]; ++q)
    {
      const std::size_t pk = elem_pairs_[q];
      double &beta = (static_cast<std::size_t>(p.i[pk]) == k ? beta_a_ : beta_b_)[pk];
      if (book && beta != 1.0)
      {
        const double e0 = stored_pair_energy(pk);
        beta = 1.0;
        energy.remeasure += e0 - stored_pair_energy(pk);
      }
      beta = 1.0;
    }
  }

  namespace
  {
    /// Arrays of split_pairs (indexed by pair; dsm by element)
    struct SplitArrays
    {
      const std::uint8_t *stage;
      const std::int32_t *i, *j;
      const double *dr, *du, *beta_a, *beta_b, *dsm, *dpu;
      double *dvb_a, *dvb_b; // written by the closure (metric_ln_j), read, then zeroed here
      double *s_ij, *s_ji, *t_ij, *t_ji, *q_ij, *q_ji; // updated on lattice pairs only
    };

    /// The arithmetic of split_range (Newton's third law for the new totals, DESIGN.md
    /// 3.3) on every pair, applied to the lattice pairs only: no scatter and no
    /// branch, so that it vectorizes
    DEM_VECTOR_CLONES void split_pairs(const SplitArrays &a, std::size_t np, double two_g, double D)
    {
      const std::uint8_t *__restrict stage = a.stage;
      const std::int32_t *__restrict pi = a.i, *__restrict pj = a.j;
      const double *__restrict drv = a.dr, *__restrict duv = a.du;
      const double *__restrict ba = a.beta_a, *__restrict bb = a.beta_b, *__restrict dsm = a.dsm;
      const double *__restrict dpu = a.dpu;
      double *__restrict dva = a.dvb_a, *__restrict dvb = a.dvb_b;
      double *__restrict sij = a.s_ij, *__restrict sji = a.s_ji, *__restrict tij = a.t_ij;
      double *__restrict tji = a.t_ji, *__restrict qij = a.q_ij, *__restrict qji = a.q_ji;
      // no store aliases a load (GCC ignores __restrict on these locals)
#pragma GCC ivdep
      for (std::size_t k = 0; k < np; ++k)
      {
        const bool lattice = stage[k] == static_cast<std::uint8_t>(PairStage::linked);
        const double q0a = qij[k], q0b = qji[k];
        const double dr = drv[k], du = duv[k];
        double qa, qb, qsum, inv_den; // midpoint arms, as in kinematics_range
        midpoint_arms(two_g, dr, q0a, q0b, qa, qb, qsum, inv_den);
        // the D terms: beta P, the uniform part U and P dbeta (split and metric closures)
        const double da = D * dsm[pi[k]] * ba[k] + dpu[pi[k]] + dva[k];
        const double db = D * dsm[pj[k]] * bb[k] + dpu[pj[k]] + dvb[k];
        const double sa = sij[k], sb = sji[k], ta = tij[k], tb = tji[k];
        // the split without the D terms, as pair_geometry had it, then the D terms
        const double de0 = (two_g * dr + qb * (sb - sa)) * inv_den;
        const double de_a = de0 + qb * (db - da) * inv_den;
        const double de_b = (two_g * dr + qa * (sa - sb + da - db)) * inv_den;
        double dg_a, dg_b;
        shear_split(two_g, du, qa, qb, ta, tb, inv_den, dg_a, dg_b);
        // the increments times 1 on lattice pairs (exact) and 0 on the others: their
        // values stay (the increments are finite there; at most a zero's sign changes).
        // GCC 12 vectorizes this form, not the select of new and old values
        const double m = lattice ? 1.0 : 0.0;
        sij[k] = sa + m * (two_g * de_a + da);
        sji[k] = sb + m * (two_g * de_b + db);
        tij[k] = ta + m * (two_g * dg_a);
        tji[k] = tb + m * (two_g * dg_b);
        qij[k] = q0a + m * (qa * de_a);
        qji[k] = q0b + m * (qb * de_b);
        dva[k] = 0.0, dvb[k] = 0.0;
      }
    }
  } // namespace

  // The split of pairs [first, last) (first a multiple of the chunk) and their sums
  void System::split_range(std::size_t first, std::size_t last)
  {
    const double two_g = 2.0 * mc_.G, D = mc_.D;
    // in chunks of 256 pairs (2026-12-21): the split, then the element sums while the
    // chunk's side values are in L1 (until then a second pass over all pairs read them
    // again: cachegrind, tests/bench/RESULTS.md)
    constexpr std::size_t chunk = 256;
    for (std::size_t k0 = first; k0 < last; k0 += chunk)
    {
      const std::size_t m = std::min(chunk, last - k0);
      const std::size_t r0 = k0 & pair_ring_; // the chunk's place in the scratch by pair
      const SplitArrays arrays{p.stage.data() + k0, p.i.data() + k0,     p.j.data() + k0,
                               dr_.data() + r0,     du_.data() + r0,     beta_a_.data() + k0,
                               beta_b_.data() + k0, dsm_.data(),         dpu_.data(),
                               dvb_a_.data() + r0,  dvb_b_.data() + r0,  p.s_ij.data() + k0,
                               p.s_ji.data() + k0,  p.t_ij.data() + k0,  p.t_ji.data() + k0,
                               p.q_ij.data() + k0,  p.q_ji.data() + k0};
      split_pairs(arrays, m, two_g, D);
      PairSumArrays sums = pair_sum_arrays(p, pw_a_, pw_b_, k0);
      sums.s1 = p.s_ij.data() + k0, sums.t1 = p.t_ij.data() + k0; // the j side: the same form
      sums.s2 = p.s_ji.data() + k0, sums.t2 = p.t_ji.data() + k0;
      sums.acc = reinterpret_cast<double *>(acc_.data());
      traction_sums(sums, m);
    }
  }

  // The lattice pairs' reference fabric G = sum w X^ (x) X^ of element k, turned with
  // its neighbourhood (the polar rotation of this step's B = sum r (x) X). Until
  // 2026-12-12 G was used in the lab frame: a debris element with few links that rolled
  // recovered its stress in the wrong directions, and in plane strain the trace
  // closure ratcheted (Fabric.TurnedDebrisClusterKeepsItsStress: a yielded four-element
  // cluster turned once round changed sigma_eq by 0.69 sigma_y in plane stress and
  // reached 1e16 sigma_y in plane strain). A full neighbourhood has an isotropic G,
  // which the rotation leaves bit for bit as it is.
  void System::reference_fabric(std::size_t k, double &ga, double &gb, double &gc) const
  {
    ga = gxx_[k], gb = gxy_[k], gc = gyy_[k];
    if (fabric_class_[k] & 2)
      return; // isotropic (rotate_reference_fabric leaves it; B is not needed)
    double bxx, bxy, byx, byy;
    least_squares_sums(k, bxx, bxy, byx, byy);
    rotate_reference_fabric(ga, gb, gc, bxx, bxy, byx, byy);
  }

  // B = sum r (x) X over element k's lattice pairs (r the current pair vector, X the
  // reference one): what the polar rotation of reference_fabric and the least-squares
  // volume of the closure read, for the few elements that need it (an anisotropic
  // reference fabric, a failed metric fit). The terms and their order are those the
  // kinematics' element sums added for every element until 2026-12-21 (the pair vector
  // as pair_geometry forms it, the element's pairs in pair order), so the same bits;
  // those sums cost 32 bytes of sums and 48 of reference vectors from memory per
  // element-step (cachegrind, tests/bench/RESULTS.md). Positions do not change within
  // a force computation.
  void System::least_squares_sums(std::size_t k, double &bxx, double &bxy, double &byx,
                                  double &byy) const
  {
    bxx = bxy = byx = byy = 0.0;
    double lx, ly;
    periods(box, lx, ly);
    const double hx = half_period(lx), hy = half_period(ly);
    for (std::size_t q = elem_pair_start_[k]; q < elem_pair_start_[k + 1]; ++q)
    {
      const std::size_t pk = elem_pairs_[q];
      if (!in_lattice(p.stage[pk]))
        continue;
      const int ea = p.i[pk], eb = p.j[pk];
      double rx = e.x[eb] - e.x[ea], ry = e.y[eb] - e.y[ea];
      image_shift(rx, ry, lx, ly, hx, hy); // as pair_geometry
      const double X = p.xref[pk], Y = p.yref[pk];
      bxx += rx * X, bxy += rx * Y, byx += ry * X, byy += ry * Y;
    }
  }

  // Traces of G^-1 S and G^-1 F over the lattice pairs alone (G the reference
  // fabric), for the trace closure of the next step (plane strain).
  DEM_VECTOR_CLONES void System::traces_range(std::size_t k0, std::size_t k1)
  {
    for (std::size_t k = k0; k < k1; ++k)
    {
      double ga, gb, gc;
      reference_fabric(k, ga, gb, gc);
      const double det = ga * gc - gb * gb;
      if (!(det > 0.0))
      {
        lat_tr_[k] = lat_f_[k] = 0.0;
        continue;
      }
      lat_tr_[k] =
          (gc * acc_[k].sxx - gb * acc_[k].syx - gb * acc_[k].sxy + ga * acc_[k].syy) / det;
      lat_f_[k] = (gc * acc_[k].fxx - 2.0 * gb * acc_[k].fxy + ga * acc_[k].fyy) / det;
    }
  }

  // The trial of return_range for the elements element_trials does not take: the
  // reference fabric turned with the element, the pseudo-inverse, the guard. False
  // for an element with no fabric (its stress is zero; no return).
  bool System::return_trial_slow(std::size_t k, double &Pxx, double &Pyy, double &Pxy)
  {
    double ga, gb, gc;
    reference_fabric(k, ga, gb, gc);
    const double fa = ga + cgxx_[k], fb = gb + cgxy_[k], fc = gc + cgyy_[k];
    if (fa + fc <= 0.0)
    {
      e.sxx[k] = e.syy[k] = e.sxy[k] = 0.0;
      tsxx_[k] = tsyy_[k] = tsxy_[k] = 0.0;
      tszz_[k] = e.szz[k];
      return false;
    }
    // pseudo-inverse of the symmetric fabric tensor (eigenvalues below 0.1 dropped):
    // the reference fabric of the lattice pairs plus the current one of the contacts
    Sym2 inv = fabric_pseudo_inverse(fa, fb, fc);
    // Guard (2026-12-12): G holds reference normals, the tractions S and the fabric F
    // current ones. An element with few links that is strongly distorted (debris)
    // can get G^-1 F far from a projection: a uniform side shift comes back
    // amplified, and the plane-stress re-anchor of P at (lambda / K) sigma_m then
    // feeds P back into itself (x8 a step to 4e11 Pa in a sliding run before the
    // rotation above and this guard, docs/sliding.md). Where G^-1 F amplifies by
    // more than shift_gain_limit the current fabric F is inverted instead (F^+ F is
    // a projection). F for every element fails the large-strain isochoric tests
    // (spurious sigma_m of 5.8 sigma_y in plane strain), so G stays the default.
    if (shift_gain(inv, acc_[k].fxx, acc_[k].fxy, acc_[k].fyy) > shift_gain_limit)
    {
      inv = fabric_pseudo_inverse(acc_[k].fxx, acc_[k].fxy, acc_[k].fyy);
      ++fabric_fallbacks;
    }
    const Sym2 t = recovered_stress(inv, acc_[k].sxx, acc_[k].sxy, acc_[k].syx, acc_[k].syy);
    tsxx_[k] = t.xx, tsyy_[k] = t.yy, tsxy_[k] = t.xy, tszz_[k] = e.szz[k];
    // what a uniform shift of the sides does to sigma_hat: P = G^-1 F (symmetrised;
    // tr P = 2 for a full neighbourhood, so the return keeps the mean stress)
    const Sym2 P = shift_response(inv, acc_[k].fxx, acc_[k].fxy, acc_[k].fyy);
    Pxx = P.xx, Pyy = P.yy, Pxy = P.xy;
    return true;
  }

  // The radial return of element k from its trial (tsxx_ ...; P = G^-1 F, seq0 the
  // trial sigma_eq), the map of its sides, and its stress.
  DEM_VECTOR_CLONES __attribute__((flatten)) void System::return_element(std::size_t k, double Pxx, double Pyy,
                                                       double Pxy, double seq0)
  {
    const MaterialConstants &c = mc_;
    const double tol = prm.plane_stress_tolerance * material.yield_stress;
    const bool plane_stress = prm.plane_state == PlaneState::plane_stress;
    double sxx = tsxx_[k], syy = tsyy_[k], sxy = tsxy_[k], szz = tszz_[k];
    if (material.plasticity && !e.elastic[k])
    {
      double a = 0.0, b = 1.0, ep = e.eps_p[k], padd = 0.0;
      for (unsigned int pass = 0; pass < prm.plane_stress_passes; ++pass)
      {
        // pass 0: the trial sigma_eq, computed with the trial
        const double seq = pass == 0 ? seq0 : von_mises(sxx, syy, sxy, szz);
        const double sy = curve_.stress(ep);
        bool yielded = false;
        if (seq > sy)
        {
          // linear hardening: exact; tables: Newton on sigma_eq - 3G dep = sigma_y(ep + dep)
          double dep = (seq - sy) / (3.0 * c.G + curve_.slope(ep));
          for (int it = 0; it < 20; ++it)
          {
            const double res = seq - 3.0 * c.G * dep - curve_.stress(ep + dep);
            if (std::abs(res) < 1e-12 * sy)
              break;
            dep += res / (3.0 * c.G + curve_.slope(ep + dep));
          }
          const double sy1 = curve_.stress(ep + dep);
          const double M = sy1 / seq;
          const double sm = (sxx + syy + szz) / 3.0;
          e.w_plastic[k] += 0.5 * (sy + sy1) * dep;
          e.eps_zz_p[k] += dep * 1.5 * (szz - sm) / seq;
          ep += dep;
          const double shift = sm * (1.0 - M);
          a = shift + M * a;
          b *= M;
          sxx = shift * Pxx + M * sxx;
          syy = shift * Pyy + M * syy;
          sxy = shift * Pxy + M * sxy;
          szz = sm + M * (szz - sm);
          yielded = true;
        }
        if (!plane_stress || std::abs(szz) <= tol)
          break;
        if (!yielded && pass > 0)
          break;
        // out-of-plane elastic correction: d eps_zz = -sigma_zz / (lambda + 2G)
        const double dez = -szz / (c.lambda + 2.0 * c.G);
        const double add = c.lambda * dez;
        a += add;
        padd += add; // an elastic eps_zz change: the volumetric part P moves with it
        sxx += add * Pxx;
        syy += add * Pyy;
        sxy += add * Pxy;
        szz = 0.0;
      }
      if (plane_stress)
        szz = 0.0;
      e.eps_p[k] = ep;
      map_a_[k] = a;
      map_b_[k] = b;
      mapped_[k] = a != 0.0 || b != 1.0;
      lat_trace_[k] = a * lat_f_[k] + b * lat_tr_[k]; // the map acts on the lattice sides too
      if (a != 0.0 || b != 1.0)
      {
        // dissipation = drop of elastic_energy() under the maps: the element terms
        // here, the pair springs in correction_range
        // the radial return is isochoric: in plane strain it leaves the volumetric
        // part P = lambda tr(eps_e) of the sides alone and scales their spring parts;
        // in plane stress the trial carries the plastic area change into P and the
        // sigma_zz correction takes part of it back, so P is re-anchored at its
        // continuum value (lambda / K) sigma_m
        const double p0 = e.p_side[k], u = e.p_uni[k];
        p_trial_[k] = p0, u_trial_[k] = u; // P and U before the return
        sy_map_[k] = curve_.stress(ep);    // what correct_side computes from e.eps_p
        // elements not measured by the least-squares fit of a full neighbourhood
        // (free faces, corners, debris) re-anchor too in plane strain: their
        // measures are not affine under non-affine plastic flow, and keeping P let
        // it ratchet to -4.9 GPa against sigma_m = -0.65 GPa on debris in the
        // sliding scene
        // Least-squares elements keep P, unless it has come loose from the mean
        // stress by more than half the initial yield stress (2026-12-13): under
        // strongly non-affine flow of a full neighbourhood (welds that do not break,
        // pairs stretched to 2x at W_fract = 4 x 141 MJ/m^3, plane strain) P
        // ratcheted to -21 GPa against sigma_m = -0.5 GPa while the side springs
        // carried the difference, and the elastic energy of that split grew to 64 %
        // of the work (balance error 63 %). No element of the tension, shear and
        // free-face tests reaches the bound (their printouts are unchanged by it)
        // The split closure keeps P and U as the least-squares elements keep P (its
        // sides carry P + U up to the beta weights); a re-anchor moves P, so that U
        // (0 elsewhere) never changes in the return
        const std::uint8_t vm = e.volume_measure[k];
        const double p_anchor = c.lambda / c.K * (sxx + syy + szz) / 3.0;
        const bool reanchor =
            plane_stress ||
            (vm != static_cast<std::uint8_t>(VolumeMeasure::least_squares) &&
             vm != static_cast<std::uint8_t>(VolumeMeasure::split)) ||
            std::abs(p0 + u + padd - p_anchor) > 0.5 * material.yield_stress;
        double p1 = reanchor ? p_anchor - u : p0 + padd, u1 = u;
        if (plane_stress && vm == static_cast<std::uint8_t>(VolumeMeasure::split))
        {
          // the split closure in plane stress: P and U both carry the plastic area
          // change (P through lnJ, U through the pair strains), so both are
          // re-anchored, in the ratio of a uniform elastic dilatation,
          // P : U = k_J : -G (P + U = the anchor); with P alone re-anchored they grew
          // apart and their energies cancelled (negative elastic energy in tension)
          const double kj = split_kj(), den = kj - c.G;
          p1 = std::abs(den) > 1e-12 * kj ? p_anchor * kj / den : 0.0;
          u1 = std::abs(den) > 1e-12 * kj ? -p_anchor * c.G / den : 0.0;
        }
        energy.plastic += e.volume0[k] * element_j(k) *
                          (volumetric_energy_density(k, p0, u, tszz_[k]) -
                           volumetric_energy_density(k, p1, u1, szz));
        // P as the map left it, before the re-anchor: the backward-Euler booking of the
        // pair springs (correction_range) takes the energy of the correction
        // from the map alone
        p_map_[k] = p0 + padd;
        e.p_side[k] = p1;
        e.p_uni[k] = u1;
      }
    }
    e.sxx[k] = sxx, e.syy[k] = syy, e.sxy[k] = sxy, e.szz[k] = szz;
  }

  namespace
  {
    /// Inputs and outputs of element_trials (element arrays from the chunk's first
    /// element; acc the chunk's ElementAccumulators as doubles, stride acc_stride)
    struct ElementTrialArrays
    {
      const double *gxx, *gxy, *gyy, *cgxx, *cgxy, *cgyy, *acc, *szz;
      double *tsxx, *tsyy, *tsxy, *tszz, *pxx, *pyy, *pxy, *seq;
      double *fast;
    };
    /// Offsets in System::ElementAccumulators (checked in return_range)
    constexpr std::size_t acc_stride = 8, acc_fxx = 1, acc_fxy = 2, acc_fyy = 3, acc_sxx = 4,
                          acc_sxy = 5, acc_syx = 6, acc_syy = 7;

    /// The common case of return_range's trial for n elements, vectorized: an isotropic
    /// reference fabric (rotate_reference_fabric leaves it), a fabric with both
    /// eigenvalues above the cut-off (fabric_pseudo_inverse is the inverse) and a
    /// shift gain within the limit. fast[k] says whether element k is such a case;
    /// only then are its outputs those of the scalar form (the same operations in
    /// the same order, so bit for bit). The others take the scalar path.
    DEM_VECTOR_CLONES void element_trials(const ElementTrialArrays &t, std::size_t n)
    {
      const double *__restrict gxx = t.gxx, *__restrict gxy = t.gxy, *__restrict gyy = t.gyy;
      const double *__restrict cgxx = t.cgxx, *__restrict cgxy = t.cgxy, *__restrict cgyy = t.cgyy;
      const double *__restrict acc = t.acc, *__restrict szzi = t.szz;
      double *__restrict tsxx = t.tsxx, *__restrict tsyy = t.tsyy, *__restrict tsxy = t.tsxy,
                         *__restrict tszz = t.tszz;
      double *__restrict pxxo = t.pxx, *__restrict pyyo = t.pyy, *__restrict pxyo = t.pxy,
                         *__restrict seqo = t.seq;
      double *__restrict fast = t.fast;
#pragma GCC ivdep
      for (std::size_t k = 0; k < n; ++k)
      {
        const double ga = gxx[k], gb = gxy[k], gc = gyy[k];
        const bool iso = isotropic_fabric(ga, gb, gc); // rotate_reference_fabric leaves it
        const double fa = ga + cgxx[k], fb = gb + cgxy[k], fc = gc + cgyy[k];
        // fabric_pseudo_inverse, the branch of both eigenvalues above the cut-off
        double l1, l2;
        fabric_eigenvalues(fa, fb, fc, l1, l2);
        const Sym2 inv = fabric_inverse(fa, fb, fc);
        const double *s = acc + acc_stride * k;
        const Sym2 P = shift_response(inv, s[acc_fxx], s[acc_fxy], s[acc_fyy]);
        const double gain = shift_gain(inv, s[acc_fxx], s[acc_fxy], s[acc_fyy]);
        // (a double 0 / 1 from one & of the bools: GCC 12 vectorizes this form, not a
        // byte store nor a product of casts)
        fast[k] = static_cast<double>(iso & (fa + fc > 0.0) & (l2 > fabric_eigenvalue_cutoff) &
                                      !(gain > shift_gain_limit));
        const Sym2 t = recovered_stress(inv, s[acc_sxx], s[acc_sxy], s[acc_syx], s[acc_syy]);
        const double szz = szzi[k];
        tsxx[k] = t.xx, tsyy[k] = t.yy, tsxy[k] = t.xy, tszz[k] = szz;
        pxxo[k] = P.xx, pyyo[k] = P.yy, pxyo[k] = P.xy;
        seqo[k] = von_mises(t.xx, t.yy, t.xy, szz);
      }
    }
  } // namespace

  // Element stress sigma_hat = F^-1 S (exact for uniform tractions with any fabric)
  // and the Wilkins radial return (Eq. 3). The correction of each element is kept
  // as one affine map of its sides, sigma <- a + b sigma, tau <- b tau, which scales
  // the deviator of sigma_hat by M and keeps the mean stress. Plane stress: an
  // elastic out-of-plane correction restores sigma_zz = 0 after each return.
  // In chunks of 256 elements: the trial of the common case vectorized
  // (element_trials), then per element the other cases' trial (return_trial_slow)
  // and the return (return_element).
  void System::return_range(std::size_t first, std::size_t last)
  {
    static_assert(sizeof(ElementAccumulators) == acc_stride * sizeof(double) &&
                      offsetof(ElementAccumulators, fxx) == acc_fxx * sizeof(double) &&
                      offsetof(ElementAccumulators, fxy) == acc_fxy * sizeof(double) &&
                      offsetof(ElementAccumulators, fyy) == acc_fyy * sizeof(double) &&
                      offsetof(ElementAccumulators, sxx) == acc_sxx * sizeof(double) &&
                      offsetof(ElementAccumulators, sxy) == acc_sxy * sizeof(double) &&
                      offsetof(ElementAccumulators, syx) == acc_syx * sizeof(double) &&
                      offsetof(ElementAccumulators, syy) == acc_syy * sizeof(double),
                  "element_trials reads ElementAccumulators as doubles");
    std::copy_n(lat_tr_.begin() + first, last - first, lat_trace_.begin() + first);
    // an element whose map is the identity keeps its P and U, and its map_a_, map_b_,
    // p_trial_, u_trial_, p_map_ and sy_map_ are not set this step: they are read only
    // where mapped_ says they were, or under a zero mask that discards them (map_sides;
    // until 2026-12-13 five passes over the elements set them for all)
    // (mapped_ sized by compute_forces: a restored checkpoint does not archive it)
    std::fill(mapped_.begin() + first, mapped_.begin() + last, 0);
    constexpr std::size_t chunk = 256;
    double pxx[chunk], pyy[chunk], pxy[chunk], seq[chunk], fast[chunk];
    for (std::size_t k0 = first; k0 < last; k0 += chunk)
    {
      const std::size_t m = std::min(chunk, last - k0);
      const ElementTrialArrays t{gxx_.data() + k0,
                                 gxy_.data() + k0,
                                 gyy_.data() + k0,
                                 cgxx_.data() + k0,
                                 cgxy_.data() + k0,
                                 cgyy_.data() + k0,
                                 &acc_[k0].a,
                                 e.szz.data() + k0,
                                 tsxx_.data() + k0,
                                 tsyy_.data() + k0,
                                 tsxy_.data() + k0,
                                 tszz_.data() + k0,
                                 pxx,
                                 pyy,
                                 pxy,
                                 seq,
                                 fast};
      element_trials(t, m);
      for (std::size_t o = 0; o < m; ++o)
      {
        const std::size_t k = k0 + o;
        if (fast[o] != 0.0)
          return_element(k, pxx[o], pyy[o], pxy[o], seq[o]);
        else
        {
          double Pxx, Pyy, Pxy;
          if (return_trial_slow(k, Pxx, Pyy, Pxy))
            return_element(k, Pxx, Pyy, Pxy, von_mises(tsxx_[k], tsyy_[k], tsxy_[k], tszz_[k]));
        }
      }
    }
    const bool plane_stress = prm.plane_state == PlaneState::plane_stress;
    if (prm.face_area == FaceArea::current)
      for (std::size_t k = first; k < last; ++k)
      {
        // J R of the element for the face areas S = S0 J R / q; in plane stress J
        // includes the thickness change (plastic + elastic eps_zz)
        double lnv = e.ln_j[k];
        if (plane_stress)
          lnv += e.eps_zz_p[k] - mc_.nu / mc_.E * (e.sxx[k] + e.syy[k]);
        // J held in [0.5, 2]: the pair-based measure of an element with one or two
        // links integrates that pair's plastic compression as volume, and on debris in
        // the sliding scene the face areas S0 J R / q then grew without bound (an
        // element reached 2.7e6 m/s); no element of a test comes near the bounds
        jr_[k] = std::exp(std::clamp(lnv, -0.6931471805599453, 0.6931471805599453)) * e.radius[k];
      }
  }

  // Applies element el's return map to one of its sides (sigma, tau) and returns
  // the side's plastic work increment (DESIGN.md 3.6): the local tensor at the face
  // is (sigma_nn, sigma_nt, sigma_tt = t.sigma_hat.t, sigma_zz), trial and corrected.
  double System::correct_side(int el, double nx, double ny, double &sig, double &tau,
                              bool shift) const
  {
    if (!mapped_[el])
      return 0.0; // the identity (map_a_, map_b_ not set this step)
    const double a = shift ? map_a_[el] : 0.0, b = map_b_[el];
    if (a == 0.0 && b == 1.0)
      return 0.0;
    // (map_side is the same arithmetic in the form map_sides vectorizes; the two are
    // kept apart so that CorrectionPass.* compares two codings of it)
    const double ttt = tsxx_[el] * ny * ny - 2.0 * tsxy_[el] * nx * ny + tsyy_[el] * nx * nx;
    const double tc = e.sxx[el] * ny * ny - 2.0 * e.sxy[el] * nx * ny + e.syy[el] * nx * nx;
    const double s1 = a + b * sig, t1 = b * tau;
    const double dep =
        (von_mises(sig, ttt, tau, tszz_[el]) - von_mises(s1, tc, t1, e.szz[el])) / (3.0 * mc_.G);
    sig = s1, tau = t1;
    return curve_.stress(e.eps_p[el]) * std::max(dep, 0.0);
  }

  void System::scalar_side_map(std::size_t k, double &sa, double &sb, double &ta, double &tb,
                               double &dwa, double &dwb, double &plc) const
  {
    const int a = p.i[k], b = p.j[k];
    const double nx = p.nx[k], ny = p.ny[k];
    sa = p.s_ij[k], sb = p.s_ji[k], ta = p.t_ij[k], tb = p.t_ji[k];
    const double pta = mapped_[a] ? p_trial_[a] : e.p_side[a];
    const double ptb = mapped_[b] ? p_trial_[b] : e.p_side[b];
    const double uta = mapped_[a] ? u_trial_[a] : e.p_uni[a];
    const double utb = mapped_[b] ? u_trial_[b] : e.p_uni[b];
    const double pma = mapped_[a] ? p_map_[a] : e.p_side[a];
    const double pmb = mapped_[b] ? p_map_[b] : e.p_side[b];
    const double spring0 = pair_spring_energy(k, sa, sb, ta, tb, pta, ptb, uta, utb);
    const double sa0 = sa, sb0 = sb, ta0 = ta, tb0 = tb;
    dwa = correct_side(a, nx, ny, sa, ta);
    dwb = correct_side(b, nx, ny, sb, tb);
    const double aa = e.volume0[a] * pw_a_[k], ab = e.volume0[b] * pw_b_[k];
    const double ds = sa - sb, dt = ta - tb;
    plc = pair_j(k) *
          (spring0 -
           pair_spring_energy(k, sa, sb, ta, tb, e.p_side[a], e.p_side[b], e.p_uni[a], e.p_uni[b]) -
           pair_spring_energy(k, sa0 - sa, sb0 - sb, ta0 - ta, tb0 - tb, pta - pma, ptb - pmb, 0.0,
                              0.0) +
           aa * ab / (aa + ab) * (ds * ds + dt * dt) / (4.0 * mc_.G));
  }

  // Force sigma n + tau t (areas included) on j and its opposite on i, torques with
  // the arms, and pair damping (tangential only if asked: contacts damp their normal
  // motion only, interaction.cc).
  void System::apply_pair_force(std::size_t k, double sig, double tau, bool tangential_damping)
  {
    const int a = p.i[k], b = p.j[k];
    double fx, fy, tq, work;
    if (prm.damping_ratio > 0.0)
    {
      pair_force_terms<true>(p.nx[k], p.ny[k], sig, tau, prm.damping_ratio * pc_[k],
                             e.vx[b] - e.vx[a], e.vy[b] - e.vy[a],
                             p.q_ij[k] * e.omega[a] + p.q_ji[k] * e.omega[b], tangential_damping,
                             dt_, fx, fy, tq, work);
      energy.damping += work;
    }
    else
      pair_force_terms<false>(p.nx[k], p.ny[k], sig, tau, 0.0, 0.0, 0.0, 0.0, false, dt_, fx, fy,
                              tq, work);
    e.fx[a] += fx, e.fy[a] += fy, e.fx[b] -= fx, e.fy[b] -= fy;
    e.torque[a] += p.q_ij[k] * tq;
    e.torque[b] += p.q_ji[k] * tq;
  }

  double System::side_equivalent_stress(std::size_t k, int side) const
  {
    const int el = side == 0 ? p.i[k] : p.j[k];
    const double nx = p.nx[k], ny = p.ny[k];
    const double tt = e.sxx[el] * ny * ny - 2.0 * e.sxy[el] * nx * ny + e.syy[el] * nx * nx;
    return side == 0 ? von_mises(p.s_ij[k], tt, p.t_ij[k], e.szz[el])
                     : von_mises(p.s_ji[k], tt, p.t_ji[k], e.szz[el]);
  }

  namespace
  {
    /// Inputs and outputs of pair_forces: per-pair arrays from the chunk's first pair
    /// (jr, vx, vy, omega by element)
    struct PairForceArrays
    {
      const std::int32_t *i, *j;
      const double *nx, *ny, *s_ij, *s_ji, *t_ij, *t_ji, *area0, *weight, *q_ij, *q_ji, *pc;
      const double *jr, *vx, *vy, *omega;
      double *fx, *fy, *tq_a, *tq_b, *damping_work;
    };

    /// The arithmetic of apply_pair_force for a linked pair (the mean of both sides
    /// times face_area(k, weight), pair damping with its tangential part) for np
    /// pairs of any stage (correction_range uses the linked ones): no scatter and
    /// no branch, so that the compiler vectorizes it; the same operations in the same
    /// order as the scalar form, so the results are bit for bit those of one loop.
    template <bool current_areas, bool damping>
    DEM_VECTOR_CLONES void pair_forces(const PairForceArrays &a, std::size_t np, double ratio,
                                       double dt)
    {
      const std::int32_t *__restrict pi = a.i, *__restrict pj = a.j;
      const double *__restrict nxa = a.nx, *__restrict nya = a.ny;
      const double *__restrict sij = a.s_ij, *__restrict sji = a.s_ji;
      const double *__restrict tij = a.t_ij, *__restrict tji = a.t_ji;
      const double *__restrict area0 = a.area0, *__restrict weight = a.weight;
      const double *__restrict qij = a.q_ij, *__restrict qji = a.q_ji, *__restrict pc = a.pc;
      const double *__restrict jr = a.jr, *__restrict vx = a.vx, *__restrict vy = a.vy,
                               *__restrict om = a.omega;
      double *__restrict fxo = a.fx, *__restrict fyo = a.fy, *__restrict tqa = a.tq_a,
                         *__restrict tqb = a.tq_b, *__restrict dwo = a.damping_work;
#pragma GCC ivdep
      for (std::size_t k = 0; k < np; ++k)
      {
        const int ea = pi[k], eb = pj[k];
        double area = area0[k] * weight[k];
        if constexpr (current_areas)
          area *= face_area_factor(jr[ea], qij[k], jr[eb], qji[k]);
        const double sig = 0.5 * (sij[k] + sji[k]) * area, tau = 0.5 * (tij[k] + tji[k]) * area;
        double fx, fy, tq, work = 0.0;
        if constexpr (damping)
          pair_force_terms<true>(nxa[k], nya[k], sig, tau, ratio * pc[k], vx[eb] - vx[ea],
                                 vy[eb] - vy[ea], qij[k] * om[ea] + qji[k] * om[eb], true, dt, fx,
                                 fy, tq, work);
        else
          pair_force_terms<false>(nxa[k], nya[k], sig, tau, 0.0, 0.0, 0.0, 0.0, false, dt, fx, fy,
                                  tq, work);
        dwo[k] = work;
        fxo[k] = fx, fyo[k] = fy;
        tqa[k] = qij[k] * tq, tqb[k] = qji[k] * tq;
      }
    }

    /// Inputs and outputs of map_sides: a list of n linked pairs (k, offsets into the
    /// pair arrays; ea, eb their ends; ma, mb masks of pick, all ones where that end's
    /// map is not the identity), the pair arrays, the element arrays, and the results
    /// by list position
    struct MapSideArrays
    {
      const std::int32_t *k, *ea, *eb;
      const std::uint64_t *ma, *mb; // masks of pick
      const double *nx, *ny, *s_ij, *s_ji, *t_ij, *t_ji, *q_ij, *q_ji, *beta_a, *beta_b, *pw_a,
          *pw_b;
      const double *map_a, *map_b, *tsxx, *tsxy, *tsyy, *tszz, *sxx, *sxy, *syy, *szz, *sy_map;
      const double *p_trial, *u_trial, *p_map, *p_side, *p_uni, *volume0, *jr, *radius;
      double *sa, *sb, *ta, *tb, *dwa, *dwb, *plc;
    };

    /// Step 1 of correction_range on the listed pairs (at least one end mapped):
    /// the sides under the ends' maps, the plastic work of each side, and the energy
    /// the maps dissipate in the pair's springs (plc), with no scatter and no branch,
    /// so that it vectorizes (2026-12-21; until then a scalar loop over the pairs with
    /// correct_side and pair_spring_energy inlined). The same operations in the same
    /// order as that loop, so bit for bit: an end whose map is the identity computes
    /// its correction too, and keeps its sides and a zero work (correct_side's early
    /// return), by a select.
    template <bool current_areas>
    DEM_VECTOR_CLONES void map_sides(const MapSideArrays &a, std::size_t n, double G)
    {
      const std::int32_t *__restrict kl = a.k, *__restrict eal = a.ea, *__restrict ebl = a.eb;
#pragma GCC ivdep
      for (std::size_t o = 0; o < n; ++o)
      {
        const std::size_t k = static_cast<std::size_t>(kl[o]);
        const std::size_t ea = static_cast<std::size_t>(eal[o]), eb = static_cast<std::size_t>(ebl[o]);
        const std::uint64_t ma = a.ma[o], mb = a.mb[o];
        const double nx = a.nx[k], ny = a.ny[k];
        const double qa = a.q_ij[k], qb = a.q_ji[k], ba = a.beta_a[k], bb = a.beta_b[k];
        const double va = a.volume0[ea], vb = a.volume0[eb], pwa = a.pw_a[k], pwb = a.pw_b[k];
        double sa = a.s_ij[k], sb = a.s_ji[k], ta = a.t_ij[k], tb = a.t_ji[k];
        // P and U before the return and P after the map: an end whose map is the
        // identity kept its own
        const double psa = a.p_side[ea], psb = a.p_side[eb], pua = a.p_uni[ea], pub = a.p_uni[eb];
        const double ptrial_a = a.p_trial[ea], ptrial_b = a.p_trial[eb];
        const double utrial_a = a.u_trial[ea], utrial_b = a.u_trial[eb];
        const double pmap_a = a.p_map[ea], pmap_b = a.p_map[eb];
        const double pta = pick(ma, ptrial_a, psa), ptb = pick(mb, ptrial_b, psb);
        const double uta = pick(ma, utrial_a, pua), utb = pick(mb, utrial_b, pub);
        const double pma = pick(ma, pmap_a, psa), pmb = pick(mb, pmap_b, psb);
        const double spring0 =
            spring_energy(qa, qb, ba, bb, va, vb, pwa, pwb, G, sa, sb, ta, tb, pta, ptb, uta, utb);
        const double sa0 = sa, sb0 = sb, ta0 = ta, tb0 = tb;
        double dwa, dwb;
        map_side(ma, a.map_a[ea], a.map_b[ea], nx, ny, a.tsxx[ea], a.tsxy[ea], a.tsyy[ea],
                 a.tszz[ea], a.sxx[ea], a.sxy[ea], a.syy[ea], a.szz[ea], a.sy_map[ea], G, sa, ta,
                 dwa);
        map_side(mb, a.map_a[eb], a.map_b[eb], nx, ny, a.tsxx[eb], a.tsxy[eb], a.tsyy[eb],
                 a.tszz[eb], a.sxx[eb], a.sxy[eb], a.syy[eb], a.szz[eb], a.sy_map[eb], G, sb, tb,
                 dwb);
        // dissipation: the springs' share of the energy the returns release, and the
        // energy the next split will remove by equalising the two sides (Newton's
        // third law for the new totals: springs in series brought to one stress at
        // fixed elongation lose (A_a A_b / (A_a + A_b)) (mismatch)^2 / 4G, A = V0 w)
        // Backward-Euler dissipation sigma_n+1 : d eps_p = drop - energy of the
        // correction itself: the drop alone counts the trial overshoot (first order in
        // the step: 60 m/s impact at dt = 0.2 d/c_p, plane strain, energy error 5.2 %
        // -> 0.27 %; plane stress 7.9 % -> 2.4 %). The element terms keep the drop
        // (subtracting their correction's energy too gave 0.41 % and 3.6 %).
        // Plane stress too since 2026-12-13: it was plane strain only, because in the
        // quasi-static weld shear (Bonds.WeldingAbove*, plane stress) it took the
        // balance from 0.11 % to 1.55 %; but that 0.11 % was the trial overshoot
        // cancelling the unbooked J - 1 work of the face areas. With the energies
        // booked at the forces' J (pair_j) the weld shear is at 0.94 % without this
        // term and -0.59 % with it, and the quick sliding scene (pure DEM, 10 um)
        // at 2.28 % without and 0.30 % with it (5.24 % before either change).
        // The correction's own energy is the map's change of the sides and of P
        // (p_map_), not the re-anchor of P and U. A re-anchor is a re-measure of
        // the volumetric part, not the trial's overshoot; taken as a correction it
        // dropped 7.6e-12 J in one step of the plane-stress weld shear, where an
        // element that had been elastic since the slide yielded again with P + U
        // 220 MPa off its anchor (2026-12-13: -1.15 % -> +0.05 % of the work; the
        // collision 1.3 % -> 0.57 %).
        // (all per reference volume, times the J of the pair's forces; added to
        // energy.plastic in step 3, in pair order)
        const double aa = va * pwa, ab = vb * pwb;
        const double ds = sa - sb, dt = ta - tb;
        double pj = 1.0; // System::pair_j
        if constexpr (current_areas)
          pj = (a.jr[ea] * qb + a.jr[eb] * qa) / (a.radius[ea] * qb + a.radius[eb] * qa);
        a.plc[o] =
            pj * (spring0 -
                  spring_energy(qa, qb, ba, bb, va, vb, pwa, pwb, G, sa, sb, ta, tb, psa, psb, pua,
                                pub) -
                  spring_energy(qa, qb, ba, bb, va, vb, pwa, pwb, G, sa0 - sa, sb0 - sb, ta0 - ta,
                                tb0 - tb, pta - pma, ptb - pmb, 0.0, 0.0) +
                  aa * ab / (aa + ab) * (ds * ds + dt * dt) / (4.0 * G));
        a.sa[o] = sa, a.sb[o] = sb, a.ta[o] = ta, a.tb[o] = tb;
        a.dwa[o] = dwa, a.dwb[o] = dwb;
      }
    }
  } // namespace

  // Per chunk of pairs: (1) the return maps on the sides of the mapped linked pairs,
  // vectorized over a list of them (map_sides), (2) the forces of all pairs of the
  // chunk, vectorized (pair_forces; only the linked ones are used), (3) in pair order,
  // as one loop did: the forces and the energies of the linked pairs, and the other
  // pairs (contacts, welding and breaking pairs, interaction.cc), so every sum is
  // added in the order it was before.
  // (flatten: the helpers of the scalar parts inlined; callgrind bench_dem_lattice 96
  // 20, when step 1 was scalar: -4 % instructions, bit for bit)
  __attribute__((flatten)) void System::correction_range(std::size_t first, std::size_t last)
  {
    const InteractionParameters &ip = prm.interaction;
    const bool areas = current_areas(), damping = prm.damping_ratio > 0.0;
    // on the stack: 256 B of flags, 3 kB of the mapped pairs' offsets and ends, and 15 x
    // 2 kB of forces, energies, masks and the mapped pairs' sides and works (33 kB, in
    // the 48 kB L1 of this machine)
    constexpr std::size_t chunk = 256;
    std::uint8_t kind[chunk]; // 0 other, 1 linked, 2 linked and mapped, 3 ... and breaking
    double fxc[chunk], fyc[chunk], tqac[chunk], tqbc[chunk], dwc[chunk], plc[chunk];
    std::int32_t mk[chunk], mea[chunk], meb[chunk]; // the mapped pairs: offset, ends
    std::uint64_t mma[chunk], mmb[chunk];
    double msa[chunk], msb[chunk], mta[chunk], mtb[chunk];
    double mwa[chunk], mwb[chunk], mplc[chunk];
    const double G = mc_.G;
    for (std::size_t k0 = first; k0 < last; k0 += chunk)
    {
      const std::size_t m = std::min(chunk, last - k0);
      // 1. the mapped linked pairs' sides: listed, mapped (map_sides), written back
      std::size_t nm = 0;
      for (std::size_t o = 0; o < m; ++o)
      {
        const std::size_t k = k0 + o;
        if (p.stage[k] != static_cast<std::uint8_t>(PairStage::linked))
        {
          kind[o] = 0;
          continue;
        }
        const int a = p.i[k], b = p.j[k];
        // most pairs in most steps have the identity map at both ends: their sides stay
        // as they are, with no plastic work (correct_side would add +0 to the
        // non-negative w), and only the force is left
        kind[o] = 1;
        if (!(mapped_[a] | mapped_[b]))
          continue;
        mk[nm] = static_cast<std::int32_t>(o), mea[nm] = a, meb[nm] = b;
        mma[nm] = mask_of(mapped_[a]), mmb[nm] = mask_of(mapped_[b]);
        ++nm;
      }
      if (nm > 0 && !scalar_side_maps)
      {
        const MapSideArrays ms{mk, mea, meb, mma, mmb,
                               p.nx.data() + k0, p.ny.data() + k0, p.s_ij.data() + k0,
                               p.s_ji.data() + k0, p.t_ij.data() + k0, p.t_ji.data() + k0,
                               p.q_ij.data() + k0, p.q_ji.data() + k0, beta_a_.data() + k0,
                               beta_b_.data() + k0, pw_a_.data() + k0, pw_b_.data() + k0,
                               map_a_.data(), map_b_.data(), tsxx_.data(), tsxy_.data(),
                               tsyy_.data(), tszz_.data(), e.sxx.data(), e.sxy.data(),
                               e.syy.data(), e.szz.data(), sy_map_.data(), p_trial_.data(),
                               u_trial_.data(), p_map_.data(), e.p_side.data(), e.p_uni.data(),
                               e.volume0.data(), jr_.data(), e.radius.data(),
                               msa, msb, mta, mtb, mwa, mwb, mplc};
        areas ? map_sides<true>(ms, nm, G) : map_sides<false>(ms, nm, G);
      }
      for (std::size_t q = 0; q < nm; ++q)
      {
        const std::size_t o = static_cast<std::size_t>(mk[q]), k = k0 + o;
        if (scalar_side_maps)
          scalar_side_map(k, msa[q], msb[q], mta[q], mtb[q], mwa[q], mwb[q], mplc[q]);
        p.w_ij[k] += mwa[q];
        p.w_ji[k] += mwb[q];
        plc[o] = mplc[q];
        p.s_ij[k] = msa[q], p.s_ji[k] = msb[q], p.t_ij[k] = mta[q], p.t_ji[k] = mtb[q];
        const int a = mea[q], b = meb[q];
        // Eq. 6: breaking begins (apply_bond_events)
        kind[o] = ip.fracture && std::max(p.w_ij[k], p.w_ji[k]) >= ip.w_fract &&
                          !(e.no_fracture[a] | e.no_fracture[b])
                      ? 3
                      : 2;
      }
      // 2. the forces of the chunk's pairs
      const PairForceArrays f{p.i.data() + k0,
                              p.j.data() + k0,
                              p.nx.data() + k0,
                              p.ny.data() + k0,
                              p.s_ij.data() + k0,
                              p.s_ji.data() + k0,
                              p.t_ij.data() + k0,
                              p.t_ji.data() + k0,
                              p.area0.data() + k0,
                              p.weight.data() + k0,
                              p.q_ij.data() + k0,
                              p.q_ji.data() + k0,
                              pc_.data() + k0,
                              jr_.data(),
                              e.vx.data(),
                              e.vy.data(),
                              e.omega.data(),
                              fxc,
                              fyc,
                              tqac,
                              tqbc,
                              dwc};
      const double ratio = prm.damping_ratio;
      if (areas)
        damping ? pair_forces<true, true>(f, m, ratio, dt_)
                : pair_forces<true, false>(f, m, ratio, dt_);
      else
        damping ? pair_forces<false, true>(f, m, ratio, dt_)
                : pair_forces<false, false>(f, m, ratio, dt_);
      // 3. in pair order: the sums
      for (std::size_t o = 0; o < m; ++o)
      {
        const std::size_t k = k0 + o;
        if (kind[o] == 0)
        {
          interaction_pair(k);
          continue;
        }
        if (kind[o] >= 2)
        {
          // (after the returns' terms: deferred where the returns run interleaved)
          if (defer_plastic_)
            deferred_plastic_.push_back(plc[o]);
          else
            energy.plastic += plc[o];
          if (kind[o] == 3)
            onset_events_.push_back(k);
        }
        const int a = p.i[k], b = p.j[k];
        if (damping)
          energy.damping += dwc[o];
        e.fx[a] += fxc[o], e.fy[a] += fyc[o], e.fx[b] -= fxc[o], e.fy[b] -= fyc[o];
        e.torque[a] += tqac[o];
        e.torque[b] += tqbc[o];
      }
    }
  }

  void System::mixed_pair_forces()
  {
    // Handshake weights (coupling/handshake.h): the element's volumetric part P
    // is energy of the element, booked at the element's weight (elastic_energy),
    // so the force it puts on each of its pairs must carry the element's weight,
    // not the pair's (which the loop above applied to the whole side stress). On
    // the band's pairs whose weight differs from an end's, the difference goes
    // here, along the pair (no torque, no damping). Without it the weighted DEM is
    // not conservative: an element's P measured from pads it cannot push (pair
    // weight 0) grew without a force against it, and in the coupled vibration the
    // band's FE-end row (element weight 0.016, pairs to the row above at 0.125)
    // carried a mode that grew x10 per 2000 steps (Handshake.* tests; docs/coupling.md).
    for (std::size_t k : mixed_pairs_)
    {
      if (p.stage[k] != static_cast<std::uint8_t>(PairStage::linked))
        continue; // contacts carry no P; the band is elastic and has no welds
      const int a = p.i[k], b = p.j[k];
      const double qa = p.q_ij[k], qb = p.q_ji[k], wk = p.weight[k];
      const double area = face_area(k, 1.0);
      // the arm-weighted mean of both ends' beta P + U (pair_pbar), each end
      // at its own weight minus the pair's
      const double wa = e.vol_weight[a] - wk, wb = e.vol_weight[b] - wk;
      const double sig = (qa * beta_a_[k] * wa * e.p_side[a] + qb * beta_b_[k] * wb * e.p_side[b] +
                          (qa * wa * e.p_uni[a] + qb * wb * e.p_uni[b])) /
                         (qa + qb) * area;
      const double fx = sig * p.nx[k], fy = sig * p.ny[k];
      e.fx[a] += fx, e.fy[a] += fy, e.fx[b] -= fx, e.fy[b] -= fy;
    }
  }

  // The passes of a force computation: in sequence, or, on a lattice with no pair
  // outside it (no contact, welding or breaking pair), interleaved in pieces by
  // schedule_ (pass_schedule.h) so that a few rows' data stay in cache from one pass
  // to the next: the same bits (Pipeline.* tests). What makes it so:
  //  - each pass reads, of other items than its own, only what the passes before it
  //    wrote: a pair its two elements, an element its pairs, and in the closure
  //    (stored_pair_energy, pair_j) the P, U and J R of its neighbours and their
  //    pairs' weights and arms, which the closure itself writes in element order and
  //    later passes only once the element's closure is done (a neighbour's return
  //    waits for the split of their pair, and so do the split and the correction);
  //  - the fills a pass made at its start over all elements are made per element
  //    where nothing reads them any more or yet: reset_range for the pair sums and
  //    the forces, the closure for the S tensors the split sums anew;
  //  - the one sum two passes share, energy.plastic (the returns', then the
  //    correction's), gets the correction's terms after the last return: they wait
  //    in deferred_plastic_ (a sum of another order would change the last bits);
  //  - contact_pass, which sits between the traces and the returns, has nothing to
  //    do without contact pairs; the handshake's mixed pairs follow the last pass.
  void System::compute_forces()
  {
    const std::size_t n = e.size(), np = p.size();
    const bool plane_strain = prm.plane_state == PlaneState::plane_strain;
    if (plane_strain && r_edge_.size() != n)
      r_edge_.assign(n, 0.0);
    if (mapped_.size() != n)
      mapped_.assign(n, 0);
    if (n_contact_pairs_ == 0 && !sequential_passes)
    {
      static constexpr PassKind kinds[] = {PassKind::elements, PassKind::pairs,
                                           PassKind::elements, PassKind::pairs,
                                           PassKind::elements, PassKind::pairs};
      if (!schedule_.built_for(n, np))
      {
        schedule_.build(n, np, p.i.data(), p.j.data());
        // a dry run (the schedule depends on the pairs alone): how far apart in the
        // pairs the passes run, so the size of the ring of scratch by pair
        schedule_.run(kinds, std::size(kinds), [](std::size_t, std::size_t, std::size_t) {});
        pipeline_ring_ = PassSchedule::pair_chunk;
        while (pipeline_ring_ < 2 * schedule_.pair_span() + PassSchedule::pair_chunk)
          pipeline_ring_ *= 2;
      }
      pair_ring_ = pipeline_ring_ - 1;
      deferred_plastic_.clear();
      defer_plastic_ = true;
      ++interleaved_force_computations;
      static constexpr void (System::*passes[])(std::size_t, std::size_t) = {
          &System::reset_range,  &System::kinematics_range,      &System::closure_range,
          &System::split_range, &System::traces_return_range, &System::correction_range};
      schedule_.run(kinds, std::size(kinds), [this](std::size_t pass, std::size_t begin, std::size_t end)
                    { (this->*passes[pass])(begin, end); });
      defer_plastic_ = false;
      for (double w : deferred_plastic_)
        energy.plastic += w;
    }
    else
    {
      pair_ring_ = ~std::size_t(0);
      defer_plastic_ = false; // (also if an interleaved run was left by an exception)
      reset_range(0, n);
      kinematics_range(0, np);
      closure_range(0, n);
      split_range(0, np);
      if (plane_strain)
        traces_range(0, n);
      contact_pass();
      return_range(0, n);
      correction_range(0, np);
    }
    mixed_pair_forces();
    if (!link_events_.empty() || !onset_events_.empty())
      apply_bond_events();
    for (auto &g : groups)
    {
      g.reaction_x = g.reaction_y = 0.0;
      for (std::size_t k : g.members)
        g.reaction_x += e.fx[k], g.reaction_y += e.fy[k];
      if (g.kind == GroupKind::force)
      {
        const double r = g.ramp(time);
        for (std::size_t k : g.members)
          e.fx[k] += r * g.fx, e.fy[k] += r * g.fy;
      }
    }
    if (prm.mass_damping > 0.0)
    {
      // after the reactions (they stay the lattice's forces); v is the drift's
      // velocity v_{n+1/2}, the work booked as alpha m v^2 dt
      const double a = prm.mass_damping;
      for (std::size_t k = 0; k < e.n_local; ++k)
      {
        const double m = e.mass[k], in = e.inertia[k];
        e.fx[k] -= a * m * e.vx[k], e.fy[k] -= a * m * e.vy[k], e.torque[k] -= a * in * e.omega[k];
        energy.damping +=
            a * (m * (e.vx[k] * e.vx[k] + e.vy[k] * e.vy[k]) + in * e.omega[k] * e.omega[k]) * dt_;
      }
    }
  }

  // ---------------------------------------------------------------- integrator

  DEM_VECTOR_CLONES void System::half_kick(double h)
  {
    for (std::size_t k = 0; k < e.n_local; ++k)
    {
      e.vx[k] += h * e.fx[k] * e.inv_mass[k];
      e.vy[k] += h * e.fy[k] * e.inv_mass[k];
      e.omega[k] += h * e.torque[k] * e.inv_inertia[k];
    }
    for (auto &g : groups)
      if (g.kind == GroupKind::platen)
      {
        const double total = g.reaction_y + g.ramp(time) * g.fy_total;
        g.platen_vy += h * total / g.platen_mass;
      }
  }

  void System::apply_boundary_velocities(double t)
  {
    for (auto &g : groups)
    {
      if (g.kind == GroupKind::force)
      {
        if (g.hold_x)
          for (std::size_t k : g.members)
            e.vx[k] = 0.0;
        continue;
      }
      const double r = g.ramp(t);
      if (g.kind == GroupKind::kinematic && !g.member_vx.empty())
      {
        for (std::size_t m = 0; m < g.members.size(); ++m)
        {
          const std::size_t k = g.members[m];
          e.vx[k] = g.member_vx[m], e.vy[k] = g.member_vy[m];
          e.omega[k] = g.member_omega.empty() ? 0.0 : g.member_omega[m];
        }
        continue;
      }
      for (std::size_t k : g.members)
      {
        if (g.kind == GroupKind::platen)
        {
          e.vx[k] = 0.0;
          e.vy[k] = g.platen_vy;
          e.omega[k] = 0.0;
          continue;
        }
        if (g.fix_x)
          e.vx[k] = r * g.vx;
        if (g.fix_y)
          e.vy[k] = r * g.vy;
        if (g.fix_rotation)
          e.omega[k] = 0.0;
      }
    }
  }

  DEM_VECTOR_CLONES void System::drift()
  {
    const double h = dt_;
    double v2 = 0.0;
    for (std::size_t k = 0; k < e.n_local; ++k)
    {
      v2 = std::max(v2, e.vx[k] * e.vx[k] + e.vy[k] * e.vy[k]);
      e.dx[k] = h * e.vx[k];
      e.dy[k] = h * e.vy[k];
      e.dtheta[k] = h * e.omega[k];
      e.x[k] += e.dx[k];
      e.y[k] += e.dy[k];
      e.theta[k] += e.dtheta[k];
      box.wrap(e.x[k], e.y[k]);
    }
    // an upper bound of every element's displacement since the contact search last
    // looked: the search checks the elements only when it may exceed half the skin
    disp_bound_ += h * std::sqrt(v2);
  }

  void System::step()
  {
    const double h = dt_;
    // kinetic energy of constrained dofs (their change is work of the boundary)
    auto constrained_ke = [this]()
    {
      double ke = 0.0;
      for (const auto &g : groups)
        if (g.kind != GroupKind::force)
          for (std::size_t k : g.members)
          {
            const bool fx = g.kind == GroupKind::platen || g.fix_x;
            const bool fy = g.kind != GroupKind::platen && g.fix_y; // platen y: dynamic, in the KE
            const bool fr = g.kind == GroupKind::platen || g.fix_rotation;
            ke += 0.5 * e.mass[k] *
                      ((fx ? e.vx[k] * e.vx[k] : 0.0) + (fy ? e.vy[k] * e.vy[k] : 0.0)) +
                  (fr ? 0.5 * e.inertia[k] * e.omega[k] * e.omega[k] : 0.0);
          }
      return ke;
    };
    // work of boundary groups over the drift, half with old forces, half with new
    auto boundary_work = [this]()
    {
      double w = 0.0;
      for (const auto &g : groups)
        for (std::size_t k : g.members)
        {
          if (g.kind == GroupKind::force)
          {
            const double r = g.ramp(time);
            w += 0.5 * r * (g.fx * e.dx[k] + g.fy * e.dy[k]);
            continue;
          }
          const bool fx = g.kind == GroupKind::platen || g.fix_x;
          const bool fy = g.kind != GroupKind::platen && g.fix_y; // platen y: dynamic, in the KE
          if (fx)
            w -= 0.5 * e.fx[k] * e.dx[k];
          if (fy)
            w -= 0.5 * e.fy[k] * e.dy[k];
        }
      return w;
    };
    const double ke0 = constrained_ke();
    half_kick(0.5 * h);
    apply_boundary_velocities(time + 0.5 * h);
    drift();
    if (prm.interaction.contacts)
      sync_contacts(false);
    // platen: external force does work on the platen's y motion
    for (auto &g : groups)
      if (g.kind == GroupKind::platen)
        for (std::size_t k : g.members)
          energy.external +=
              0.5 * g.ramp(time) * g.fy_total / static_cast<double>(g.members.size()) * e.dy[k];
    energy.external += boundary_work();
    time += h;
    compute_forces();
    energy.external += boundary_work();
    for (auto &g : groups)
      if (g.kind == GroupKind::platen)
        for (std::size_t k : g.members)
          energy.external +=
              0.5 * g.ramp(time) * g.fy_total / static_cast<double>(g.members.size()) * e.dy[k];
    half_kick(0.5 * h);
    apply_boundary_velocities(time);
    energy.external += constrained_ke() - ke0;
    ++step_count;
  }

  // ---------------------------------------------------------------- energies

  double System::kinetic_energy() const
  {
    double ke = 0.0;
    for (std::size_t k = 0; k < e.n_local; ++k)
      ke += 0.5 * e.mass[k] * (e.vx[k] * e.vx[k] + e.vy[k] * e.vy[k]) +
            0.5 * e.inertia[k] * e.omega[k] * e.omega[k];
    return ke;
  }

  // Elastic energy as a state function of the side values: the side springs carry
  // ((sigma_ij - P)^2 + tau_ij^2) / 4G per unit of weighted volume, the element its
  // out-of-plane and volumetric parts, P = (lambda/K) sigma_m; exact for uniform
  // states (3-D complementary energy s:s/4G + sigma_m^2/2K).
  // The exact potential of the pair-based closure, used for every element: a
  // pair's springs are measured from the volumetric part its sides carry after
  // Newton's third law, the arm-weighted mean of both ends' beta P; each element
  // holds (3 - D (f + c)) P^2 / 4GD (f = 2 for least-squares and metric elements)
  // and (sigma_zz - c P)^2 / 4G.
  double System::pair_spring_energy(std::size_t k, double sa, double sb, double ta, double tb,
                                    double pa, double pb, double ua, double ub) const
  {
    // (spring_energy is the same arithmetic on operands, for map_sides; kept apart so
    // that CorrectionPass.* compares two codings of it)
    const double pbar = pair_pbar(k, pa, pb, ua, ub);
    const double da = sa - pbar, db = sb - pbar;
    return (e.volume0[p.i[k]] * pw_a_[k] * (da * da + ta * ta) +
            e.volume0[p.j[k]] * pw_b_[k] * (db * db + tb * tb)) /
           (4.0 * mc_.G);
  }

  double System::volumetric_energy_density(std::size_t k, double P, double U, double szz) const
  {
    const MaterialConstants &c = mc_;
    if (e.volume_measure[k] == static_cast<std::uint8_t>(VolumeMeasure::split))
    {
      // the split closure's potential: P = k_J lnJ on the beta weights holds
      // P^2 / 2 k_J, U = -(springs' trace) / 2 on uniform weights -U^2 / 2G (it takes
      // the springs' own mean out: springs plus U carry no energy in a uniform
      // dilatation), and sigma_zz - (lambda / k_J) P stays as in elastic motion
      if (std::abs(c.D) < 1e-12)
        return szz * szz / (4.0 * c.G);
      const double kj = split_kj();
      const double z = szz - c.dszz_coef / kj * P;
      return (2.0 * c.G / kj * P * P - 2.0 * U * U + z * z) / (4.0 * c.G);
    }
    const double f =
        e.volume_measure[k] == static_cast<std::uint8_t>(VolumeMeasure::pairs) ? fab_f_[k] : 2.0;
    const double vol = std::abs(c.D) < 1e-12 ? 0.0 : (3.0 - c.D * (f + c.c_zz)) * P * P / c.D;
    const double z = szz - c.c_zz * P;
    return (vol + z * z) / (4.0 * c.G);
  }

  double System::elastic_energy() const
  {
    double u = 0.0;
    // handshake weights (1 outside an overlap band): the pair springs at the pair's
    // weight (its forces are scaled so), the volumetric part at the element's
    for (std::size_t k = 0; k < p.size(); ++k)
      u += p.weight[k] * stored_pair_energy(k);
    for (std::size_t k = 0; k < e.n_local; ++k)
      u += e.vol_weight[k] * e.volume0[k] * element_j(k) *
           volumetric_energy_density(k, e.p_side[k], e.p_uni[k], e.szz[k]);
    return u;
  }

  EnergyReport System::energy_report() const
  {
    EnergyReport r;
    r.kinetic = kinetic_energy();
    r.elastic = elastic_energy();
    r.plastic = energy.plastic;
    r.closure = energy.closure;
    r.fracture = energy.fracture;
    r.friction = energy.friction;
    r.welding = energy.welding;
    r.remeasure = energy.remeasure;
    r.damping = energy.damping;
    r.external = energy.external;
    return r;
  }
} // namespace dem
