#include "sipdem/io/frame_output.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>

#include "sipdem/io/output_files.hpp"
#include "sipdem/measure/coordination.hpp"
#include "sipdem/measure/outline.hpp"
#include "sipdem/scenario/hopper_geometry.hpp"

namespace sipdem {

namespace {

// Frames are compressed: a 2000-hexagon frame shrinks about threefold.
constexpr bool compress_frames = true;

std::string frame_name(int index) { return fmt::format("{:05d}", index); }

double field_value(const VtkPolyData& p, const char* name) {
  const VtkArray* a = p.find(p.field_data, name);
  if (a == nullptr || a->tuples() == 0) throw std::runtime_error(fmt::format("frame has no field data {}", name));
  return a->as_double()[0];
}

const VtkArray& cell_array(const VtkPolyData& p, const char* name) {
  const VtkArray* a = p.find(p.cell_data, name);
  if (a == nullptr) throw std::runtime_error(fmt::format("frame has no cell data {}", name));
  return *a;
}

VtkPolyData host_frame(const World& w, const std::vector<size_t>& bed, const FrameInfo& f, double speed_scale) {
  const Hosts& h = w.hosts;
  const auto body = shape_outlines(w);
  const std::vector<int32_t> z_all = coordination_numbers(w);
  VtkPolyData p;
  std::vector<int32_t> id, sides, layer, z, species;
  std::vector<double> vel, omega, speed;
  std::vector<Vec2> outline;
  for (size_t i : bed) {
    outline.clear();
    host_outline(w, body, i, outline);
    for (Vec2 v : outline) {
      p.connectivity.push_back(static_cast<int64_t>(p.points.size() / 3));
      p.points.insert(p.points.end(), {v.x, v.y, 0.0});
    }
    p.offsets.push_back(static_cast<int64_t>(p.connectivity.size()));
    id.push_back(h.id[i]);
    sides.push_back(w.shapes[static_cast<size_t>(h.shape[i])].shape.sides);
    layer.push_back(h.layer[i]);
    species.push_back(w.shapes[static_cast<size_t>(h.shape[i])].species);
    z.push_back(z_all[i]);
    vel.insert(vel.end(), {h.vx[i], h.vy[i], 0.0});
    omega.push_back(h.omega[i]);
    speed.push_back(std::hypot(h.vx[i], h.vy[i]));
  }
  p.cell_data = {vtk_array("id", id),          vtk_array("sides", sides),        vtk_array("layer", layer),
                 vtk_array("velocity", vel, 3), vtk_array("angular_velocity", omega), vtk_array("speed", speed),
                 vtk_array("coordination", z)};
  // a mixture's species (HostShape::species), for colour = "species"
  if (std::any_of(w.shapes.begin(), w.shapes.end(), [](const HostShape& s) { return s.species != 0; }))
    p.cell_data.push_back(vtk_array("species", species));
  const double since_open = f.t_open < 0.0 ? -1.0 : f.t - f.t_open;
  p.field_data = {vtk_array("TimeValue", std::vector<double>{f.t}),
                  vtk_array("time_since_opening", std::vector<double>{since_open}),
                  vtk_array("phase", std::vector<int32_t>{static_cast<int32_t>(f.phase)}),
                  vtk_array("inserted", std::vector<int32_t>{f.inserted}),
                  vtk_array("discharged", std::vector<int32_t>{f.discharged}),
                  vtk_array("in_bed", std::vector<int32_t>{static_cast<int32_t>(bed.size())}),
                  vtk_array("speed_scale", std::vector<double>{speed_scale})};
  return p;
}

VtkPolyData subsphere_frame(const World& w, const std::vector<size_t>& bed, double t) {
  const Hosts& h = w.hosts;
  const SubSpheres& b = w.subs;
  VtkPolyData p;
  p.cell_kind = VtkCells::verts;
  std::vector<double> radius;
  std::vector<int32_t> host;
  for (size_t i : bed)
    for (int32_t m = h.sub_begin[i]; m < h.sub_begin[i] + h.sub_count[i]; ++m) {
      const size_t k = static_cast<size_t>(m);
      p.connectivity.push_back(static_cast<int64_t>(radius.size()));
      p.offsets.push_back(static_cast<int64_t>(radius.size()) + 1);
      p.points.insert(p.points.end(), {b.x[k], b.y[k], 0.0});
      radius.push_back(b.radius[k]);
      host.push_back(h.id[i]);
    }
  p.point_data = {vtk_array("radius", radius), vtk_array("host", host)};
  p.field_data = {vtk_array("TimeValue", std::vector<double>{t})};
  return p;
}

VtkImageData field_image(const Fields& f, double t) {
  VtkImageData img;
  img.origin[0] = f.grid.origin.x;
  img.origin[1] = f.grid.origin.y;
  img.spacing[0] = img.spacing[1] = img.spacing[2] = f.grid.cell;
  img.cells[0] = f.grid.nx;
  img.cells[1] = f.grid.ny;
  const size_t n = f.grid.size();
  std::vector<double> voidage(n), envelope_voidage(n), vel(3 * n), speed(n);
  for (size_t c = 0; c < n; ++c) {
    voidage[c] = 1.0 - f.solid_fraction[c];
    envelope_voidage[c] = 1.0 - f.envelope_solid_fraction[c];
    vel[3 * c] = f.vx[c];
    vel[3 * c + 1] = f.vy[c];
    speed[c] = std::hypot(f.vx[c], f.vy[c]);
  }
  img.cell_data = {vtk_array("solid_fraction", f.solid_fraction), vtk_array("voidage", voidage),
                   vtk_array("velocity", vel, 3), vtk_array("speed", speed),
                   vtk_array("temperature", f.temperature),
                   vtk_array("envelope_solid_fraction", f.envelope_solid_fraction),
                   vtk_array("envelope_voidage", envelope_voidage)};
  img.field_data = {vtk_array("TimeValue", std::vector<double>{t}),
                    vtk_array("cell_size_over_d_eq", std::vector<double>{field_cell_diameters})};
  return img;
}

// A wall as the segments that draw it: the segment itself, or a disc wall's circle as
// 48 chords (frames and snapshots draw walls as lines).
void append_outline(const Wall& w, std::vector<Segment>& out) {
  if (w.radius == 0.0) {
    out.push_back({w.a, w.b});
    return;
  }
  constexpr int chords = 48;
  auto at = [&](int k) {
    const double t = 2.0 * std::numbers::pi * k / chords;
    return w.a + Vec2{std::cos(t), std::sin(t)} * w.radius;
  };
  for (int k = 0; k < chords; ++k) out.push_back({at(k), at(k + 1)});
}

// The region the snapshots show, from walls.vtp.
std::pair<Vec2, Vec2> view_box(const VtkPolyData& walls) {
  const VtkArray* box = walls.find(walls.field_data, "view_box");
  if (box == nullptr || box->tuples() != 1) throw std::runtime_error("walls.vtp has no view_box");
  const std::vector<double> b = box->as_double();
  return {{b[0], b[1]}, {b[2], b[3]}};
}

std::vector<Segment> wall_segments(const VtkPolyData& walls) {
  std::vector<Segment> out;
  for (size_t k = 0; k + 1 < walls.connectivity.size(); k += 2) {
    const size_t a = static_cast<size_t>(walls.connectivity[k]), b = static_cast<size_t>(walls.connectivity[k + 1]);
    out.push_back({{walls.points[3 * a], walls.points[3 * a + 1]}, {walls.points[3 * b], walls.points[3 * b + 1]}});
  }
  return out;
}

}  // namespace

FrameOutput::FrameOutput(std::string dir, const ResolvedCase& c)
    : dir_(std::move(dir)),
      colour_(c.def.output.colour),
      subspheres_(c.def.particles.representation == Representation::subspheres),
      y_exit_(-exit_depth_diameters * c.props.equivalent_diameter),
      // Twice the free-fall speed over one orifice width: the jet's speeds stay on scale.
      speed_scale_(2.0 * std::sqrt(c.gravity * c.def.hopper.orifice)),
      grid_(hopper_field_grid(c.def.hopper.width, c.def.hopper.height, c.props.equivalent_diameter)) {
  const HopperGeometry g(c.def.hopper, c.def.obstacle);
  const std::vector<Wall> all = g.walls(c.def.contact.wall_friction);
  for (size_t k = 0; k < all.size(); ++k)
    if (static_cast<int>(k) != HopperGeometry::plug_wall) append_outline(all[k], walls_);
  if (all.size() > HopperGeometry::obstacle_wall) {
    const Wall& ob = all[HopperGeometry::obstacle_wall];
    obstacle_top_ = std::max(ob.a.y, ob.b.y) + ob.radius;
  }
}

void FrameOutput::write(const World& w, const FrameInfo& f) {
  const std::vector<size_t> bed = hosts_above(w.hosts, y_exit_);
  if (walls_vtp_.points.empty() && f.index > 0 && std::filesystem::exists(dir_ + "/walls.vtp")) {
    // A resumed run: keep the view and the series of the frames written before the resume
    // (the mean fields restart from here).
    walls_vtp_ = read_vtp(dir_ + "/walls.vtp");
    std::tie(view_lo_, view_hi_) = view_box(walls_vtp_);
    auto earlier = [&](const char* pvd) {
      std::vector<std::pair<double, std::string>> steps = read_pvd(dir_ + "/" + pvd);
      steps.resize(std::min(steps.size(), static_cast<size_t>(f.index)));
      return steps;
    };
    particles_pvd_ = earlier("particles.pvd");
    if (subspheres_) subspheres_pvd_ = earlier("subspheres.pvd");
    fields_pvd_ = earlier("fields.pvd");
  }
  if (walls_vtp_.points.empty()) {
    // The first frame of the run: nothing is created before it, so a run without frames
    // leaves no empty folders.
    for (const std::string sub : {"frames", "fields", "snapshots"}) make_output_dir(dir_ + "/" + sub);
    if (subspheres_) make_output_dir(dir_ + "/subspheres");
    walls_vtp_ = walls_poly(w, bed);
    std::tie(view_lo_, view_hi_) = view_box(walls_vtp_);
    write_file_atomically(dir_ + "/walls.vtp", vtp_text(walls_vtp_, compress_frames));
  }
  const std::string name = frame_name(f.index);
  const VtkPolyData frame = host_frame(w, bed, f, speed_scale_);
  write_file_atomically(dir_ + "/frames/" + name + ".vtp", vtp_text(frame, compress_frames));
  if (subspheres_)
    write_file_atomically(dir_ + "/subspheres/" + name + ".vtp", vtp_text(subsphere_frame(w, bed, f.t), compress_frames));
  const Fields fields = coarse_grain(w, bed, grid_);
  write_file_atomically(dir_ + "/fields/" + name + ".vti", vti_text(field_image(fields, f.t), compress_frames));
  const double fraction = f.inserted > 0 ? static_cast<double>(f.discharged) / f.inserted : 0.0;
  if (f.phase == Phase::discharge && fraction >= steady_fraction_lo && fraction <= steady_fraction_hi) mean_.add(fields);
  render_snapshot_png(dir_ + "/snapshots/" + name + ".png", scene_from_frame(frame, walls_vtp_), colour_);

  particles_pvd_.emplace_back(f.t, "frames/" + name + ".vtp");
  if (subspheres_) subspheres_pvd_.emplace_back(f.t, "subspheres/" + name + ".vtp");
  fields_pvd_.emplace_back(f.t, "fields/" + name + ".vti");
  write_file_atomically(dir_ + "/particles.pvd", pvd_text(particles_pvd_));
  if (subspheres_) write_file_atomically(dir_ + "/subspheres.pvd", pvd_text(subspheres_pvd_));
  write_file_atomically(dir_ + "/fields.pvd", pvd_text(fields_pvd_));
}

VtkPolyData FrameOutput::walls_poly(const World& w, const std::vector<size_t>& bed) const {
  // The view: the bin's width, from the exit line to the top of the charge as poured
  // (grains only fall from there) or of the obstacle, at most the bin's height.
  double top = obstacle_top_;
  for (size_t i : bed) top = std::max(top, w.hosts.y[i] + w.hosts.reach[i]);
  const double half = 0.5 * grid_.nx * grid_.cell;
  const double y_top = std::min(std::max(top, grid_.cell), grid_.origin.y + grid_.ny * grid_.cell);
  VtkPolyData p;
  for (const Segment& s : walls_) {
    p.connectivity.push_back(static_cast<int64_t>(p.points.size() / 3));
    p.points.insert(p.points.end(), {s.a.x, s.a.y, 0.0});
    p.connectivity.push_back(static_cast<int64_t>(p.points.size() / 3));
    p.points.insert(p.points.end(), {s.b.x, s.b.y, 0.0});
    p.offsets.push_back(static_cast<int64_t>(p.connectivity.size()));
  }
  p.cell_kind = VtkCells::lines;
  p.field_data = {vtk_array("view_box", std::vector<double>{-half, y_exit_, half, y_top}, 4)};
  return p;
}

SnapshotScene FrameOutput::scene(const World& w, const FrameInfo& f) const {
  const std::vector<size_t> bed = hosts_above(w.hosts, y_exit_);
  return scene_from_frame(host_frame(w, bed, f, speed_scale_), walls_vtp_.points.empty() ? walls_poly(w, bed) : walls_vtp_);
}

int FrameOutput::finish() {
  if (mean_.frames() == 0) return 0;
  const Fields m = mean_.mean();
  VtkImageData img = field_image(m, 0.0);
  img.field_data = {vtk_array("frames_averaged", std::vector<int32_t>{mean_.frames()}),
                    vtk_array("discharged_fraction_window", std::vector<double>{steady_fraction_lo, steady_fraction_hi}, 2),
                    vtk_array("cell_size_over_d_eq", std::vector<double>{field_cell_diameters})};
  write_file_atomically(dir_ + "/fields_mean.vti", vti_text(img, compress_frames));
  std::vector<double> voidage(m.grid.size()), speed(m.grid.size());
  for (size_t c = 0; c < voidage.size(); ++c) {
    voidage[c] = 1.0 - m.solid_fraction[c];
    speed[c] = std::hypot(m.vx[c], m.vy[c]);
  }
  const double v_max = *std::max_element(speed.begin(), speed.end());
  const std::string window = fmt::format("{:.0f}-{:.0f} % discharged, {} frames", 100 * steady_fraction_lo,
                                         100 * steady_fraction_hi, mean_.frames());
  render_heatmap_png(dir_ + "/fields_mean_voidage.png", m.grid, voidage, walls_, view_lo_, view_hi_, 0.0, 1.0,
                     "mean voidage, " + window);
  render_heatmap_png(dir_ + "/fields_mean_speed.png", m.grid, speed, walls_, view_lo_, view_hi_, 0.0, v_max,
                     "mean speed (m/s), " + window);
  return mean_.frames();
}

SnapshotScene scene_from_frame(const VtkPolyData& frame, const VtkPolyData& walls) {
  SnapshotScene s;
  std::tie(s.view_lo, s.view_hi) = view_box(walls);
  s.walls = wall_segments(walls);
  for (size_t k = 0; k + 2 < frame.points.size(); k += 3) s.vertices.push_back({frame.points[k], frame.points[k + 1]});
  s.ends = frame.offsets;
  for (double v : cell_array(frame, "layer").as_double()) s.layer.push_back(static_cast<int32_t>(v));
  s.speed = cell_array(frame, "speed").as_double();
  if (const VtkArray* a = frame.find(frame.cell_data, "species"))
    for (double v : a->as_double()) s.species.push_back(static_cast<int32_t>(v));
  s.speed_scale = field_value(frame, "speed_scale");
  const double t = field_value(frame, "TimeValue"), since = field_value(frame, "time_since_opening");
  const double inserted = field_value(frame, "inserted"), discharged = field_value(frame, "discharged");
  const auto phase = static_cast<Phase>(static_cast<int>(field_value(frame, "phase")));
  s.caption = fmt::format("t = {:.3f} s   {}{}   discharged {:.1f} % ({:.0f} of {:.0f})", t, to_string(phase),
                          since >= 0.0 ? fmt::format(" +{:.3f} s", since) : "",
                          inserted > 0 ? 100.0 * discharged / inserted : 0.0, discharged, inserted);
  return s;
}

int render_snapshots(const std::string& dir, Colouring colour) {
  namespace fs = std::filesystem;
  const VtkPolyData walls = read_vtp(dir + "/walls.vtp");
  std::vector<fs::path> frames;
  for (const auto& e : fs::directory_iterator(dir + "/frames"))
    if (e.path().extension() == ".vtp") frames.push_back(e.path());
  std::sort(frames.begin(), frames.end());
  make_output_dir(dir + "/snapshots");
  for (const fs::path& p : frames)
    render_snapshot_png(dir + "/snapshots/" + p.stem().string() + ".png", scene_from_frame(read_vtp(p.string()), walls),
                        colour);
  return static_cast<int>(frames.size());
}

}  // namespace sipdem
