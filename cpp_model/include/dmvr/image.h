// dmvr::Image: 8-bit RGB, row 0 at the top, and its PNG files (through OpenImageIO).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace dmvr {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3, row-major from the top-left

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0) {}
  uint8_t* pixel(int x, int y) { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  const uint8_t* pixel(int x, int y) const {
    return &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
  }
};

// Writes beside the target and renames, so a failed write leaves no partial file.
void write_png(const Image& image, const std::filesystem::path& file);
// Reads any image OpenImageIO reads; keeps the first three channels (grey is replicated).
Image read_image(const std::filesystem::path& file);

}  // namespace dmvr
