// The only translation unit of helicam that includes CGAL for mesh checks.
#include "helicam/mesh/mesh_check.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <map>
#include <utility>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

namespace helicam::mesh {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Surface = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

/// Edges of the soup that only one triangle uses.
std::size_t soup_border_edges(const std::vector<std::array<std::size_t, 3>>& polygons) {
  std::map<std::pair<std::size_t, std::size_t>, int> uses;
  for (const auto& t : polygons) {
    for (int k = 0; k < 3; ++k) {
      const std::size_t a = t[k], b = t[(k + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  return static_cast<std::size_t>(std::count_if(uses.begin(), uses.end(), [](const auto& e) { return e.second == 1; }));
}

}  // namespace

MeshCheck check_mesh(const TriMesh& mesh, const MeshCheckOptions& options) {
  MeshCheck out;
  std::vector<Point> points;
  points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::array<std::size_t, 3>> polygons;
  polygons.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const std::array<std::size_t, 3> p{static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                                       static_cast<std::size_t>(t[2])};
    const bool repeated = p[0] == p[1] || p[1] == p[2] || p[0] == p[2];
    const bool in_range = std::all_of(p.begin(), p.end(), [&](std::size_t i) { return i < points.size(); });
    if (!in_range) return out;  // not even a soup over these vertices
    if (repeated || CGAL::collinear(points[p[0]], points[p[1]], points[p[2]])) ++out.degenerate_triangles;
    polygons.push_back(p);
  }

  out.polygon_mesh = PMP::is_polygon_soup_a_polygon_mesh(polygons);
  if (!out.polygon_mesh) {
    out.border_edges = soup_border_edges(polygons);
    out.area_mm2 = area_mm2(mesh);
    return out;
  }
  Surface surface;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, surface);
  out.polygon_mesh = CGAL::is_valid_polygon_mesh(surface);
  for (const auto h : halfedges(surface)) {
    if (CGAL::is_border(h, surface)) ++out.border_edges;
  }
  out.closed = CGAL::is_closed(surface);
  auto component = surface.add_property_map<Surface::Face_index, std::size_t>("f:component", 0).first;
  out.connected_components = PMP::connected_components(surface, component);
  out.area_mm2 = CGAL::to_double(PMP::area(surface));
  if (out.closed) {
    out.outward_oriented = PMP::is_outward_oriented(surface);
    out.volume_mm3 = CGAL::to_double(PMP::volume(surface));
  }
  if (options.self_intersections) out.self_intersecting = PMP::does_self_intersect(surface);
  return out;
}

}  // namespace helicam::mesh
