#include "calibration/strength_calibration.hpp"

#include "dem/input.hpp"

#include <nlopt.h>

#include <chrono>
#include <cstring>
#include <sstream>

namespace calibration {

nlohmann::json StrengthCalibrationSettings::as_json() const {
  return {{"stage", "strength"},
          {"target", target},
          {"pressures_Pa", pressures},
          {"measured_sigma_1_Pa", measured_sigma_1},
          {"lower", lower},
          {"upper", upper},
          {"parameters", {"c_Pa", "phi_rad", "T_Pa"}},
          {"budget", budget},
          {"start_design", start_design},
          {"batch", batch},
          {"tolerance", tolerance},
          {"optimizer", optimizer},
          {"seed", seed},
          {"base_parameters", nlohmann::json::parse(dem::parameters_as_json(base))},
          {"packing", packing_fingerprint},
          {"extra", extra}};
}

dem::Parameters with_strength(const dem::Parameters& base, const Point& x) {
  dem::Parameters p = base;
  p.contact.cohesion = x[0];
  p.contact.friction_angle = x[1];
  p.contact.tensile_strength = x[2];
  return p;
}

std::string packing_fingerprint(const dem::Particles& s) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](double v) {
    unsigned char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    for (unsigned char c : b) h = (h ^ c) * 1099511628211ull;
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    mix(s.position[i].x());
    mix(s.position[i].y());
    mix(s.position[i].z());
    mix(s.radius[i]);
  }
  std::ostringstream os;
  os << s.size() << " spheres, fnv1a " << std::hex << h;
  return os.str();
}

namespace {

// Evaluation `index` at x: from the history if it got that far (it must be the same point), else
// computed and appended.
double evaluate(const StrengthCalibrationSettings& s, const dem::Particles& packing, History& history, int jobs,
                int index, const Point& x, const std::function<void(const Evaluation&, const Evaluation&)>& progress,
                const std::function<Evaluation()>& best_of, const JobRanks& ranks) {
  if (index < static_cast<int>(history.evaluations().size())) {
    if (history.evaluations()[index].x != x)
      throw dem::InputError("calibrate: the history's evaluation " + std::to_string(index) +
                            " is not the point this calibration proposes there; it was not written by this program "
                            "with these settings");
    return history.evaluations()[index].objective;  // finished before the kill: not run again
  }
  const auto t0 = std::chrono::steady_clock::now();
  Evaluation e;
  e.index = index;
  e.x = x;
  e.points = computed_envelope(with_strength(s.base, e.x), packing, s.pressures, jobs, {}, ranks);
  std::vector<double> simulated;
  for (const EnvelopePoint& p : e.points) simulated.push_back(p.peak_sigma_1);
  e.objective = envelope_misfit(s.measured_sigma_1, simulated);
  e.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  history.append(e);
  if (progress) progress(e, best_of());
  return e.objective;
}

struct NloptContext {
  const StrengthCalibrationSettings* s;
  const dem::Particles* packing;
  History* history;
  int jobs;
  const JobRanks* ranks;
  int next = 0;
  const std::function<void(const Evaluation&, const Evaluation&)>* progress;
  std::function<Evaluation()> best_of;
  std::exception_ptr error;
  nlopt_opt opt;
};

double nlopt_objective(unsigned n, const double* u, double*, void* data) {
  auto& c = *static_cast<NloptContext*>(data);
  Point x(n);
  for (unsigned k = 0; k < n; ++k) x[k] = c.s->lower[k] + u[k] * (c.s->upper[k] - c.s->lower[k]);
  try {
    if (c.next >= c.s->budget) {
      nlopt_force_stop(c.opt);
      return HUGE_VAL;
    }
    return evaluate(*c.s, *c.packing, *c.history, c.jobs, c.next++, x, *c.progress, c.best_of, *c.ranks);
  } catch (...) {
    c.error = std::current_exception();
    nlopt_force_stop(c.opt);
    return HUGE_VAL;
  }
}

// The NLopt baselines on the unit cube: evaluations one at a time, stopping at the budget or once
// Eq. 9 reaches the tolerance; CRS2's random numbers come from the seed.
void run_nlopt(const StrengthCalibrationSettings& s, const dem::Particles& packing, History& history, int jobs,
               const std::function<void(const Evaluation&, const Evaluation&)>& progress,
               const std::function<Evaluation()>& best_of, const JobRanks& ranks) {
  const unsigned n = static_cast<unsigned>(s.lower.size());
  nlopt_opt opt = nlopt_create(s.optimizer == "crs2" ? NLOPT_GN_CRS2_LM : NLOPT_GN_DIRECT_L, n);
  std::vector<double> lo(n, 0.0), hi(n, 1.0), u(n, 0.5);
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_maxeval(opt, s.budget);
  nlopt_set_stopval(opt, s.tolerance);
  nlopt_srand(s.seed);
  NloptContext c{&s, &packing, &history, jobs, &ranks, 0, &progress, best_of, nullptr, opt};
  nlopt_set_min_objective(opt, nlopt_objective, &c);
  double f = 0.0;
  nlopt_optimize(opt, u.data(), &f);
  nlopt_destroy(opt);
  if (c.error) std::rethrow_exception(c.error);
}

}  // namespace

void check_budget(int budget, int start_design, const std::string& optimizer) {
  if (optimizer != "gp" && optimizer != "direct-l" && optimizer != "crs2")
    throw dem::InputError("calibrate: --optimizer " + optimizer + ": valid gp | direct-l | crs2");
  if (optimizer == "gp" && budget < start_design)
    throw dem::InputError("calibrate: --budget " + std::to_string(budget) + " is below the start design of " +
                          std::to_string(start_design) + " envelopes (--start-design)");
}

StrengthCalibrationOutcome calibrate_strength(const StrengthCalibrationSettings& s, const dem::Particles& packing,
                                              History& history, int jobs,
                                              const std::function<void(const Evaluation&, const Evaluation&)>& progress,
                                              const JobRanks& ranks) {
  check_budget(s.budget, s.start_design, s.optimizer);
  auto best_of = [&] {
    const auto& e = history.evaluations();
    std::size_t b = 0;
    for (std::size_t i = 1; i < e.size(); ++i)
      if (e[i].objective < e[b].objective) b = i;
    return e[b];
  };
  auto outcome = [&] {
    StrengthCalibrationOutcome r;
    r.best = best_of();
    r.evaluations = static_cast<int>(history.evaluations().size());
    r.converged = r.best.objective <= s.tolerance;
    return r;
  };
  if (s.optimizer != "gp") {
    run_nlopt(s, packing, history, jobs, progress, best_of, ranks);
    return outcome();
  }
  const GpOptimizer optimiser(s.lower, s.upper, s.seed);
  const std::vector<Point> design = optimiser.space_filling(s.start_design);
  int start = 0;
  while (start < s.budget) {
    // The batch beginning at evaluation `start`: from the design, or proposed from what came before.
    std::vector<Point> batch;
    if (start < s.start_design) {
      batch.assign(design.begin() + start, design.end());
    } else {
      if (best_of().objective <= s.tolerance) break;
      std::vector<Point> x;
      std::vector<double> f;
      for (int i = 0; i < start; ++i) {
        x.push_back(history.evaluations()[i].x);
        f.push_back(history.evaluations()[i].objective);
      }
      batch = optimiser.propose(x, f, std::min(s.batch, s.budget - start));
    }
    for (std::size_t b = 0; b < batch.size(); ++b)
      evaluate(s, packing, history, jobs, start + static_cast<int>(b), batch[b], progress, best_of, ranks);
    start += static_cast<int>(batch.size());
  }
  return outcome();
}

}  // namespace calibration
