#include "report/image/golden.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "compute/core/atomic_file.h"
#include "compute/core/input_error.h"
#include "compute/core/read_file.h"

namespace apsis::report {

namespace fs = std::filesystem;

GoldenTolerance scene_tolerance() { return {3, 0.001, ""}; }
GoldenTolerance plot_tolerance() { return {1, 0.0005, ""}; }

namespace {
std::string read_all(const fs::path& p) {
  return compute::read_input_file(p.string(), std::size_t{1} << 20, "golden sidecar");
}

// |difference| x 10 in red over a faded grey copy of the expected image.
render::RgbImage diff_image(const render::RgbImage& a, const render::RgbImage& e) {
  render::RgbImage d(e.width, e.height);
  for (int y = 0; y < e.height; ++y) {
    for (int x = 0; x < e.width; ++x) {
      const uint8_t* pa = a.at(x, y);
      const uint8_t* pe = e.at(x, y);
      int delta = 0;
      for (int c = 0; c < 3; ++c) delta = std::max(delta, std::abs(pa[c] - pe[c]));
      const int grey = (pe[0] * 30 + pe[1] * 59 + pe[2] * 11) / 100;
      const uint8_t faded = static_cast<uint8_t>(200 + grey * 55 / 255);
      uint8_t* pd = d.at(x, y);
      if (delta > 0) {
        const int v = std::min(255, delta * 10);
        pd[0] = 255;
        pd[1] = static_cast<uint8_t>(255 - v);
        pd[2] = static_cast<uint8_t>(255 - v);
      } else {
        pd[0] = pd[1] = pd[2] = faded;
      }
    }
  }
  return d;
}
}  // namespace

GoldenResult compare_with_golden(const render::RgbImage& actual, const std::string& golden_root,
                                 const std::string& suite, const std::string& name,
                                 const GoldenTolerance& tol_in, const std::string& artefact_dir,
                                 const std::string& fingerprint) {
  GoldenResult r;
  const fs::path golden = fs::path(golden_root) / suite / (name + ".png");
  const fs::path sidecar = fs::path(golden_root) / suite / (name + ".json");
  const fs::path art = fs::path(artefact_dir) / suite;
  GoldenTolerance tol = tol_in;
  if (fs::exists(sidecar)) {
    const auto j = nlohmann::json::parse(read_all(sidecar));
    tol.max_channel_delta = j.value("max_channel_delta", tol.max_channel_delta);
    tol.max_fraction = j.value("max_fraction", tol.max_fraction);
    tol.reason = j.value("reason", std::string());
  }
  const char* update = std::getenv("APSIS_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    if (std::getenv("CI")) {
      r.message = "APSIS_UPDATE_GOLDEN=1 is refused when CI is set: goldens change only by hand";
      return r;
    }
    render::write_png(golden.string(), actual);
    r.updated = r.passed = true;
    r.message = "golden rewritten: " + golden.string() + " (look at it before committing)";
    return r;
  }
  const std::string fp_note = fingerprint.empty() ? "" : "\n  renderer now: " + fingerprint + [&] {
    const fs::path f = fs::path(golden_root) / "FINGERPRINT";
    return fs::exists(f) ? "\n  goldens made with: " + read_all(f) : std::string();
  }();
  fs::create_directories(art);
  const fs::path actual_png = art / (name + ".actual.png");
  if (!fs::exists(golden)) {
    render::write_png(actual_png.string(), actual);
    r.missing = true;
    r.message = "no golden " + golden.string() + "; the picture is at " + actual_png.string() +
                " (look at it, then APSIS_UPDATE_GOLDEN=1 to accept)";
    return r;
  }
  const render::RgbImage expected = render::read_png(golden.string());
  if (expected.width != actual.width || expected.height != actual.height) {
    render::write_png(actual_png.string(), actual);
    r.message = "size differs: golden " + std::to_string(expected.width) + "x" +
                std::to_string(expected.height) + ", actual " + std::to_string(actual.width) + "x" +
                std::to_string(actual.height) + "; actual at " + actual_png.string() + fp_note;
    return r;
  }
  if (expected.pixels == actual.pixels) {
    r.passed = r.exact = true;
    r.message = "identical";
    return r;
  }
  size_t bad = 0;
  double sq = 0;
  for (size_t i = 0; i < actual.pixels.size(); i += 3) {
    int delta = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(actual.pixels[i + c] - expected.pixels[i + c]);
      delta = std::max(delta, d);
      sq += static_cast<double>(d) * d;
    }
    r.max_delta = std::max(r.max_delta, delta);
    if (delta > tol.max_channel_delta) ++bad;
  }
  const double n = static_cast<double>(actual.pixels.size() / 3);
  r.differing_fraction = bad / n;
  r.rms = std::sqrt(sq / actual.pixels.size());
  r.passed = r.differing_fraction <= tol.max_fraction;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%.4f %% of pixels differ by more than %d/255 (allowed %.4f %%), max delta %d, "
                "RMS %.3f",
                100 * r.differing_fraction, tol.max_channel_delta, 100 * tol.max_fraction,
                r.max_delta, r.rms);
  r.message = buf;
  if (!r.passed) {
    const fs::path exp_png = art / (name + ".expected.png"), diff_png = art / (name + ".diff.png");
    render::write_png(actual_png.string(), actual);
    render::write_png(exp_png.string(), expected);
    render::write_png(diff_png.string(), diff_image(actual, expected));
    const nlohmann::json metrics = {{"golden", golden.string()},
                                    {"differing_fraction", r.differing_fraction},
                                    {"max_delta", r.max_delta},
                                    {"rms", r.rms},
                                    {"max_channel_delta", tol.max_channel_delta},
                                    {"max_fraction", tol.max_fraction},
                                    {"fingerprint", fingerprint}};
    write_file_atomically((art / (name + ".json")).string(), metrics.dump(2));
    r.message += "\n  actual:   " + actual_png.string() + "\n  expected: " + exp_png.string() +
                 "\n  diff:     " + diff_png.string() + fp_note;
  }
  return r;
}

}  // namespace apsis::report
