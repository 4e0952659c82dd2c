// render/image/rgb_image.h: 8-bit RGB images and PNG I/O. It lives in the render layer, the
// lowest layer that makes pictures, so that render, report and the golden comparator share it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace apsis::render {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // rows top to bottom, 3 bytes a pixel

  RgbImage() = default;
  RgbImage(int w, int h, uint8_t fill = 0)
      : width(w), height(h), pixels(static_cast<size_t>(w) * h * 3, fill) {}
  uint8_t* row(int y) { return pixels.data() + static_cast<size_t>(y) * width * 3; }
  const uint8_t* row(int y) const { return pixels.data() + static_cast<size_t>(y) * width * 3; }
  uint8_t* at(int x, int y) { return row(y) + 3 * x; }
  const uint8_t* at(int x, int y) const { return row(y) + 3 * x; }
};

// PNG bytes of the image (no time or text chunks, so the same image gives the same bytes).
std::string encode_png(const RgbImage& img);
// Baseline JPEG bytes of the image at `quality` (1-100), 4:4:4 (no chroma subsampling, so thin
// coloured lines keep their colour). For photographic pictures (the 3-D views) embedded in a
// PDF, where JPEG is about ten times faster than deflate and smaller; deterministic for the same
// image on the same machine.
std::string encode_jpeg(const RgbImage& img, int quality = 92);
// Writes a PNG through a temporary file and a rename. Throws apsis::InputError on failure.
void write_png(const std::string& path, const RgbImage& img);
// Reads any 8-bit PNG as RGB (alpha is composited onto black, grey expanded). Throws
// apsis::InputError naming the file when it cannot be read.
RgbImage read_png(const std::string& path);

}  // namespace apsis::render
