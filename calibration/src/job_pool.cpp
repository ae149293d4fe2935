#include "calibration/job_pool.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <thread>

namespace calibration {

int jobs_or_cores(int requested) {
  return requested > 0 ? requested : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

std::exception_ptr run_owned_jobs(std::size_t n, int jobs, const JobRanks& ranks,
                                  const std::function<void(std::size_t)>& run_one) {
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < n; ++i)
    if (ranks.owns(i)) mine.push_back(i);
  std::atomic<std::size_t> next{0};
  std::mutex guard;
  std::exception_ptr error;
  auto work = [&] {
    for (std::size_t m = next++; m < mine.size(); m = next++) {
      try {
        run_one(mine[m]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(guard);
        if (!error) error = std::current_exception();
      }
    }
  };
  const int threads = std::max(1, std::min<int>(jobs, static_cast<int>(mine.size())));
  if (threads == 1) {
    work();  // the caller's engine threads stay as they are
    return error;
  }
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      omp_set_num_threads(1);  // one engine thread per job: the jobs fill the cores
      work();
    });
  for (auto& t : pool) t.join();
  return error;
}

std::string failure_message(const std::exception_ptr& error) {
  if (!error) return "";
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown failure";
  }
}

}  // namespace calibration
