#include "vtk.hpp"

#include <bit>
#include <cstdio>
#include <cstring>
#include <system_error>
#include <type_traits>

#include "io_error.hpp"
#include "run_folder.hpp"

namespace sph::io {

namespace fs = std::filesystem;

namespace {

const char* byte_order() {
  return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
}

/// The appended block: each array as a UInt64 byte count followed by its bytes.
class AppendedData {
 public:
  /// Appends one array; returns its offset (from the first byte after the '_').
  template <class T>
  std::uint64_t add(const std::vector<T>& values) {
    const std::uint64_t offset = bytes_.size();
    const std::uint64_t size = values.size() * sizeof(T);
    append(&size, sizeof size);
    if (size > 0) append(values.data(), size);
    return offset;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void append(const void* data, std::size_t size) {
    bytes_.append(static_cast<const char*>(data), size);
  }
  std::string bytes_;
};

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

}  // namespace

std::string vtk_relative_name(std::int64_t step) {
  char name[64];
  std::snprintf(name, sizeof name, "vtk/particles_%06lld.vtp", static_cast<long long>(step));
  return name;
}

fs::path vtk_path(const fs::path& dir, std::int64_t step) {
  return dir / vtk_relative_name(step);
}

namespace {

template <class T>
const char* vtk_type() {
  if constexpr (std::is_same_v<T, double>) {
    return "Float64";
  } else if constexpr (std::is_same_v<T, std::uint32_t>) {
    return "UInt32";
  } else if constexpr (std::is_same_v<T, std::int64_t>) {
    return "Int64";
  } else {
    static_assert(std::is_same_v<T, ParticleKind>);  // written as its uint8 value
    return "UInt8";
  }
}

std::string array_line(const char* type, const char* name, int components, std::uint64_t offset) {
  std::string line = "        <DataArray type=\"";
  line.append(type).append("\" Name=\"").append(name).append("\"");
  if (components > 1) line.append(" NumberOfComponents=\"").append(std::to_string(components));
  if (components > 1) line.append("\"");
  line.append(" format=\"appended\" offset=\"").append(std::to_string(offset)).append("\"/>\n");
  return line;
}

/// The particles' arrays in id order, as kParticleFields says VTK shows them: the point
/// data (scalars, and vectors (x, y, 0) from component pairs) into `point_data`, the points
/// (x, y, 0) into `points`, their blocks appended to `data` in that order.
struct VtkArrays {
  const Particles& p;
  const std::vector<std::size_t>& by_id;
  AppendedData& data;
  std::string point_data, points;
  std::vector<double> pending_x;  ///< the x component of the vector being assembled

  template <class T>
  std::vector<T> in_id_order(const std::vector<T>& values) const {
    std::vector<T> out(by_id.size());
    for (std::size_t k = 0; k < by_id.size(); ++k)
      out[k] = values[by_id[k]];
    return out;
  }

  template <class Field>
  void operator()(const Field& field) {
    const auto& values = p.*field.member;
    switch (field.vtk) {
      case VtkShown::no:
        return;
      case VtkShown::scalar:
        point_data.append(array_line(vtk_type<typename Field::Element>(), field.vtk_name, 1,
                                     data.add(in_id_order(values))));
        return;
      case VtkShown::vector_x:
      case VtkShown::point_x:
        if constexpr (std::is_same_v<typename Field::Element, double>)
          pending_x = in_id_order(values);
        return;
      case VtkShown::vector_y:
      case VtkShown::point_y:
        if constexpr (std::is_same_v<typename Field::Element, double>) {
          std::vector<double> xyz(3 * by_id.size(), 0.0);
          for (std::size_t k = 0; k < by_id.size(); ++k) {
            xyz[3 * k] = pending_x[k];
            xyz[3 * k + 1] = values[by_id[k]];
          }
          std::string& to = field.vtk == VtkShown::vector_y ? point_data : points;
          to.append(array_line("Float64", field.vtk_name, 3, data.add(xyz)));
        }
        return;
    }
  }
};

}  // namespace

std::string encode_vtp(const Particles& p, double time) {
  const std::size_t n = p.size();
  std::vector<std::size_t> by_id(n);
  for (std::size_t i = 0; i < n; ++i)
    by_id[p.id[i]] = i;
  AppendedData data;
  // Point data first, then the points: the order of the blocks in the appended data.
  VtkArrays arrays{p, by_id, data, {}, {}, {}};
  for_each_particle_field([&](const auto& field) {
    if (field.vtk != VtkShown::point_x && field.vtk != VtkShown::point_y) arrays(field);
  });
  for_each_particle_field([&](const auto& field) {
    if (field.vtk == VtkShown::point_x || field.vtk == VtkShown::point_y) arrays(field);
  });
  std::vector<std::int64_t> connectivity(n), offsets(n);
  for (std::size_t k = 0; k < n; ++k) {
    connectivity[k] = static_cast<std::int64_t>(k);
    offsets[k] = static_cast<std::int64_t>(k + 1);
  }
  std::string xml;
  xml.append("<?xml version=\"1.0\"?>\n")
      .append("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"")
      .append(byte_order())
      .append("\" header_type=\"UInt64\">\n")
      .append("  <PolyData>\n")
      .append("    <FieldData>\n")
      .append(
          "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
          "format=\"ascii\">")
      .append(number(time))
      .append("</DataArray>\n")
      .append("    </FieldData>\n")
      .append("    <Piece NumberOfPoints=\"")
      .append(std::to_string(n))
      .append("\" NumberOfVerts=\"")
      .append(std::to_string(n))
      .append("\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n")
      .append("      <PointData Scalars=\"density\" Vectors=\"velocity\">\n");
  xml.append(arrays.point_data);
  xml.append("      </PointData>\n      <Points>\n");
  xml.append(arrays.points);
  xml.append("      </Points>\n      <Verts>\n");
  xml.append(array_line(vtk_type<std::int64_t>(), "connectivity", 1, data.add(connectivity)));
  xml.append(array_line(vtk_type<std::int64_t>(), "offsets", 1, data.add(offsets)));
  xml.append("      </Verts>\n    </Piece>\n  </PolyData>\n")
      .append("  <AppendedData encoding=\"raw\">\n   _")
      .append(data.bytes())
      .append("\n  </AppendedData>\n</VTKFile>\n");
  return xml;
}

std::string encode_pvd(const std::vector<VtkStep>& steps) {
  std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" ";
  xml.append("byte_order=\"").append(byte_order()).append("\">\n  <Collection>\n");
  for (const VtkStep& s : steps) {
    xml.append("    <DataSet timestep=\"")
        .append(number(s.time))
        .append("\" group=\"\" part=\"0\" file=\"")
        .append(vtk_relative_name(s.step))
        .append("\"/>\n");
  }
  xml.append("  </Collection>\n</VTKFile>\n");
  return xml;
}

VtkSeries::VtkSeries(fs::path dir, std::vector<VtkStep> steps)
    : dir_(std::move(dir)), steps_(std::move(steps)) {
  make_run_subfolder(dir_ / "vtk");  // never through a link planted in the folder
}

void VtkSeries::write(const Particles& particles, std::int64_t step, double time) {
  write_file_atomically(vtk_path(dir_, step), encode_vtp(particles, time));
  if (!steps_.empty() && steps_.back().step == step) {
    steps_.back().time = time;
  } else {
    steps_.push_back({step, time});
  }
  write_collection();
}

void VtkSeries::write_collection() const {
  write_file_atomically(dir_ / "particles.pvd", encode_pvd(steps_));
}

}  // namespace sph::io
