// Element-steps per second with the full physics of issue 3: two blocks (50,176
// elements) pressed together across an unlinked interface and slid, contact search
// active, pairs welding (Eqs. 4-5) and breaking (Eqs. 6-7) during the timed steps,
// one core. Usage: bench_dem_interface [nx] [rows per block] [steps] [warm-up steps]
#include "dem/press_shear.h"
#include "lattice_helpers.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>

int main(int argc, char **argv)
{
  const std::size_t nx = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 448;
  const std::size_t rows = argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 56;
  const int steps = argc > 3 ? std::atoi(argv[3]) : 200;
  for (auto ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
    for (const bool full : {false, true})
  {
    dem::System s;
    s.material = test::bronze();
    s.prm.plane_state = ps;
    s.prm.damping_ratio = 0.1;
    auto &ip = s.prm.interaction;
    ip.friction = 1.0;             // sticking interface: plastic shear next to it
    ip.weld_w0 = ip.weld_w1 = 2e6;  // welding during the timed steps
    ip.w_fract = 30e6;             // and breaking next to the interface
    s.record_events = true;
    // reference: the same scene as one linked body, contacts, welding and fracture off
    ip.contacts = ip.welding = ip.fracture = full;
    dem::TwoBlocks t = dem::make_two_blocks(s, nx, rows, rows, 400e6, 2e-9, !full);
    auto &base = s.groups[t.base];
    base.vx = 20.0;
    base.ramp_start = 2e-9;
    base.ramp_time = 2e-9;
    const int warm = argc > 4 ? std::atoi(argv[4]) : 800; // pressed, sliding, welding
    for (int w = 0; w < warm; ++w)
      s.step();
    const std::size_t ev0 = s.events.size();
    const std::size_t rebuilds0 = s.contact_search().rebuilds();
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k)
      s.step();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const dem::PairCounts c = s.pair_counts();
    std::printf("%s, %s: %zu elements, %zu pairs (%zu linked, %zu welding, %zu breaking, %zu "
                "unlinked of which %zu touching), %d steps, %.3f s, %.3g element-steps/s; "
                "%zu bond events and %zu contact-search rebuilds in the timed steps\n",
                ps == dem::PlaneState::plane_strain ? "plane strain" : "plane stress",
                full ? "full physics (contacts, welding, fracture)" : "linked reference",
                s.e.size(),
                s.p.size(), c.linked, c.welding, c.breaking, c.unlinked, c.touching, steps, wall,
                static_cast<double>(steps) * s.e.size() / wall, s.events.size() - ev0,
                s.contact_search().rebuilds() - rebuilds0);
  }
}
