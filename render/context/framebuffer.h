// render/context/framebuffer.h: an off-screen render target we own: 4x multisampled colour
// (RGBA8) and depth (24 bit) renderbuffers, resolved by a blit into a single-sample target and
// read back as RGB, top row first.
#pragma once
#include "render/context/gl.h"
#include "render/context/gl_context.h"
#include "render/image/rgb_image.h"

namespace apsis::render {

class Framebuffer {
 public:
  // width, height [px]; samples: 1 or 4 (llvmpipe's GL_MAX_SAMPLES). Throws when incomplete.
  Framebuffer(int width, int height, int samples = 4);
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  void bind();          // binds the multisampled target and sets the viewport
  RgbImage read_rgb();  // resolves, reads back and flips to top-down rows

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_, samples_;
  GLuint msaa_fbo_ = 0, msaa_color_ = 0, msaa_depth_ = 0;
  GLuint resolve_fbo_ = 0, resolve_color_ = 0;
};

// The framebuffer of `ctx` of this size, made once and kept with the context: llvmpipe zeroes
// each new 4x-multisampled colour and depth store (about 20 MB at 800 x 800), which was 6 % of a
// briefing's CPU. Its contents are whatever the last view drew: views clear it first (every view
// starts with draw_background_gradient, which clears colour and depth).
Framebuffer& framebuffer(GlContext& ctx, int width, int height, int samples = 4);

}  // namespace apsis::render
