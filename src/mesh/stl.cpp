#include "helicam/mesh/stl.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <unordered_map>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "helicam/core/atomic_file.hpp"
#include "helicam/core/error.hpp"

namespace helicam::mesh {

namespace {

static_assert(std::endian::native == std::endian::little, "binary STL I/O assumes a little-endian host");

constexpr std::size_t header_bytes = 80;
constexpr std::size_t preamble_bytes = header_bytes + 4;
constexpr std::size_t triangle_bytes = 50;

[[noreturn]] void invalid(const std::filesystem::path& path, std::string message) {
  core::Diagnostic d;
  d.file = path.string();
  d.message = std::move(message);
  throw core::InvalidInput({d});
}

void put_float(std::string& out, float v) {
  char b[4];
  std::memcpy(b, &v, 4);
  out.append(b, 4);
}

float get_float(const char* p) {
  float v;
  std::memcpy(&v, p, 4);
  return v;
}

struct FloatKey {
  std::uint32_t x, y, z;
  bool operator==(const FloatKey&) const = default;
};

struct FloatKeyHash {
  std::size_t operator()(const FloatKey& k) const {
    std::uint64_t h = k.x;
    h = h * 0x9E3779B97F4A7C15ull ^ k.y;
    h = h * 0x9E3779B97F4A7C15ull ^ k.z;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

}  // namespace

void write_stl(const TriMesh& mesh, const std::filesystem::path& path, std::string_view solid_name) {
  const std::size_t n = mesh.triangles.size();
  if (n > UINT32_MAX) invalid(path, fmt::format("{} triangles do not fit a binary STL (at most {})", n, UINT32_MAX));
  const int nv = static_cast<int>(mesh.vertices.size());
  std::string out;
  out.reserve(preamble_bytes + triangle_bytes * n);
  std::string header = fmt::format("helicam binary STL: {}", solid_name);
  header.resize(header_bytes, ' ');
  out += header;
  const auto count = static_cast<std::uint32_t>(n);
  char c[4];
  std::memcpy(c, &count, 4);
  out.append(c, 4);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    for (int k : t) {
      if (k < 0 || k >= nv) {
        invalid(path, fmt::format("triangle {} refers to vertex {}, but the mesh has {} vertices", i, k, nv));
      }
    }
    Eigen::Vector3f v[3];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& x = mesh.vertices[t[k]];
      v[k] = {static_cast<float>(x.x()), static_cast<float>(x.y()), static_cast<float>(x.z())};
    }
    Eigen::Vector3f normal = (v[1] - v[0]).cross(v[2] - v[0]);
    const float len = normal.norm();
    normal = len > 0.0f ? Eigen::Vector3f(normal / len) : Eigen::Vector3f::Zero();
    for (int k = 0; k < 3; ++k) put_float(out, normal[k]);
    for (const auto& p : v) {
      for (int k = 0; k < 3; ++k) put_float(out, p[k]);
    }
    out.append(2, '\0');
  }
  core::write_file_atomically(path, out);
}

TriMesh read_stl(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::IoError(fmt::format("{}: cannot open for reading: {}", path.string(), std::strerror(errno)));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw core::IoError(fmt::format("{}: read error", path.string()));
  if (bytes.size() < preamble_bytes) {
    invalid(path, fmt::format("truncated binary STL: {} bytes, but the header and triangle count alone take {}",
                              bytes.size(), preamble_bytes));
  }
  std::uint32_t count;
  std::memcpy(&count, bytes.data() + header_bytes, 4);
  const std::uint64_t expected = preamble_bytes + std::uint64_t{triangle_bytes} * count;
  if (bytes.size() != expected) {
    const bool ascii = bytes.compare(0, 5, "solid") == 0 && bytes.find("facet") != std::string::npos;
    invalid(path, fmt::format("{}: the header announces {} triangles ({} bytes), but the file has {} bytes{}",
                              bytes.size() < expected ? "truncated binary STL" : "binary STL with trailing bytes",
                              count, expected, bytes.size(),
                              ascii ? " (it looks like ASCII STL, which is not supported)" : ""));
  }
  TriMesh mesh;
  mesh.triangles.reserve(count);
  mesh.vertices.reserve(count / 2 + 3);
  std::unordered_map<FloatKey, int, FloatKeyHash> index;
  index.reserve(count / 2 + 3);
  for (std::uint32_t i = 0; i < count; ++i) {
    const char* p = bytes.data() + preamble_bytes + std::size_t{triangle_bytes} * i + 12;  // skip the normal
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const char* q = p + 12 * k;
      const float x = get_float(q), y = get_float(q + 4), z = get_float(q + 8);
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
        invalid(path, fmt::format("triangle {} vertex {} has a coordinate that is not finite", i, k));
      }
      const FloatKey key{std::bit_cast<std::uint32_t>(x), std::bit_cast<std::uint32_t>(y), std::bit_cast<std::uint32_t>(z)};
      const auto [it, inserted] = index.try_emplace(key, static_cast<int>(mesh.vertices.size()));
      if (inserted) mesh.vertices.emplace_back(x, y, z);
      tri[k] = it->second;
    }
    mesh.triangles.push_back(tri);
  }
  return mesh;
}

}  // namespace helicam::mesh
