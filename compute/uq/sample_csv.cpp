#include "compute/uq/sample_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "compute/core/input_error.h"
#include "compute/core/read_file.h"

namespace apsis::compute {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

std::string sample_csv(const UqModel& model, const SampleTable& sample) {
  std::string out = "run,status";
  for (const UqVariable& v : model.inputs) out += "," + v.name;
  for (const UqVariable& v : model.outputs) out += "," + v.name;
  out += "\n";
  char buf[40];
  for (Eigen::Index i = 0; i < sample.x.rows(); ++i) {
    out += std::to_string(i) + "," + std::to_string(sample.status[i]);
    for (Eigen::Index j = 0; j < sample.x.cols(); ++j) {
      std::snprintf(buf, sizeof buf, ",%.17g", sample.x(i, j));
      out += buf;
    }
    for (Eigen::Index j = 0; j < sample.y.cols(); ++j) {
      std::snprintf(buf, sizeof buf, ",%.17g", sample.y(i, j));
      out += buf;
    }
    out += "\n";
  }
  return out;
}

SampleTable read_sample_csv(const std::string& path, const UqModel& model) {
  return parse_sample_csv(read_input_file(path, kMaxSampleCsvBytes, "sample CSV"), path, model);
}

SampleTable parse_sample_csv(std::string_view text, const std::string& path, const UqModel& model) {
  size_t pos = 0;
  std::string line;
  // The next line of `text` without its LF, as std::getline would give it (no copy of the
  // whole text: a sample file may be gigabytes).
  auto next_line = [&](std::string& out) {
    if (pos >= text.size()) return false;
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    out.assign(text.substr(pos, end - pos));
    pos = end + 1;
    return true;
  };
  if (!next_line(line)) throw InputError(path, 1, "", "is empty (expected a header line)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = split(line);
  std::vector<std::string> expected = {"run", "status"};
  for (const UqVariable& v : model.inputs) expected.push_back(v.name);
  for (const UqVariable& v : model.outputs) expected.push_back(v.name);
  for (size_t c = 0; c < std::max(header.size(), expected.size()); ++c) {
    if (c >= header.size())
      throw InputError(path, 1, expected[c], "column missing from the header");
    if (c >= expected.size())
      throw InputError(path, 1, header[c],
                       "unexpected column (not a " + model.name + " input or output)");
    if (header[c] != expected[c]) {
      throw InputError(
          path, 1, header[c],
          "expected column \"" + expected[c] + "\" here (column " + std::to_string(c + 1) + ")");
    }
  }
  const size_t k = model.inputs.size(), q = model.outputs.size();
  std::vector<std::vector<double>> rows;
  std::vector<int> status;
  int line_no = 1;
  while (next_line(line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != expected.size()) {
      throw InputError(path, line_no, "",
                       std::to_string(cells.size()) + " values where the header has " +
                           std::to_string(expected.size()));
    }
    std::vector<double> v(k + q);
    for (size_t c = 0; c < cells.size(); ++c) {
      const char* s = cells[c].c_str();
      char* end = nullptr;
      errno = 0;
      const double d = std::strtod(s, &end);
      // Underflow is not an error: %.17g writes a subnormal as such and strtod reads it back
      // exactly (with ERANGE set). Overflow, "nan" and "inf" are: the model's outputs are
      // always finite (uq-mav.md 4.8), so a non-finite value is a damaged file.
      if (end == s || *end != '\0' || !std::isfinite(d) ||
          (errno == ERANGE && std::abs(d) >= 1.0)) {
        throw InputError(path, line_no, expected[c], "\"" + cells[c] + "\" is not a finite number");
      }
      if (c == 0) {
        // Row order is the design: a pick-freeze file's blocks [A; B; AB_1..AB_k] are told
        // apart by position alone, so a sorted, filtered or concatenated file must not be read.
        if (d != static_cast<double>(rows.size())) {
          throw InputError(path, line_no, "run",
                           "is " + cells[c] + " where the row order gives " +
                               std::to_string(rows.size()) +
                               " (rows must stay in the order written)");
        }
      } else if (c == 1) {
        if (d != std::floor(d) || std::abs(d) > 1e9)
          throw InputError(path, line_no, "status", "must be an integer");
        status.push_back(static_cast<int>(d));
      } else {
        v[c - 2] = d;
      }
    }
    rows.push_back(std::move(v));
    if (rows.size() > kMaxSampleRows) {
      throw InputError(path, line_no, "",
                       "more than " + std::to_string(kMaxSampleRows) +
                           " runs (the limit of `apsis mav run --samples`)");
    }
  }
  if (rows.empty()) throw InputError(path, line_no, "", "has a header but no runs");
  SampleTable t;
  t.x.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(k));
  t.y.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(q));
  for (size_t i = 0; i < rows.size(); ++i) {
    for (size_t j = 0; j < k; ++j) t.x(i, j) = rows[i][j];
    for (size_t j = 0; j < q; ++j) t.y(i, j) = rows[i][k + j];
  }
  t.status = std::move(status);
  return t;
}

}  // namespace apsis::compute
