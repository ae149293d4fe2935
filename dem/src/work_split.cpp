#include "dem/work_split.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dem {

std::pair<std::int64_t, std::int64_t> WorkSplit::range(int t, int threads, std::int64_t n) const {
  if (threads != threads_) {  // before the first end_pass of this thread count: equal shares
    return {n * t / threads, n * (t + 1) / threads};
  }
  const auto at = [n](double b) { return std::min(n, static_cast<std::int64_t>(std::llround(b * n))); };
  const std::int64_t lo = t == 0 ? 0 : at(boundary_[t]);
  const std::int64_t hi = t == threads - 1 ? n : at(boundary_[t + 1]);
  return {lo, std::max(lo, hi)};
}

void WorkSplit::reset(int threads) {
  if (threads < 1 || threads > max_threads)
    throw std::invalid_argument("WorkSplit: thread count " + std::to_string(threads) + " outside [1, " +
                                std::to_string(max_threads) + "]");
  threads_ = threads;
  passes_ = 0;
  for (int t = 0; t <= threads; ++t) boundary_[t] = static_cast<double>(t) / threads;
  for (Busy& b : busy_) b.seconds = 0.0;
}

void WorkSplit::end_pass(int threads) {
  if (threads != threads_) {
    reset(threads);
    return;
  }
  if (++passes_ < passes_per_update) return;
  passes_ = 0;
  if (threads == 1) {
    busy_[0].seconds = 0.0;
    return;
  }
  // Thread t ran share s_t in time b_t, so at speed s_t / b_t; the shares that end together are
  // proportional to the speeds. A thread that did nothing measurable keeps its share.
  std::array<double, max_threads> speed{};
  double total = 0.0;
  for (int t = 0; t < threads; ++t) {
    const double s = share(t), b = busy_[t].seconds;
    speed[t] = b > 0.0 && s > 0.0 ? s / b : 0.0;
    busy_[t].seconds = 0.0;
  }
  for (int t = 0; t < threads; ++t) {
    if (!(speed[t] > 0.0) || !std::isfinite(speed[t])) return;  // keep the shares
    total += speed[t];
  }
  // Halfway, and no thread below about a tenth of an equal share (the floor is applied before the
  // shares are renormalised), so a core that was busy with something else for a moment is
  // measured again soon.
  const double floor_share = 0.1 / threads;
  std::array<double, max_threads> next{};
  double sum = 0.0;
  for (int t = 0; t < threads; ++t) {
    next[t] = std::max(floor_share, 0.5 * share(t) + 0.5 * speed[t] / total);
    sum += next[t];
  }
  double b = 0.0;
  for (int t = 0; t < threads; ++t) {
    boundary_[t] = b;
    b += next[t] / sum;
  }
  boundary_[threads] = 1.0;
}

}  // namespace dem
