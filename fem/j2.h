// J2 (von Mises) elastic-plastic material point of the FEM bulk (DESIGN.md 5):
// small-strain, total-strain form with the plastic strain tensor as history,
// backward-Euler radial return, isotropic hardening from the same curve as the
// DEM (dem::HardeningCurve: linear or tabulated).
//   - plane strain: eps_zz = 0, sigma_zz follows from the return;
//   - plane stress: eps_zz is an unknown found by a safeguarded Newton
//     iteration on sigma_zz(eps_zz) = 0 with the algorithmic tangent, so the
//     return keeps sigma_zz = 0 (|sigma_zz| below `tolerance` sigma_y0).
// No deal.II here: the return is unit-tested in milliseconds.
#pragma once

#include "dem/hardening.h"
#include "dem/parameters.h"

namespace fem
{
  /// History of one quadrature point. Components are ordered xx, yy, zz, xy
  /// (tensor, not engineering, shear).
  struct PointState
  {
    double ep[4] = {0, 0, 0, 0}; ///< plastic strain tensor
    double alpha = 0;            ///< equivalent plastic strain
    double ezz = 0;              ///< total eps_zz (plane stress; 0 in plane strain)
  };

  class J2Material
  {
  public:
    J2Material(const dem::Material &m, dem::PlaneState ps, double tolerance = 1e-12);

    /// Stress s = {xx, yy, zz, xy} for the in-plane total strain e = {xx, yy, xy}
    /// (tensor shear) from the history `old`; the new history goes to `now`, the
    /// plastic work density of the increment (sigma : d eps_p) to `dwp`.
    /// Returns the number of plane-stress iterations (0 in plane strain).
    int update(const double e[3], const PointState &old, PointState &now, double s[4],
               double &dwp) const;

    /// Elastic energy density 1/2 sigma : C^-1 sigma.
    double elastic_energy(const double s[4]) const;
    static double von_mises(const double s[4]);

    /// In-plane elastic matrix (Voigt xx, yy, xy with engineering shear) of the
    /// 2-D state: plane strain (lambda, 2G) or plane stress (E / (1 - nu^2)).
    void elastic_matrix(double c[3][3]) const;
    /// P-wave modulus of the 2-D state (lambda + 2G, or E / (1 - nu^2)).
    double p_wave_modulus() const;
    double shear_modulus() const { return g_; }
    dem::PlaneState plane_state() const { return ps_; }
    const dem::Material &material() const { return m_; }

  private:
    /// 3-D return for a full strain (eps_zz given); the zz-zz component of the
    /// algorithmic tangent goes to czz.
    void return3d(const double eps[4], const PointState &old, PointState &now, double s[4],
                  double &dwp, double &czz) const;

    dem::Material m_;
    dem::PlaneState ps_;
    dem::HardeningCurve curve_;
    double tol_, k_, g_, lambda_;
  };
} // namespace fem
