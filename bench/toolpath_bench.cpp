// Kernels and whole steps of the D2 finishing job: flank evaluation, CL poses (5-axis planning and the 3-axis
// drop), gouge/collision queries (per mesh size), G-code emission, simulation, the whole job, and how planning
// grows with the scallop target and the tooth count. Items/s are reported by Google Benchmark; every benchmark
// also reports the process's peak resident memory so far (counter peak_MB; run one benchmark per process, with
// --benchmark_filter, for a figure of its own).

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <map>
#include <memory>
#include <random>

#include "helicam/collision/ball_index.hpp"
#include "helicam/collision/check_toolpath.hpp"
#include "helicam/collision/gouge_checker.hpp"
#include "helicam/mesh/tessellate.hpp"
#include "helicam/surface/part_faces.hpp"
#include "helicam/post/gcode.hpp"
#include "helicam/post/machine.hpp"
#include "helicam/post/moves.hpp"
#include "helicam/post/program.hpp"
#include "helicam/toolpath/drop_cutter.hpp"
#include "helicam/toolpath/plan.hpp"
#include "helicam/verify/positions.hpp"
#include "helicam/verify/simulation.hpp"
#include "d2_design.hpp"
#include "polar_grid.hpp"
#include "wave_mesh.hpp"

namespace {

using namespace helicam;

/// Peak resident memory of the process so far, as counter peak_MB.
void report_memory(benchmark::State& state) {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  state.counters["peak_MB"] = static_cast<double>(ru.ru_maxrss) / 1024.0;
}

using bench::d2;

toolpath::Tool ball(double radius_mm) {
  toolpath::Tool t;
  t.radius_mm = radius_mm;
  t.flute_length_mm = 3.0 * radius_mm;
  t.neck_radius_mm = 0.9 * radius_mm;
  t.neck_length_mm = 8.0;
  t.shank_radius_mm = std::max(1.5, radius_mm);
  t.shank_length_mm = 20.0;
  return t;
}

/// The D2 gear, its checker and its finishing path with a ball of R = 0.5, built once.
struct GearJob {
  surface::PartFaces part = surface::end_face_gear_faces(d2());
  collision::GougeChecker checker{part, mesh::tessellate(part)};
  toolpath::Tool tool = ball(0.5);
  toolpath::Toolpath path = [this] {
    toolpath::PlanOptions o;
    o.axis = toolpath::GrooveBisector{};
    o.r_max_mm = 31.0;
    return toolpath::plan_finishing(part, tool, o).path;
  }();
};

GearJob& gear_job() {
  static GearJob job;
  return job;
}

void BM_FlankPointNormal(benchmark::State& state) {
  const surface::PartFaces cam = surface::wave_generator_faces(d2());
  const surface::HelicoidFlank& f = cam.flanks[0].surface;
  double r = 30.0;
  double phi = 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.point(r, phi) + f.normal(r, phi));
    phi += 1e-6;
  }
  state.SetItemsProcessed(state.iterations());
  report_memory(state);
}
BENCHMARK(BM_FlankPointNormal);

void BM_ClosestPoint(benchmark::State& state) {
  const surface::PartFaces gear = surface::end_face_gear_faces(d2());
  const surface::HelicoidFlank& f = gear.flanks[0].surface;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (auto _ : state) {
    const Eigen::Vector3d q = f.point(37.0, 0.05) + Eigen::Vector3d(u(rng), u(rng), u(rng));
    benchmark::DoNotOptimize(f.closest_point(q));
  }
  state.SetItemsProcessed(state.iterations());
  report_memory(state);
}
BENCHMARK(BM_ClosestPoint);

void BM_PlanD2(benchmark::State& state) {
  const drive::DriveDesign d = d2();
  const surface::PartFaces part =
      state.range(0) == 0 ? surface::wave_generator_faces(d) : surface::end_face_gear_faces(d);
  const toolpath::Tool tool = ball(state.range(0) == 0 ? 3.0 : 0.5);
  std::size_t poses = 0;
  for (auto _ : state) {
    const toolpath::PlanResult r = toolpath::plan_finishing(part, tool, {});
    poses = r.path.poses.size();
    benchmark::DoNotOptimize(r.stats.pass_length_mm);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * poses));
  state.SetLabel(state.range(0) == 0 ? "cam R3, poses/s" : "gear R0.5, poses/s");
  report_memory(state);
}
BENCHMARK(BM_PlanD2)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// Poses checked per second (ball exact + tool bodies), motion off so the figure is per pose.
void BM_CheckPoses(benchmark::State& state) {
  GearJob& job = gear_job();
  collision::CheckOptions o;
  o.check_motion = false;
  core::Execution execution;
  execution.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(collision::check_toolpath(job.checker, job.path, job.tool, o, execution));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * job.path.poses.size()));
  state.SetLabel(execution.threads == 1 ? "1 thread" : "all threads");
  report_memory(state);
}
BENCHMARK(BM_CheckPoses)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The whole check with motion sampling, positions (poses + motion samples) per second.
void BM_CheckPath(benchmark::State& state) {
  GearJob& job = gear_job();
  core::Execution execution;
  execution.threads = static_cast<int>(state.range(0));
  std::size_t positions = 0;
  for (auto _ : state) {
    const collision::GougeReport r = collision::check_toolpath(job.checker, job.path, job.tool, {}, execution);
    positions = r.poses_checked + r.motion_samples_checked;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * positions));
  state.SetLabel(execution.threads == 1 ? "1 thread, positions/s" : "all threads, positions/s");
  report_memory(state);
}
BENCHMARK(BM_CheckPath)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The D2 cam finishing path (R = 3) and a machine, built once.
struct CamJob {
  surface::PartFaces part = surface::wave_generator_faces(d2());
  toolpath::Tool tool = ball(3.0);
  toolpath::Toolpath path = toolpath::plan_finishing(part, tool, {}).path;
};

CamJob& cam_job() {
  static CamJob job;
  return job;
}

/// Inverse kinematics, interpolation checks and G-code text for the D2 cam on the 4-axis machine (state.range 0)
/// and the trunnion (1); items = motion blocks emitted.
void BM_PostD2Cam(benchmark::State& state) {
  const CamJob& job = cam_job();
  const post::Machine machine = post::read_machine(std::string(HELICAM_SOURCE_DIR) + "/postprocessors/" +
                                                   (state.range(0) == 0 ? "linuxcnc-xyzc" : "linuxcnc-xyzac-trt") +
                                                   ".toml");
  const post::MoveList moves = post::to_moves(job.path);
  std::size_t blocks = 0;
  for (auto _ : state) {
    const post::MachineProgram program = post::make_program(moves, machine);
    benchmark::DoNotOptimize(post::emit_gcode(program, machine).text.size());
    blocks = static_cast<std::size_t>(program.stats.motion_blocks);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * blocks));
  state.SetLabel(machine.name + ", blocks/s");
  report_memory(state);
}
BENCHMARK(BM_PostD2Cam)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// Material removal on a 10 mm square of the D2 cam at the default 0.02 mm grid; items = cells of the square
/// times tool positions that reach it, i.e. stock updates the brute force would do... reported as positions/s.
void BM_SimulateCamPatch(benchmark::State& state) {
  const CamJob& job = cam_job();
  verify::SimulationOptions o;
  o.region = verify::Region{25.0, 35.0, 5.0, 15.0};
  core::Execution execution;
  execution.threads = static_cast<int>(state.range(0));
  const std::vector<verify::ToolPosition> positions =
      verify::positions_along(job.path, verify::motion_step_mm(3.0, 1e-4));
  std::size_t cells = 0;
  for (auto _ : state) {
    verify::HeightField stock = verify::make_stock(job.part, o, execution);
    verify::cut(stock, job.tool, positions, o, execution);
    cells = stock.z_mm.size();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * positions.size()));
  state.counters["cells"] = static_cast<double>(cells);
  state.SetLabel(execution.threads == 1 ? "1 thread, positions/s" : "all threads, positions/s");
  report_memory(state);
}
BENCHMARK(BM_SimulateCamPatch)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();


/// One wave of the D2 cam face meshed with about `triangles` triangles (bench/wave_mesh.hpp), its ball index, and
/// the 3-axis CL poses of a ball of R = 3 dropped on the exact face over a 100 x 2000 polar grid in path order.
struct CamWave {
  surface::PartFaces part = surface::wave_generator_faces(d2());
  double radius_mm = 3.0;
  toolpath::Tool ball = [] {
    toolpath::Tool t;
    t.radius_mm = 3.0;
    return t;
  }();
  mesh::TessellationResult mesh;
  std::unique_ptr<collision::BallIndex> index;
  std::vector<Eigen::Vector2d> grid;
  std::vector<Eigen::Vector3d> centres;

  explicit CamWave(std::size_t triangles) {
    const Eigen::Vector2d sector = bench::cam_wave_sector(part, 2);
    bench::WaveMeshOptions o;
    o.phi_begin_rad = sector[0];
    o.phi_end_rad = sector[1];
    o.target_triangles = triangles;
    mesh = bench::wave_mesh(part, o);
    index = std::make_unique<collision::BallIndex>(mesh.mesh);
    grid = bench::polar_grid(part, sector[0], sector[1], radius_mm, 100, 2000);
    for (const Eigen::Vector2d& p : grid) centres.push_back(toolpath::drop_cutter(part, p.x(), p.y(), ball)->center_mm);
  }
};

CamWave& cam_wave(std::size_t triangles) {
  static std::map<std::size_t, std::unique_ptr<CamWave>> cache;
  auto& w = cache[triangles];
  if (!w) w = std::make_unique<CamWave>(triangles);
  return *w;
}

/// Exact 3-axis ball CL points (toolpath::drop_cutter) on the cam wave's grid; items = CL points.
void BM_DropBall(benchmark::State& state) {
  const CamWave& w = cam_wave(20000);
  std::size_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector2d& p = w.grid[i];
    benchmark::DoNotOptimize(toolpath::drop_cutter(w.part, p.x(), p.y(), w.ball));
    i = i + 1 == w.grid.size() ? 0 : i + 1;
  }
  state.SetItemsProcessed(state.iterations());
  report_memory(state);
}
BENCHMARK(BM_DropBall);

/// The 3-axis gouge check of the dropped ball centres against the mesh of the cam wave (BallIndex, early exit at
/// R - 1 um), per mesh size (range 0: triangles), in path order (range 1 = 0) or shuffled (1); items = queries.
void BM_BallQuery(benchmark::State& state) {
  const CamWave& w = cam_wave(static_cast<std::size_t>(state.range(0)));
  std::vector<Eigen::Vector3d> centres = w.centres;
  if (state.range(1) == 1) std::shuffle(centres.begin(), centres.end(), std::mt19937(5));
  const double d = w.radius_mm - 1e-3;
  std::size_t i = 0;
  std::size_t hits = 0;
  for (auto _ : state) {
    hits += w.index->ball_meets_mesh(centres[i], d) ? 1 : 0;
    i = i + 1 == centres.size() ? 0 : i + 1;
  }
  if (hits != 0) state.SkipWithError("a dropped ball gouges the mesh");
  state.SetItemsProcessed(state.iterations());
  state.counters["triangles"] = static_cast<double>(w.mesh.mesh.triangles.size());
  state.counters["groups"] = static_cast<double>(w.index->group_count());
  state.SetLabel(state.range(1) == 0 ? "path order" : "random order");
  report_memory(state);
}
BENCHMARK(BM_BallQuery)->ArgsProduct({{20000, 200000, 2000000}, {0, 1}});

/// The whole D2 finishing job: for the cam (R = 3, fixed axis, whole face) and the gear (R = 0.5, groove bisector,
/// contact radii 30..31 mm) tessellate, build the checker, plan, check (motion included) and post (linuxcnc-xyzc,
/// linuxcnc-xyzac-trt). Checking on 1 thread (range 0 = 1) or all (0); planning and posting are single-threaded.
/// Items = poses planned.
void BM_D2Job(benchmark::State& state) {
  const drive::DriveDesign d = d2();
  const post::Machine xyzc = post::read_machine(std::string(HELICAM_SOURCE_DIR) + "/postprocessors/linuxcnc-xyzc.toml");
  const post::Machine trt = post::read_machine(std::string(HELICAM_SOURCE_DIR) + "/postprocessors/linuxcnc-xyzac-trt.toml");
  core::Execution check;
  check.threads = static_cast<int>(state.range(0));
  std::size_t poses = 0;
  for (auto _ : state) {
    poses = 0;
    for (const bool cam : {true, false}) {
      const surface::PartFaces part = cam ? surface::wave_generator_faces(d) : surface::end_face_gear_faces(d);
      const toolpath::Tool tool = ball(cam ? 3.0 : 0.5);
      const collision::GougeChecker checker(part, mesh::tessellate(part));
      toolpath::PlanOptions o;
      if (!cam) {
        o.axis = toolpath::GrooveBisector{};
        o.r_max_mm = 31.0;
      }
      const toolpath::Toolpath path = toolpath::plan_finishing(part, tool, o).path;
      const collision::GougeReport report = collision::check_toolpath(checker, path, tool, {}, check);
      if (!report.clean()) state.SkipWithError("the D2 job gouges or collides");
      const post::Machine& machine = cam ? xyzc : trt;
      benchmark::DoNotOptimize(post::emit_gcode(post::make_program(post::to_moves(path), machine), machine).text.size());
      poses += path.poses.size();
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * poses));
  state.SetLabel(check.threads == 1 ? "check on 1 thread, poses/s" : "check on all threads, poses/s");
  report_memory(state);
}
BENCHMARK(BM_D2Job)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

/// Planning the D2 gear's whole face (R = 0.5, fixed axis) for a scallop target (range 0, in nm) and a tooth count
/// (range 1: z_E); counters passes, poses and path_MB (poses and moves held by the toolpath). items = poses.
void BM_PlanScaling(benchmark::State& state) {
  const surface::PartFaces part = surface::end_face_gear_faces(d2(static_cast<int>(state.range(1))));
  const toolpath::Tool tool = ball(0.5);
  toolpath::PlanOptions o;
  o.scallop_mm = static_cast<double>(state.range(0)) * 1e-6;
  toolpath::PlanStats stats;
  double path_mb = 0.0;
  for (auto _ : state) {
    const toolpath::PlanResult r = toolpath::plan_finishing(part, tool, o);
    if (!r.ok) state.SkipWithError("planning failed");
    stats = r.stats;
    path_mb = static_cast<double>(r.path.poses.size() * sizeof(toolpath::Pose) +
                                  r.path.moves.size() * sizeof(toolpath::Move)) / (1024.0 * 1024.0);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * stats.poses);
  state.counters["passes"] = stats.passes;
  state.counters["poses"] = stats.poses;
  state.counters["path_MB"] = path_mb;
  report_memory(state);
}
BENCHMARK(BM_PlanScaling)
    ->ArgsProduct({{8000, 4000, 2000, 1000}, {40, 80, 160}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
