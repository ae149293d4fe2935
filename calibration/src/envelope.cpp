#include "calibration/envelope.hpp"

#include "dem/bonded_specimen.hpp"
#include "dem/laboratory_test.hpp"

#include <omp.h>

#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace calibration {

double envelope_misfit(const std::vector<double>& measured, const std::vector<double>& simulated) {
  if (measured.size() != simulated.size() || measured.empty())
    throw std::invalid_argument("envelope_misfit: measured and simulated envelopes differ in length");
  double sum = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const double r = (measured[i] - simulated[i]) / measured[i];  // Eq. 9
    sum += r * r;
  }
  return std::sqrt(sum);
}

namespace {
EnvelopePoint run_point(dem::Parameters p, const dem::Particles& packing, double pressure) {
  p.test.type = pressure > 0.0 ? dem::TestKind::triaxial : dem::TestKind::uniaxial;
  p.test.confining_pressure = pressure;
  auto sim = dem::make_bonded_simulation(packing, p);
  const dem::TestResult r = dem::run_laboratory_test(*sim, p);
  EnvelopePoint e;
  e.confining_pressure = pressure;
  e.peak_sigma_1 = r.axial.macro.peak_stress;
  e.E = r.axial.macro.platen.E_average;
  e.nu = r.axial.macro.platen.nu_average;
  e.strain_at_peak = r.axial.macro.strain_at_peak;
  e.steps = r.steps;
  e.wall_s = r.wall_s;
  e.stop_reason = r.stop_reason;
  for (const dem::HistoryRow& row : r.history)
    if (row.stage == 1) e.curve.emplace_back(row.axial_strain, 0.5 * (row.stress_top + row.stress_bottom));
  return e;
}
}  // namespace

std::vector<EnvelopePoint> computed_envelope(const dem::Parameters& p, const dem::Particles& packing,
                                             const std::vector<double>& pressures, int jobs,
                                             const std::function<void(const EnvelopePoint&)>& progress,
                                             const JobRanks& ranks) {
  std::vector<EnvelopePoint> out(pressures.size());
  std::vector<std::size_t> mine;
  for (std::size_t i = static_cast<std::size_t>(ranks.rank); i < pressures.size(); i += static_cast<std::size_t>(ranks.size))
    mine.push_back(i);
  std::atomic<std::size_t> next{0};
  std::mutex report;
  std::exception_ptr error;
  auto worker = [&] {
    omp_set_num_threads(1);  // one engine thread per job: the jobs fill the cores
    for (std::size_t m = next++; m < mine.size(); m = next++) {
      const std::size_t i = mine[m];
      try {
        out[i] = run_point(p, packing, pressures[i]);
        std::lock_guard<std::mutex> lock(report);
        if (progress) progress(out[i]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(report);
        if (!error) error = std::current_exception();
      }
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(mine.size())));
  std::vector<std::thread> threads;
  for (int t = 0; t < n; ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  if (ranks.size > 1) {
    std::string why;
    if (error) try {
        std::rethrow_exception(error);
      } catch (const std::exception& e) {
        why = e.what();
      }
    ranks.exchange(out, why);
  }
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace calibration
