#include "render/assets/texture.h"

#include <jpeglib.h>

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "compute/core/input_error.h"

namespace apsis::render {

namespace {
struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
};
void on_jpeg_error(j_common_ptr cinfo) {
  std::longjmp(reinterpret_cast<JpegError*>(cinfo->err)->jump, 1);
}
}  // namespace

RgbImage read_jpeg(const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), std::fclose);
  if (!f) throw InputError(path, 0, "", "cannot open the JPEG file");
  jpeg_decompress_struct cinfo{};
  JpegError err{};
  cinfo.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = on_jpeg_error;
  RgbImage img;
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&cinfo);
    throw InputError(path, 0, "", "corrupt JPEG file");
  }
  jpeg_create_decompress(&cinfo);
  jpeg_stdio_src(&cinfo, f.get());
  jpeg_read_header(&cinfo, TRUE);
  cinfo.out_color_space = JCS_RGB;
  jpeg_start_decompress(&cinfo);
  if (cinfo.output_components != 3 || cinfo.output_width > 16384 || cinfo.output_height > 16384) {
    jpeg_destroy_decompress(&cinfo);
    throw InputError(path, 0, "", "unsupported JPEG layout");
  }
  img = RgbImage(static_cast<int>(cinfo.output_width), static_cast<int>(cinfo.output_height));
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = img.row(static_cast<int>(cinfo.output_scanline));
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  return img;
}

std::optional<std::string> find_earth_texture() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("APSIS_EARTH_TEXTURE")) {
    if (fs::exists(env)) return std::string(env);
    return std::nullopt;  // an explicit path that is missing is not silently replaced
  }
  for (const char* p : {"/usr/share/xplanet/images/earth.jpg"}) {
    if (fs::exists(p)) return std::string(p);
  }
  return std::nullopt;
}

std::optional<std::string> find_earth_night_texture() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("APSIS_EARTH_NIGHT_TEXTURE")) {
    if (fs::exists(env)) return std::string(env);
    return std::nullopt;
  }
  if (fs::exists("/usr/share/xplanet/images/night.jpg")) {
    return std::string("/usr/share/xplanet/images/night.jpg");
  }
  return std::nullopt;
}

namespace {
// The next level of a mipmap chain: each texel the mean of (up to) 2 x 2 texels of `img`, with
// rounding; a dimension of 1 stays 1. Done on the CPU because glGenerateMipmap on llvmpipe
// renders every level through a blit shader that it JIT-compiles first: about 60 ms of a 1.4 s
// briefing for the two 2048 x 1024 Earth maps (bench/brief_bench), against about 5 ms here.
RgbImage half_size(const RgbImage& img) {
  RgbImage out(std::max(1, img.width / 2), std::max(1, img.height / 2));
  const int sx = img.width > 1 ? 2 : 1, sy = img.height > 1 ? 2 : 1;
  for (int y = 0; y < out.height; ++y) {
    const uint8_t* r0 = img.row(y * sy);
    const uint8_t* r1 = img.row(y * sy + sy - 1);
    uint8_t* o = out.row(y);
    for (int x = 0; x < out.width; ++x) {
      const int a = 3 * x * sx, b = a + 3 * (sx - 1);
      for (int c = 0; c < 3; ++c) {
        o[3 * x + c] =
            static_cast<uint8_t>((r0[a + c] + r0[b + c] + r1[a + c] + r1[b + c] + 2) / 4);
      }
    }
  }
  return out;
}
}  // namespace

Texture2D::Texture2D(const RgbImage& img) {
  glGenTextures(1, &id_);
  glBindTexture(GL_TEXTURE_2D, id_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, img.width, img.height, 0, GL_RGB, GL_UNSIGNED_BYTE,
               img.pixels.data());
  // The full chain down to 1 x 1, as glGenerateMipmap would make it (a 2 x 2 box filter).
  RgbImage level = img;
  for (int l = 1; level.width > 1 || level.height > 1; ++l) {
    level = half_size(level);
    glTexImage2D(GL_TEXTURE_2D, l, GL_RGB8, level.width, level.height, 0, GL_RGB, GL_UNSIGNED_BYTE,
                 level.pixels.data());
  }
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

Texture2D::~Texture2D() {
  if (id_) glDeleteTextures(1, &id_);
}

void Texture2D::bind(int unit) const {
  glActiveTexture(GL_TEXTURE0 + unit);
  glBindTexture(GL_TEXTURE_2D, id_);
}

}  // namespace apsis::render
