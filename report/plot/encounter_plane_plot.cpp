#include "report/plot/encounter_plane_plot.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/views/scale_bar.h"
#include "report/plot/axes.h"
#include "report/plot/ticks.h"

namespace apsis::report {

namespace {
// Viridis samples (Smith, van der Walt, Firing; CC0) for the 1, 2 and 3-sigma ellipses: dark to
// light, so the innermost reads strongest in print and in grey.
const char* const kSigmaColors[3] = {"#440154", "#3b528b", "#21918c"};
const Color kInk{0.13, 0.13, 0.16, 1};

std::vector<Eigen::Vector2d> ellipse(const compute::Vector2d& c, const compute::Matrix2d& cov,
                                     double k) {
  Eigen::SelfAdjointEigenSolver<compute::Matrix2d> es(cov);
  const compute::Vector2d s = es.eigenvalues().cwiseMax(0).cwiseSqrt();
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= 180; ++i) {
    const double t = 2 * M_PI * i / 180;
    pts.push_back(c + k * es.eigenvectors() *
                          compute::Vector2d(s(0) * std::cos(t), s(1) * std::sin(t)));
  }
  return pts;
}

// The plane's contents in plot units: ellipses (tinted inside when `tint`), disk (with a
// locator ring when it is smaller than `ring_below_pt`), miss vector, both objects.
void draw_contents(Figure& fig, Axes& ax, const EncounterPlaneData& d, const Color& disk,
                   double ring_below_pt, bool tint) {
  for (int k = 3; k >= 1; --k) {
    const Color c = hex(kSigmaColors[k - 1]);
    ax.polyline(ellipse(d.miss, d.cov, k), c, k == 1 ? 1.3 : 0.9, k == 3,
                tint ? std::optional<Color>(Color{c.r, c.g, c.b, 0.06}) : std::nullopt, true);
  }
  ax.circle({0, 0}, d.hbr_m, disk, 0.9, Color{disk.r, disk.g, disk.b, 0.35});
  if (d.hbr_m * ax.scale_x() < ring_below_pt) {
    cairo_t* cr = fig.cr();
    cairo_new_path(cr);
    cairo_arc(cr, ax.px(0), ax.py(0), 4.0, 0, 2 * M_PI);
    cairo_set_line_width(cr, 0.8);
    fig.set_color(disk);
    cairo_stroke(cr);
  }
  ax.arrow({0, 0}, d.miss, hex("#1a1a1f"), 1.1);
  ax.marker({0, 0}, 2.4, hex("#56b4e9"), hex("#1a1a1f"));
  ax.marker(d.miss, 2.4, hex("#e69f00"), hex("#1a1a1f"));
}

// Below this radius [pt] the disk is marked by a 4 pt ring (not to scale).
constexpr double kRingBelowPt = 3.0;
// Below this extent [pt] of disk and miss vector together, they get a zoomed inset: the two
// 2.4 pt markers and a 4 pt arrow head no longer read as separate things.
constexpr double kInsetBelowPt = 10.0;
}  // namespace

std::unique_ptr<Figure> encounter_plane_plot(const EncounterPlaneData& in, double width,
                                             double scale, EncounterPlaneLayout* layout) {
  EncounterPlaneLayout info;
  // Limits [m]: the 3-sigma ellipse, the disk and the origin, with a margin.
  double x0 = -in.hbr_m, x1 = in.hbr_m, y0 = -in.hbr_m, y1 = in.hbr_m;
  for (const auto& p : ellipse(in.miss, in.cov, 3.0)) {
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
  // Kilometres from a 5 km range on: metre labels ("-15000") are long and say no more.
  info.km = std::max(x1 - x0, y1 - y0) >= 5e3;
  const double u = info.km ? 1e-3 : 1.0;
  EncounterPlaneData d = in;
  d.miss *= u;
  d.cov *= u * u;
  d.hbr_m *= u;
  x0 *= u;
  x1 *= u;
  y0 *= u;
  y1 *= u;
  if (info.km) {
    for (std::string* label : {&d.x_label, &d.y_label}) {
      const size_t at = label->rfind("[m]");
      if (at != std::string::npos) label->replace(at, 3, "[km]");
    }
  }

  // The axes take the data's shape (equal scales), within reason; the left margin holds the
  // widest y tick label and the rotated axis title (measured, so long labels are not cut).
  const double right = 8, top = 16, below_axes = 30;
  double left = 44, aw = 0, ah = 0;
  {
    Figure scratch(width, width, 1);
    double title_w = 0, title_h = 0;
    scratch.measure(d.y_label, label_style(), title_w, title_h);
    for (int pass = 0; pass < 3; ++pass) {
      aw = width - left - right;
      ah = std::clamp(aw * (y1 - y0) / (x1 - x0), 0.62 * aw, 0.85 * aw);
      Axes probe(scratch, Rect{left, top, aw, ah});
      probe.set_limits(x0, x1, y0, y1);
      probe.set_equal_aspect();
      const double need = std::ceil(probe.y_tick_label_width() + 9 + title_h + 3);
      if (std::fabs(need - left) < 0.5) break;
      left = need;
    }
  }

  auto make_axes = [&](Figure& f) {
    Axes a(f, Rect{left, top, aw, ah});
    a.set_limits(x0, x1, y0, y1);
    a.set_equal_aspect();
    return a;
  };
  // Scale on the main axes decides the ring and the inset before the legend is written.
  double scale_pt = 0;
  {
    Figure scratch(width, width, 1);
    scale_pt = make_axes(scratch).scale_x();
  }
  const double disk_pt = d.hbr_m * scale_pt, miss_pt = d.miss.norm() * scale_pt;
  info.disk_to_scale = disk_pt >= kRingBelowPt;
  info.inset = std::max(miss_pt, 2 * disk_pt) < kInsetBelowPt && in.miss.norm() + in.hbr_m > 0;

  // Inset geometry in plot units: centred between the objects, square, the disk and both
  // objects within its middle 60 % (the scale bar has the bottom strip).
  const Eigen::Vector2d centre = 0.5 * d.miss;
  const double half = 1.65 * std::max(0.5 * d.miss.norm() + d.hbr_m, 2.0 * d.hbr_m);
  const double inset_w = std::round(0.42 * std::min(aw, ah));
  bool inset_disk_to_scale = true;
  if (info.inset) inset_disk_to_scale = d.hbr_m * inset_w / (2 * half) >= kRingBelowPt;

  char miss[96], hbr[128];
  std::snprintf(miss, sizeof miss, "miss vector, %s m", format_number(in.miss.norm(), 4).c_str());
  // A ring is a locator, not the disk's size: the legend must not claim otherwise.
  const char* hbr_note = info.disk_to_scale                  ? ""
                         : info.inset && inset_disk_to_scale ? " (to scale in the inset)"
                                                             : " (ring not to scale)";
  std::snprintf(hbr, sizeof hbr, "hard-body disk, R = %s m%s", format_number(in.hbr_m, 3).c_str(),
                hbr_note);
  const Color disk = hex("#d62728");
  // The k-sigma ellipse of a 2-D Gaussian holds 1 - exp(-k^2/2) of it: 39 %, 86 %, 99 %. The
  // disk's entry is last in the left column, where a long label has the row to itself.
  const std::vector<LegendEntry> legend = {
      {LegendEntry::Kind::line, "1\xCF\x83 (39 %)", hex(kSigmaColors[0])},
      {LegendEntry::Kind::line, "2\xCF\x83 (86 %)", hex(kSigmaColors[1])},
      {LegendEntry::Kind::line, "3\xCF\x83 (99 %)", hex(kSigmaColors[2]), {}, true},
      {LegendEntry::Kind::patch, hbr, disk, Color{disk.r, disk.g, disk.b, 0.35}},
      {LegendEntry::Kind::arrow, miss, hex("#1a1a1f")},
      {LegendEntry::Kind::marker, "primary", hex("#1a1a1f"), hex("#56b4e9")},
      {LegendEntry::Kind::marker, "secondary (mean)", hex("#1a1a1f"), hex("#e69f00")}};

  const int columns = legend_columns(legend, width - 12, 2);
  const double legend_h = legend_height(legend.size(), columns);
  const double height = top + ah + below_axes + legend_h + 4;
  auto fig = std::make_unique<Figure>(width, height, scale);
  Axes ax = make_axes(*fig);
  ax.draw_frame(d.x_label, d.y_label);
  ax.title("Encounter plane at TCA");
  ax.clip();
  draw_contents(*fig, ax, d, disk, kRingBelowPt, true);
  ax.unclip();
  info.axes_x = left;
  info.axes_y = top;
  info.axes_w = aw;
  info.axes_h = ah;

  if (info.inset) {
    // The corner farthest from the objects, so the locator ring stays in view.
    const double ox = ax.px(centre.x()), oy = ax.py(centre.y()), pad = 6;
    double best = -1, ix = 0, iy = 0;
    for (const double cx : {left + pad, left + aw - pad - inset_w}) {
      for (const double cy : {top + pad, top + ah - pad - inset_w}) {
        const double dist = std::hypot(cx + inset_w / 2 - ox, cy + inset_w / 2 - oy);
        if (dist > best) {
          best = dist;
          ix = cx;
          iy = cy;
        }
      }
    }
    info.inset_x = ix;
    info.inset_y = iy;
    info.inset_w = inset_w;
    cairo_t* cr = fig->cr();
    // A leader from the locator to the inset's nearest corner says what is magnified.
    const double lx = ox < ix ? ix : ix + inset_w, ly = oy < iy ? iy : iy + inset_w;
    const double len = std::hypot(lx - ox, ly - oy);
    if (len > 6) {
      cairo_new_path(cr);
      cairo_move_to(cr, ox + (lx - ox) * 5 / len, oy + (ly - oy) * 5 / len);
      cairo_line_to(cr, lx, ly);
      cairo_set_line_width(cr, 0.6);
      fig->set_color(Color{0.45, 0.45, 0.5, 1});
      cairo_stroke(cr);
    }
    cairo_rectangle(cr, ix, iy, inset_w, inset_w);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_fill(cr);
    Axes zoom(*fig, Rect{ix, iy, inset_w, inset_w});
    zoom.set_limits(centre.x() - half, centre.x() + half, centre.y() - half, centre.y() + half);
    zoom.clip();
    // Untinted: the inset usually lies wholly inside the 1-sigma ellipse, and three layers of
    // tint would grey the disk; the main axes give that context.
    draw_contents(*fig, zoom, d, disk, kRingBelowPt, false);
    zoom.unclip();
    info.inset_disk_radius_pt = d.hbr_m * zoom.scale_x();
    // Its own scale: a bar of a round length, at most a quarter of the inset, bottom left,
    // labelled on its right.
    const double bar = render::nice_length_at_most(0.25 * 2 * half);
    info.inset_scale_bar_m = bar / u;
    const double bx = ix + 5, by = iy + inset_w - 5, bw = bar * zoom.scale_x();
    cairo_new_path(cr);
    cairo_move_to(cr, bx, by - 2);
    cairo_line_to(cr, bx, by);
    cairo_line_to(cr, bx + bw, by);
    cairo_line_to(cr, bx + bw, by - 2);
    cairo_set_line_width(cr, 0.9);
    fig->set_color(kInk);
    cairo_stroke(cr);
    TextStyle ts = tick_style();
    ts.valign = VAlign::middle;
    fig->text(bx + bw + 3, by - 1.5, render::length_label(info.inset_scale_bar_m), ts);
    cairo_rectangle(cr, ix, iy, inset_w, inset_w);
    cairo_set_line_width(cr, 0.8);
    fig->set_color(kInk);
    cairo_stroke(cr);
  }
  draw_legend(*fig, legend, 8, top + ah + below_axes, width - 12, columns);
  if (layout) *layout = info;
  return fig;
}

}  // namespace apsis::report
