#include "compute/uq/runner.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace apsis::compute {
namespace {

void draw_bar(const std::string& label, long done, long total, double elapsed_s, bool final) {
  constexpr int kWidth = 40;
  const double f = total > 0 ? static_cast<double>(done) / total : 1.0;
  const int filled = static_cast<int>(f * kWidth);
  std::string bar(static_cast<size_t>(filled), '#');
  bar.append(static_cast<size_t>(kWidth - filled), ' ');
  std::fprintf(stderr, "\r%s%s[%s] %3d%% %ld/%ld %.1f s", label.c_str(), label.empty() ? "" : " ",
               bar.c_str(), static_cast<int>(100.0 * f), done, total, elapsed_s);
  if (final) std::fputc('\n', stderr);
  std::fflush(stderr);
}

}  // namespace

int RunResult::failures() const {
  return static_cast<int>(
      std::count_if(status.begin(), status.end(), [](int s) { return s != 0; }));
}

RunResult run_model(const UqModel& model, const Eigen::MatrixXd& x, const RunOptions& options) {
  const int nin = static_cast<int>(model.inputs.size());
  const int nout = static_cast<int>(model.outputs.size());
  if (!model.evaluate)
    throw std::invalid_argument("run_model: model '" + model.name + "' has no evaluate");
  if (x.cols() != nin) {
    throw std::invalid_argument("run_model: model '" + model.name + "' takes " +
                                std::to_string(nin) + " inputs, the design has " +
                                std::to_string(x.cols()) + " columns");
  }
  const long n = static_cast<long>(x.rows());
  RunResult result;
  result.y = Eigen::MatrixXd::Zero(n, nout);
  result.status.assign(static_cast<size_t>(n), 0);

  int threads = options.threads > 0
                    ? options.threads
                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::max<long>(1, std::min<long>(threads, n)));
  result.threads = threads;
  // Chunks small enough to balance uneven run times (a failing MAV run stops early), large
  // enough that the counter is not contended: about 32 chunks a thread, at most 64 rows.
  const long chunk = std::clamp<long>(n / (32L * threads), 1, 64);

  std::atomic<long> next{0}, done{0};
  std::atomic<bool> abort{false};
  std::mutex error_mutex;
  long error_row = -1;
  std::string error_what;

  auto worker = [&]() {
    std::vector<double> xi(static_cast<size_t>(nin)), yi(static_cast<size_t>(nout));
    while (!abort.load(std::memory_order_relaxed)) {
      const long start = next.fetch_add(chunk);
      if (start >= n) break;
      const long stop = std::min(n, start + chunk);
      for (long i = start; i < stop; ++i) {
        for (int j = 0; j < nin; ++j) xi[static_cast<size_t>(j)] = x(i, j);
        std::fill(yi.begin(), yi.end(), 0.0);
        int st = 0;
        try {
          st = model.evaluate(xi.data(), yi.data());
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (error_row < 0 || i < error_row) {
            error_row = i;
            error_what = e.what();
          }
          abort = true;
          return;
        } catch (...) {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (error_row < 0 || i < error_row) {
            error_row = i;
            error_what = "unknown exception";
          }
          abort = true;
          return;
        }
        // Distinct rows are distinct elements: no two threads write the same memory.
        for (int j = 0; j < nout; ++j) result.y(i, j) = yi[static_cast<size_t>(j)];
        result.status[static_cast<size_t>(i)] = st;
      }
      done.fetch_add(stop - start);
    }
  };

  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&]() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(threads));
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);

  const bool show = options.force_progress || (options.progress && isatty(STDERR_FILENO));
  if (show) {
    // The caller's thread only draws: at most 10 updates a second, asleep in between.
    while (done.load() < n && !abort.load()) {
      draw_bar(options.label, done.load(), n, seconds(), false);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  for (std::thread& t : pool) t.join();
  result.elapsed_s = seconds();
  if (show) draw_bar(options.label, done.load(), n, result.elapsed_s, true);

  if (error_row >= 0) {
    throw std::runtime_error("model '" + model.name + "' threw at row " +
                             std::to_string(error_row) + ": " + error_what);
  }
  return result;
}

}  // namespace apsis::compute
