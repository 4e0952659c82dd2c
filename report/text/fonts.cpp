#include "report/text/fonts.h"

#include <fontconfig/fontconfig.h>

#include <map>
#include <mutex>
#include <stdexcept>

namespace apsis::report {

std::string font_file(FontFace face) {
  static std::mutex mu;
  static std::map<FontFace, std::string> cache;
  std::lock_guard<std::mutex> lock(mu);
  if (auto it = cache.find(face); it != cache.end()) return it->second;
  const char* pattern = "DejaVu Sans";
  switch (face) {
    case FontFace::sans:
      pattern = "DejaVu Sans:style=Book";
      break;
    case FontFace::sans_bold:
      pattern = "DejaVu Sans:style=Bold";
      break;
    case FontFace::sans_oblique:
      pattern = "DejaVu Sans:style=Oblique";
      break;
    case FontFace::mono:
      pattern = "DejaVu Sans Mono:style=Book";
      break;
  }
  FcInit();
  FcPattern* pat = FcNameParse(reinterpret_cast<const FcChar8*>(pattern));
  FcConfigSubstitute(nullptr, pat, FcMatchPattern);
  FcDefaultSubstitute(pat);
  FcResult result = FcResultNoMatch;
  FcPattern* match = FcFontMatch(nullptr, pat, &result);
  std::string path;
  FcChar8* file = nullptr;
  FcChar8* family = nullptr;
  if (match && FcPatternGetString(match, FC_FILE, 0, &file) == FcResultMatch &&
      FcPatternGetString(match, FC_FAMILY, 0, &family) == FcResultMatch &&
      std::string(reinterpret_cast<const char*>(family)).rfind("DejaVu", 0) == 0) {
    path = reinterpret_cast<const char*>(file);
  }
  if (match) FcPatternDestroy(match);
  FcPatternDestroy(pat);
  if (path.empty()) {
    throw std::runtime_error(std::string("fontconfig finds no font for '") + pattern +
                             "' (install fonts-dejavu-core)");
  }
  cache[face] = path;
  return path;
}

}  // namespace apsis::report
