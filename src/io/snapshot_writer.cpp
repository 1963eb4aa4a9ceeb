#include "io/snapshot_writer.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/atomic_file.h"

namespace millopt::io {

SnapshotWriter::SnapshotWriter(std::string directory, double ball_radius)
    : dir_(std::move(directory)), radius_(ball_radius) {
  std::filesystem::create_directories(dir_);
}

std::string snapshot_csv(const mill::Snapshot& s, int digits, bool world_frame) {
  std::ostringstream csv;
  csv.precision(digits);
  csv << "# time_s=" << s.time
      << (world_frame ? " world frame: gravity along -y, z along the pot axis at rest" : " pot frame: z along the pot axis");
  // The pot's turn about its axis (fin k sits at this angle plus 2 pi k / fins).
  if (world_frame) csv << " pot_angle_rad=" << std::atan2(s.orientation(1, 0), s.orientation(0, 0));
  csv << "\nball,x_m,y_m,z_m,speed_m_per_s\n";
  for (std::size_t i = 0; i < s.ball.size(); ++i) {
    const dem::Vec3 x = world_frame ? dem::Vec3(s.orientation * s.position[i]) : s.position[i];
    csv << s.ball[i] << ',' << x.x() << ',' << x.y() << ',' << x.z() << ',' << s.speed[i] << '\n';
  }
  return csv.str();
}

ChargeSnapshot read_snapshot_csv(const std::string& path) {
  std::ifstream in(path);
  ChargeSnapshot out;
  std::string line;
  while (std::getline(in, line)) {
    if (const auto at = line.find("pot_angle_rad="); line.starts_with("#") && at != std::string::npos)
      out.pot_angle = std::strtod(line.c_str() + at + 14, nullptr);
    ChargePoint p;
    unsigned long id;
    if (std::sscanf(line.c_str(), "%lu,%lf,%lf,%lf,%lf", &id, &p.x, &p.y, &p.z, &p.speed) == 5) out.balls.push_back(p);
  }
  return out;
}

void SnapshotWriter::write(const mill::Snapshot& s) {
  char stem[32];
  std::snprintf(stem, sizeof stem, "snapshot_%04zu", written_.size());
  write_file_atomically(dir_ + "/" + stem + ".csv", snapshot_csv(s, 9, false));

  std::ostringstream vtp;
  vtp.precision(9);
  vtp << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "<PolyData><Piece NumberOfPoints=\"" << s.ball.size() << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
      << "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n<PointData Scalars=\"speed\">\n"
      << "<DataArray type=\"Float64\" Name=\"speed\" format=\"ascii\">\n";
  for (double v : s.speed) vtp << v << ' ';
  vtp << "\n</DataArray>\n<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < s.ball.size(); ++i) vtp << radius_ << ' ';
  vtp << "\n</DataArray>\n<DataArray type=\"UInt32\" Name=\"ball\" format=\"ascii\">\n";
  for (auto id : s.ball) vtp << id << ' ';
  vtp << "\n</DataArray>\n</PointData>\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& x : s.position) vtp << x.x() << ' ' << x.y() << ' ' << x.z() << '\n';
  vtp << "</DataArray></Points>\n</Piece></PolyData>\n</VTKFile>\n";
  write_file_atomically(dir_ + "/" + stem + ".vtp", vtp.str());

  written_.emplace_back(s.time, std::string(stem) + ".vtp");
  std::ostringstream pvd;
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, f] : written_) pvd << "<DataSet timestep=\"" << t << "\" file=\"" << f << "\"/>\n";
  pvd << "</Collection>\n</VTKFile>\n";
  write_file_atomically(dir_ + "/snapshots.pvd", pvd.str());
}

}  // namespace millopt::io
