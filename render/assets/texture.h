// render/assets/texture.h: images from disk (JPEG, PNG) and GL textures.
#pragma once
#include <optional>
#include <string>

#include "render/context/gl.h"
#include "render/image/rgb_image.h"

namespace apsis::render {

// Decodes a baseline or progressive JPEG (libjpeg) as RGB. Throws apsis::InputError naming the
// file when it cannot be read.
RgbImage read_jpeg(const std::string& path);

// Where the Earth texture is: $APSIS_EARTH_TEXTURE, else Debian's xplanet-images map
// (an equirectangular day map, longitude -180..180 left to right). nullopt when neither exists.
std::optional<std::string> find_earth_texture();
// The Earth's night side (city lights, same projection): $APSIS_EARTH_NIGHT_TEXTURE, else
// xplanet-images' night.jpg. nullopt when neither exists.
std::optional<std::string> find_earth_night_texture();

class Texture2D {
 public:
  explicit Texture2D(const RgbImage& img);  // RGB8, trilinear mipmaps, wraps in u
  ~Texture2D();
  Texture2D(const Texture2D&) = delete;
  Texture2D& operator=(const Texture2D&) = delete;
  void bind(int unit) const;

 private:
  GLuint id_ = 0;
};

}  // namespace apsis::render
