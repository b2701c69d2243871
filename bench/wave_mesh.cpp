#include "wave_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "helicam/core/units.hpp"

namespace helicam::bench {

int flank_at(const surface::PartFaces& part, double& phi) {
  for (std::size_t k = 0; k < part.flanks.size(); ++k) {
    const surface::HelicoidFlank& f = part.flanks[k].surface;
    if (f.outward != 1) continue;
    const double mid = 0.5 * (f.domain.phi_min_rad + f.domain.phi_max_rad);
    const double shifted = phi + core::two_pi * std::round((mid - phi) / core::two_pi);
    if (shifted >= f.domain.phi_min_rad - 1e-12 && shifted <= f.domain.phi_max_rad + 1e-12) {
      phi = shifted;
      return static_cast<int>(k);
    }
  }
  return -1;
}

mesh::TessellationResult wave_mesh(const surface::PartFaces& part, const WaveMeshOptions& o) {
  if (!part.full_turn) throw std::invalid_argument("wave_mesh: the part must go all round");
  const double span = o.phi_end_rad - o.phi_begin_rad;
  if (!(span > 0.0) || span > core::two_pi + 1e-12 || o.target_triangles < 2) {
    throw std::invalid_argument("wave_mesh: empty sector or too few triangles");
  }
  // Angular breakpoints: the sector's ends and every flank end inside it.
  std::vector<double> breaks{o.phi_begin_rad, o.phi_end_rad};
  for (const surface::Flank& f : part.flanks) {
    for (const double end : {f.surface.domain.phi_min_rad, f.surface.domain.phi_max_rad}) {
      const double a = end + core::two_pi * std::ceil((o.phi_begin_rad - end) / core::two_pi);
      if (a > o.phi_begin_rad + 1e-9 && a < o.phi_end_rad - 1e-9) breaks.push_back(a);
    }
  }
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end(), [](double a, double b) { return b - a < 1e-9; }), breaks.end());

  // Nearly square cells at the mid radius: rows * columns = target / 2, columns / rows = arc / width.
  const double width = part.r_outer_mm - part.r_inner_mm;
  const double arc = span * 0.5 * (part.r_inner_mm + part.r_outer_mm);
  const double cells = 0.5 * static_cast<double>(o.target_triangles);
  const int rows = std::max(1, static_cast<int>(std::lround(std::sqrt(cells * width / arc))));
  const double dphi = span / (cells / rows);
  std::vector<double> phis{breaks.front()};
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::lround((breaks[i + 1] - breaks[i]) / dphi)));
    for (int j = 1; j <= n; ++j) phis.push_back(breaks[i] + (breaks[i + 1] - breaks[i]) * j / n);
  }
  const int columns = static_cast<int>(phis.size()) - 1;

  mesh::TessellationResult out;
  out.phi_intervals = columns;
  out.r_intervals_upper = rows;
  mesh::TriMesh& m = out.mesh;
  m.vertices.reserve(static_cast<std::size_t>(rows + 1) * (columns + 1));
  std::vector<int> column_flank(static_cast<std::size_t>(columns));
  for (int j = 0; j < columns; ++j) {
    double mid = 0.5 * (phis[j] + phis[j + 1]);
    column_flank[j] = flank_at(part, mid);
    if (column_flank[j] < 0) throw std::invalid_argument("wave_mesh: a column of the sector has no upward flank");
  }
  for (int i = 0; i <= rows; ++i) {
    const double r = i == rows ? part.r_outer_mm : part.r_inner_mm + width * i / rows;
    for (int j = 0; j <= columns; ++j) {
      double phi = phis[j];
      const int k = flank_at(part, phi);
      const Eigen::Vector3d x = part.flanks[k].surface.point(r, phi);
      m.vertices.emplace_back(static_cast<float>(x.x()), static_cast<float>(x.y()), static_cast<float>(x.z()));
    }
  }
  const auto v = [&](int i, int j) { return i * (columns + 1) + j; };
  m.triangles.reserve(2 * static_cast<std::size_t>(rows) * columns);
  out.triangle_faces.reserve(m.triangles.capacity());
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < columns; ++j) {
      const mesh::FaceRef face{mesh::FaceKind::Flank, column_flank[j]};
      // Counter-clockwise seen from above (r and phi increasing form a right-handed pair with +z);
      // diagonals alternate in a checkerboard.
      if ((i + j) % 2 == 0) {
        m.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
        m.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
      } else {
        m.triangles.push_back({v(i, j), v(i + 1, j), v(i, j + 1)});
        m.triangles.push_back({v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
      }
      out.triangle_faces.push_back(face);
      out.triangle_faces.push_back(face);
    }
  }

  const std::size_t n = m.triangles.size();
  const std::size_t stride = std::max<std::size_t>(1, n / std::max<std::size_t>(1, o.deviation_samples));
  for (std::size_t t = 0; t < n; t += stride) {
    const auto& tri = m.triangles[t];
    const surface::HelicoidFlank& f = part.flanks[out.triangle_faces[t].flank].surface;
    const Eigen::Vector3d& a = m.vertices[tri[0]];
    const Eigen::Vector3d& b = m.vertices[tri[1]];
    const Eigen::Vector3d& c = m.vertices[tri[2]];
    for (const Eigen::Vector3d& q : {Eigen::Vector3d((a + b + c) / 3.0), Eigen::Vector3d(0.5 * (a + b)),
                                     Eigen::Vector3d(0.5 * (b + c)), Eigen::Vector3d(0.5 * (c + a))}) {
      const double d = f.closest_point(q).distance_mm;
      if (d > out.max_deviation_mm) {
        out.max_deviation_mm = d;
        out.worst_face = out.triangle_faces[t];
      }
    }
  }
  return out;
}

}  // namespace helicam::bench
