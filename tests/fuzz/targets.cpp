#include "targets.hpp"

#include <string>

#include "helicam/core/error.hpp"
#include "helicam/job/job_file.hpp"
#include "helicam/job/posting.hpp"
#include "helicam/job/toolpath_csv.hpp"
#include "helicam/post/machine.hpp"

namespace helicam::fuzz {

namespace {

/// Toolpaths longer than this are parsed but not posted: posting is the slow part and short paths reach
/// every branch of it.
constexpr std::size_t kMaxPostedPoses = 64;

/// A short path of the kind helicam run writes: a start, a screw, a line, a retract.
const char* const kShortToolpath =
    "# helicam toolpath, ball_radius_mm=3, operation=fuzz, part=wave_generator, tool=ball3\n"
    "pose,move,screw_angle_rad,screw_pitch_mm_per_rad,feed,pass,center_x_mm,center_y_mm,center_z_mm,axis_x,axis_y,"
    "axis_z,contact_x_mm,contact_y_mm,contact_z_mm,flank,flank2,r_mm,phi_rad,flags\n"
    "0,start,0,0,rapid,-1,30,0,20,0,0,1,30,0,17,0,-1,30,0,0\n"
    "1,line,0,0,plunge,0,30,0,10,0,0,1,30,0,7,0,-1,30,0,0\n"
    "2,screw,0.5,4,feed,0,30,0,12,0,0,1,30,0,9,0,-1,30,0.5,0\n"
    "3,line,0,0,feed,0,31,0.5,12,0,0.1,0.99498743710662,31,0.5,9,0,-1,31,0.5,0\n"
    "4,line,0,0,retract,-1,31,0.5,30,0,0,1,31,0.5,27,-1,-1,31,0.5,0\n";

void post_for(const toolpath::Toolpath& path, const post::Machine& machine) {
  job::PostSettings settings;
  post::ProgramHeader header;
  job::post_toolpath(path, machine, settings, header);
}

}  // namespace

void job_file(std::string_view bytes) {
  try {
    job::parse_job(bytes, "fuzz.toml");
  } catch (const core::InvalidInput&) {
  }
}

void machine_file(std::string_view bytes) {
  post::Machine machine;
  try {
    machine = post::parse_machine(bytes, "fuzz.toml");
  } catch (const core::InvalidInput&) {
    return;
  }
  static const toolpath::Toolpath path = job::parse_toolpath_csv(kShortToolpath, "short.toolpath.csv");
  try {
    post_for(path, machine);
  } catch (const core::InvalidInput&) {
  }
}

void toolpath_file(std::string_view bytes) {
  toolpath::Toolpath path;
  try {
    path = job::parse_toolpath_csv(bytes, "fuzz.toolpath.csv");
  } catch (const core::InvalidInput&) {
    return;
  }
  if (path.poses.size() > kMaxPostedPoses) return;
  static const post::Machine four_axis = job::load_machine("linuxcnc-xyzc", {});
  static const post::Machine trunnion = job::load_machine("linuxcnc-xyzac-trt", {});
  for (const post::Machine* machine : {&four_axis, &trunnion}) {
    try {
      post_for(path, *machine);
    } catch (const core::InvalidInput&) {
    }
  }
}

}  // namespace helicam::fuzz
