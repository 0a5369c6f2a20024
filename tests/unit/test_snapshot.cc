// HDF5 snapshots read back exactly what was written (issue 4).
#include "dem/slide.h"
#include "io/snapshot.h"
#include "lattice_helpers.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

TEST(Snapshot, Hdf5SnapshotReadsBackIdenticalValues)
{
  dem::Material m = test::bronze();
  dem::DEMParameters d;
  d.element_size = 2e-6;
  dem::SlideSceneParameters sp;
  sp.length = 60e-6;
  sp.height = 50e-6;
  dem::SlideRunParameters rp;
  rp.sliding_distance = 0.2e-6;
  rp.output_interval = 0.1e-6;
  dem::SlideRun run(m, d, sp, rp);
  while (!run.done())
    run.step_to_next_output();
  const dem::BodyAnalysis a = run.analysis();
  const output::SnapshotData w = output::collect(run.sys, a.components.label, run.distance());
  const std::string dir = std::filesystem::temp_directory_path() / "fdc_snapshot_test";
  std::filesystem::create_directories(dir);
  output::write_snapshot(dir, 7, w);
  output::write_xdmf(dir, {w}, {7});
  const output::SnapshotData r = output::read_snapshot(dir + "/snapshot_0007.h5");
  // bit-identical: HDF5 stores the doubles and ints as they are
  EXPECT_EQ(r.x, w.x);
  EXPECT_EQ(r.y, w.y);
  EXPECT_EQ(r.theta, w.theta);
  EXPECT_EQ(r.vx, w.vx);
  EXPECT_EQ(r.vy, w.vy);
  EXPECT_EQ(r.eps_p, w.eps_p);
  EXPECT_EQ(r.sigma_eq, w.sigma_eq);
  EXPECT_EQ(r.sigma_mean, w.sigma_mean);
  EXPECT_EQ(r.origin, w.origin);
  EXPECT_EQ(r.fragment, w.fragment);
  EXPECT_EQ(r.time, w.time);
  EXPECT_EQ(r.distance, w.distance);
  EXPECT_EQ(w.x.size(), run.sys.e.size());
  EXPECT_TRUE(std::filesystem::exists(dir + "/snapshots.xdmf"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/snapshot_0007.h5.tmp"));
  std::filesystem::remove_all(dir);
}
