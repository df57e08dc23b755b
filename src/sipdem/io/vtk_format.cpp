#include "sipdem/io/vtk_format.hpp"

#include <zlib.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace sipdem {

static_assert(std::endian::native == std::endian::little, "the VTK files are written as LittleEndian");

namespace {

constexpr size_t zlib_block = 32768;

size_t type_size(const std::string& type) {
  if (type == "Float64" || type == "Int64" || type == "UInt64") return 8;
  if (type == "Int32" || type == "Float32") return 4;
  throw std::runtime_error("unsupported VTK array type " + type);
}

template <class T>
VtkArray make_array(std::string name, const char* type, const std::vector<T>& v, int components) {
  VtkArray a{std::move(name), type, components, std::string(v.size() * sizeof(T), '\0')};
  if (!v.empty()) std::memcpy(a.bytes.data(), v.data(), a.bytes.size());
  return a;
}

void put_u64(std::string& out, uint64_t v) { out.append(reinterpret_cast<const char*>(&v), 8); }

// One appended block: a UInt64 byte count and the raw bytes, or the zlib header
// [blocks, block size, last block size, compressed sizes...] and the compressed blocks.
std::string encode(const std::string& raw, bool compress) {
  std::string out;
  if (!compress) {
    put_u64(out, raw.size());
    return out + raw;
  }
  const size_t blocks = (raw.size() + zlib_block - 1) / zlib_block;
  std::vector<std::string> packed(blocks);
  for (size_t k = 0; k < blocks; ++k) {
    const size_t n = std::min(zlib_block, raw.size() - k * zlib_block);
    uLongf size = compressBound(static_cast<uLong>(n));
    packed[k].resize(size);
    if (compress2(reinterpret_cast<Bytef*>(packed[k].data()), &size,
                  reinterpret_cast<const Bytef*>(raw.data() + k * zlib_block), static_cast<uLong>(n),
                  Z_BEST_SPEED) != Z_OK)
      throw std::runtime_error("zlib compression failed");
    packed[k].resize(size);
  }
  put_u64(out, blocks);
  put_u64(out, zlib_block);
  put_u64(out, raw.size() % zlib_block);
  for (const std::string& p : packed) put_u64(out, p.size());
  for (const std::string& p : packed) out += p;
  return out;
}

// Collects the XML of the arrays and their appended blocks.
class Appender {
 public:
  explicit Appender(bool compress) : compress_(compress) {}
  std::string tag(const VtkArray& a, const std::string& indent) {
    const std::string t = fmt::format(
        "{}<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" NumberOfTuples=\"{}\" format=\"appended\" "
        "offset=\"{}\"/>\n",
        indent, a.type, a.name, a.components, a.tuples(), data_.size());
    data_ += encode(a.bytes, compress_);
    return t;
  }
  std::string section(const char* name, const std::vector<VtkArray>& arrays, const std::string& indent) {
    if (arrays.empty()) return "";
    std::string s = fmt::format("{}<{}>\n", indent, name);
    for (const VtkArray& a : arrays) s += tag(a, indent + "  ");
    return s + fmt::format("{}</{}>\n", indent, name);
  }
  std::string header(const char* type) const {
    return fmt::format(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"{}\" version=\"1.0\" byte_order=\"LittleEndian\" "
        "header_type=\"UInt64\"{}>\n",
        type, compress_ ? " compressor=\"vtkZLibDataCompressor\"" : "");
  }
  std::string footer() const { return "  <AppendedData encoding=\"raw\">\n_" + data_ + "\n  </AppendedData>\n</VTKFile>\n"; }

 private:
  bool compress_;
  std::string data_;
};

const char* cell_section(VtkCells k) {
  switch (k) {
    case VtkCells::verts: return "Verts";
    case VtkCells::lines: return "Lines";
    case VtkCells::polys: return "Polys";
  }
  return "Polys";
}

std::string decode(const std::string& file, size_t at, bool compressed, const std::string& path) {
  auto u64 = [&](size_t pos) {
    if (pos + 8 > file.size()) throw std::runtime_error(path + ": appended data is truncated");
    uint64_t v;
    std::memcpy(&v, file.data() + pos, 8);
    return v;
  };
  if (!compressed) {
    const uint64_t n = u64(at);
    if (at + 8 + n > file.size()) throw std::runtime_error(path + ": appended data is truncated");
    return file.substr(at + 8, n);
  }
  const uint64_t blocks = u64(at), block = u64(at + 8), last = u64(at + 16);
  std::string raw;
  size_t pos = at + 24 + 8 * blocks;
  for (uint64_t k = 0; k < blocks; ++k) {
    const uint64_t csize = u64(at + 24 + 8 * k);
    uLongf size = (k + 1 == blocks && last != 0) ? last : block;
    std::string out(size, '\0');
    if (pos + csize > file.size() ||
        uncompress(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(file.data() + pos),
                   static_cast<uLong>(csize)) != Z_OK)
      throw std::runtime_error(path + ": corrupt zlib block in appended data");
    raw.append(out.data(), size);
    pos += csize;
  }
  return raw;
}

template <class T>
std::vector<T> values_of(const VtkArray& a) {
  std::vector<T> v(a.bytes.size() / sizeof(T));
  if (!v.empty()) std::memcpy(v.data(), a.bytes.data(), a.bytes.size());
  return v;
}

}  // namespace

size_t VtkArray::tuples() const { return bytes.size() / (type_size(type) * static_cast<size_t>(components)); }

std::vector<double> VtkArray::as_double() const {
  if (type == "Float64") return values_of<double>(*this);
  std::vector<double> out;
  if (type == "Int32")
    for (int32_t v : values_of<int32_t>(*this)) out.push_back(v);
  else if (type == "Int64")
    for (int64_t v : values_of<int64_t>(*this)) out.push_back(static_cast<double>(v));
  else
    throw std::runtime_error("unsupported VTK array type " + type);
  return out;
}

VtkArray vtk_array(std::string name, const std::vector<double>& v, int c) { return make_array(std::move(name), "Float64", v, c); }
VtkArray vtk_array(std::string name, const std::vector<int32_t>& v, int c) { return make_array(std::move(name), "Int32", v, c); }
VtkArray vtk_array(std::string name, const std::vector<int64_t>& v, int c) { return make_array(std::move(name), "Int64", v, c); }

const VtkArray* VtkPolyData::find(const std::vector<VtkArray>& arrays, const std::string& name) const {
  for (const VtkArray& a : arrays)
    if (a.name == name) return &a;
  return nullptr;
}

std::string vtp_text(const VtkPolyData& p, bool compress) {
  Appender ap(compress);
  const size_t n_cells = p.offsets.size();
  const char* kind = cell_section(p.cell_kind);
  std::string s = ap.header("PolyData") + "  <PolyData>\n";
  s += ap.section("FieldData", p.field_data, "    ");
  s += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
                   "NumberOfPolys=\"{}\">\n",
                   p.points.size() / 3, p.cell_kind == VtkCells::verts ? n_cells : 0,
                   p.cell_kind == VtkCells::lines ? n_cells : 0, p.cell_kind == VtkCells::polys ? n_cells : 0);
  s += ap.section("PointData", p.point_data, "      ");
  s += ap.section("CellData", p.cell_data, "      ");
  s += ap.section("Points", {vtk_array("Points", p.points, 3)}, "      ");
  s += ap.section(kind, {vtk_array("connectivity", p.connectivity), vtk_array("offsets", p.offsets)}, "      ");
  s += "    </Piece>\n  </PolyData>\n";
  return s + ap.footer();
}

std::string vti_text(const VtkImageData& img, bool compress) {
  Appender ap(compress);
  const std::string extent = fmt::format("0 {} 0 {} 0 {}", img.cells[0], img.cells[1], img.cells[2]);
  std::string s = ap.header("ImageData");
  s += fmt::format("  <ImageData WholeExtent=\"{}\" Origin=\"{:.17g} {:.17g} {:.17g}\" Spacing=\"{:.17g} {:.17g} {:.17g}\">\n",
                   extent, img.origin[0], img.origin[1], img.origin[2], img.spacing[0], img.spacing[1], img.spacing[2]);
  s += ap.section("FieldData", img.field_data, "    ");
  s += fmt::format("    <Piece Extent=\"{}\">\n", extent);
  s += ap.section("CellData", img.cell_data, "      ");
  s += "    </Piece>\n  </ImageData>\n";
  return s + ap.footer();
}

std::string pvd_text(const std::vector<std::pair<double, std::string>>& steps) {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
                  "  <Collection>\n";
  for (const auto& [t, file] : steps)
    s += fmt::format("    <DataSet timestep=\"{:.9g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, file);
  return s + "  </Collection>\n</VTKFile>\n";
}

std::vector<std::pair<double, std::string>> read_pvd(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::pair<double, std::string>> steps;
  const std::regex step_re(R"(<DataSet timestep=\"([^\"]*)\"[^>]*file=\"([^\"]*)\")");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, step_re)) steps.emplace_back(std::stod(m[1]), m[2]);
  }
  return steps;
}

VtkPolyData read_vtp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string file = ss.str();
  const size_t appended = file.find("<AppendedData");
  const size_t data = appended == std::string::npos ? std::string::npos : file.find('_', appended);
  if (data == std::string::npos) throw std::runtime_error(path + ": not a .vtp with appended data written by sipdem");
  const std::string head = file.substr(0, appended);
  const bool compressed = head.find("vtkZLibDataCompressor") != std::string::npos;

  VtkPolyData p;
  const std::regex tag_re(R"(<(/?)(\w+)([^>]*)>)"), attr_re(R"((\w+)=\"([^\"]*)\")");
  std::string section;
  for (auto it = std::sregex_iterator(head.begin(), head.end(), tag_re); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[2];
    if (name != "DataArray") {
      section = (*it)[1] == "/" ? "" : name;
      continue;
    }
    std::map<std::string, std::string> at;
    const std::string attrs = (*it)[3];
    for (auto a = std::sregex_iterator(attrs.begin(), attrs.end(), attr_re); a != std::sregex_iterator(); ++a)
      at[(*a)[1]] = (*a)[2];
    VtkArray arr{at["Name"], at["type"], at.count("NumberOfComponents") ? std::stoi(at["NumberOfComponents"]) : 1,
                 decode(file, data + 1 + std::stoull(at["offset"]), compressed, path)};
    if (section == "FieldData") p.field_data.push_back(std::move(arr));
    else if (section == "PointData") p.point_data.push_back(std::move(arr));
    else if (section == "CellData") p.cell_data.push_back(std::move(arr));
    else if (section == "Points") p.points = values_of<double>(arr);
    else if (arr.name == "connectivity") p.connectivity = values_of<int64_t>(arr);
    else if (arr.name == "offsets") p.offsets = values_of<int64_t>(arr);
    if (section == "Lines") p.cell_kind = VtkCells::lines;
    if (section == "Verts") p.cell_kind = VtkCells::verts;
  }
  return p;
}

}  // namespace sipdem
