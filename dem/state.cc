#include "state.h"

#include <cmath>

namespace dem
{
  void Elements::resize(std::size_t n)
  {
    gid.resize(n);
    origin.resize(n);
    group.resize(n, -1);
    for (Vec *v :
         {&x,   &y,   &vx,     &vy,     &theta,   &omega,     &dx,       &dy,       &dtheta,
          &fx,  &fy,  &torque, &radius, &volume0, &mass,      &inv_mass, &inertia,  &inv_inertia,
          &sxx, &syy, &sxy,    &szz,    &eps_p,   &w_plastic, &ln_j,     &eps_zz_p, &p_side,
          &p_uni})
      v->resize(n, 0.0);
    weight.resize(n, 1.0);
    vol_weight.resize(n, 1.0);
    volume_measure.resize(n, 0);
    no_fracture.resize(n, 0);
    elastic.resize(n, 0);
  }

  namespace
  {
    // Moves item k to slot m (m <= k) for every kept k, in order; returns the count.
    template <typename Move>
    std::size_t compact_kept(const std::vector<char> &keep, Move move)
    {
      std::size_t m = 0;
      for (std::size_t k = 0; k < keep.size(); ++k)
        if (keep[k])
        {
          if (m != k)
            move(m, k);
          ++m;
        }
      return m;
    }
  } // namespace

  void Elements::compact(const std::vector<char> &keep)
  {
    const std::size_t m = compact_kept(
        keep,
        [this](std::size_t to, std::size_t from)
        {
          gid[to] = gid[from], origin[to] = origin[from], group[to] = group[from];
          volume_measure[to] = volume_measure[from], no_fracture[to] = no_fracture[from];
          elastic[to] = elastic[from];
          for (Vec *v : {&x,    &y,        &vx,      &vy,          &theta,  &omega,  &dx,
                         &dy,   &dtheta,   &fx,      &fy,          &torque, &radius, &volume0,
                         &mass, &inv_mass, &inertia, &inv_inertia, &weight, &sxx,    &syy,
                         &sxy,  &szz,      &eps_p,   &w_plastic,   &ln_j,   &eps_zz_p, &p_side,
                         &p_uni,  &vol_weight})
            (*v)[to] = (*v)[from];
        });
    resize(m);
    n_local = m;
  }

  void Pairs::resize(std::size_t n)
  {
    i.resize(n);
    j.resize(n);
    stage.resize(n, static_cast<std::uint8_t>(PairStage::linked));
    for (Vec *v : {&k_link, &area0, &q_ij, &q_ji, &s_ij, &s_ji, &t_ij, &t_ji, &w_ij, &w_ji,
                   &eps_fract, &tau_f, &w_onset, &r_onset, &xref, &yref, &nx, &ny, &r})
      v->resize(n, 0.0);
    weight.resize(n, 1.0);
  }

  std::size_t Pairs::add_linked(std::int32_t a, std::int32_t b, double ra, double rb, double s0,
                                double rx, double ry)
  {
    const std::size_t p = size();
    resize(p + 1);
    i[p] = a;
    j[p] = b;
    k_link[p] = 1.0;
    area0[p] = s0;
    q_ij[p] = ra;
    q_ji[p] = rb;
    xref[p] = rx;
    yref[p] = ry;
    const double len = std::hypot(rx, ry);
    r[p] = len;
    nx[p] = rx / len;
    ny[p] = ry / len;
    return p;
  }

  std::size_t Pairs::add_contact(std::int32_t a, std::int32_t b, double ra, double rb, double s0,
                                 double dist)
  {
    const std::size_t p = size();
    resize(p + 1);
    i[p] = a;
    j[p] = b;
    stage[p] = static_cast<std::uint8_t>(PairStage::unlinked);
    k_link[p] = 0.0;
    area0[p] = s0;
    q_ij[p] = ra;
    q_ji[p] = rb;
    r[p] = dist;
    return p;
  }

  void Pairs::compact(const std::vector<char> &keep)
  {
    const std::size_t m = compact_kept(
        keep,
        [this](std::size_t to, std::size_t from)
        {
          i[to] = i[from], j[to] = j[from], stage[to] = stage[from], weight[to] = weight[from];
          for (Vec *v : {&k_link, &area0, &q_ij, &q_ji, &s_ij, &s_ji, &t_ij, &t_ji, &w_ij, &w_ji,
                         &eps_fract, &tau_f, &w_onset, &r_onset, &xref, &yref, &nx, &ny, &r})
            (*v)[to] = (*v)[from];
        });
    resize(m);
  }
} // namespace dem
