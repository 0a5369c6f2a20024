// Restart (dem/checkpoint.h, System::save/load, SlideRun::save/load): a sliding
// run saved part-way and loaded into a second run built from the same
// parameters continues bit for bit as the run that never stopped: every output
// row and, at the end, every element and pair array are equal to the last bit
// (operator== on doubles: no tolerance, the point of a restart). The saved part
// ends before the bond events and contact-search rebuilds that follow, so the
// loaded pair lists, bond states and search state are all exercised. A
// checkpoint of another scene or a damaged one is refused with a message.
#include "dem/checkpoint.h"
#include "dem/slide.h"
#include "lattice_helpers.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

namespace
{
  dem::SlideRun run_of(dem::PlaneState ps, double length = 100e-6)
  {
    dem::DEMParameters d;
    d.element_size = 2e-6;
    d.plane_state = ps;
    dem::SlideSceneParameters sp;
    sp.length = length;
    sp.height = 50e-6;
    dem::SlideRunParameters rp;
    rp.sliding_distance = 3e-6;
    rp.output_interval = 0.25e-6;
    return dem::SlideRun(test::bronze(), d, sp, rp);
  }

  template <typename V>
  bool same(const V &a, const V &b)
  {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
  }

  bool same_rows(const dem::SlideRow &a, const dem::SlideRow &b)
  {
    const auto &x = a.energy, &y = b.energy;
    return a.time == b.time && a.distance == b.distance && a.fn == b.fn && a.ft == b.ft &&
           a.cof_interval == b.cof_interval && a.cof_mean == b.cof_mean &&
           a.fragments == b.fragments && a.pairs.linked == b.pairs.linked &&
           a.pairs.welding == b.pairs.welding && a.pairs.breaking == b.pairs.breaking &&
           a.pairs.touching == b.pairs.touching && a.welded_area == b.welded_area &&
           a.broken_area == b.broken_area && a.max_speed == b.max_speed &&
           x.kinetic == y.kinetic && x.elastic == y.elastic && x.plastic == y.plastic &&
           x.external == y.external && x.fracture == y.fracture && x.friction == y.friction &&
           x.welding == y.welding && x.remeasure == y.remeasure && x.damping == y.damping;
  }
} // namespace

TEST(Restart, PureDemSlideContinuesBitForBit)
{
  for (auto ps : {dem::PlaneState::plane_stress, dem::PlaneState::plane_strain})
  {
    const char *name = ps == dem::PlaneState::plane_stress ? "plane stress" : "plane strain";
    dem::SlideRun a = run_of(ps);
    a.observe();
    // 1.5 um in: contacts have closed, welds and breaks come later
    for (int k = 0; k < 6; ++k)
    {
      a.step_to_next_output();
      a.observe();
    }
    dem::CheckpointWriter w;
    a.save(w);
    const auto bonds0 = a.sys.bonds;
    const std::size_t rebuilds0 = a.sys.contact_search().rebuilds(), pairs0 = a.sys.p.size();
    const std::size_t steps0 = a.sys.step_count;

    dem::SlideRun b = run_of(ps);
    dem::CheckpointReader r(w.data(), "test checkpoint");
    b.load(r);
    EXPECT_TRUE(r.at_end());
    ASSERT_EQ(b.rows.size(), a.rows.size());
    std::size_t rows = 0, differ = 0;
    while (!a.done())
    {
      a.step_to_next_output();
      b.step_to_next_output();
      differ += !same_rows(a.observe(), b.observe());
      ++rows;
    }
    EXPECT_TRUE(b.done());
    EXPECT_EQ(differ, 0u) << name;
    const auto &ea = a.sys.e, &eb = b.sys.e;
    EXPECT_TRUE(same(ea.x, eb.x) && same(ea.y, eb.y) && same(ea.vx, eb.vx) &&
                same(ea.vy, eb.vy) && same(ea.theta, eb.theta) && same(ea.omega, eb.omega))
        << name << ": kinematics";
    EXPECT_TRUE(same(ea.sxx, eb.sxx) && same(ea.sxy, eb.sxy) && same(ea.szz, eb.szz) &&
                same(ea.eps_p, eb.eps_p) && same(ea.p_side, eb.p_side) &&
                same(ea.w_plastic, eb.w_plastic))
        << name << ": stresses and plastic state";
    const auto &pa = a.sys.p, &pb = b.sys.p;
    EXPECT_TRUE(same(pa.i, pb.i) && same(pa.j, pb.j) && same(pa.stage, pb.stage) &&
                same(pa.k_link, pb.k_link) && same(pa.s_ij, pb.s_ij) && same(pa.t_ji, pb.t_ji) &&
                same(pa.eps_fract, pb.eps_fract))
        << name << ": pairs";
    EXPECT_EQ(a.sys.step_count, b.sys.step_count);
    EXPECT_EQ(a.sys.time, b.sys.time);
    EXPECT_EQ(a.distance(), b.distance());
    // what the continued part went through (so the loaded state was used)
    const auto &bd = a.sys.bonds;
    const std::size_t events = bd.welds_completed - bonds0.welds_completed +
                               bd.breaks_started - bonds0.breaks_started;
    const std::size_t rebuilds = a.sys.contact_search().rebuilds() - rebuilds0;
    std::printf("%s: checkpoint after %zu steps (%zu bytes), %zu rows continued: %zu differ; "
                "after it %zu bond events, %zu contact-search rebuilds, pairs %zu -> %zu\n",
                name, steps0, w.data().size(),
                rows, differ, events, rebuilds, pairs0, a.sys.p.size());
    EXPECT_GT(events, 0u) << name;
    EXPECT_GT(rebuilds, 0u) << name;
  }
}

TEST(Restart, AnotherSceneOrADamagedCheckpointIsRefused)
{
  dem::SlideRun a = run_of(dem::PlaneState::plane_stress);
  a.step_to_next_output();
  a.observe();
  dem::CheckpointWriter w;
  a.save(w);
  {
    dem::SlideRun other = run_of(dem::PlaneState::plane_stress, 80e-6);
    dem::CheckpointReader r(w.data(), "ck.bin");
    try
    {
      other.load(r);
      ADD_FAILURE() << "a checkpoint of another scene loaded";
    }
    catch (const std::runtime_error &e)
    {
      std::printf("another scene: %s\n", e.what());
      EXPECT_NE(std::string(e.what()).find("elements"), std::string::npos);
    }
  }
  {
    const std::string cut = w.data().substr(0, w.data().size() / 2);
    dem::SlideRun same_scene = run_of(dem::PlaneState::plane_stress);
    dem::CheckpointReader r(cut, "ck.bin");
    try
    {
      same_scene.load(r);
      ADD_FAILURE() << "a truncated checkpoint loaded";
    }
    catch (const std::runtime_error &e)
    {
      std::printf("truncated: %s\n", e.what());
      EXPECT_NE(std::string(e.what()).find("ck.bin"), std::string::npos);
    }
  }
}
