#include "report/plot/contour.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace apsis::report {

namespace {
// An edge of the grid, as the pair of its node indices (row-major node id), lower id first.
using Edge = std::pair<long, long>;
Edge edge(long a, long b) { return a < b ? Edge{a, b} : Edge{b, a}; }
}  // namespace

std::vector<std::vector<Eigen::Vector2d>> contour_lines(const Eigen::MatrixXd& z,
                                                        const std::vector<double>& x,
                                                        const std::vector<double>& y,
                                                        double level) {
  const long ny = z.rows(), nx = z.cols();
  std::vector<std::vector<Eigen::Vector2d>> lines;
  if (ny < 2 || nx < 2 || static_cast<long>(x.size()) != nx || static_cast<long>(y.size()) != ny) {
    return lines;
  }
  auto id = [nx](long i, long j) { return i * nx + j; };
  auto point = [&](const Edge& e) {
    const long i0 = e.first / nx, j0 = e.first % nx, i1 = e.second / nx, j1 = e.second % nx;
    const double z0 = z(i0, j0), z1 = z(i1, j1);
    const double t = z1 == z0 ? 0.5 : (level - z0) / (z1 - z0);
    return Eigen::Vector2d(x[j0] + t * (x[j1] - x[j0]), y[i0] + t * (y[i1] - y[i0]));
  };
  // Segments, each joining two crossed edges; then chains by shared edges.
  std::vector<std::pair<Edge, Edge>> segs;
  for (long i = 0; i + 1 < ny; ++i) {
    for (long j = 0; j + 1 < nx; ++j) {
      // Corners counter-clockwise: (i,j) (i,j+1) (i+1,j+1) (i+1,j).
      const long c[4] = {id(i, j), id(i, j + 1), id(i + 1, j + 1), id(i + 1, j)};
      const double v[4] = {z(i, j), z(i, j + 1), z(i + 1, j + 1), z(i + 1, j)};
      if (std::isnan(v[0]) || std::isnan(v[1]) || std::isnan(v[2]) || std::isnan(v[3])) continue;
      int code = 0;
      for (int k = 0; k < 4; ++k) code |= (v[k] >= level ? 1 : 0) << k;
      if (code == 0 || code == 15) continue;
      const Edge e[4] = {edge(c[0], c[1]), edge(c[1], c[2]), edge(c[2], c[3]), edge(c[3], c[0])};
      // Edge k joins corners k and k+1; it is crossed when they differ.
      std::vector<int> crossed;
      for (int k = 0; k < 4; ++k) {
        if (((code >> k) & 1) != ((code >> ((k + 1) % 4)) & 1)) crossed.push_back(k);
      }
      if (crossed.size() == 2) {
        segs.push_back({e[crossed[0]], e[crossed[1]]});
      } else {  // saddle: corners 0 and 2 on one side, 1 and 3 on the other
        const bool centre_high = 0.25 * (v[0] + v[1] + v[2] + v[3]) >= level;
        const bool c0_high = (code & 1) != 0;
        if (centre_high == c0_high) {  // corner 0's side connects through the centre
          segs.push_back({e[0], e[1]});
          segs.push_back({e[2], e[3]});
        } else {
          segs.push_back({e[3], e[0]});
          segs.push_back({e[1], e[2]});
        }
      }
    }
  }
  std::multimap<Edge, size_t> at;
  for (size_t s = 0; s < segs.size(); ++s) {
    at.insert({segs[s].first, s});
    at.insert({segs[s].second, s});
  }
  std::vector<bool> used(segs.size(), false);
  auto next_from = [&](const Edge& e, size_t self) -> long {
    auto [b, end] = at.equal_range(e);
    for (auto it = b; it != end; ++it) {
      if (it->second != self && !used[it->second]) return static_cast<long>(it->second);
    }
    return -1;
  };
  for (size_t s0 = 0; s0 < segs.size(); ++s0) {
    if (used[s0]) continue;
    used[s0] = true;
    // Grow both ways from the first segment.
    std::vector<Edge> chain = {segs[s0].first, segs[s0].second};
    for (int dir = 0; dir < 2; ++dir) {
      size_t cur = s0;
      while (true) {
        const Edge tip = chain.back();
        const long n = next_from(tip, cur);
        if (n < 0) break;
        used[n] = true;
        chain.push_back(segs[n].first == tip ? segs[n].second : segs[n].first);
        cur = static_cast<size_t>(n);
      }
      std::reverse(chain.begin(), chain.end());
    }
    std::vector<Eigen::Vector2d> pts;
    pts.reserve(chain.size());
    for (const Edge& e : chain) pts.push_back(point(e));
    lines.push_back(std::move(pts));
  }
  return lines;
}

}  // namespace apsis::report
