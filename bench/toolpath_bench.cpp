// Kernels and whole steps of the D2 finishing job: flank evaluation, CL pose planning, gouge/collision
// checking (poses per second, one thread and all threads). Items/s are reported by Google Benchmark.

#include <benchmark/benchmark.h>

#include <random>

#include "helicam/collision/check_toolpath.hpp"
#include "helicam/collision/gouge_checker.hpp"
#include "helicam/drive/drive_design.hpp"
#include "helicam/mesh/tessellate.hpp"
#include "helicam/surface/part_faces.hpp"
#include "helicam/post/gcode.hpp"
#include "helicam/post/machine.hpp"
#include "helicam/post/moves.hpp"
#include "helicam/post/program.hpp"
#include "helicam/toolpath/plan.hpp"
#include "helicam/verify/positions.hpp"
#include "helicam/verify/simulation.hpp"

namespace {

using namespace helicam;

drive::DriveDesign d2() {
  drive::DesignSpec s;
  s.U = 2;
  s.z_E = 40;
  s.lambda = 0.7;
  s.h_mm = 6.0;
  s.R_f_mm = 30.0;
  s.R_a_mm = 45.0;
  return drive::make_design(s).design.value();
}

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
    benchmark::DoNotOptimize(r.stats.cut_length_mm);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * poses));
  state.SetLabel(state.range(0) == 0 ? "cam R3, poses/s" : "gear R0.5, poses/s");
}
BENCHMARK(BM_PlanD2)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// Poses checked per second (ball exact + tool bodies), motion off so the figure is per pose.
void BM_CheckPoses(benchmark::State& state) {
  GearJob& job = gear_job();
  collision::CheckOptions o;
  o.check_motion = false;
  o.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(collision::check_toolpath(job.checker, job.path, job.tool, o));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * job.path.poses.size()));
  state.SetLabel(o.threads == 1 ? "1 thread" : "all threads");
}
BENCHMARK(BM_CheckPoses)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The whole check with motion sampling, positions (poses + motion samples) per second.
void BM_CheckPath(benchmark::State& state) {
  GearJob& job = gear_job();
  collision::CheckOptions o;
  o.threads = static_cast<int>(state.range(0));
  std::size_t positions = 0;
  for (auto _ : state) {
    const collision::GougeReport r = collision::check_toolpath(job.checker, job.path, job.tool, o);
    positions = r.poses_checked + r.motion_samples_checked;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * positions));
  state.SetLabel(o.threads == 1 ? "1 thread, positions/s" : "all threads, positions/s");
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
}
BENCHMARK(BM_PostD2Cam)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// Material removal on a 10 mm square of the D2 cam at the default 0.02 mm grid; items = cells of the square
/// times tool positions that reach it, i.e. stock updates the brute force would do... reported as positions/s.
void BM_SimulateCamPatch(benchmark::State& state) {
  const CamJob& job = cam_job();
  verify::SimulationOptions o;
  o.region = verify::Region{25.0, 35.0, 5.0, 15.0};
  o.threads = static_cast<int>(state.range(0));
  const std::vector<verify::ToolPosition> positions =
      verify::positions_along(job.path, verify::motion_step_mm(3.0, 1e-4));
  std::size_t cells = 0;
  for (auto _ : state) {
    verify::HeightField stock = verify::make_stock(job.part, o);
    verify::cut(stock, job.tool, positions, o);
    cells = stock.z_mm.size();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * positions.size()));
  state.counters["cells"] = static_cast<double>(cells);
  state.SetLabel(o.threads == 1 ? "1 thread, positions/s" : "all threads, positions/s");
}
BENCHMARK(BM_SimulateCamPatch)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
