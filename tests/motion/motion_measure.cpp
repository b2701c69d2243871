// helicam_motion_measure: what LinuxCNC's motion controller commanded (samples of linuxcnc_run.py) against the
// path helicam planned (tests/motion/README.md).
//
//   helicam_motion_measure machine --job J --operation OP
//   helicam_motion_measure program --job J --operation OP --toolpath T [--poses N] --out P.ngc
//   helicam_motion_measure measure --job J --operation OP --toolpath T [--poses N] --gcode P.ngc --samples S.txt
//                                  [--json R.json] [--check]
//
// Both post the toolpath (its first N poses with --poses) as `helicam run` does. `measure` maps every motion line
// of the program to its block (the program's motion lines must be the post's: a stale program is an error; lines
// added by hand, such as G64 P.., are allowed), every sample through the machine's forward kinematics to the
// part frame, and measures its distance to the planned path of its block and the blocks either side: the exact
// screw or straight feed of the move the block belongs to, for rapids and safe blocks the joint-interpolated
// line the post plans. Exit 0; 4 with --check when a feed block leaves the plan by more than the operation's gouge
// tolerance or a rapid comes closer to the part than its clearance; 2 bad input; 3 I/O; 1 a run that did not
// complete.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "helicam/core/atomic_file.hpp"
#include "helicam/core/error.hpp"
#include "helicam/core/frames.hpp"
#include "helicam/job/job_file.hpp"
#include "helicam/job/posting.hpp"
#include "helicam/job/toolpath_csv.hpp"
#include "helicam/post/kinematics.hpp"
#include "helicam/toolpath/linking.hpp"

namespace helicam {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kCurveStepMm = 0.25;  ///< spacing of the coarse points a foot point search starts from
/// How far helicam's cycle-time estimate may be from the time LinuxCNC takes (issue 13: within 5 %).
constexpr double kCycleTimeTolerance = 0.05;
constexpr std::size_t kMaxNeighbours = 64;  ///< most blocks either side a sample is measured against

struct Options {
  std::string job, operation, toolpath, out, gcode, samples, json;
  std::vector<std::string> set;  ///< --set KEY=VALUE overrides of the job, as helicam run takes them
  std::size_t poses = 0;  ///< 0: all
  double neighbours_mm = 1.0;  ///< path length either side of a sample's block it is measured against [mm]
  bool check = false;
};

/// Exit status for a run that did not do what the measurement needs.
struct RunProblem : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The job's operation and its program, posted as `helicam run` posts it.
struct Posting {
  job::Job job;
  const job::Operation* op = nullptr;
  toolpath::Toolpath path;      ///< the posted poses (a prefix with --poses)
  std::size_t toolpath_poses = 0;  ///< the poses of the whole toolpath
  job::Posted posted;
};

const job::Operation& find_operation(const job::Job& job, const Options& o);

job::Job read_job(const Options& o) {
  std::vector<job::KeyOverride> overrides;
  for (const auto& text : o.set) overrides.push_back(job::parse_override(text, "--set"));
  return job::read_job_file(o.job, overrides);
}

Posting post_operation(const Options& o) {
  Posting p;
  p.job = read_job(o);
  p.op = &find_operation(p.job, o);
  p.path = job::read_toolpath_csv(o.toolpath);
  p.toolpath_poses = p.path.poses.size();
  if (o.poses > 0) {
    if (o.poses < 2 || o.poses > p.path.poses.size()) {
      throw core::InvalidInput({core::problem("--poses", static_cast<double>(o.poses),
                                              fmt::format("must be 2 .. {} (the poses of {})", p.path.poses.size(), o.toolpath))});
    }
    p.path.poses.resize(o.poses);
    p.path.moves.resize(o.poses - 1);
    std::erase_if(p.path.passes, [&](const toolpath::PassInfo& pass) { return pass.first_pose >= o.poses; });
    for (auto& pass : p.path.passes) pass.last_pose = std::min(pass.last_pose, o.poses - 1);
  }
  post::ProgramHeader header;
  header.program = p.op->name;
  header.job = p.job.source;
  header.tool = p.op->tool;
  header.tolerances = o.poses > 0 ? fmt::format("first {} of the toolpath's poses", o.poses) : "";
  job::PostSettings settings = job::post_settings(job::origin_of(p.job, *p.op));
  settings.limits = p.job.limits;
  p.posted = job::post_toolpath(p.path, p.op->machine, settings, header);
  return p;
}

// G-code lines ----------------------------------------------------------------------------------------------

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

/// Whether the line moves an axis: an axis letter followed by a number, outside comments.
bool is_motion_line(const std::string& line, const std::string& axis_letters) {
  int depth = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '(') ++depth;
    if (c == ')') depth = std::max(0, depth - 1);
    if (c == ';' && depth == 0) return false;
    if (depth > 0 || i + 1 >= line.size()) continue;
    const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    const char n = line[i + 1];
    if (axis_letters.find(u) != std::string::npos && (std::isdigit(static_cast<unsigned char>(n)) || n == '-' || n == '+' || n == '.')) {
      return true;
    }
  }
  return false;
}

/// 1-based line numbers of the motion lines.
std::vector<int> motion_lines(const std::vector<std::string>& lines, const std::string& axis_letters) {
  std::vector<int> out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (is_motion_line(lines[i], axis_letters)) out.push_back(static_cast<int>(i) + 1);
  }
  return out;
}

// Samples ---------------------------------------------------------------------------------------------------

struct Sample {
  long number = 0;
  int line = 0;         ///< motion.program-line
  int motion_type = 0;  ///< motion.motion-type
  post::Joints joints;
};

struct Samples {
  double period_s = 0.001;
  double speedup = 1.0;
  std::vector<std::string> limits;  ///< the "# limit" lines: the velocities and accelerations simulated
  std::vector<Sample> samples;
};

Samples read_samples(const std::string& file, const post::Machine& m) {
  std::ifstream in(file);
  if (!in) throw core::IoError(file + ": cannot read the samples file");
  std::string expected = "XYZ";
  for (const auto& r : m.rotary) expected += r.letter;
  Samples s;
  int line_no = 0;
  bool have_joints = false;
  const auto bad = [&](const std::string& why) {
    return core::InvalidInput({{file, "", line_no, 0, "", why}});
  };
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty()) continue;
    std::istringstream f(line);
    if (line[0] == '#') {
      std::string hash, key;
      f >> hash >> key;
      if (key == "servo_period_s") f >> s.period_s;
      if (key == "speedup") f >> s.speedup;
      if (key == "limit") s.limits.push_back(line.substr(line.find("limit") + 6));
      if (key == "joints") {
        std::string joints, letter;
        while (f >> letter) joints += letter;
        if (joints != expected) throw bad(fmt::format("joints {} in the samples, the machine {} has {}", joints, m.name, expected));
        have_joints = true;
      }
      continue;
    }
    if (!have_joints) throw bad("no '# joints' line before the samples (not a file of linuxcnc_run.py)");
    Sample x;
    double v[5] = {0, 0, 0, 0, 0};
    f >> x.number >> x.line >> x.motion_type;
    for (std::size_t i = 0; i < expected.size(); ++i) f >> v[i];
    if (!f) throw bad("a sample line needs: sample line motion_type and " + std::to_string(expected.size()) + " joints");
    x.joints.xyz_mm = Eigen::Vector3d(v[0], v[1], v[2]);
    for (std::size_t i = 0; i < m.rotary.size(); ++i) x.joints.rotary_rad[i] = v[3 + i] * kDeg;
    s.samples.push_back(x);
  }
  if (s.samples.empty()) throw bad("no samples");
  return s;
}

// Planned curves --------------------------------------------------------------------------------------------

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

/// The planned path of one block as a function of t in [0, 1], with coarse points to start searches from.
struct Curve {
  std::function<post::ToolPose(double)> at;
  double ball_radius_mm = 0.0;
  std::vector<Eigen::Vector3d> centre, tip;
  Eigen::AlignedBox3d box;  ///< of the centres, grown by the coarse spacing
  double length_mm = 0.0;   ///< of the centre path

  Eigen::Vector3d centre_at(double t) const {
    const post::ToolPose p = at(t);
    return p.tip_mm + ball_radius_mm * p.axis;
  }
};

struct Foot {
  double distance_mm = 1e300;
  double t = 0.0;
};

/// Nearest point of the curve to q: the nearest coarse point, then golden-section search between its neighbours.
template <class Eval>
Foot nearest(const std::vector<Eigen::Vector3d>& coarse, const Eval& eval, const Eigen::Vector3d& q) {
  std::size_t best = 0;
  double best_d2 = 1e300;
  for (std::size_t i = 0; i < coarse.size(); ++i) {
    const double d2 = (coarse[i] - q).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  const double n = static_cast<double>(coarse.size() - 1);
  double a = static_cast<double>(best > 0 ? best - 1 : 0) / n;
  double b = static_cast<double>(std::min(best + 1, coarse.size() - 1)) / n;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = (eval(c) - q).squaredNorm(), fd = (eval(d) - q).squaredNorm();
  for (int it = 0; it < 48; ++it) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = (eval(c) - q).squaredNorm();
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = (eval(d) - q).squaredNorm();
    }
  }
  Foot f;
  f.t = 0.5 * (a + b);
  f.distance_mm = std::sqrt(std::min({(eval(f.t) - q).squaredNorm(), best_d2}));
  return f;
}

class Plan {
 public:
  Plan(const Posting& p, const std::vector<const post::MotionBlock*>& blocks)
      : m_(p.op->machine), moves_(p.posted.moves), blocks_(blocks) {
    // The pose each move starts from: the end of the motion before it.
    from_.resize(moves_.moves.size());
    post::ToolPose at;
    for (std::size_t i = 0; i < moves_.moves.size(); ++i) {
      from_[i] = at;
      std::visit(Overloaded{[&](const post::Rapid& r) { at = r.to; }, [&](const post::LinearFeed& f) { at = f.to; },
                            [&](const post::ScrewFeed& s) { at = s.to; }, [&](const post::ArcFeed& a) { at = a.to; },
                            [](const post::ToolChange&) {},
                            [](const post::Spindle&) {}, [](const post::Coolant&) {}, [](const post::Dwell&) {},
                            [](const post::Comment&) {}},
                 moves_.moves[i]);
    }
    // Where each block leaves the machine: a safe block moves only the axes it names (its `joints` hold the
    // pose it positions for), the others stay where the block before left them. The start is the machine as
    // linuxcnc_run.py homes it: at the safe height, every other joint at 0.
    post::MotionBlock at_block;
    at_block.rapid = true;
    at_block.joints.xyz_mm.z() = m_.safe_z_mm;
    for (const post::MotionBlock* b : blocks_) {
      post::MotionBlock e = *b;
      if (!b->only.empty()) {
        e.joints = at_block.joints;
        for (const char letter : b->only) {
          if (letter == 'X' || letter == 'Y' || letter == 'Z') {
            const Eigen::Index i = letter - 'X';
            e.joints.xyz_mm[i] = b->joints.xyz_mm[i];
          }
          for (std::size_t r = 0; r < m_.rotary.size(); ++r) {
            if (m_.rotary[r].letter == letter) e.joints.rotary_rad[r] = b->joints.rotary_rad[r];
          }
        }
      }
      effective_.push_back(e);
      at_block = e;
    }
    start_.rapid = true;
    start_.joints.xyz_mm.z() = m_.safe_z_mm;
  }

  /// The joints the machine is at after block k.
  const post::Joints& joints_after(std::size_t k) const { return effective_[k].joints; }

  const Curve& curve(std::size_t k) {
    auto it = cache_.find(k);
    if (it != cache_.end()) return it->second;
    while (!cache_.empty() && cache_.begin()->first + 2 * kMaxNeighbours + 2 < k) cache_.erase(cache_.begin());
    return cache_.emplace(k, make(k)).first->second;
  }

  /// What kind of toolpath move a feed block is part of: "helix screw", "crest pivot", or the feed kind of the
  /// pose its straight move arrives at ("feed" for radial and pencil passes, "link", "plunge", "retract").
  std::string kind_of(std::size_t k, const toolpath::Toolpath& path) const {
    const post::MotionBlock& b = *blocks_[k];
    if (b.rapid || b.move < 0) return "rapid";
    const auto pose_kind = [&](int pose) -> std::string {
      if (pose < 0) return "feed";
      const toolpath::Pose& p = path.poses[static_cast<std::size_t>(pose)];
      if (p.flags & toolpath::kFlagCrestPivot) return "crest pivot";
      return job::feed_name(p.feed);
    };
    return std::visit(Overloaded{[&](const post::LinearFeed& f) { return pose_kind(f.pose_index); },
                                 [](const post::ScrewFeed&) { return std::string("helix screw"); },
                                 [](const post::ArcFeed&) { return std::string("crest pivot (arc)"); },
                                 [](const auto&) { return std::string("rapid"); }},
                      moves_.moves[static_cast<std::size_t>(b.move)]);
  }

 private:
  Curve make(std::size_t k) const {
    const post::MotionBlock& b = effective_[k];
    const post::MotionBlock& prev = k > 0 ? effective_[k - 1] : start_;
    Curve c;
    c.ball_radius_mm = moves_.cl_height_mm;
    const auto joint_line = [&]() -> std::function<post::ToolPose(double)> {
      const post::Machine* m = &m_;
      return [m, prev, b](double t) { return post::interpolate(*m, prev, b, t); };
    };
    if (b.rapid || b.move < 0) {
      c.at = joint_line();
    } else {
      const std::size_t i = static_cast<std::size_t>(b.move);
      const post::ToolPose from = from_[i];
      const double r = moves_.cl_height_mm;
      c.at = std::visit(
          Overloaded{
              [&](const post::LinearFeed& f) -> std::function<post::ToolPose(double)> {
                const post::ToolPose to = f.to;
                return [from, to, r](double t) { return post::linear_at(from, to, r, t); };
              },
              [&](const post::ScrewFeed& s) -> std::function<post::ToolPose(double)> {
                const double pitch = s.pitch_mm_per_rad, angle = s.angle_rad;
                return [from, pitch, angle](double t) { return post::screw_at(from, pitch, t * angle); };
              },
              [&](const post::ArcFeed& a) -> std::function<post::ToolPose(double)> {
                const Eigen::Vector3d centre = a.centre_mm, normal = a.normal;
                const double angle = a.angle_rad;
                return [from, centre, normal, angle](double t) { return post::arc_at(from, centre, normal, t * angle); };
              },
              [&](const post::Rapid&) { return joint_line(); },
              [&](const post::ToolChange&) -> std::function<post::ToolPose(double)> { throw not_motion(k); },
              [&](const post::Spindle&) -> std::function<post::ToolPose(double)> { throw not_motion(k); },
              [&](const post::Coolant&) -> std::function<post::ToolPose(double)> { throw not_motion(k); },
              [&](const post::Dwell&) -> std::function<post::ToolPose(double)> { throw not_motion(k); },
              [&](const post::Comment&) -> std::function<post::ToolPose(double)> { throw not_motion(k); }},
          moves_.moves[i]);
    }
    double length = 0.0;
    Eigen::Vector3d last = c.centre_at(0.0);
    for (int i = 1; i <= 64; ++i) {
      const Eigen::Vector3d p = c.centre_at(i / 64.0);
      length += (p - last).norm();
      last = p;
    }
    const int n = std::clamp(static_cast<int>(std::ceil(length / kCurveStepMm)), 16, 1'000'000);
    c.box.setEmpty();
    for (int i = 0; i <= n; ++i) {
      const post::ToolPose p = c.at(static_cast<double>(i) / n);
      c.tip.push_back(p.tip_mm);
      c.centre.push_back(p.tip_mm + c.ball_radius_mm * p.axis);
      c.box.extend(c.centre.back());
    }
    c.length_mm = length;
    c.box.min().array() -= kCurveStepMm;
    c.box.max().array() += kCurveStepMm;
    return c;
  }

  static std::logic_error not_motion(std::size_t k) {
    return std::logic_error(fmt::format("motion block {} belongs to a move that is not a motion", k));
  }

  const post::Machine& m_;
  const post::MoveList& moves_;
  const std::vector<const post::MotionBlock*>& blocks_;
  std::vector<post::ToolPose> from_;
  std::vector<post::MotionBlock> effective_;
  post::MotionBlock start_;
  std::map<std::size_t, Curve> cache_;
};

// Statistics ------------------------------------------------------------------------------------------------

struct Worst {
  double value = 0.0;
  int line = 0;
};

struct Deviation {
  std::vector<double> centre_mm;  ///< per sample
  Worst centre, tip, axis_rad;
  std::map<int, double> per_line;  ///< largest centre deviation on each program line

  void add(double centre_dev, double tip_dev, double axis_dev, int line) {
    centre_mm.push_back(centre_dev);
    if (centre_dev > centre.value) centre = {centre_dev, line};
    if (tip_dev > tip.value) tip = {tip_dev, line};
    if (axis_dev > axis_rad.value) axis_rad = {axis_dev, line};
    double& l = per_line[line];
    l = std::max(l, centre_dev);
  }
  double p99() const {
    if (centre_mm.empty()) return 0.0;
    std::vector<double> v = centre_mm;
    const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(v.size()))) - 1);
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
    return v[i];
  }
  std::vector<std::pair<int, double>> worst_lines(std::size_t n) const {
    std::vector<std::pair<int, double>> v(per_line.begin(), per_line.end());
    std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
    if (v.size() > n) v.resize(n);
    return v;
  }
};


/// Smallest gap between the ball and the part's upper bound along a run of ball centres (helicam's rapid check).
double rapid_gap(const surface::PartFaces& part, double ball_radius_mm, const std::vector<Eigen::Vector3d>& centres) {
  toolpath::Toolpath tp;
  tp.ball_radius_mm = ball_radius_mm;
  for (const Eigen::Vector3d& c : centres) {
    toolpath::Pose p;
    p.center_mm = c;
    p.feed = toolpath::FeedKind::Rapid;
    tp.poses.push_back(p);
  }
  if (tp.poses.size() == 1) tp.poses.push_back(tp.poses.front());
  tp.moves.assign(tp.poses.size() - 1, toolpath::LinearMove{});
  return toolpath::check_rapids(part, tp, 0.0).min_gap_mm;
}

nlohmann::json deviation_json(const Deviation& d, const std::vector<std::string>& lines) {
  nlohmann::json worst = nlohmann::json::array();
  for (const auto& [line, value] : d.worst_lines(8)) {
    worst.push_back({{"line", line}, {"deviation_mm", value}, {"gcode", lines[static_cast<std::size_t>(line - 1)]}});
  }
  return {{"samples", d.centre_mm.size()},
          {"max_deviation_mm", d.centre.value},
          {"max_line", d.centre.line},
          {"p99_deviation_mm", d.p99()},
          {"max_tip_deviation_mm", d.tip.value},
          {"max_tip_line", d.tip.line},
          {"max_axis_deviation_deg", d.axis_rad.value / kDeg},
          {"max_axis_line", d.axis_rad.line},
          {"worst_lines", worst}};
}

int measure(const Options& o) {
  const Posting p = post_operation(o);
  const post::Machine& m = p.op->machine;
  std::string letters = "XYZ";
  for (const auto& r : m.rotary) letters += r.letter;

  // The program's motion lines against the post's.
  std::ifstream in(o.gcode);
  if (!in) throw core::IoError(o.gcode + ": cannot read the program");
  std::stringstream text;
  text << in.rdbuf();
  const std::vector<std::string> lines = split_lines(text.str());
  const std::vector<int> lines_of = motion_lines(lines, letters);
  const std::vector<std::string> posted_lines = split_lines(p.posted.gcode);
  const std::vector<int> posted_of = motion_lines(posted_lines, letters);
  const auto& items = p.posted.program.items;
  const std::vector<std::size_t>& motion_items = p.posted.motion_items;
  if (posted_of.size() != motion_items.size()) {
    throw std::logic_error(fmt::format("{} motion lines found in the posted text, {} emitted", posted_of.size(), motion_items.size()));
  }
  for (std::size_t k = 0; k < std::max(lines_of.size(), posted_of.size()); ++k) {
    const std::string have = k < lines_of.size() ? lines[static_cast<std::size_t>(lines_of[k] - 1)] : "(none)";
    const std::string want = k < posted_of.size() ? posted_lines[static_cast<std::size_t>(posted_of[k] - 1)] : "(none)";
    if (have != want) {
      throw core::InvalidInput({{o.gcode, "", k < lines_of.size() ? lines_of[k] : 0, 0, have,
                                 fmt::format("motion line {} is not the post's '{}' for {} of {} (a stale program, or "
                                             "another job, toolpath or --poses?)",
                                             k + 1, want, o.operation, o.toolpath)}});
    }
  }
  std::vector<const post::MotionBlock*> blocks;
  for (const std::size_t i : motion_items) blocks.push_back(&std::get<post::MotionBlock>(items[i]));
  std::map<int, std::size_t> block_of_line;
  for (std::size_t k = 0; k < lines_of.size(); ++k) block_of_line[lines_of[k]] = k;

  const Samples s = read_samples(o.samples, m);
  const surface::PartFaces part = job::part_faces(p.job, p.op->part);
  Plan plan(p, blocks);
  const double R = p.posted.moves.cl_height_mm;

  // When the machine moved: the first and last sample whose joints differ from the one before.
  const auto moved = [&](std::size_t i) {
    const post::Joints& a = s.samples[i - 1].joints;
    const post::Joints& b = s.samples[i].joints;
    return (a.xyz_mm - b.xyz_mm).cwiseAbs().maxCoeff() > 0.0 ||
           std::abs(a.rotary_rad[0] - b.rotary_rad[0]) > 0.0 || std::abs(a.rotary_rad[1] - b.rotary_rad[1]) > 0.0;
  };
  std::size_t first = 0, last = 0, moving = 0;
  for (std::size_t i = 1; i < s.samples.size(); ++i) {
    if (moved(i)) {
      if (first == 0) first = i;
      last = i;
      ++moving;
    }
  }
  if (first == 0) throw RunProblem(o.samples + ": the machine never moved");
  // The run must have reached the program's end: the last block's position, its line seen.
  const post::Joints& end = s.samples.back().joints;
  const post::Joints& want = plan.joints_after(blocks.size() - 1);
  double end_error = (end.xyz_mm - want.xyz_mm).cwiseAbs().maxCoeff();
  for (std::size_t i = 0; i < m.rotary.size(); ++i) end_error = std::max(end_error, std::abs(end.rotary_rad[i] - want.rotary_rad[i]) / kDeg);
  if (end_error > 1e-3) {
    throw RunProblem(fmt::format("{}: the run ended {} mm (or deg) away from the program's last block (line {}): it "
                                 "did not complete",
                                 o.samples, end_error, lines_of.back()));
  }

  // A prefix cut where the tool touches the part ends with the post's retract from the surface: not a rapid
  // that has to keep the clearance.
  const toolpath::FeedKind last_feed = p.path.poses.back().feed;
  const bool cut_in_contact = p.path.poses.size() < p.toolpath_poses &&
                              last_feed != toolpath::FeedKind::Retract && last_feed != toolpath::FeedKind::Rapid;
  // The program's own block ends (the words, through the forward kinematics) against the plan's: what the
  // controller is asked for before it blends anything.
  Worst end_tip, end_axis;
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    if (blocks[k]->rapid || blocks[k]->move < 0 || blocks[k]->pose_index < 0) continue;  // the moves' last blocks
    const post::ToolPose want_end = plan.curve(k).at(1.0);
    const post::ToolPose have_end = post::forward(m, plan.joints_after(k));
    const double dt = (want_end.tip_mm - have_end.tip_mm).norm();
    const double da = helicam::core::angle_between(want_end.axis, have_end.axis);
    if (dt > end_tip.value) end_tip = {dt, lines_of[k]};
    if (da > end_axis.value) end_axis = {da, lines_of[k]};
  }
  Deviation cutting, rapid;
  std::map<std::string, Deviation> by_kind;
  long unassigned = 0;
  double min_gap = 1e300;
  int min_gap_line = 0;
  std::vector<Eigen::Vector3d> run;  // ball centres of the current run of rapid samples
  std::size_t run_block = 0;
  const auto close_run = [&]() {
    if (run.empty()) return;
    const double gap = rapid_gap(part, R, run);
    if (gap < min_gap) {
      min_gap = gap;
      min_gap_line = lines_of[run_block];
    }
    run.clear();
  };
  for (std::size_t i = first; i <= last; ++i) {
    const Sample& x = s.samples[i];
    const auto found = block_of_line.find(x.line);
    if (found == block_of_line.end()) {
      if (moved(i)) ++unassigned;
      close_run();
      continue;
    }
    const std::size_t k = found->second;
    const post::ToolPose q = post::forward(m, x.joints);
    const Eigen::Vector3d qc = q.tip_mm + R * q.axis;
    Foot best_c, best_t;
    const Curve* best_curve = nullptr;
    // The planned path near the sample: its block and the blocks either side, at least one and as many more as
    // lie within --neighbours-mm of path length (a blend can span several short blocks).
    std::size_t lo = k, hi = k;
    for (double along = 0.0; lo > 0 && k - lo < kMaxNeighbours && (lo == k || along < o.neighbours_mm);) {
      --lo;
      along += plan.curve(lo).length_mm;
    }
    for (double along = 0.0; hi + 1 < blocks.size() && hi - k < kMaxNeighbours && (hi == k || along < o.neighbours_mm);) {
      ++hi;
      along += plan.curve(hi).length_mm;
    }
    for (std::size_t j = lo; j <= hi; ++j) {
      const Curve& c = plan.curve(j);
      if (c.box.exteriorDistance(qc) < best_c.distance_mm) {
        const Foot f = nearest(c.centre, [&](double t) { return c.centre_at(t); }, qc);
        if (f.distance_mm < best_c.distance_mm) {
          best_c = f;
          best_curve = &c;
        }
      }
      if (c.box.exteriorDistance(q.tip_mm) < best_t.distance_mm + 2.0 * R + kCurveStepMm) {
        const Foot f = nearest(c.tip, [&](double t) { return c.at(t).tip_mm; }, q.tip_mm);
        best_t.distance_mm = std::min(best_t.distance_mm, f.distance_mm);
      }
    }
    const double axis = helicam::core::angle_between(best_curve->at(best_c.t).axis, q.axis);
    const post::MotionBlock& b = *blocks[k];
    if (b.rapid) {
      rapid.add(best_c.distance_mm, best_t.distance_mm, axis, x.line);
      if (!run.empty() && run_block != k) close_run();
      if (k + 1 == blocks.size() && cut_in_contact) continue;
      run_block = k;
      run.push_back(qc);
    } else {
      close_run();
      cutting.add(best_c.distance_mm, best_t.distance_mm, axis, x.line);
      by_kind[plan.kind_of(k, p.path)].add(best_c.distance_mm, best_t.distance_mm, axis, x.line);
    }
  }
  close_run();

  // In motion: the machine's stops for the controller's own bookkeeping (the io cycle of a coolant or tool
  // command, the hold at the first feed move) are not the program's time.
  const double cycle_s = static_cast<double>(moving) * s.period_s;
  const double tolerance = p.op->check.gouge_tolerance_mm;
  const double clearance = p.op->plan.linking.clearance_mm;
  const bool cut_ok = cutting.centre.value <= tolerance;
  const bool rapid_ok = min_gap >= clearance;
  // helicam's estimate of the same program (the header's), against the time LinuxCNC took.
  const double estimate_s = p.posted.cycle_time.total_s;
  const double time_error = cycle_s > 0.0 ? std::abs(estimate_s - cycle_s) / cycle_s : 0.0;
  const bool time_ok = time_error <= kCycleTimeTolerance;

  // Report.
  const auto line_text = [&](int line) { return line > 0 ? lines[static_cast<std::size_t>(line - 1)] : std::string(); };
  std::string out;
  out += fmt::format("{} ({} on {}): {} motion blocks, {} samples of {} ms (LinuxCNC at {}x)\n", o.gcode, o.operation, m.name,
                     blocks.size(), s.samples.size(), s.period_s * 1e3, s.speedup);
  for (const auto& l : s.limits) out += "  axis limit " + l + "\n";
  out += fmt::format("  cycle time {:.3f} s (servo periods in which a joint moved); helicam's estimate {:.3f} s ({:+.2f} %)\n",
                     cycle_s, estimate_s, 100.0 * (estimate_s - cycle_s) / std::max(cycle_s, 1e-9));
  const auto row = [&](const char* name, const Deviation& d) {
    out += fmt::format("  {:<12} {:>8} samples: ball centre max {:.4f} um (line {}), p99 {:.4f} um; tip max {:.4f} um; "
                       "axis max {:.5f} deg\n",
                       name, d.centre_mm.size(), d.centre.value * 1e3, d.centre.line, d.p99() * 1e3, d.tip.value * 1e3,
                       d.axis_rad.value / kDeg);
  };
  out += fmt::format("  feed block ends (the words) against the plan: tip {:.4f} um (line {}), axis {:.5f} deg (line {})\n",
                     end_tip.value * 1e3, end_tip.line, end_axis.value / kDeg, end_axis.line);
  row("feed moves", cutting);
  for (const auto& [kind, d] : by_kind) row(("  " + kind).c_str(), d);
  row("rapids", rapid);
  out += fmt::format("  rapid clearance to the part: {:.4f} mm (line {}: {}), required {} mm\n", min_gap, min_gap_line,
                     line_text(min_gap_line), clearance);
  out += "  worst feed lines:";
  for (const auto& [line, v] : cutting.worst_lines(5)) out += fmt::format(" {} ({:.3f} um: {})", line, v * 1e3, line_text(line));
  out += "\n";
  if (unassigned > 0) out += fmt::format("  {} samples in motion on lines that are not motion lines\n", unassigned);
  out += fmt::format("  gouge tolerance {} mm: {}; clearance {} mm: {}; cycle-time estimate within {} %: {}\n", tolerance,
                     cut_ok ? "held" : "EXCEEDED", clearance, rapid_ok ? "held" : "VIOLATED", 100.0 * kCycleTimeTolerance,
                     time_ok ? "yes" : "NO");
  std::fwrite(out.data(), 1, out.size(), stdout);

  if (!o.json.empty()) {
    nlohmann::json kinds = nlohmann::json::object();
    for (const auto& [kind, d] : by_kind) kinds[kind] = deviation_json(d, lines);
    const nlohmann::json j = {{"program", o.gcode},
                              {"operation", o.operation},
                              {"machine", m.name},
                              {"motion_blocks", blocks.size()},
                              {"samples", s.samples.size()},
                              {"servo_period_s", s.period_s},
                              {"speedup", s.speedup},
                              {"axis_limits", s.limits},
                              {"cycle_time_s", cycle_s},
                              {"estimated_cycle_time_s", estimate_s},
                              {"feed", deviation_json(cutting, lines)},
                              {"feed_by_kind", kinds},
                              {"rapid", deviation_json(rapid, lines)},
                              {"block_end_tip_deviation_mm", end_tip.value},
                              {"block_end_axis_deviation_deg", end_axis.value / kDeg},
                              {"rapid_min_clearance_mm", min_gap},
                              {"rapid_min_clearance_line", min_gap_line},
                              {"gouge_tolerance_mm", tolerance},
                              {"clearance_mm", clearance},
                              {"unassigned_samples", unassigned}};
    core::write_file_atomically(o.json, j.dump(2) + "\n");
  }
  return o.check && !(cut_ok && rapid_ok && time_ok) ? 4 : 0;
}

/// The job's operation, without its toolpath.
const job::Operation& find_operation(const job::Job& job, const Options& o) {
  for (const auto& op : job.operations) {
    if (op.name == o.operation) return op;
  }
  std::string names;
  for (const auto& op : job.operations) names += (names.empty() ? "" : ", ") + op.name;
  throw core::InvalidInput({{o.job, "--operation", 0, 0, o.operation, "no such operation; the job has " + names}});
}

int print_machine(const Options& o) {
  const job::Job job = read_job(o);
  std::fputs((find_operation(job, o).machine.source.string() + "\n").c_str(), stdout);
  return 0;
}

int write_program(const Options& o) {
  const Posting p = post_operation(o);
  core::write_file_atomically(o.out, p.posted.gcode);
  std::fputs(fmt::format("{}: {} motion blocks from {} poses of {} ({})\n", o.out, p.posted.program.stats.motion_blocks,
                         p.path.poses.size(), o.toolpath, p.op->machine.name)
                 .c_str(),
             stdout);
  return 0;
}

}  // namespace
}  // namespace helicam

int main(int argc, char** argv) {
  using namespace helicam;
  Options o;
  CLI::App app{"helicam's plan against the motion LinuxCNC commanded (tests/motion/README.md)"};
  app.require_subcommand(1);
  const auto job_options = [&](CLI::App* c) {
    c->add_option("--job", o.job, "Job file")->required();
    c->add_option("--operation", o.operation, "Operation of the job")->required();
    c->add_option("--set", o.set, "KEY=VALUE: replace a key of the job file, as helicam run --set");
  };
  const auto common = [&](CLI::App* c) {
    job_options(c);
    c->add_option("--toolpath", o.toolpath, "<operation>.toolpath.csv written by helicam run")->required();
    c->add_option("--poses", o.poses, "Post only the first N poses of the toolpath (a prefix of the program)");
  };
  CLI::App* program = app.add_subcommand("program", "Write the program (or a prefix) as helicam run posts it");
  common(program);
  program->add_option("--out", o.out, "G-code file")->required();
  CLI::App* machine = app.add_subcommand("machine", "Print the machine file of the operation");
  job_options(machine);
  CLI::App* meas = app.add_subcommand("measure", "Measure LinuxCNC's samples against the plan");
  common(meas);
  meas->add_option("--gcode", o.gcode, "The program LinuxCNC ran")->required();
  meas->add_option("--samples", o.samples, "Samples file of linuxcnc_run.py")->required();
  meas->add_option("--json", o.json, "Also write the figures as JSON");
  meas->add_option("--neighbours-mm", o.neighbours_mm,
                   "Measure each sample against its block and the blocks within this path length either side [mm]")
      ->capture_default_str();
  meas->add_flag("--check", o.check, "Exit 4 when the gouge tolerance or the rapid clearance is not held, or the cycle-time estimate is more than 5 % off");
  CLI11_PARSE(app, argc, argv);
  try {
    if (machine->parsed()) return print_machine(o);
    return program->parsed() ? write_program(o) : measure(o);
  } catch (const core::InvalidInput& e) {
    for (const auto& d : e.diagnostics()) std::fprintf(stderr, "helicam_motion_measure: error: %s\n", core::format(d).c_str());
    return 2;
  } catch (const core::IoError& e) {
    std::fprintf(stderr, "helicam_motion_measure: error: %s\n", e.what());
    return 3;
  } catch (const RunProblem& e) {
    std::fprintf(stderr, "helicam_motion_measure: error: %s\n", e.what());
    return 1;
  }
}
