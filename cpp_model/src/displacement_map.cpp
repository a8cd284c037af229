#include "dmvr/displacement_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <OpenImageIO/imageio.h>

#include "dmvr/error.h"

namespace dmvr {
namespace {

// The two texels and the weight of the second along one axis for coordinate c in [0, 1].
struct Taps {
  int i0, i1;
  double f;
};

Taps taps(double c, int n, bool wrap) {
  const double x = c * n - 0.5;
  const double fl = std::floor(x);
  Taps t{0, 0, x - fl};
  const long long i = static_cast<long long>(std::clamp(fl, -1e9, 1e9));
  if (wrap) {
    t.i0 = static_cast<int>(((i % n) + n) % n);
    t.i1 = (t.i0 + 1) % n;
  } else {
    t.i0 = static_cast<int>(std::clamp<long long>(i, 0, n - 1));
    t.i1 = static_cast<int>(std::clamp<long long>(i + 1, 0, n - 1));
  }
  return t;
}

// 5x7 glyphs, one row per string, '#' set.
constexpr std::array<std::array<const char*, 7>, 4> kGlyphs{{
    {"####.", "#...#", "#...#", "#...#", "#...#", "#...#", "####."},  // D
    {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"},  // M
    {"#...#", "#...#", "#...#", "#...#", ".#.#.", ".#.#.", "..#.."},  // V
    {"####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"},  // R
}};

}  // namespace

double DisplacementMap::sample(double u, double v) const {
  const Taps tu = taps(u, width, wrap_u), tv = taps(v, height, false);
  const double top = value(tu.i0, tv.i0) + tu.f * (value(tu.i1, tv.i0) - value(tu.i0, tv.i0));
  const double bottom = value(tu.i0, tv.i1) + tu.f * (value(tu.i1, tv.i1) - value(tu.i0, tv.i1));
  return top + tv.f * (bottom - top);
}

glm::dvec2 DisplacementMap::gradient(double u, double v) const {
  const Taps tu = taps(u, width, wrap_u), tv = taps(v, height, false);
  const double a = value(tu.i0, tv.i0), b = value(tu.i1, tv.i0), c = value(tu.i0, tv.i1),
               d = value(tu.i1, tv.i1);
  // Clamped taps coincide at the border, where the map is flat.
  const double du = tu.i0 == tu.i1 ? 0.0 : ((b - a) + tv.f * ((d - c) - (b - a))) * width;
  const double dv = tv.i0 == tv.i1 ? 0.0 : ((c - a) + tu.f * ((d - b) - (c - a))) * height;
  return {du, dv};
}

DisplacementMap load_displacement_map(const std::filesystem::path& file) {
  auto in = OIIO::ImageInput::open(file.string());
  if (!in) throw Error(file.string() + ": cannot read the map (" + OIIO::geterror() + ")");
  const OIIO::ImageSpec& spec = in->spec();
  DisplacementMap m;
  m.width = spec.width;
  m.height = spec.height;
  if (m.width < 1 || m.height < 1 || m.width > 16384 || m.height > 16384)
    throw Error(file.string() + ": a map of " + std::to_string(m.width) + "x" +
                std::to_string(m.height) + " texels is outside 1..16384 per side");
  m.texels.resize(static_cast<std::size_t>(m.width) * m.height);
  if (!in->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT16, m.texels.data()))
    throw Error(file.string() + ": cannot read the map (" + in->geterror() + ")");
  return m;
}

const std::vector<std::string>& synthetic_displacement_map_names() {
  static const std::vector<std::string> names{"waves", "bumps", "step", "text", "constant"};
  return names;
}

std::string synthetic_displacement_map_choices() {
  std::string list;
  for (const std::string& n : synthetic_displacement_map_names())
    list += (list.empty() ? "" : ", ") + n;
  return list;
}

DisplacementMap synthetic_displacement_map(const std::string& name, int size) {
  const auto& names = synthetic_displacement_map_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw Error("'" + name + "' is not one of " + synthetic_displacement_map_choices());
  DisplacementMap m;
  m.width = m.height = size;
  m.wrap_u = name == "waves";
  m.texels.resize(static_cast<std::size_t>(size) * size);
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      const double u = (i + 0.5) / size, v = (j + 0.5) / size;
      double d = 1.0;
      if (name == "waves") {
        // Flat near the poles, where a sphere's u is singular (colatitudes below 9 degrees).
        const auto ramp = [](double x) {
          const double t = std::clamp((x - 0.05) / 0.1, 0.0, 1.0);
          return t * t * (3.0 - 2.0 * t);
        };
        d = 0.5 + 0.5 * std::sin(16.0 * std::numbers::pi * u) *
                      std::sin(6.0 * std::numbers::pi * v) * ramp(v) * ramp(1.0 - v);
      } else if (name == "bumps") {
        const double s =
            std::sin(3.0 * std::numbers::pi * u) * std::sin(3.0 * std::numbers::pi * v);
        d = i == 0 || j == 0 || i == size - 1 || j == size - 1 ? 0.0 : s * s;
      } else if (name == "step") {
        d = u < 0.5 ? 0.0 : 1.0;
      } else if (name == "text") {
        // Four glyphs of 5x7 cells, one cell apart, centred in a square of 28x28 cells.
        const int gx = static_cast<int>(std::floor(u * 28.0)) - 2;
        const int gy = static_cast<int>(std::floor(v * 28.0)) - 10;
        const int glyph = gx / 6, column = gx % 6;
        d = gx >= 0 && gx < 24 && gy >= 0 && gy < 7 && column < 5 &&
                    kGlyphs[glyph][gy][column] == '#'
                ? 1.0
                : 0.0;
      }
      m.texels[static_cast<std::size_t>(j) * size + i] =
          static_cast<std::uint16_t>(std::lround(std::clamp(d, 0.0, 1.0) * 65535.0));
    }
  return m;
}

}  // namespace dmvr
