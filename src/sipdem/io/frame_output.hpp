#pragma once
// The frame outputs of a hopper run, written every output.frame_interval into DIR:
//   particles.pvd + frames/NNNNN.vtp        hosts as polygon cells (true outlines)
//   subspheres.pvd + subspheres/NNNNN.vtp   sub-sphere centres with radius and host id
//                                           (not under the spheropolygon representation)
//   walls.vtp                               the hopper walls (without the plug)
//   fields.pvd + fields/NNNNN.vti           coarse-grained fields (measure/fields.hpp)
//   snapshots/NNNNN.png                     the picture of the frame
// and at the end fields_mean.vti with heat maps fields_mean_voidage.png and
// fields_mean_speed.png, averaged over the steady discharge (20-80 % discharged).
// Only the bed is written: hosts whose centroid is above the exit line.
// `sipdem render` re-renders the snapshots from frames/*.vtp and walls.vtp.
#include <string>
#include <utility>
#include <vector>

#include "sipdem/io/snapshot.hpp"
#include "sipdem/io/vtk_format.hpp"
#include "sipdem/measure/discharge.hpp"
#include "sipdem/measure/fields.hpp"
#include "sipdem/scenario/hopper_run.hpp"

namespace sipdem {

class FrameOutput {
 public:
  FrameOutput(std::string dir, const ResolvedCase& c);
  void write(const World& w, const FrameInfo& f);
  // Writes the time-averaged fields; returns the number of frames averaged (0: none in
  // the steady window, and nothing is written).
  int finish();
  // The picture of the world now, as a frame's snapshot would show it (the view of the
  // first frame once one was written, else from the charge as it stands).
  SnapshotScene scene(const World& w, const FrameInfo& f) const;

 private:
  VtkPolyData walls_poly(const World& w, const std::vector<size_t>& bed) const;

  std::string dir_;
  Colouring colour_;
  bool subspheres_;  // the hosts are sub-sphere covers (else spheropolygons: no sub-sphere frames)
  double y_exit_, speed_scale_;
  double obstacle_top_ = 0.0;  // m, the top of the obstacle (0 without one)
  Grid grid_;
  std::vector<Segment> walls_;
  Vec2 view_lo_, view_hi_;  // set at the first frame
  VtkPolyData walls_vtp_;
  FieldAverage mean_;
  std::vector<std::pair<double, std::string>> particles_pvd_, subspheres_pvd_, fields_pvd_;
};

// The picture of one frame as written by FrameOutput, from the frame and walls.vtp.
SnapshotScene scene_from_frame(const VtkPolyData& frame, const VtkPolyData& walls);

// Renders DIR/snapshots/NNNNN.png from every DIR/frames/NNNNN.vtp; returns the count.
// Throws std::runtime_error (unreadable frame) or OutputError.
int render_snapshots(const std::string& dir, Colouring colour);

}  // namespace sipdem
