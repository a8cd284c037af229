#include "dmvr/image.h"

#include <OpenImageIO/imageio.h>

#include "dmvr/error.h"

namespace dmvr {

void write_png(const Image& image, const std::filesystem::path& file) {
  const std::filesystem::path partial = file.string() + ".partial.png";
  auto out = OIIO::ImageOutput::create(partial.string());
  OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
  if (!out || !out->open(partial.string(), spec) ||
      !out->write_image(OIIO::TypeDesc::UINT8, image.rgb.data()) || !out->close()) {
    std::string why = out ? out->geterror() : OIIO::geterror();
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw Error(file.string() + ": cannot write the image (" + why + ")");
  }
  std::error_code ec;
  std::filesystem::rename(partial, file, ec);
  if (ec) {
    std::filesystem::remove(partial, ec);
    throw Error(file.string() + ": cannot write the image (" + ec.message() + ")");
  }
}

Image read_image(const std::filesystem::path& file) {
  auto in = OIIO::ImageInput::open(file.string());
  if (!in) throw Error(file.string() + ": cannot read the image (" + OIIO::geterror() + ")");
  const OIIO::ImageSpec& spec = in->spec();
  const int channels = spec.nchannels;
  std::vector<uint8_t> all(static_cast<std::size_t>(spec.width) * spec.height * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, all.data()))
    throw Error(file.string() + ": cannot read the image (" + in->geterror() + ")");
  Image image(spec.width, spec.height);
  for (std::size_t p = 0; p < static_cast<std::size_t>(spec.width) * spec.height; ++p)
    for (int c = 0; c < 3; ++c) image.rgb[p * 3 + c] = all[p * channels + std::min(c, channels - 1)];
  return image;
}

}  // namespace dmvr
