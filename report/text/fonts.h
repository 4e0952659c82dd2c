// report/text/fonts.h: DejaVu font files found with fontconfig (never by a hard-coded path).
#pragma once
#include <string>

namespace apsis::report {

enum class FontFace { sans, sans_bold, sans_oblique, mono };

// The font family Pango and Cairo use for every figure.
inline constexpr const char* kFontFamily = "DejaVu Sans";

// Path of the TrueType file for a face (libharu embeds files). Throws std::runtime_error when
// fontconfig finds no DejaVu font (install fonts-dejavu-core).
std::string font_file(FontFace face);

}  // namespace apsis::report
