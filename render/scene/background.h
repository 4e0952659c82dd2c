// render/scene/background.h: the dark vertical gradient behind every 3-D view (navy at the top
// to near black at the bottom), so that a lit globe and bright lines stand out and print well.
#pragma once
#include "render/scene/shader.h"

namespace apsis::render {

// Clears colour and depth, then draws the gradient with flat_program(ctx).
void draw_background_gradient(const ShaderProgram& flat_program);

}  // namespace apsis::render
