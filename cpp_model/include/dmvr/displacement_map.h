// dmvr::DisplacementMap: the height field d(u, v) of displacement and bump mapping (DESIGN §5),
// texels of 16 bits (d = texel / 65535, in [0, 1]), shared by the float and fixed models.
// Texel (i, j) sits at u = (i + 0.5) / width, v = (j + 0.5) / height; row 0 is the image's top.
// Lookups are bilinear; u wraps or clamps (wrap_u), v always clamps.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

namespace dmvr {

struct DisplacementMap {
  int width = 0, height = 0;
  std::vector<std::uint16_t> texels;  // width * height, row-major from the top
  bool wrap_u = false;

  std::uint16_t texel(int i, int j) const {
    return texels[static_cast<std::size_t>(j) * width + i];
  }
  double value(int i, int j) const { return texel(i, j) / 65535.0; }
  // Bilinear d(u, v) in [0, 1] and its derivatives (dd/du, dd/dv) inside the cell of (u, v).
  double sample(double u, double v) const;
  glm::dvec2 gradient(double u, double v) const;
};

// u brought within half a period of `reference`, so that an interpolation between the two takes
// the short way round a wrapping map (lookups wrap, so the value is the same texture point).
inline double unwrapped_u(double reference, double u) {
  if (u - reference > 0.5) return u - 1.0;
  if (u - reference < -0.5) return u + 1.0;
  return u;
}

// Any image OpenImageIO reads; the first channel, scaled from its type's range to 16 bits.
DisplacementMap load_displacement_map(const std::filesystem::path& file);

// size x size texels of a named map, or an Error naming the accepted names:
//   waves:    0.5 + 0.5 sin(16πu) sin(6πv) s(v) s(1 − v), periodic in u, and 0.5 within
//             v < 0.05 of either pole (s a smoothstep from 0.05 to 0.15): for spheres
//   bumps:    sin²(3πu) sin²(3πv), its border texels 0 (patches of the teapot: no cracks)
//   step:     0 for u < 0.5, 1 from there (a map with a step)
//   text:     the letters DMVR, 1 on 0 (a text-like map, thesis figure 2.2)
//   constant: 1 everywhere (maximal displacement)
DisplacementMap synthetic_displacement_map(const std::string& name, int size);
const std::vector<std::string>& synthetic_displacement_map_names();
std::string synthetic_displacement_map_choices();  // "waves, bumps, ..." for messages

}  // namespace dmvr
