#include "dmvr/mesh.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>

#include <glm/geometric.hpp>

#include "dmvr/error.h"

namespace dmvr {
namespace {

glm::dvec2 sphere_uv(const glm::dvec3& p) {
  if (p.x == 0.0 && p.z == 0.0) return {0.0, p.y > 0.0 ? 0.0 : 1.0};
  double u = std::atan2(p.x, p.z) / (2.0 * std::numbers::pi);
  if (u < 0.0) u += 1.0;
  if (u >= 1.0) u = 0.0;
  return {u, std::acos(std::clamp(p.y, -1.0, 1.0)) / std::numbers::pi};
}

}  // namespace

TriangleMesh make_icosphere(int level) {
  std::vector<glm::dvec3> points{{0.0, 1.0, 0.0}};
  const double ring_y = 1.0 / std::sqrt(5.0), ring_r = 2.0 / std::sqrt(5.0);
  for (int k = 0; k < 5; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 5.0;
    points.push_back({ring_r * std::sin(a), ring_y, ring_r * std::cos(a)});
  }
  for (int k = 0; k < 5; ++k) {
    const double a = 2.0 * std::numbers::pi * (k + 0.5) / 5.0;
    points.push_back({ring_r * std::sin(a), -ring_y, ring_r * std::cos(a)});
  }
  points.push_back({0.0, -1.0, 0.0});
  // Upper ring 1..5, lower ring 6..10; lower vertex 6+k lies between upper k and k+1. Longitude
  // grows towards +x, so counter-clockwise from outside runs against it at the top.
  std::vector<std::array<std::uint32_t, 3>> faces;
  for (std::uint32_t k = 0; k < 5; ++k) {
    const std::uint32_t u0 = 1 + k, u1 = 1 + (k + 1) % 5, l0 = 6 + k, l1 = 6 + (k + 1) % 5;
    faces.push_back({0, u0, u1});
    faces.push_back({u0, l0, u1});
    faces.push_back({u1, l0, l1});
    faces.push_back({11, l1, l0});
  }
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto [it, added] = midpoints.emplace(key, static_cast<std::uint32_t>(points.size()));
      if (added) points.push_back(glm::normalize(points[a] + points[b]));
      return it->second;
    };
    std::vector<std::array<std::uint32_t, 3>> finer;
    for (const auto& f : faces) {
      const std::uint32_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]),
                          c = midpoint(f[2], f[0]);
      finer.push_back({f[0], a, c});
      finer.push_back({a, f[1], b});
      finer.push_back({c, b, f[2]});
      finer.push_back({a, b, c});
    }
    faces = std::move(finer);
  }
  TriangleMesh m;
  m.triangles = std::move(faces);
  for (const glm::dvec3& p : points) {
    m.positions.push_back(p);
    m.normals.push_back(p);
    m.uv.push_back(sphere_uv(p));
  }
  return m;
}

TriangleMesh make_plane(int divisions, double aspect) {
  const double ex = aspect >= 1.0 ? 1.0 : aspect, ez = aspect >= 1.0 ? 1.0 / aspect : 1.0;
  TriangleMesh m;
  const int n = divisions;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double u = static_cast<double>(i) / n, v = static_cast<double>(j) / n;
      m.positions.push_back({(2.0 * u - 1.0) * ex, 0.0, (2.0 * v - 1.0) * ez});
      m.normals.push_back({0.0, 1.0, 0.0});
      m.uv.push_back({u, v});
    }
  const auto at = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      // Seen from +y, +z is towards the viewer's bottom: (i,j) -> (i,j+1) -> (i+1,j) is ccw.
      m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j)});
      m.triangles.push_back({at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)});
    }
  return m;
}

TriangleMesh load_bezier_patches(const std::filesystem::path& file, int divisions) {
  std::ifstream in(file);
  if (!in) throw Error(file.string() + ": cannot open the patch file");
  std::vector<glm::dvec3> control;
  std::vector<std::array<int, 16>> patches;
  std::string line, word;
  int line_number = 0;
  const auto fail = [&](const std::string& what) -> void {
    throw Error(file.string() + ":" + std::to_string(line_number) + ": " + what);
  };
  std::size_t expected = 0;
  enum { none, vertices, patch_lines } section = none;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    if (line.rfind("vertices", 0) == 0 || line.rfind("patches", 0) == 0) {
      long long n = -1;
      s >> word >> n;
      if (n < 1 || n > 100000) fail("expected a count from 1 to 100000 after '" + word + "'");
      expected = static_cast<std::size_t>(n);
      section = word == "vertices" ? vertices : patch_lines;
      continue;
    }
    if (section == vertices && control.size() < expected) {
      glm::dvec3 p;
      if (!(s >> p.x >> p.y >> p.z) || !std::isfinite(p.x + p.y + p.z))
        fail("expected three numbers");
      control.push_back(p);
    } else if (section == patch_lines && patches.size() < expected) {
      std::array<int, 16> idx;
      for (int& i : idx)
        if (!(s >> i) || i < 0 || static_cast<std::size_t>(i) >= control.size())
          fail("expected 16 indices of the " + std::to_string(control.size()) + " vertices");
      patches.push_back(idx);
    } else {
      fail("unexpected line");
    }
  }
  if (patches.empty() || patches.size() != expected)
    throw Error(file.string() + ": expected " + std::to_string(expected) + " patches, found " +
                std::to_string(patches.size()));
  glm::dvec3 lo(1e300), hi(-1e300);
  for (glm::dvec3& p : control) {
    p = {p.x, p.z, -p.y};  // z up to y up
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double scale = 1.0 / (0.5 * glm::length(hi - lo));
  const auto bernstein = [](double t) {
    const double s = 1.0 - t;
    return std::array<double, 4>{s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t};
  };
  const auto derivative = [](double t) {
    const double s = 1.0 - t;
    return std::array<double, 4>{-3.0 * s * s, 3.0 * s * s - 6.0 * t * s, 6.0 * t * s - 3.0 * t * t,
                                 3.0 * t * t};
  };
  const auto snap = [](double x) { return std::round(x * 1048576.0) / 1048576.0; };
  TriangleMesh m;
  const int n = divisions;
  for (const auto& patch : patches) {
    const auto at = [&](double u, double v, glm::dvec3& du, glm::dvec3& dv) {
      const auto bu = bernstein(u), bv = bernstein(v), eu = derivative(u), ev = derivative(v);
      glm::dvec3 p(0.0);
      du = dv = glm::dvec3(0.0);
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
          const glm::dvec3 q = (control[patch[r * 4 + c]] - centre) * scale;
          p += bv[r] * bu[c] * q;
          du += bv[r] * eu[c] * q;
          dv += ev[r] * bu[c] * q;
        }
      return p;
    };
    const auto first = static_cast<std::uint32_t>(m.positions.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const double u = static_cast<double>(i) / n, v = static_cast<double>(j) / n;
        glm::dvec3 du, dv;
        const glm::dvec3 p = at(u, v, du, dv);
        glm::dvec3 normal = glm::cross(du, dv);
        if (glm::length(normal) < 1e-9) {  // a collapsed edge: just beside it
          glm::dvec3 du2, dv2;
          at(std::clamp(u, 1e-4, 1.0 - 1e-4), std::clamp(v, 1e-4, 1.0 - 1e-4), du2, dv2);
          normal = glm::cross(du2, dv2);
        }
        m.positions.push_back({snap(p.x), snap(p.y), snap(p.z)});
        m.normals.push_back(glm::normalize(normal));
        m.uv.push_back({u, v});
      }
    const auto index = [&](int i, int j) {
      return first + static_cast<std::uint32_t>(j * (n + 1) + i);
    };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        m.triangles.push_back({index(i, j), index(i + 1, j), index(i + 1, j + 1)});
        m.triangles.push_back({index(i, j), index(i + 1, j + 1), index(i, j + 1)});
      }
  }
  return m;
}

void write_ply(const TriangleMesh& mesh, const std::filesystem::path& file) {
  static_assert(std::endian::native == std::endian::little);
  const bool normals = mesh.normals.size() == mesh.positions.size() && !mesh.normals.empty();
  const std::filesystem::path partial = file.string() + ".partial";
  {
    std::ofstream out(partial, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\ncomment dmvr displaced mesh\n"
        << "element vertex " << mesh.positions.size() << "\n"
        << "property double x\nproperty double y\nproperty double z\n";
    if (normals) out << "property double nx\nproperty double ny\nproperty double nz\n";
    out << "element face " << mesh.triangles.size() << "\n"
        << "property list uchar int vertex_indices\nend_header\n";
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
      out.write(reinterpret_cast<const char*>(&mesh.positions[i]), 3 * sizeof(double));
      if (normals) out.write(reinterpret_cast<const char*>(&mesh.normals[i]), 3 * sizeof(double));
    }
    for (const auto& t : mesh.triangles) {
      const char count = 3;
      const std::array<std::int32_t, 3> v{static_cast<std::int32_t>(t[0]),
                                          static_cast<std::int32_t>(t[1]),
                                          static_cast<std::int32_t>(t[2])};
      out.write(&count, 1);
      out.write(reinterpret_cast<const char*>(v.data()), sizeof v);
    }
    if (!out) throw Error(file.string() + ": cannot write the mesh");
  }
  std::filesystem::rename(partial, file);
}

}  // namespace dmvr
