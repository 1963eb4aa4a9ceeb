#pragma once
// Charge snapshots in the pot frame, for the paper's Table 3/4 pictures: one CSV and one VTK
// PolyData (.vtp) file per snapshot, and a ParaView collection (.pvd) indexing them by time.
#include <string>
#include <vector>

#include "mill/mill_run.h"

namespace millopt::io {

// One snapshot as CSV (ball, x, y, z, speed) with `digits` significant digits, in the pot frame
// or the world frame (gravity along -y: the view of the paper's Tables 3-4), and read back.
std::string snapshot_csv(const mill::Snapshot& s, int digits, bool world_frame);
struct ChargePoint {
  double x, y, z, speed;
};
struct ChargeSnapshot {
  std::vector<ChargePoint> balls;
  double pot_angle = 0;  // [rad] about the axis, world frame files only
};
ChargeSnapshot read_snapshot_csv(const std::string& path);

class SnapshotWriter {
 public:
  SnapshotWriter(std::string directory, double ball_radius);
  void write(const mill::Snapshot& s);  // writes snapshot_NNNN.csv/.vtp and rewrites the .pvd

 private:
  std::string dir_;
  double radius_;
  std::vector<std::pair<double, std::string>> written_;
};

}  // namespace millopt::io
