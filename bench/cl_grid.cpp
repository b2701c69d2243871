// helicam_cl_grid: helicam's side of the comparison with OpenCAMLib (bench/compare_opencamlib.py). On one wave of
// the D2 cam face meshed with about --triangles triangles: fixed-axis (3-axis) ball CL points over a polar grid,
// computed on the exact surface (toolpath::drop_cutter) and gouge-checked against the mesh (an early-exit query: is
// any triangle within R - tolerance of the ball centre?), timed on 1 and more threads; their error against the
// reference answer (cl_reference.hpp); the mesh written as binary STL and the reference heights of the peer's
// (coarser) grid written as CSV for the peer. Prints one JSON object. Options: see usage().

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cl_reference.hpp"
#include "helicam/collision/ball_index.hpp"
#include "helicam/core/parallel.hpp"
#include "helicam/mesh/stl.hpp"
#include "helicam/surface/part_faces.hpp"
#include "helicam/toolpath/drop_cutter.hpp"
#include "d2_design.hpp"
#include "polar_grid.hpp"
#include "wave_mesh.hpp"

namespace {

using namespace helicam;
using Clock = std::chrono::steady_clock;

const char* usage() {
  return "usage: helicam_cl_grid [--triangles N] [--rows N --columns N] [--peer-rows N --peer-columns N]\n"
         "                       [--threads 1,2] [--repeat N] [--radius MM] [--gouge-tolerance MM] [--normal-cells N]\n"
         "                       [--stl FILE] [--peer-grid FILE]\n";
}

struct Options {
  std::size_t triangles = 20000;
  int rows = 200, columns = 4000;          // helicam's grid (timed)
  int peer_rows = 20, peer_columns = 200;  // the peer's grid (reference heights written for it)
  std::vector<int> threads{1, 2};
  int repeat = 3;
  double radius_mm = 3.0;
  double gouge_tolerance_mm = 1e-3;
  collision::BallIndexOptions index;
  std::string stl, peer_grid;
};

Options parse(int argc, char** argv) {
  std::map<std::string, std::string> kv;
  for (int i = 1; i < argc; i += 2) {
    const std::string key = argv[i];
    if (key.rfind("--", 0) != 0 || i + 1 >= argc) throw std::invalid_argument(usage());
    kv[key.substr(2)] = argv[i + 1];
  }
  Options o;
  for (const auto& [k, v] : kv) {
    if (k == "triangles") o.triangles = std::stoull(v);
    else if (k == "rows") o.rows = std::stoi(v);
    else if (k == "columns") o.columns = std::stoi(v);
    else if (k == "peer-rows") o.peer_rows = std::stoi(v);
    else if (k == "peer-columns") o.peer_columns = std::stoi(v);
    else if (k == "repeat") o.repeat = std::max(1, std::stoi(v));
    else if (k == "radius") o.radius_mm = std::stod(v);
    else if (k == "gouge-tolerance") o.gouge_tolerance_mm = std::stod(v);
    else if (k == "normal-cells") o.index.normal_cells = std::stoi(v);
    else if (k == "stl") o.stl = v;
    else if (k == "peer-grid") o.peer_grid = v;
    else if (k == "threads") {
      o.threads.clear();
      for (std::size_t a = 0; a < v.size();) {
        const std::size_t b = std::min(v.find(',', a), v.size());
        o.threads.push_back(std::stoi(v.substr(a, b - a)));
        a = b + 1;
      }
    } else {
      throw std::invalid_argument("unknown option --" + k + "\n" + usage());
    }
  }
  if (o.rows < 2 || o.columns < 2 || o.peer_rows < 2 || o.peer_columns < 2) throw std::invalid_argument(usage());
  return o;
}

using bench::d2;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct ErrorStats {
  double max_mm = 0.0, rms_mm = 0.0;
};
ErrorStats errors(const std::vector<double>& z, const std::vector<double>& ref) {
  ErrorStats e;
  double sum = 0.0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double d = std::abs(z[i] - ref[i]);
    e.max_mm = std::max(e.max_mm, d);
    sum += d * d;
  }
  e.rms_mm = std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, z.size())));
  return e;
}

std::vector<double> reference(const surface::PartFaces& part, const std::vector<Eigen::Vector2d>& pts, double R) {
  std::vector<double> z(pts.size());
  core::parallel_for(pts.size(), 0, [&](std::size_t i) {
    z[i] = bench::reference_drop_z(part, pts[i].x(), pts[i].y(), R).value();
  });
  return z;
}

int run(const Options& o) {
  const surface::PartFaces part = surface::wave_generator_faces(d2());
  const double R = o.radius_mm;
  toolpath::Tool ball;
  ball.radius_mm = R;
  const Eigen::Vector2d sector = bench::cam_wave_sector(part, 2);  // D2: U = 2 waves
  const double phi0 = sector[0], phi1 = sector[1];

  Clock::time_point t = Clock::now();
  bench::WaveMeshOptions mo;
  mo.phi_begin_rad = phi0;
  mo.phi_end_rad = phi1;
  mo.target_triangles = o.triangles;
  const mesh::TessellationResult tess = bench::wave_mesh(part, mo);
  const double mesh_s = seconds_since(t);
  if (!(o.gouge_tolerance_mm > tess.max_deviation_mm)) {
    throw std::invalid_argument(fmt::format("--gouge-tolerance {} mm must exceed the mesh deviation {} mm",
                                            o.gouge_tolerance_mm, tess.max_deviation_mm));
  }
  if (!o.stl.empty()) mesh::write_stl(tess.mesh, o.stl, "D2 cam, one wave");

  t = Clock::now();
  const collision::BallIndex index(tess.mesh, o.index);
  const double index_s = seconds_since(t);

  const std::vector<Eigen::Vector2d> pts = bench::polar_grid(part, phi0, phi1, R, o.rows, o.columns);
  const std::size_t n = pts.size();
  const double check_radius = R - o.gouge_tolerance_mm;
  std::vector<double> z(n);
  std::vector<char> gouge(n);
  // The timed work per point: the exact CL, then the early-exit ball query against the mesh.
  const auto cl_and_check = [&](std::size_t i) {
    const std::optional<toolpath::DropContact> c = toolpath::drop_cutter(part, pts[i].x(), pts[i].y(), ball);
    z[i] = c->center_mm.z();
    gouge[i] = index.ball_meets_mesh(c->center_mm, check_radius) ? 1 : 0;
  };
  std::string runs;
  for (const int threads : o.threads) {
    double best = 1e300;
    for (int k = 0; k < o.repeat; ++k) {
      t = Clock::now();
      core::parallel_for(n, threads, cl_and_check, 1024);
      best = std::min(best, seconds_since(t));
    }
    runs += fmt::format("{}{{\"threads\": {}, \"seconds\": {:.6f}, \"points_per_s\": {:.1f}}}", runs.empty() ? "" : ", ",
                        threads, best, static_cast<double>(n) / best);
  }
  std::size_t gouges = 0;
  for (const char g : gouge) gouges += static_cast<std::size_t>(g);

  // The check can fail: every pose moved 2 tolerances deeper along its contact normal must read as a gouge.
  std::vector<char> caught(n);
  core::parallel_for(n, 0, [&](std::size_t i) {
    const std::optional<toolpath::DropContact> c = toolpath::drop_cutter(part, pts[i].x(), pts[i].y(), ball);
    const Eigen::Vector3d normal = (c->center_mm - c->contact_mm) / R;
    caught[i] = index.ball_meets_mesh(c->center_mm - 2.0 * o.gouge_tolerance_mm * normal, check_radius) ? 1 : 0;
  });
  std::size_t deep_caught = 0;
  for (const char g : caught) deep_caught += static_cast<std::size_t>(g);

  const ErrorStats dense = errors(z, reference(part, pts, R));

  const std::vector<Eigen::Vector2d> peer = bench::polar_grid(part, phi0, phi1, R, o.peer_rows, o.peer_columns);
  const std::vector<double> peer_ref = reference(part, peer, R);
  std::vector<double> peer_z(peer.size());
  for (std::size_t i = 0; i < peer.size(); ++i) peer_z[i] = toolpath::drop_cutter(part, peer[i].x(), peer[i].y(), ball)->center_mm.z();
  const ErrorStats peer_err = errors(peer_z, peer_ref);
  if (!o.peer_grid.empty()) {
    std::ofstream f(o.peer_grid);
    f << "x_mm,y_mm,z_center_mm\n";
    for (std::size_t i = 0; i < peer.size(); ++i) f << fmt::format("{:.17g},{:.17g},{:.17g}\n", peer[i].x(), peer[i].y(), peer_ref[i]);
    if (!f) throw std::runtime_error("cannot write " + o.peer_grid);
  }

  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  fmt::print(
      "{{\"triangles\": {}, \"mesh_deviation_mm\": {:.3e}, \"gouge_tolerance_mm\": {:.3e}, \"radius_mm\": {}, "
      "\"mesh_s\": {:.4f}, \"index_build_s\": {:.4f}, \"index_groups\": {}, \"points\": {}, \"runs\": [{}], \"gouges\": {}, "
      "\"deep_poses_caught\": {}, \"cl_error_max_mm\": {:.3e}, \"cl_error_rms_mm\": {:.3e}, \"peer_points\": {}, "
      "\"peer_cl_error_max_mm\": {:.3e}, \"peer_cl_error_rms_mm\": {:.3e}, \"peak_rss_mb\": {:.1f}}}\n",
      tess.mesh.triangles.size(), tess.max_deviation_mm, o.gouge_tolerance_mm, R, mesh_s, index_s, index.group_count(), n, runs, gouges,
      deep_caught, dense.max_mm, dense.rms_mm, peer.size(), peer_err.max_mm, peer_err.rms_mm,
      static_cast<double>(ru.ru_maxrss) / 1024.0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "helicam_cl_grid: %s\n", e.what());
    return 2;
  }
}
