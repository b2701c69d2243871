// The toolpath file: what run writes reads back exactly, poses and the posting origin (feeds, spindle, tool number
// and shape, free text with commas and line breaks); CRLF line ends are read; names that could leave the output
// folder or split the header are refused when written and when read.

#include "helicam/job/toolpath_csv.hpp"

#include <gtest/gtest.h>

#include <string>
#include <tuple>
#include <vector>

#include "helicam/core/error.hpp"
#include "helicam/job/posting.hpp"

namespace helicam::job {
namespace {

toolpath::Toolpath two_poses() {
  toolpath::Toolpath path;
  path.ball_radius_mm = 0.75;
  toolpath::Pose a;
  a.center_mm = {30.1, -2.5, 4.25};
  a.feed = toolpath::FeedKind::Rapid;
  toolpath::Pose b = a;
  b.center_mm.z() = 1.0 / 3.0;
  b.feed = toolpath::FeedKind::Plunge;
  b.flank = 2;
  b.flags = 9;
  path.poses = {a, b};
  path.moves = {toolpath::ScrewMove{0.125, -0.5}};
  return path;
}

ToolpathOrigin full_origin() {
  ToolpathOrigin o;
  o.operation = "cam.finish-2";
  o.part = "wave_generator";
  o.tool = "ball_075";
  o.job = "jobs/a,b=c%d\nline two.toml";
  o.feed_mm_per_min = 1234.5;
  o.rapid_mm_per_min = 7777.0;
  o.spindle_rpm = 23456.0;
  o.tool_number = 42;
  o.post_tolerance_mm = 0.0025;
  o.tolerances = "scallop 0.002 mm, chord 0.001 mm";
  toolpath::Tool t;
  t.radius_mm = 0.75;
  t.flute_length_mm = 2.5;
  t.neck_radius_mm = 0.7;
  t.holder = {{12.0, 6.0, 9.5}, {5.0, 9.5, 9.5}};
  o.tool_shape = t;
  return o;
}

TEST(ToolpathCsv, PosesAndOriginReadBackExactly) {
  const std::string text = toolpath_csv(two_poses(), full_origin());
  ToolpathOrigin read;
  const toolpath::Toolpath back = parse_toolpath_csv(text, "t.csv", &read);
  ASSERT_EQ(back.poses.size(), 2u);
  EXPECT_EQ(back.poses[1].center_mm.z(), 1.0 / 3.0);
  EXPECT_EQ(std::get<toolpath::ScrewMove>(back.moves[0]).pitch_mm_per_rad, -0.5);
  EXPECT_EQ(back.poses[1].flags, 9u);
  const ToolpathOrigin o = full_origin();
  EXPECT_EQ(read.operation, o.operation);
  EXPECT_EQ(read.job, o.job);  // commas, '=', '%' and the line break survive
  EXPECT_EQ(read.tolerances, o.tolerances);
  EXPECT_EQ(read.feed_mm_per_min, o.feed_mm_per_min);
  EXPECT_EQ(read.spindle_rpm, o.spindle_rpm);
  EXPECT_EQ(read.tool_number, o.tool_number);
  EXPECT_EQ(read.post_tolerance_mm, o.post_tolerance_mm);
  ASSERT_TRUE(read.tool_shape);
  EXPECT_EQ(read.tool_shape->flute_length_mm, 2.5);
  ASSERT_EQ(read.tool_shape->holder.size(), 2u);
  EXPECT_EQ(read.tool_shape->holder[0].radius_top_mm, 9.5);
  // The settings posting takes from it, the tool length among them.
  const PostSettings s = post_settings(read);
  EXPECT_EQ(s.feed_mm_per_min, 1234.5);
  EXPECT_EQ(s.tool_number, 42);
  EXPECT_DOUBLE_EQ(s.tool_length_mm, toolpath::overall_length_mm(*o.tool_shape));
  // One line of header: the escapes keep the job's line break out of it.
  EXPECT_EQ(text.find('\n'), text.find("\npose,move,"));
}

TEST(ToolpathCsv, CrlfLineEndsReadTheSame) {
  const std::string text = toolpath_csv(two_poses(), full_origin());
  std::string crlf;
  for (const char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  ToolpathOrigin a, b;
  const toolpath::Toolpath pa = parse_toolpath_csv(text, "lf.csv", &a);
  const toolpath::Toolpath pb = parse_toolpath_csv(crlf, "crlf.csv", &b);
  ASSERT_EQ(pa.poses.size(), pb.poses.size());
  EXPECT_EQ(pa.poses[1].center_mm, pb.poses[1].center_mm);
  EXPECT_EQ(a.tool_number, b.tool_number);
  EXPECT_EQ(b.tool_shape->holder.size(), 2u);
}

TEST(ToolpathCsv, NamesThatCouldLeaveTheFolderOrSplitTheHeaderAreRefused) {
  for (const std::string& bad : std::vector<std::string>{"../x", "a/b", ".hidden", "", "a,b", "a\nb", "a=b", std::string(101, 'a')}) {
    ToolpathOrigin o = full_origin();
    o.tool = bad;
    if (!bad.empty()) {
      EXPECT_THROW((void)toolpath_csv(two_poses(), o), core::InvalidInput) << bad;
    }
  }
  const std::string text = toolpath_csv(two_poses(), full_origin());
  for (const std::string& bad : std::vector<std::string>{"../../../elsewhere/pwn", "a/b", ".x", "a b"}) {
    std::string edited = text;
    const std::string from = "operation=cam.finish-2";
    edited.replace(edited.find(from), from.size(), "operation=" + bad);
    try {
      (void)parse_toolpath_csv(edited, "t.csv");
      ADD_FAILURE() << bad;
    } catch (const core::InvalidInput& e) {
      EXPECT_EQ(e.diagnostics().front().line, 1);
      EXPECT_NE(e.diagnostics().front().message.find(bad), std::string::npos);
    }
  }
}

TEST(ToolpathCsv, ReadingStopsAtThePoseBound) {
  const std::string text = toolpath_csv(two_poses(), full_origin());
  EXPECT_EQ(parse_toolpath_csv(text, "t.csv", nullptr, 2).poses.size(), 2u);
  try {
    (void)parse_toolpath_csv(text, "t.csv", nullptr, 1);
    ADD_FAILURE();
  } catch (const core::InvalidInput& e) {
    EXPECT_EQ(e.diagnostics().front().key, "max_poses");
    EXPECT_EQ(e.diagnostics().front().line, 4);
  }
}

/// full_origin() with a flat end mill, or a bull nose of corner radius 0.25 mm.
ToolpathOrigin origin_with(toolpath::ToolShape shape) {
  ToolpathOrigin o = full_origin();
  o.tool_shape->shape = shape;
  if (shape == toolpath::ToolShape::Bull) o.tool_shape->corner_radius_mm = 0.25;
  return o;
}

/// The message of the problem reading `text` raises (line 1), empty when it reads.
std::string header_problem(const std::string& text) {
  try {
    (void)parse_toolpath_csv(text, "t.csv");
  } catch (const core::InvalidInput& e) {
    EXPECT_EQ(e.diagnostics().front().line, 1);
    return e.diagnostics().front().message;
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

/// two_poses() planned for a flat end, or for a bull nose of corner 0.25 mm.
toolpath::Toolpath planned_for(toolpath::ToolShape shape) {
  toolpath::Toolpath p = two_poses();
  p.shape = shape;
  p.corner_radius_mm = shape == toolpath::ToolShape::Bull ? 0.25 : 0.0;
  return p;
}

TEST(ToolpathCsv, FlatAndBullToolsReadBackAndABallsFileIsAsBefore) {
  const std::string ball = toolpath_csv(two_poses(), full_origin());
  EXPECT_EQ(ball.find("shape="), std::string::npos);
  EXPECT_EQ(ball.find("corner_radius_mm="), std::string::npos);
  const std::string flat = toolpath_csv(planned_for(toolpath::ToolShape::Flat), origin_with(toolpath::ToolShape::Flat));
  const std::string bull = toolpath_csv(planned_for(toolpath::ToolShape::Bull), origin_with(toolpath::ToolShape::Bull));
  // A path planned for one end is not written with another tool's.
  EXPECT_THROW((void)toolpath_csv(two_poses(), origin_with(toolpath::ToolShape::Flat)), core::InvalidInput);
  EXPECT_THROW((void)toolpath_csv(planned_for(toolpath::ToolShape::Flat), origin_with(toolpath::ToolShape::Bull)),
               core::InvalidInput);
  // The same file with the shape (and the bull's corner radius) at the end of the first line.
  EXPECT_EQ(flat, replaced(ball, "\npose,move,", ", shape=flat\npose,move,"));
  EXPECT_EQ(bull, replaced(ball, "\npose,move,", ", shape=bull, corner_radius_mm=0.25\npose,move,"));
  for (const auto& [text, shape, corner] : {std::tuple{flat, toolpath::ToolShape::Flat, 0.0},
                                            std::tuple{bull, toolpath::ToolShape::Bull, 0.25}}) {
    ToolpathOrigin read;
    const toolpath::Toolpath back = parse_toolpath_csv(text, "t.csv", &read);
    EXPECT_EQ(back.ball_radius_mm, 0.75);
    ASSERT_TRUE(read.tool_shape);
    EXPECT_EQ(read.tool_shape->shape, shape);
    EXPECT_EQ(read.tool_shape->corner_radius_mm, corner);
    EXPECT_EQ(read.tool_shape->radius_mm, 0.75);
    EXPECT_EQ(read.tool_shape->flute_length_mm, 2.5);
    EXPECT_EQ(back.shape, shape);  // the path knows its end: the post places the tips from it
    EXPECT_EQ(toolpath::cl_height_mm(back), corner);
    EXPECT_EQ(toolpath_csv(back, read), text);  // and writes back the same
  }
  ToolpathOrigin read;
  (void)parse_toolpath_csv(ball, "t.csv", &read);
  EXPECT_EQ(read.tool_shape->shape, toolpath::ToolShape::Ball);
  EXPECT_EQ(read.tool_shape->corner_radius_mm, 0.0);
}

TEST(ToolpathCsv, BadShapesAreRefusedNamingTheField) {
  const std::string ball = toolpath_csv(two_poses(), full_origin());
  const std::string bull = toolpath_csv(planned_for(toolpath::ToolShape::Bull), origin_with(toolpath::ToolShape::Bull));
  const auto at_end = [&](const std::string& text, const std::string& fields) {
    return replaced(text, "\npose,move,", fields + "\npose,move,");
  };
  EXPECT_NE(header_problem(at_end(ball, ", shape=round")).find("shape = \"round\"; allowed: ball, flat, bull"),
            std::string::npos);
  EXPECT_NE(header_problem(at_end(ball, ", shape=")).find("allowed: ball, flat, bull"), std::string::npos);
  EXPECT_NE(header_problem(at_end(ball, ", corner_radius_mm=0.25")).find("only a bull nose has a corner radius"),
            std::string::npos);
  EXPECT_NE(header_problem(at_end(ball, ", shape=flat, corner_radius_mm=0.25")).find("only a bull nose"),
            std::string::npos);
  EXPECT_NE(header_problem(at_end(ball, ", shape=bull")).find("corner radius must be > 0 and < radius_mm = 0.75"),
            std::string::npos);
  EXPECT_NE(header_problem(replaced(bull, "corner_radius_mm=0.25", "corner_radius_mm=0.75")).find("< radius_mm = 0.75"),
            std::string::npos);
  EXPECT_NE(header_problem(replaced(bull, "corner_radius_mm=0.25", "corner_radius_mm=1e308")).find("out of range"),
            std::string::npos);
  EXPECT_NE(header_problem(replaced(bull, "corner_radius_mm=0.25", "corner_radius_mm=nan")).find("finite"),
            std::string::npos);
  EXPECT_NE(header_problem(at_end(bull, ", shape=flat")).find("given twice"), std::string::npos);
  // A tool whose radius is not the path's: the file could not give it back.
  ToolpathOrigin other = origin_with(toolpath::ToolShape::Bull);
  other.tool_shape->radius_mm = 1.0;
  try {
    (void)toolpath_csv(two_poses(), other);
    ADD_FAILURE();
  } catch (const core::InvalidInput& e) {
    EXPECT_EQ(e.diagnostics().front().key, "radius_mm");
    EXPECT_NE(e.diagnostics().front().message.find("ball_radius_mm = 0.75"), std::string::npos);
  }
}

TEST(ToolpathCsv, TheProgramHeaderNamesTheShapeWithoutAToolText) {
  const auto tool_line = [](const ToolpathOrigin& o) { return program_header(o, 0.75, "0").tool; };
  EXPECT_EQ(tool_line(full_origin()), "ball_075 (ball R 0.75 mm)");
  ToolpathOrigin old = full_origin();  // an older file: no shape
  old.tool_shape.reset();
  EXPECT_EQ(tool_line(old), "ball_075 (ball R 0.75 mm)");
  EXPECT_EQ(tool_line(origin_with(toolpath::ToolShape::Flat)), "ball_075 (flat R 0.75 mm)");
  EXPECT_EQ(tool_line(origin_with(toolpath::ToolShape::Bull)), "ball_075 (bull R 0.75 mm, corner r 0.25 mm)");
  ToolpathOrigin given = origin_with(toolpath::ToolShape::Bull);
  given.tool_text = "T1 b: bull nose end mill";
  EXPECT_EQ(tool_line(given), "T1 b: bull nose end mill");
}

}  // namespace
}  // namespace helicam::job
