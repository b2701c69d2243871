#include "helicam/mesh/stl.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "helicam/core/error.hpp"
#include "helicam/mesh/tessellate.hpp"
#include "mesh_test_support.hpp"

namespace helicam::mesh {
namespace {

namespace fs = std::filesystem;

class Stl : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("helicam_stl_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                       "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  static std::string bytes_of(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  static void put(const fs::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
  }
  /// The message of the InvalidInput that reading p throws ("" when it does not throw one).
  static std::string read_error(const fs::path& p) {
    try {
      read_stl(p);
    } catch (const core::InvalidInput& e) {
      EXPECT_EQ(e.diagnostics().at(0).file, p.string());
      return e.what();
    }
    return "";
  }

  fs::path dir;
};

TEST_F(Stl, RoundTripIsBitExact) {
  const TessellationResult r = tessellate(testing::reference_part(2, testing::Part::Tooth));
  const fs::path a = dir / "tooth.stl";
  write_stl(r.mesh, a, "oscillating tooth");
  const std::string first = bytes_of(a);
  ASSERT_EQ(first.size(), 84 + 50 * r.mesh.triangles.size());
  EXPECT_NE(first.rfind("solid", 0), 0u) << "a binary header must not look like ASCII STL";
  EXPECT_NE(first.find("oscillating tooth"), std::string::npos);

  const TriMesh back = read_stl(a);
  // Same topology, vertices rounded to float and merged back into the same shared vertices.
  ASSERT_EQ(back.vertices.size(), r.mesh.vertices.size());
  ASSERT_EQ(back.triangles.size(), r.mesh.triangles.size());
  for (std::size_t t = 0; t < back.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      // Compared as floats: GCC 12's SLP vectoriser drops the rounding in double -> float -> double
      // (Eigen::Vector3d(float(x), float(y), float(z)) keeps x and y unrounded at -O2).
      const Eigen::Vector3d& x = r.mesh.vertices[r.mesh.triangles[t][k]];
      const Eigen::Vector3d& y = back.vertices[back.triangles[t][k]];
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(static_cast<float>(y[c]), static_cast<float>(x[c])) << "triangle " << t << " vertex " << k;
        ASSERT_LE(std::abs(y[c] - x[c]), 4e-6) << "float rounding at |x| < 64 mm";
      }
    }
  }
  const fs::path b = dir / "again.stl";
  write_stl(back, b, "oscillating tooth");
  EXPECT_EQ(bytes_of(b), first);
  EXPECT_EQ(read_stl(b).vertices, back.vertices);
}

TEST_F(Stl, NormalsPointOutward) {
  const TessellationResult r = tessellate(testing::reference_part(1, testing::Part::Tooth));
  const fs::path p = dir / "t.stl";
  write_stl(r.mesh, p, "t");
  const std::string s = bytes_of(p);
  for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t) {
    float n[3];
    std::memcpy(n, s.data() + 84 + 50 * t, 12);
    const auto& tri = r.mesh.triangles[t];
    const Eigen::Vector3d e = (r.mesh.vertices[tri[1]] - r.mesh.vertices[tri[0]])
                                  .cross(r.mesh.vertices[tri[2]] - r.mesh.vertices[tri[0]])
                                  .normalized();
    ASSERT_NEAR(Eigen::Vector3d(n[0], n[1], n[2]).dot(e), 1.0, 1e-5) << "triangle " << t;
  }
}

TEST_F(Stl, TruncatedFileIsAClearError) {
  const TessellationResult r = tessellate(testing::reference_part(2, testing::Part::Tooth));
  const fs::path p = dir / "cut.stl";
  write_stl(r.mesh, p, "tooth");
  const std::string full = bytes_of(p);

  put(p, full.substr(0, full.size() - 7));
  const std::string cut = read_error(p);
  EXPECT_NE(cut.find("truncated"), std::string::npos) << cut;
  EXPECT_NE(cut.find(std::to_string(r.mesh.triangles.size()) + " triangles"), std::string::npos) << cut;
  EXPECT_NE(cut.find(p.string()), std::string::npos) << cut;

  put(p, full.substr(0, 50));
  const std::string header = read_error(p);
  EXPECT_NE(header.find("truncated"), std::string::npos) << header;
  EXPECT_NE(header.find("50 bytes"), std::string::npos) << header;

  put(p, full + "extra");
  const std::string trailing = read_error(p);
  EXPECT_NE(trailing.find("trailing"), std::string::npos) << trailing;
}

TEST_F(Stl, AsciiStlIsNamed) {
  const fs::path p = dir / "ascii.stl";
  put(p, "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
         "  endloop\n endfacet\nendsolid x\n");
  const std::string message = read_error(p);
  EXPECT_NE(message.find("ASCII"), std::string::npos) << message;
}

TEST_F(Stl, NonFiniteCoordinateIsRejected) {
  TriMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, std::numeric_limits<double>::infinity(), 0}};
  m.triangles = {{0, 1, 2}};
  const fs::path p = dir / "inf.stl";
  write_stl(m, p, "inf");
  EXPECT_NE(read_error(p).find("not finite"), std::string::npos);
}

TEST_F(Stl, MissingFileAndUnwritableDirectoryAreIoErrors) {
  EXPECT_THROW(read_stl(dir / "nope.stl"), core::IoError);
  const TriMesh m = tessellate(testing::reference_part(2, testing::Part::Tooth)).mesh;
  EXPECT_THROW(write_stl(m, dir / "no" / "such" / "dir" / "t.stl", "t"), core::IoError);
}

TEST_F(Stl, BadIndexLeavesNoFileBehind) {
  TriMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 3}};
  const fs::path p = dir / "bad.stl";
  EXPECT_THROW(write_stl(m, p, "bad"), core::InvalidInput);
  EXPECT_TRUE(fs::is_empty(dir)) << "no target and no temporary file may remain";
}

}  // namespace
}  // namespace helicam::mesh
