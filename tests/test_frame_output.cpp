// VTK round trip and snapshots: what FrameOutput writes is read back (by our reader
// here; by VTK's own in tests/check_vtk.py), and a rendered frame shows the particles
// inside the hopper.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sipdem/io/case_file.hpp"
#include "sipdem/io/frame_output.hpp"
#include "sipdem/io/output_files.hpp"
#include "sipdem/scenario/run.hpp"

namespace sipdem {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("sipdem_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(VtkFormat, PolyDataRoundTripsRawAndCompressed) {
  VtkPolyData p;
  p.points = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0};
  p.connectivity = {0, 1, 2, 3, 1, 4, 2};
  p.offsets = {4, 7};
  // Larger than one 32 KiB zlib block, so the multi-block header is exercised.
  std::vector<double> big(10000);
  for (size_t k = 0; k < big.size(); ++k) big[k] = std::sin(static_cast<double>(k));
  p.cell_data = {vtk_array("id", std::vector<int32_t>{7, -3}), vtk_array("v", std::vector<double>{1, 2, 0, 3, 4, 0}, 3)};
  p.field_data = {vtk_array("big", big), vtk_array("empty", std::vector<double>{})};
  const fs::path d = fresh_dir("vtk_roundtrip");
  for (bool compress : {false, true}) {
    const std::string path = (d / (compress ? "z.vtp" : "raw.vtp")).string();
    write_file_atomically(path, vtp_text(p, compress));
    const VtkPolyData q = read_vtp(path);
    EXPECT_EQ(q.points, p.points);
    EXPECT_EQ(q.connectivity, p.connectivity);
    EXPECT_EQ(q.offsets, p.offsets);
    ASSERT_NE(q.find(q.cell_data, "v"), nullptr);
    EXPECT_EQ(q.find(q.cell_data, "v")->components, 3);
    EXPECT_EQ(q.find(q.cell_data, "v")->as_double(), (std::vector<double>{1, 2, 0, 3, 4, 0}));
    EXPECT_EQ(q.find(q.cell_data, "id")->as_double(), (std::vector<double>{7, -3}));
    EXPECT_EQ(q.find(q.field_data, "big")->as_double(), big);
    EXPECT_EQ(q.find(q.field_data, "empty")->tuples(), 0u);
  }
  EXPECT_LT(fs::file_size(d / "z.vtp"), fs::file_size(d / "raw.vtp"));
}

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

struct Png {
  int width = 0, height = 0;
  std::vector<uint32_t> pixels;  // 0x00RRGGBB
};

Png read_png(const std::string& path) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  Png p;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    p.width = cairo_image_surface_get_width(s);
    p.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x)
        p.pixels.push_back(reinterpret_cast<const uint32_t*>(data + y * stride)[x] & 0xFFFFFFu);
  }
  cairo_surface_destroy(s);
  return p;
}

TEST(FrameOutput, PouredBedFrameAndSnapshot) {
  LoadedCase lc = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/small_hopper.toml", {"particles.count=60"});
  ASSERT_TRUE(lc.ok());
  const RunState st = start_run(lc.resolved);
  const fs::path d = fresh_dir("frame_output");
  FrameOutput out(d.string(), lc.resolved);
  out.write(st.world, {0, 0.0, Phase::fill, -1.0, 0, 60});

  const VtkPolyData frame = read_vtp((d / "frames/00000.vtp").string());
  EXPECT_EQ(frame.offsets.size(), 60u);
  EXPECT_EQ(frame.points.size(), 3u * 60u * 6u);  // hexagons
  for (const char* name : {"id", "sides", "layer", "velocity", "angular_velocity", "speed", "coordination"})
    EXPECT_NE(frame.find(frame.cell_data, name), nullptr) << name;
  const VtkPolyData subs = read_vtp((d / "subspheres/00000.vtp").string());
  EXPECT_EQ(subs.points.size() / 3, st.world.subs.size());
  const VtkPolyData walls = read_vtp((d / "walls.vtp").string());
  EXPECT_EQ(walls.offsets.size(), 4u);  // inclines and side walls; the plug is not drawn
  EXPECT_TRUE(fs::exists(d / "fields/00000.vti"));
  EXPECT_TRUE(fs::exists(d / "particles.pvd"));
  EXPECT_EQ(out.finish(), 0);  // no frame of the steady discharge: no mean fields
  EXPECT_FALSE(fs::exists(d / "fields_mean.vti"));

  // The snapshot: 800 px wide, even height, and the pixel at each particle's centroid
  // is a fill colour, not the white background.
  const Png png = read_png((d / "snapshots/00000.png").string());
  ASSERT_EQ(png.width, snapshot_width_px);
  EXPECT_EQ(png.height % 2, 0);
  const std::vector<double> box = walls.find(walls.field_data, "view_box")->as_double();
  const double scale = (png.width - 20.0) / (box[2] - box[0]);  // 10 px margins
  EXPECT_NEAR(png.height, (box[3] - box[1]) * scale + 20.0 + 28.0, 2.0);
  int background = 0;
  for (size_t i = 0; i < st.world.hosts.size(); ++i) {
    const int px = static_cast<int>(10.0 + (st.world.hosts.x[i] - box[0]) * scale);
    const int py = static_cast<int>(png.height - 10.0 - (st.world.hosts.y[i] - box[1]) * scale);
    ASSERT_TRUE(px >= 0 && px < png.width && py >= 0 && py < png.height);
    background += png.pixels[static_cast<size_t>(py * png.width + px)] == 0xFFFFFFu;
  }
  EXPECT_EQ(background, 0);
  // Re-rendering from the files gives the same picture.
  const std::vector<uint32_t> first = png.pixels;
  EXPECT_EQ(render_snapshots(d.string(), Colouring::layer), 1);
  EXPECT_EQ(read_png((d / "snapshots/00000.png").string()).pixels, first);
}

TEST(FrameOutput, AResumedRunContinuesTheSeries) {
  LoadedCase lc = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/small_hopper.toml", {"particles.count=30"});
  ASSERT_TRUE(lc.ok());
  RunState st = start_run(lc.resolved);
  const fs::path d = fresh_dir("frame_resume");
  {
    FrameOutput first(d.string(), lc.resolved);
    first.write(st.world, {0, 0.0, Phase::fill, -1.0, 0, 30});
    first.write(st.world, {1, 0.1, Phase::fill, -1.0, 0, 30});
  }
  const std::string walls = file_text(d / "walls.vtp");
  for (double& y : st.world.hosts.y) y -= 0.01;  // the charge has sunk: the view must not follow
  FrameOutput resumed(d.string(), lc.resolved);
  resumed.write(st.world, {2, 0.2, Phase::fill, -1.0, 0, 30});
  const auto steps = read_pvd((d / "particles.pvd").string());
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[1].second, "frames/00001.vtp");
  EXPECT_DOUBLE_EQ(steps[2].first, 0.2);
  EXPECT_EQ(read_pvd((d / "fields.pvd").string()).size(), 3u);
  EXPECT_EQ(file_text(d / "walls.vtp"), walls);
}

TEST(CaseFile, OutputColourIsValidated) {
  EXPECT_EQ(parse_case("", "t.toml").def.output.colour, Colouring::layer);
  EXPECT_EQ(parse_case("[output]\ncolour = \"speed\"\n", "t.toml").def.output.colour, Colouring::speed);
  const LoadedCase bad = parse_case("[output]\ncolour = \"blue\"\n", "t.toml");
  ASSERT_EQ(bad.errors.size(), 1u);
  EXPECT_EQ(bad.errors[0].key, "output.colour");
  EXPECT_EQ(bad.errors[0].where, "t.toml:2");
  EXPECT_NE(bad.errors[0].message.find("\"layer\""), std::string::npos) << bad.errors[0].message;
  EXPECT_NE(describe_resolved(parse_case("", "t.toml").resolved).find("colour = \"layer\""), std::string::npos);
}

}  // namespace
}  // namespace sipdem
