// Snapshots of the DEM elements: HDF5 data + an XDMF index for ParaView.
#pragma once

#include "dem/system.h"

#include <string>
#include <vector>

namespace output
{
  /// The element fields of one snapshot (what the file holds).
  struct SnapshotData
  {
    double time = 0.0, distance = 0.0;
    std::vector<double> x, y, theta, vx, vy, eps_p, sigma_eq, sigma_mean;
    std::vector<int> origin, fragment;
  };

  /// Collects the fields from the system; fragment: bonded piece of each element
  /// (dem::Components::label).
  SnapshotData collect(const dem::System &s, const std::vector<int> &fragment, double distance);

  /// Writes dir/snapshot_NNNN.h5 (temporary name, then renamed).
  void write_snapshot(const std::string &dir, unsigned int index, const SnapshotData &d);
  /// Reads a snapshot written by write_snapshot; throws std::runtime_error.
  SnapshotData read_snapshot(const std::string &file);

  /// Writes dir/snapshots.xdmf listing the snapshots written so far (a temporal
  /// collection of point clouds with all fields as attributes).
  void write_xdmf(const std::string &dir, const std::vector<SnapshotData> &index_only,
                  const std::vector<unsigned int> &indices);
} // namespace output
