#include "report/plot/encounter_plane_plot.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "report/plot/axes.h"
#include "report/plot/ticks.h"

namespace apsis::report {

namespace {
// Viridis samples (Smith, van der Walt, Firing; CC0) for the 1, 2 and 3-sigma ellipses: dark to
// light, so the innermost reads strongest in print and in grey.
const char* const kSigmaColors[3] = {"#440154", "#3b528b", "#21918c"};

std::vector<Eigen::Vector2d> ellipse(const compute::Vector2d& c, const compute::Matrix2d& cov,
                                     double k) {
  Eigen::SelfAdjointEigenSolver<compute::Matrix2d> es(cov);
  const compute::Vector2d s = es.eigenvalues().cwiseMax(0).cwiseSqrt();
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= 180; ++i) {
    const double t = 2 * M_PI * i / 180;
    pts.push_back(c + k * es.eigenvectors() * compute::Vector2d(s(0) * std::cos(t), s(1) * std::sin(t)));
  }
  return pts;
}
}  // namespace

std::unique_ptr<Figure> encounter_plane_plot(const EncounterPlaneData& in, double width,
                                             double scale) {
  // Metres up to a 3-sigma extent of 20 km, kilometres beyond (long tick labels otherwise).
  Eigen::SelfAdjointEigenSolver<compute::Matrix2d> extent(in.cov);
  const double reach = in.miss.norm() + 3 * std::sqrt(std::max(extent.eigenvalues()(1), 0.0));
  const bool km = reach > 20e3;
  const double u = km ? 1e-3 : 1.0;
  EncounterPlaneData d = in;
  d.miss *= u;
  d.cov *= u * u;
  d.hbr_m *= u;
  if (km) {
    for (std::string* label : {&d.x_label, &d.y_label}) {
      const size_t at = label->rfind("[m]");
      if (at != std::string::npos) label->replace(at, 3, "[km]");
    }
  }
  // Limits: the 3-sigma ellipse, the disk and the origin, with a margin.
  const auto e3 = ellipse(d.miss, d.cov, 3.0);
  double x0 = -d.hbr_m, x1 = d.hbr_m, y0 = -d.hbr_m, y1 = d.hbr_m;
  for (const auto& p : e3) {
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  }
  const double mx = 0.08 * (x1 - x0), my = 0.08 * (y1 - y0);
  x0 -= mx;
  x1 += mx;
  y0 -= my;
  y1 += my;

  char miss[96], hbr[96];
  std::snprintf(miss, sizeof miss, "miss vector, %s m", format_number(in.miss.norm(), 4).c_str());
  std::snprintf(hbr, sizeof hbr, "hard-body disk, R = %s m", format_number(in.hbr_m, 3).c_str());
  const Color disk = hex("#d62728");
  // The k-sigma ellipse of a 2-D Gaussian holds 1 - exp(-k^2/2) of it: 39 %, 86 %, 99 %.
  const std::vector<LegendEntry> legend = {
      {LegendEntry::Kind::line, "1\xCF\x83 (39 %)", hex(kSigmaColors[0])},
      {LegendEntry::Kind::line, "2\xCF\x83 (86 %)", hex(kSigmaColors[1])},
      {LegendEntry::Kind::line, "3\xCF\x83 (99 %)", hex(kSigmaColors[2]), {}, true},
      {LegendEntry::Kind::patch, hbr, disk, Color{disk.r, disk.g, disk.b, 0.35}},
      {LegendEntry::Kind::arrow, miss, hex("#1a1a1f")},
      {LegendEntry::Kind::marker, "primary", hex("#1a1a1f"), hex("#56b4e9")},
      {LegendEntry::Kind::marker, "secondary (mean)", hex("#1a1a1f"), hex("#e69f00")}};

  // The axes take the data's shape (equal scales), within reason.
  const double left = 44, right = 8, top = 16, below_axes = 30;
  const double aw = width - left - right;
  const double ah = std::clamp(aw * (y1 - y0) / (x1 - x0), 0.62 * aw, 0.85 * aw);
  const double legend_h = legend_height(legend.size(), 2);
  const double height = top + ah + below_axes + legend_h + 4;
  auto fig = std::make_unique<Figure>(width, height, scale);
  Axes ax(*fig, Rect{left, top, aw, ah});
  ax.set_limits(x0, x1, y0, y1);
  ax.set_equal_aspect();
  ax.draw_frame(d.x_label, d.y_label);
  ax.title("Encounter plane at TCA");

  ax.clip();
  for (int k = 3; k >= 1; --k) {
    const Color c = hex(kSigmaColors[k - 1]);
    ax.polyline(ellipse(d.miss, d.cov, k), c, k == 1 ? 1.3 : 0.9, k == 3,
                Color{c.r, c.g, c.b, 0.06}, true);
  }
  ax.circle({0, 0}, d.hbr_m, disk, 0.9, Color{disk.r, disk.g, disk.b, 0.35});
  // The disk is to scale; when it is smaller than a few points, a ring shows where it is.
  if (d.hbr_m * ax.scale_x() < 3.0) {
    cairo_t* cr = fig->cr();
    cairo_new_path(cr);
    cairo_arc(cr, ax.px(0), ax.py(0), 4.0, 0, 2 * M_PI);
    cairo_set_line_width(cr, 0.8);
    fig->set_color(disk);
    cairo_stroke(cr);
  }
  ax.arrow({0, 0}, d.miss, hex("#1a1a1f"), 1.1);
  ax.marker({0, 0}, 2.4, hex("#56b4e9"), hex("#1a1a1f"));
  ax.marker(d.miss, 2.4, hex("#e69f00"), hex("#1a1a1f"));
  ax.unclip();
  draw_legend(*fig, legend, 8, top + ah + below_axes, width - 12, 2);
  return fig;
}

}  // namespace apsis::report
