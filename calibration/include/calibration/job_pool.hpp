// The independent jobs of one evaluation (an envelope's tests, the elastic sweep's probes) on
// threads of one engine thread each, spread over MPI ranks. A job's result depends only on its
// inputs, so how the jobs were spread never changes what they return.
#pragma once

#include <nlohmann/json.hpp>

#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace calibration {

// Which jobs this process runs, and how the processes share their results: with MPI
// (apps/calibrate) rank r of K runs jobs r, r + K, ... and `exchange` hands every rank every
// result; alone, rank 0 of 1 runs all and there is nothing to exchange.
struct JobRanks {
  int rank = 0, size = 1;
  // Fills the other ranks' entries of `results` (one JSON value per job, this rank's own set);
  // `error` is this rank's failure ("" if none), and every rank throws if any rank failed, so none
  // is left waiting for the others.
  std::function<void(std::vector<nlohmann::json>& results, const std::string& error)> exchange;
  bool owns(std::size_t job) const { return static_cast<int>(job % static_cast<std::size_t>(size)) == rank; }
};

// Runs run_one(i) for every job i of n this rank owns, `jobs` at a time: one job runs on the calling
// thread as it is; more run on threads of one engine thread each. Returns the first failure.
std::exception_ptr run_owned_jobs(std::size_t n, int jobs, const JobRanks& ranks,
                                  const std::function<void(std::size_t)>& run_one);

// The jobs at once a command runs: `requested` when positive (--jobs), else one per core.
int jobs_or_cores(int requested);

// The message of a failure ("" for none).
std::string failure_message(const std::exception_ptr& error);

// Every job's result on every rank: run(i) for the jobs this rank owns, the others' through
// to_json / from_json (exact for doubles); `done` (optional) is told each result this process
// made, one at a time.
template <class Result, class Run, class ToJson, class FromJson>
std::vector<Result> run_jobs(std::size_t n, int jobs, const JobRanks& ranks, Run run, ToJson to_json, FromJson from_json,
                             const std::function<void(const Result&)>& done = {}) {
  std::vector<Result> out(n);
  std::mutex report;
  std::exception_ptr error = run_owned_jobs(n, jobs, ranks, [&](std::size_t i) {
    Result r = run(i);
    std::lock_guard<std::mutex> lock(report);
    out[i] = std::move(r);
    if (done) done(out[i]);
  });
  if (ranks.size > 1) {
    std::vector<nlohmann::json> shared(n);
    for (std::size_t i = 0; i < n; ++i)
      if (ranks.owns(i)) shared[i] = to_json(out[i]);
    ranks.exchange(shared, failure_message(error));
    for (std::size_t i = 0; i < n; ++i)
      if (!ranks.owns(i)) out[i] = from_json(shared[i]);
  }
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace calibration
