#pragma once
// VTK XML files as ParaView reads them: PolyData (.vtp), ImageData (.vti) and the .pvd
// time-series index. Data arrays go into one binary appended block (header_type UInt64,
// little endian), optionally zlib-compressed in 32 KiB blocks (vtkZLibDataCompressor).
// The reader reads back the .vtp files this writer produces (used by `sipdem render`);
// it is not a general VTK reader.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace sipdem {

// One named data array: its VTK type ("Float64", "Int32", "Int64"), components per
// tuple, and its values as little-endian bytes.
struct VtkArray {
  std::string name;
  std::string type;
  int components = 1;
  std::string bytes;

  size_t tuples() const;
  std::vector<double> as_double() const;  // any of the types above, converted
};

VtkArray vtk_array(std::string name, const std::vector<double>& values, int components = 1);
VtkArray vtk_array(std::string name, const std::vector<int32_t>& values, int components = 1);
VtkArray vtk_array(std::string name, const std::vector<int64_t>& values, int components = 1);

enum class VtkCells { verts, lines, polys };

struct VtkPolyData {
  std::vector<double> points;         // x, y, z of each point
  VtkCells cell_kind = VtkCells::polys;
  std::vector<int64_t> connectivity;  // point indices of all cells, one after another
  std::vector<int64_t> offsets;       // end of each cell in `connectivity`
  std::vector<VtkArray> point_data, cell_data, field_data;

  const VtkArray* find(const std::vector<VtkArray>& arrays, const std::string& name) const;
};

struct VtkImageData {
  double origin[3] = {0, 0, 0};
  double spacing[3] = {1, 1, 1};
  int cells[3] = {1, 1, 1};           // cells along x, y, z
  std::vector<VtkArray> cell_data, field_data;
};

std::string vtp_text(const VtkPolyData& p, bool compress);
std::string vti_text(const VtkImageData& img, bool compress);
// A .pvd collection: (time, file relative to the .pvd) per step.
std::string pvd_text(const std::vector<std::pair<double, std::string>>& steps);

// The steps of a .pvd written by pvd_text (empty if the file does not exist).
std::vector<std::pair<double, std::string>> read_pvd(const std::string& path);

// Reads a .vtp written by vtp_text; throws std::runtime_error naming the path.
VtkPolyData read_vtp(const std::string& path);

}  // namespace sipdem
