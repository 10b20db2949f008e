#include "io/vtu_writer.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <sstream>

#include "analysis/backbone.hpp"
#include "analysis/mobilization.hpp"
#include "contact/static_forces.hpp"
#include "io/state_io.hpp"

namespace granpack {

namespace {
// 17 significant digits: ParaView reads back the same double.
std::string exact(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

template <class Range, class Write>
void data_array(std::ostream& out, const char* type, const char* name, int components,
                const Range& values, Write write) {
  out << "        <DataArray type=\"" << type << "\" Name=\"" << name
      << "\" NumberOfComponents=\"" << components << "\" format=\"ascii\">\n";
  for (const auto& v : values) {
    out << "         ";
    write(out, v);
    out << '\n';
  }
  out << "        </DataArray>\n";
}

void write_vec(std::ostream& out, const Vec3& v) {
  out << exact(v[0]) << ' ' << exact(v[1]) << ' ' << exact(v[2]);
}

// The cells of an UnstructuredGrid: `points_per_cell` consecutive points each, of VTK type
// `cell_type` (1 vertex, 3 line).
void cells(std::ostream& out, int n_cells, int points_per_cell, int cell_type) {
  out << "      <Cells>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (int k = 0; k < n_cells * points_per_cell; ++k) out << (k % 12 ? " " : "\n         ") << k;
  out << "\n        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (int k = 1; k <= n_cells; ++k) out << (k % 12 != 1 ? " " : "\n         ") << k * points_per_cell;
  out << "\n        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (int k = 0; k < n_cells; ++k) out << (k % 12 ? " " : "\n         ") << cell_type;
  out << "\n        </DataArray>\n      </Cells>\n";
}

void header(std::ostream& out, std::size_t points, std::size_t n_cells) {
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\""
      << points << "\" NumberOfCells=\"" << n_cells << "\">\n";
}

const char* kFooter = "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";

std::string grains_vtu(const Packing& p, const ContactForces& f, const Backbone& b) {
  std::vector<int> coordination(p.size(), 0);
  for (std::size_t c = 0; c < f.size(); ++c)
    if (f.normal_force[c] > 0.0) ++coordination[f.i[c]], ++coordination[f.j[c]];
  std::vector<Vec3> force, moment;
  accumulate_grain_loads(p, f, force, moment);
  std::vector<Vec3> x(p.size());
  for (int k = 0; k < p.size(); ++k)
    x[k] = p.position[k] + (p.has_fine_positions() ? p.position_fine[k] : Vec3::Zero());
  std::ostringstream out;
  header(out, p.size(), p.size());
  out << "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  data_array(out, "Float64", "radius", 1, p.radius, [](std::ostream& o, double r) { o << exact(r); });
  data_array(out, "Float64", "velocity", 3, p.velocity, write_vec);
  data_array(out, "Int32", "coordination", 1, coordination, [](std::ostream& o, int z) { o << z; });
  data_array(out, "UInt8", "rattler", 1, b.is_rattler, [](std::ostream& o, char r) { o << int(r != 0); });
  data_array(out, "Float64", "net_force", 1, force, [](std::ostream& o, const Vec3& v) { o << exact(v.norm()); });
  out << "      </PointData>\n      <Points>\n";
  data_array(out, "Float64", "Points", 3, x, write_vec);
  out << "      </Points>\n";
  cells(out, p.size(), 1, 1);
  out << kFooter;
  return out.str();
}

std::string contacts_vtu(const Packing& p, const ContactForces& f) {
  const double mu = p.material.friction;
  std::vector<Vec3> ends;
  std::vector<double> tangential(f.size()), mobilisation(f.size());
  std::vector<int> sliding(f.size());
  for (std::size_t c = 0; c < f.size(); ++c) {
    const Vec3 xi = p.position[f.i[c]];
    ends.push_back(xi);
    ends.push_back(xi + f.branch[c]);  // j's image nearest to i
    tangential[c] = f.tangential[c].norm();
    const double m = mobilization(tangential[c], f.normal_force[c], mu);
    mobilisation[c] = std::isnan(m) ? 0.0 : m;
    sliding[c] = is_sliding(tangential[c], f.normal_force[c], mu);
  }
  const auto number = [](std::ostream& o, double v) { o << exact(v); };
  const auto integer = [](std::ostream& o, int v) { o << v; };
  std::ostringstream out;
  header(out, ends.size(), f.size());
  out << "      <CellData Scalars=\"N\">\n";
  data_array(out, "Int32", "i", 1, f.i, integer);
  data_array(out, "Int32", "j", 1, f.j, integer);
  data_array(out, "Float64", "N", 1, f.normal_force, number);
  data_array(out, "Float64", "T", 1, tangential, number);
  data_array(out, "Float64", "mobilization", 1, mobilisation, number);
  data_array(out, "UInt8", "sliding", 1, sliding, integer);
  out << "      </CellData>\n      <Points>\n";
  data_array(out, "Float64", "Points", 3, ends, write_vec);
  out << "      </Points>\n";
  cells(out, static_cast<int>(f.size()), 2, 3);
  out << kFooter;
  return out.str();
}
}  // namespace

bool is_vtu_path(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".vtu";
}

std::string contacts_vtu_path(const std::string& path) {
  const std::string stem = is_vtu_path(path) ? path.substr(0, path.size() - 4) : path;
  return stem + "-contacts.vtu";
}

void write_vtu(const Packing& packing, const std::string& path) {
  packing.validate();
  const ContactForces f = compute_static_forces(packing);
  const Backbone b = find_backbone(packing, f);
  write_text_atomic(path, grains_vtu(packing, f, b));
  write_text_atomic(contacts_vtu_path(path), contacts_vtu(packing, f));
}

void write_pvd(const std::vector<PvdEntry>& entries, const std::string& path) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" "
         "byte_order=\"LittleEndian\">\n  <Collection>\n";
  for (const PvdEntry& e : entries)
    out << "    <DataSet timestep=\"" << exact(e.time) << "\" part=\"" << e.part
        << "\" file=\"" << e.file << "\"/>\n";
  out << "  </Collection>\n</VTKFile>\n";
  write_text_atomic(path, out.str());
}

}  // namespace granpack
