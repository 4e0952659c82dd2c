#include "compute/realism/mahalanobis_samples.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "compute/core/input_error.h"
#include "compute/core/read_file.h"
#include "compute/propagate/two_body.h"

namespace apsis::compute {
namespace {

const ConjunctionObject& pick(const Conjunction& c, RealismObject o) {
  return o == RealismObject::primary ? c.primary : c.secondary;
}

// The two-body state transition matrix over dt by central differences (columns d x(t) / d x0).
Matrix6d two_body_stm(const CartesianState& s0, double dt, double mu) {
  Matrix6d phi;
  for (int j = 0; j < 6; ++j) {
    const double h = j < 3 ? 1.0 : 1e-3;  // [m], [m/s]
    CartesianState a = s0, b = s0;
    if (j < 3) {
      a.r(j) += h;
      b.r(j) -= h;
    } else {
      a.v(j - 3) += h;
      b.v(j - 3) -= h;
    }
    const CartesianState pa = propagate_two_body(a, dt, mu), pb = propagate_two_body(b, dt, mu);
    phi.block<3, 1>(0, j) = (pa.r - pb.r) / (2 * h);
    phi.block<3, 1>(3, j) = (pa.v - pb.v) / (2 * h);
  }
  return phi;
}

struct Aligned {
  Vector3d r;
  Matrix6d cov;
};

// The object's state and covariance of CDM c at epoch tca_ref.
Aligned align(const Conjunction& c, RealismObject o, const Epoch& tca_ref, double mu, double& dt) {
  const ConjunctionObject& ob = pick(c, o);
  dt = tca_ref.seconds_since(c.tca);
  if (dt == 0) return {ob.r_eci, ob.cov_eci};
  CartesianState s0{ob.r_eci, ob.v_eci};
  const Matrix6d phi = two_body_stm(s0, dt, mu);
  Matrix6d cov = phi * ob.cov_eci * phi.transpose();
  cov = 0.5 * (cov + cov.transpose()).eval();
  return {propagate_two_body(s0, dt, mu).r, cov};
}

double mahalanobis2(const Vector3d& dr, const Matrix3d& c, bool& ok) {
  const Eigen::LLT<Matrix3d> llt(c);
  ok = llt.info() == Eigen::Success;
  if (!ok) return 0;
  const Vector3d y = llt.matrixL().solve(dr);
  return y.squaredNorm();
}

std::string trim(std::string_view s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return std::string(s.substr(a, b - a));
}

std::vector<std::string> split_commas(std::string_view line) {
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    out.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

const std::array<const char*, 14> kColumns = {"epoch",  "age_s",  "pred_x", "pred_y", "pred_z",
                                              "def_x",  "def_y",  "def_z",  "cov_xx", "cov_xy",
                                              "cov_xz", "cov_yy", "cov_yz", "cov_zz"};

}  // namespace

const char* realism_object_name(RealismObject o) {
  return o == RealismObject::primary ? "primary" : "secondary";
}

std::vector<double> MahalanobisSeries::m2() const {
  std::vector<double> v;
  v.reserve(samples.size());
  for (const auto& s : samples) v.push_back(s.m2);
  return v;
}

MahalanobisSeries mahalanobis_samples_from_series(const std::vector<Conjunction>& series,
                                                  const SeriesSamplesOptions& o) {
  if (series.size() < 2) {
    throw InputError(series.empty() ? "" : series[0].source, 0, "",
                     "covariance realism needs at least 2 CDMs of the event (got " +
                         std::to_string(series.size()) + ")");
  }
  // The reference: the latest creation date (the first of equal ones in input order).
  size_t ref = 0;
  for (size_t i = 1; i < series.size(); ++i) {
    if (series[ref].creation_date < series[i].creation_date) ref = i;
  }
  const Conjunction& cr = series[ref];
  MahalanobisSeries out;
  out.nu = 3;
  out.object = realism_object_name(o.object);
  out.designator = pick(cr, o.object).designator;
  out.reference_source = cr.source;
  out.reference_creation_date = cr.creation_date;
  out.tca = cr.tca;
  out.covariance_used = !o.add_reference_covariance ? "C_i"
                        : o.decorrelate             ? "C_i + C_ref, decorrelated"
                                                    : "C_i + C_ref";
  for (const Conjunction& c : series) {
    for (const auto& [mine, theirs, which] : {std::tuple{&c.primary, &cr.primary, "OBJECT1"},
                                              {&c.secondary, &cr.secondary, "OBJECT2"}}) {
      if (mine->designator != theirs->designator) {
        throw InputError(c.source, 0, "OBJECT_DESIGNATOR",
                         std::string(which) + " is '" + mine->designator + "' but the reference " +
                             cr.source + " has '" + theirs->designator +
                             "': the CDMs are of different events");
      }
    }
  }
  const Vector3d r_ref = pick(cr, o.object).r_eci;
  const Matrix3d c_ref = pick(cr, o.object).cov_eci.topLeftCorner<3, 3>();
  std::vector<size_t> order;
  for (size_t i = 0; i < series.size(); ++i) {
    if (i != ref) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return series[a].creation_date < series[b].creation_date;
  });
  bool frame_warned = false;
  std::vector<Matrix3d> own_covs;  // C_i at the reference TCA, for the decorrelation
  for (const size_t i : order) {
    const Conjunction& c = series[i];
    if (!(c.creation_date < cr.creation_date)) {
      out.warnings.push_back(c.source + " has the reference's creation date; used as a sample");
    }
    if (!frame_warned && c.inertial_frame != cr.inertial_frame) {
      out.warnings.push_back(c.source + " is in " + c.inertial_frame + ", the reference in " +
                             cr.inertial_frame + "; compared without a frame conversion");
      frame_warned = true;
    }
    MahalanobisSample s;
    const Aligned a = align(c, o.object, cr.tca, o.mu, s.tca_shift_s);
    s.dr = a.r - r_ref;
    s.cov = a.cov.topLeftCorner<3, 3>();
    if (o.add_reference_covariance) s.cov += c_ref;
    bool ok = false;
    s.m2 = mahalanobis2(s.dr, s.cov, ok);
    if (!ok) {
      throw InputError(c.source, 0, "COVARIANCE",
                       std::string("the ") + out.object + "'s position covariance" +
                           (o.add_reference_covariance ? " (plus the reference's)" : "") +
                           " is not positive definite");
    }
    s.source = c.source;
    s.creation_date = c.creation_date;
    s.lead_time_s = cr.tca.seconds_since(c.creation_date);
    own_covs.push_back(a.cov.topLeftCorner<3, 3>());
    out.samples.push_back(std::move(s));
  }
  if (o.decorrelate && o.add_reference_covariance && out.samples.size() > 1) {
    // The differences d_i = e_i - e_ref share e_ref: jointly they are N(0, k^2 S) with
    // S_ij = delta_ij C_i + C_ref (3x3 blocks). With S = L L', the blocks of z = L^-1 d are
    // independent N(0, k^2 I3), so |z_j|^2 / k^2 are i.i.d. chi2(3), as the KS test assumes.
    // z_j is the innovation of d_j given d_1..d_(j-1) (Cholesky in creation order), so the
    // first sample is unchanged and each later one is what it adds to the earlier ones.
    const size_t m = out.samples.size();
    Eigen::MatrixXd big(3 * m, 3 * m);
    Eigen::VectorXd d(3 * m);
    for (size_t i = 0; i < m; ++i) {
      d.segment<3>(3 * i) = out.samples[i].dr;
      for (size_t j = 0; j < m; ++j) {
        big.block<3, 3>(3 * i, 3 * j) = c_ref;
        if (i == j) big.block<3, 3>(3 * i, 3 * j) += own_covs[i];
      }
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(big);
    if (llt.info() != Eigen::Success) {
      throw InputError(cr.source, 0, "COVARIANCE",
                       "the joint covariance of the series' differences is not positive definite");
    }
    const Eigen::VectorXd z = llt.matrixL().solve(d);
    for (size_t i = 0; i < m; ++i) out.samples[i].m2 = z.segment<3>(3 * i).squaredNorm();
  }
  return out;
}

MahalanobisSeries mahalanobis_samples_from_cdms(const std::vector<Cdm>& cdms,
                                                const SeriesSamplesOptions& o) {
  std::vector<Conjunction> series;
  series.reserve(cdms.size());
  ConjunctionOptions co;
  co.hbr_m = 0.0;  // not used by the realism test; spares CDMs without an HBR
  for (const Cdm& c : cdms) series.push_back(conjunction_from_cdm(c, co));
  return mahalanobis_samples_from_series(series, o);
}

std::vector<ResidualRow> parse_residual_csv(std::string_view text, const std::string& name) {
  std::vector<ResidualRow> rows;
  std::map<std::string, int> col;  // name -> index in a row
  std::vector<std::string> header;
  int header_line = 0;
  int line_no = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view raw = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') {
      if (end == text.size()) break;
      continue;
    }
    const std::vector<std::string> cells = split_commas(line);
    if (header_line == 0) {
      header_line = line_no;
      header = cells;
      for (size_t i = 0; i < cells.size(); ++i) {
        const std::string& h = cells[i];
        if (std::find_if(kColumns.begin(), kColumns.end(), [&](const char* k) { return h == k; }) ==
            kColumns.end()) {
          throw InputError(name, line_no, h.empty() ? "header" : h,
                           "unknown column (expected " + std::string("epoch, age_s, pred_x..z, "
                                                                     "def_x..z, cov_xx..zz)"));
        }
        if (col.count(h)) throw InputError(name, line_no, h, "column given twice");
        col[h] = static_cast<int>(i);
      }
      for (const char* k : kColumns) {
        if (!col.count(k)) throw InputError(name, line_no, k, "missing column");
      }
      if (end == text.size()) break;
      continue;
    }
    if (cells.size() != header.size()) {
      throw InputError(name, line_no, "",
                       "row has " + std::to_string(cells.size()) + " values, the header " +
                           std::to_string(header.size()));
    }
    const auto number = [&](const char* k) {
      const std::string& v = cells[col.at(k)];
      if (v.empty()) throw InputError(name, line_no, k, "empty value");
      errno = 0;
      char* stop = nullptr;
      const double x = std::strtod(v.c_str(), &stop);
      if (stop != v.c_str() + v.size())
        throw InputError(name, line_no, k, "not a number: '" + v + "'");
      if (!std::isfinite(x) || errno == ERANGE) {
        throw InputError(name, line_no, k, "not a finite number: '" + v + "'");
      }
      return x;
    };
    ResidualRow r;
    r.line = line_no;
    std::string why;
    const std::string& ep = cells[col.at("epoch")];
    const auto e = parse_epoch(ep, &why);
    if (!e) throw InputError(name, line_no, "epoch", "not a UTC epoch: '" + ep + "' (" + why + ")");
    r.epoch = *e;
    r.age_s = number("age_s");
    if (r.age_s < 0) throw InputError(name, line_no, "age_s", "propagation age must be >= 0 [s]");
    r.predicted = Vector3d(number("pred_x"), number("pred_y"), number("pred_z"));
    r.definitive = Vector3d(number("def_x"), number("def_y"), number("def_z"));
    const double xx = number("cov_xx"), xy = number("cov_xy"), xz = number("cov_xz"),
                 yy = number("cov_yy"), yz = number("cov_yz"), zz = number("cov_zz");
    r.cov << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    if (!(xx > 0)) throw InputError(name, line_no, "cov_xx", "variance must be > 0 [m^2]");
    if (!(yy > 0)) throw InputError(name, line_no, "cov_yy", "variance must be > 0 [m^2]");
    if (!(zz > 0)) throw InputError(name, line_no, "cov_zz", "variance must be > 0 [m^2]");
    if (Eigen::LLT<Matrix3d>(r.cov).info() != Eigen::Success) {
      throw InputError(name, line_no, "cov_xy", "the covariance is not positive definite");
    }
    rows.push_back(r);
    if (end == text.size()) break;
  }
  if (header_line == 0) throw InputError(name, 1, "header", "no header line");
  return rows;
}

std::vector<ResidualRow> read_residual_csv(const std::string& path) {
  // 256 MiB: a residual CSV of millions of rows, far below what would exhaust memory.
  return parse_residual_csv(read_input_file(path, std::size_t{256} << 20, "residual CSV"), path);
}

std::string format_residual_csv(const std::vector<ResidualRow>& rows) {
  std::string out;
  for (size_t i = 0; i < kColumns.size(); ++i) out += std::string(i ? "," : "") + kColumns[i];
  out += '\n';
  char buf[64];
  const auto add = [&](double x) {
    std::snprintf(buf, sizeof buf, ",%.17g", x);
    out += buf;
  };
  for (const ResidualRow& r : rows) {
    out += r.epoch.iso(9);
    add(r.age_s);
    for (int k = 0; k < 3; ++k) add(r.predicted(k));
    for (int k = 0; k < 3; ++k) add(r.definitive(k));
    add(r.cov(0, 0));
    add(r.cov(0, 1));
    add(r.cov(0, 2));
    add(r.cov(1, 1));
    add(r.cov(1, 2));
    add(r.cov(2, 2));
    out += '\n';
  }
  return out;
}

MahalanobisSeries mahalanobis_samples_from_residuals(const std::vector<ResidualRow>& rows,
                                                     const std::string& source) {
  MahalanobisSeries out;
  out.nu = 3;
  out.covariance_used = "C_pred";
  for (const ResidualRow& r : rows) {
    MahalanobisSample s;
    s.dr = r.predicted - r.definitive;
    s.cov = r.cov;
    bool ok = false;
    s.m2 = mahalanobis2(s.dr, s.cov, ok);
    if (!ok) throw InputError(source, r.line, "cov_xy", "the covariance is not positive definite");
    s.source = source;
    s.line = r.line;
    s.creation_date = r.epoch;
    s.lead_time_s = r.age_s;
    out.samples.push_back(std::move(s));
  }
  return out;
}

std::vector<AgeBin> bin_by_age(const MahalanobisSeries& series, const std::vector<double>& edges) {
  for (size_t i = 1; i < edges.size(); ++i) {
    if (!(edges[i] > edges[i - 1])) throw InputError("realism: age bin edges must be ascending");
  }
  std::vector<AgeBin> bins;
  for (size_t j = 0; j + 1 < edges.size(); ++j) {
    AgeBin b;
    b.age_min_s = edges[j];
    b.age_max_s = edges[j + 1];
    b.series = series;
    b.series.samples.clear();
    for (const auto& s : series.samples) {
      if (s.lead_time_s >= edges[j] && s.lead_time_s < edges[j + 1]) b.series.samples.push_back(s);
    }
    bins.push_back(std::move(b));
  }
  return bins;
}

nlohmann::json to_json(const MahalanobisSeries& s) {
  nlohmann::json samples = nlohmann::json::array();
  for (const auto& x : s.samples) {
    samples.push_back({{"m2", x.m2},
                       {"source", x.source},
                       {"line", x.line},
                       {"creation_date", x.creation_date.iso(3)},
                       {"lead_time_s", x.lead_time_s},
                       {"tca_shift_s", x.tca_shift_s}});
  }
  return {{"nu", s.nu},
          {"object", s.object},
          {"designator", s.designator},
          {"reference_source", s.reference_source},
          {"reference_creation_date",
           s.reference_source.empty() ? "" : s.reference_creation_date.iso(3)},
          {"tca", s.reference_source.empty() ? "" : s.tca.iso(3)},
          {"covariance_used", s.covariance_used},
          {"warnings", s.warnings},
          {"samples", samples}};
}

}  // namespace apsis::compute
