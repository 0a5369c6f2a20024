// Element-steps per second of a fully linked periodic hexagonal lattice with
// plasticity on (every element yielding: pure-shear prestrain beyond yield, then
// undamped steps with velocity noise), one core. Usage:
//   bench_dem_lattice [n_side] [steps] [periodic_y] [sequential]
// periodic_y 0: free faces at the bottom and top rows (a strip periodic in x, as the
// sliding scene's layer): the passes then run interleaved (pass_schedule.h); across a
// periodic y the rows 0 and n_side - 1 are neighbours and they run nearly in sequence.
// sequential 1: the passes one after the other (System::sequential_passes), for the
// comparison; the same bits.
#include "lattice_helpers.h"

#include <chrono>
#include <cstdint>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <random>

// FNV-1a over the bytes of a state array: an optimisation that must not change results
// keeps this hash. It differs between compilers and flags, so no stored value is
// asserted; the ctest dem_clones_bit_identical compares two builds' hashes.
static std::uint64_t hash_of(const std::vector<double> &v, std::uint64_t h)
{
  for (double x : v)
  {
    unsigned char b[sizeof x];
    std::memcpy(b, &x, sizeof x);
    for (unsigned char c : b)
      h = (h ^ c) * 1099511628211ull;
  }
  return h;
}

int main(int argc, char **argv)
{
  const std::size_t side = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 224; // 50,176 elements
  const int steps = argc > 2 ? std::atoi(argv[2]) : 200;
  const bool periodic_y = argc > 3 ? std::atoi(argv[3]) != 0 : true;
  const bool sequential = argc > 4 && std::atoi(argv[4]) != 0;
  for (auto ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
  {
    dem::System s;
    test::make_lattice(s, side, side, true, periodic_y, test::bronze(), ps);
    s.sequential_passes = sequential;
    std::mt19937 rng(42);
    std::normal_distribution<double> noise(0.0, 1.0);
    for (std::size_t k = 0; k < s.e.size(); ++k)
      s.e.vx[k] = noise(rng), s.e.vy[k] = noise(rng);
    // drive every element past yield: the lattice is periodic, so prestrain each
    // pair side directly (deviatoric side values ~1.7 sigma_y in sigma_eq)
    for (std::size_t p = 0; p < s.p.size(); ++p)
    {
      const double c2 = s.p.nx[p] * s.p.nx[p] - s.p.ny[p] * s.p.ny[p];
      s.p.s_ij[p] = s.p.s_ji[p] = 3.0 * 360e6 * c2;
    }
    for (int w = 0; w < 5; ++w)
      s.step();
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k)
      s.step();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::size_t plastic = 0;
    for (std::size_t k = 0; k < s.e.size(); ++k)
      plastic += s.e.eps_p[k] > 0;
    std::uint64_t h = 14695981039346656037ull;
    for (const auto *v : {&s.e.x, &s.e.y, &s.e.theta, &s.e.vx, &s.e.sxx, &s.e.eps_p, &s.p.s_ij,
                          &s.p.t_ji, &s.p.q_ij, &s.p.w_ij})
      h = hash_of(*v, h);
    std::printf("%s: %zu elements, %zu pairs, %d steps, %.3f s, %.3g element-steps/s, %.0f %% "
                "elements plastic, pass window %zu elements, state hash %016llx\n",
                ps == dem::PlaneState::plane_strain ? "plane strain" : "plane stress", s.e.size(),
                s.p.size(), steps, wall, static_cast<double>(steps) * s.e.size() / wall,
                100.0 * plastic / s.e.size(), s.pass_window(), static_cast<unsigned long long>(h));
  }
}
