// Issue 5, test 1 (patch test): a uniform strain imposed on the boundary of a
// distorted, graded mesh gives a uniform stress, elastic, both 2-D states. The
// interior starts from a perturbed field; the static solve (CG + AMG to 1e-15
// relative residual) must bring every quadrature point to sigma = C : eps.
//
// Tolerance 1e-10 relative (the issue's): a linear field is in the Q1 space on
// any quadrilateral, and B-bar replaces a uniform dilatation by itself, so the
// only error is the solver's; with a condition number ~1e3 on this small mesh,
// a 1e-15 residual leaves ~1e-12 in the stresses.
#include "fem_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace
{
  void patch(dem::PlaneState ps)
  {
    fem::MeshParameters mp;
    mp.length = 12e-6, mp.height = 10e-6, mp.face_size = 1e-6, mp.growth_ratio = 1.3;
    mp.max_size = 3e-6, mp.fine_face = fem::FineFace::top, mp.periodic = false;
    mp.distortion = 0.25;
    fem::FEMParameters fp;
    fp.plane_state = ps;
    fem::Block b(MPI_COMM_WORLD, test::bronze(), fp, mp);
    const double exx = 1.0e-4, eyy = -0.6e-4, exy = 0.35e-4; // tensor shear
    b.set_initial(
        [&](const dealii::Point<2> &p)
        {
          const double x = p[0], y = p[1];
          dealii::Tensor<1, 2> u;
          u[0] = exx * x + exy * y;
          u[1] = exy * x + eyy * y;
          // interior perturbation (zero on the boundary)
          const double bump = std::sin(M_PI * x / mp.length) * std::sin(M_PI * y / mp.height);
          u[0] += 2e-10 * bump, u[1] -= 3e-10 * bump;
          return u;
        },
        {});
    for (auto bid : {fem::Block::left, fem::Block::right, fem::Block::bottom, fem::Block::top})
      for (unsigned int c = 0; c < 2; ++c)
        b.prescribe_velocity(bid, c, [](double) { return 0.0; });
    b.initialize();
    const double f0 = b.max_free_force();
    const unsigned int its = b.static_preload(1e-15);

    double c[3][3];
    b.material().elastic_matrix(c);
    const double sxx = c[0][0] * exx + c[0][1] * eyy, syy = c[1][0] * exx + c[1][1] * eyy;
    const double sxy = 2 * c[2][2] * exy;
    const double lam = b.material().material().lame_lambda();
    const double szz = ps == dem::PlaneState::plane_strain ? lam * (exx + eyy) : 0.0;
    const double scale = std::abs(sxx) + std::abs(syy) + std::abs(sxy);
    double err = 0;
    for (const auto &s : b.point_stresses())
      err = std::max({err, std::abs(s[0] - sxx), std::abs(s[1] - syy), std::abs(s[3] - sxy),
                      std::abs(s[2] - szz)});
    err = dealii::Utilities::MPI::max(err, MPI_COMM_WORLD) / scale;
    const double f1 = b.max_free_force();
    std::printf("patch test, %s: %u cells, CG %u iterations, stress error %.3g relative, "
                "out-of-balance force %.3g -> %.3g N/m\n",
                test::name(ps), static_cast<unsigned>(b.n_cells()), its, err, f0, f1);
    EXPECT_LT(err, 1e-10);
    // typical nodal force: stress x cell size
    EXPECT_LT(f1, 1e-10 * scale * mp.face_size);
  }
} // namespace

TEST(FemPatch, PlaneStress) { patch(dem::PlaneState::plane_stress); }
TEST(FemPatch, PlaneStrain) { patch(dem::PlaneState::plane_strain); }

// The VTU snapshot of a block: a .pvtu record naming one piece per rank, with the
// nodal and cell fields, written without leftover temporary files.
TEST(FemOutput, WritesPvtuWithFields)
{
  fem::MeshParameters mp;
  mp.length = 8e-6, mp.height = 6e-6, mp.face_size = 2e-6, mp.fine_face = fem::FineFace::none;
  fem::Block b(MPI_COMM_WORLD, test::bronze(), fem::FEMParameters(), mp);
  b.prescribe_velocity(fem::Block::bottom, 1, [](double) { return 0.0; });
  b.initialize();
  const std::string dir = "fem_output_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string rec = b.write_output(dir, 7);
  EXPECT_EQ(rec, "fem_0007.pvtu");
  std::ifstream in(dir + "/" + rec);
  std::stringstream text;
  text << in.rdbuf();
  const std::string r = text.str();
  for (const char *f : {"displacement", "velocity", "sigma_eq", "eps_p", "fem_0007.0000.vtu"})
    EXPECT_NE(r.find(f), std::string::npos) << f;
  EXPECT_TRUE(std::filesystem::exists(dir + "/fem_0007.0000.vtu"));
  for (const auto &e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".part"), std::string::npos) << e.path();
  std::filesystem::remove_all(dir);
}
