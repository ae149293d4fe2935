#include "calibration/measured_loop.hpp"

#include "calibration/effect_candidates.hpp"
#include "calibration/model_scatter.hpp"
#include "calibration/parameter_set.hpp"
#include "calibration/strength_calibration.hpp"
#include "dem/input.hpp"
#include "dem/measurement.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace calibration {

using json = nlohmann::json;

json LoopSettings::as_json(const Dataset& d, const std::string& packing) const {
  json tests = json::array();
  for (const MeasuredTest& t : d.tests)
    tests.push_back({{"p_Pa", t.confining_pressure}, {"peak_Pa", t.peak_sigma_1}, {"points", t.sigma_1.size()}});
  return {{"loop", "measured"},
          {"dataset", d.name},
          {"tests", tests},
          {"packing", packing},
          {"base_parameters", json::parse(dem::parameters_as_json(base))},
          {"candidates_to_fit", candidates_to_fit},
          {"fit_evaluations", fit_evaluations},
          {"stop_at_first_sufficient", stop_at_first_sufficient},
          {"extra", extra}};
}

std::vector<std::string> loop_overrides(bool quick, const std::vector<std::string>& overrides) {
  std::vector<std::string> all = quick ? quick_specimen_overrides() : std::vector<std::string>{};
  all.push_back("test.max_strain=0.03");
  all.insert(all.end(), overrides.begin(), overrides.end());
  return all;
}

LoopSettings loop_settings(bool quick, const std::vector<std::string>& overrides, int jobs) {
  LoopSettings s;
  const std::vector<std::string> all = loop_overrides(quick, overrides);
  s.base = dem::read_parameters("", all);
  s.jobs = jobs;
  if (quick) {
    s.fit_evaluations = 4;
    s.stop_at_first_sufficient = true;
  }
  s.extra = {{"overrides", all}, {"quick", quick}};
  return s;
}

namespace {

// A run's points with their curves, exactly (the history keeps what the loop compares).
json run_points_to_json(const std::vector<EnvelopePoint>& points) {
  json a = json::array();
  for (const EnvelopePoint& e : points) {
    json j = point_to_json(e);
    j["E_gauge_Pa"] = e.E_gauge;
    j["nu_gauge"] = e.nu_gauge;
    std::vector<double> strain, stress;
    for (const auto& [x, y] : e.curve) {
      strain.push_back(x);
      stress.push_back(y);
    }
    j["curve_strain"] = strain;
    j["curve_sigma_1_Pa"] = stress;
    j["curve_gauge_strain"] = e.gauge_axial_strain;
    j["curve_lateral_strain"] = e.lateral_strain;
    a.push_back(j);
  }
  return a;
}

std::vector<EnvelopePoint> run_points_from_json(const json& a) {
  std::vector<EnvelopePoint> points;
  for (const json& j : a) {
    EnvelopePoint e = point_from_json(j);
    e.E_gauge = j.at("E_gauge_Pa").get<double>();
    e.nu_gauge = j.at("nu_gauge").get<double>();
    const auto strain = j.at("curve_strain").get<std::vector<double>>();
    const auto stress = j.at("curve_sigma_1_Pa").get<std::vector<double>>();
    for (std::size_t i = 0; i < strain.size(); ++i) e.curve.emplace_back(strain[i], stress[i]);
    e.gauge_axial_strain = j.at("curve_gauge_strain").get<std::vector<double>>();
    e.lateral_strain = j.at("curve_lateral_strain").get<std::vector<double>>();
    points.push_back(std::move(e));
  }
  return points;
}

// FNV-1a of a text: the name a run is recorded under.
std::string digest(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  std::ostringstream os;
  os << std::hex << std::setw(16) << std::setfill('0') << h;
  return os.str();
}

// The computed curve in the dataset's strain measure, its rows kept while that strain increases
// (a gauge can turn back after the peak, when the damage localizes outside it).
Curve model_curve(const EnvelopePoint& e, bool gauge) {
  Curve c;
  for (std::size_t i = 0; i < e.curve.size(); ++i) {
    const double x = gauge ? e.gauge_axial_strain[i] : e.curve[i].first;
    if (!c.strain.empty() && !(x > c.strain.back())) continue;
    c.strain.push_back(x);
    c.sigma_1.push_back(e.curve[i].second);
  }
  return c;
}

// The ISRM average modulus of a curve: least-squares slope of sigma_1 against strain over the
// points of its rise between 40% and 60% of the peak deviator.
double curve_modulus(const std::vector<double>& strain, const std::vector<double>& sigma_1, double p) {
  const std::size_t i_peak =
      static_cast<std::size_t>(std::max_element(sigma_1.begin(), sigma_1.end()) - sigma_1.begin());
  const double q_peak = sigma_1[i_peak] - p;
  std::vector<double> x, y;
  for (std::size_t i = 0; i < i_peak; ++i) {
    const double q = sigma_1[i] - p;
    if (q >= 0.4 * q_peak && q <= 0.6 * q_peak) {
      x.push_back(strain[i]);
      y.push_back(sigma_1[i]);
    }
  }
  return x.size() >= 2 ? dem::least_squares_slope(x, y) : NAN;
}

double mean_log_peak_ratio(const std::vector<CurveResidual>& r) {
  double s = 0.0;
  for (const CurveResidual& t : r) s += std::log(t.measured_peak / t.computed_peak);
  return s / static_cast<double>(r.size());
}

dem::Parameters scaled_strength(const dem::Parameters& p, double scale) {
  dem::Parameters q = p;
  q.contact.cohesion *= scale;
  q.contact.tensile_strength *= scale;
  return q;
}

class Loop {
public:
  Loop(const Dataset& d, const dem::Particles& packing, const LoopSettings& s, History& h,
       const std::function<void(const std::string&)>& say)
      : d_(d), packing_(packing), s_(s), history_(h), say_(say) {
    for (std::size_t i = 0; i < d.tests.size(); ++i)
      if (!d.tests[i].sigma_1.empty() && d.tests[i].in_envelope) scored_.push_back(i);  // use: excluded stays out
    if (scored_.empty()) throw dem::InputError("verify --suite measured: dataset " + d.name + " has no curve to compare (only peaks, or every curve use: excluded)");
    std::sort(scored_.begin(), scored_.end(),
              [&](std::size_t a, std::size_t b) { return d.tests[a].confining_pressure < d.tests[b].confining_pressure; });
    for (std::size_t i : scored_) pressures_.push_back(d.tests[i].confining_pressure);
    if (scored_.size() >= 3)
      for (std::size_t k = 1; k < scored_.size(); k += 2) held_.push_back(k);
    gauge_ = d.strain_measure == StrainMeasure::gauge;
    double full_stress = 0.0, full_strain = 0.0;
    for (std::size_t i : scored_)
      for (std::size_t k = 0; k < d.tests[i].sigma_1.size(); ++k) {
        full_stress = std::max(full_stress, d.tests[i].sigma_1[k]);
        full_strain = std::max(full_strain, d.tests[i].axial_strain[k]);
      }
    o_.uncertainty_stated = std::isfinite(d.uncertainty.stress) && std::isfinite(d.uncertainty.strain);
    o_.uncertainty_stress = std::isfinite(d.uncertainty.stress) ? d.uncertainty.stress : 0.01 * full_stress;
    o_.uncertainty_strain = std::isfinite(d.uncertainty.strain) ? d.uncertainty.strain : 0.01 * full_strain;
    o_.dataset = d.name;
    o_.strain_measure = gauge_ ? "gauge" : "platen";
    for (std::size_t k : held_) o_.held_out.push_back(scored_[k]);
    t0_ = std::chrono::steady_clock::now();
  }

  LoopOutcome run() {
    fit_base();
    o_.chi2_95 = chi_square_95(o_.base.all.segments);
    o_.significant = o_.base.all.value > o_.chi2_95;
    if (!o_.significant) {
      o_.verdict = "nothing_added";
      return finish();
    }
    trace();
    add();
    return finish();
  }

private:
  // Planned runs for the ETA: fit up to 9 (start, scatter, two rescales, scatter at the fitted
  // base), trace up to two per candidate, add ~1.5 per fit evaluation and the base at its scales.
  int planned() const {
    return 9 + 2 * static_cast<int>(effect_candidates().size()) +
           s_.candidates_to_fit * (s_.fit_evaluations * 3 / 2 + 2);
  }

  LoopRun run(const std::string& stage, const std::string& label, const dem::Parameters& p) {
    const std::string name = "run:" + digest(dem::parameters_as_json(p) + json(pressures_).dump());
    LoopRun r;
    r.stage = stage;
    r.label = label;
    const auto t = std::chrono::steady_clock::now();
    if (const json* done = history_.record(name)) {
      r.points = run_points_from_json(done->at("points"));
      r.wall_s = done->at("wall_s").get<double>();
      r.reused = true;
      ++o_.reused;
    } else {
      r.points = computed_envelope(p, packing_, pressures_, s_.jobs);
      r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
      history_.add_record(name, {{"stage", stage}, {"label", label}, {"points", run_points_to_json(r.points)}, {"wall_s", r.wall_s}});
      run_time_ += r.wall_s;
      ++fresh_;
    }
    ++o_.runs;
    score(r);
    if (say_) {
      std::ostringstream os;
      const double eta = fresh_ > 0 ? run_time_ / fresh_ * std::max(0, planned() - o_.runs) : 0.0;
      os << std::setprecision(4) << "[" << stage << "] run " << o_.runs << " (" << label << "): chi2 " << r.all.value << " over "
         << r.all.segments << " segments" << (r.reused ? " (from the history)" : "") << " (" << std::setprecision(3) << r.wall_s
         << " s); ETA " << eta << " s (upper bound)";
      say_(os.str());
    }
    return r;
  }

  void score(LoopRun& r) const {
    r.residual.clear();
    for (std::size_t k = 0; k < scored_.size(); ++k) {
      const MeasuredTest& t = d_.tests[scored_[k]];
      PointErrors errors{o_.uncertainty_stress, o_.uncertainty_strain, {}, 0.0};
      if (!model_var_.empty()) {
        errors.model_variance = model_var_[k];
        errors.peak_model_variance = peak_var_[k];
      }
      r.residual.push_back(
          curve_residual({t.axial_strain, t.sigma_1}, model_curve(r.points[k], gauge_), t.confining_pressure, errors));
    }
    r.all = chi_square(r.residual);
    std::vector<CurveResidual> fit, held;
    for (std::size_t k = 0; k < r.residual.size(); ++k)
      (std::find(held_.begin(), held_.end(), k) != held_.end() ? held : fit).push_back(r.residual[k]);
    r.fit = chi_square(fit);
    r.held_out = chi_square(held);
  }

  // The peaks' own noise as a relative tolerance on their mean ratio: below it a re-fit of the
  // strengths would chase noise.
  double peak_tolerance() const {
    double mean_peak = 0.0, var = 0.0;
    for (std::size_t k = 0; k < scored_.size(); ++k) {
      mean_peak += d_.tests[scored_[k]].peak_sigma_1;
      var += o_.uncertainty_stress * o_.uncertainty_stress + (peak_var_.empty() ? 0.0 : peak_var_[k]);
    }
    const double n = static_cast<double>(scored_.size());
    return std::sqrt(var / n) / (mean_peak / n) / std::sqrt(n);
  }

  // The model's own scatter at p: realizations under changes of the bond strengths no
  // measurement resolves (x 1 +- 1e-3, 1 + 2e-3), with `start` (the run at p) the fourth; pooled
  // over tests and points per segment and counted for both specimens, measured and computed
  // (calibration/model_scatter.hpp). And the sample scatter of E. Every realization, `start`
  // included, is then scored against that variance: they are the base's null runs.
  void measure_scatter(const dem::Parameters& p, LoopRun& start) {
    std::vector<LoopRun> runs{start};
    for (double f : {1.001, 0.999, 1.002})
      runs.push_back(run("fit", "scatter: strengths x" + fmt(f), scaled_strength(p, f)));
    std::vector<Curve> measured;
    for (std::size_t i : scored_) measured.push_back({d_.tests[i].axial_strain, d_.tests[i].sigma_1});
    std::vector<std::vector<Curve>> realizations;
    for (const LoopRun& r : runs) {
      realizations.emplace_back();
      for (const EnvelopePoint& e : r.points) realizations.back().push_back(model_curve(e, gauge_));
    }
    const ModelScatter m = pooled_model_scatter(measured, pressures_, realizations, specimens_in_residual);
    model_var_ = m.point_variance;
    peak_var_ = m.peak_variance;
    o_.scatter_relative_sd.clear();
    for (double v : m.relative_variance) o_.scatter_relative_sd.push_back(std::sqrt(v));
    o_.scatter_peak_sd.clear();
    for (double v : peak_var_) o_.scatter_peak_sd.push_back(std::sqrt(v / specimens_in_residual));
    std::vector<double> E;
    for (const LoopRun& r : runs) E.push_back(model_E(r));
    const SampleMoments e = sample_moments(E);
    E_mean_start_ = e.mean;
    E_scatter_ = std::sqrt(e.variance) / e.mean;
    o_.scatter_E_relative = E_scatter_;
    realizations_ = std::move(runs);
    o_.base_realization_chi2.clear();
    for (LoopRun& r : realizations_) {
      score(r);
      o_.base_realization_chi2.push_back(r.all.value);
    }
    start = realizations_.front();
  }

  double model_E(const LoopRun& r) const {
    if (E_from_gauge_) return r.points.front().E_gauge;
    const Curve c = model_curve(r.points.front(), gauge_);
    return curve_modulus(c.strain, c.sigma_1, pressures_.front());
  }

  void fit_base() {
    const MeasuredTest& lowest = d_.tests[scored_.front()];
    E_from_gauge_ = std::isfinite(d_.laboratory.E) && lowest.confining_pressure == 0.0;
    if (E_from_gauge_) {
      o_.E_target = d_.laboratory.E;
      o_.E_target_source = "laboratory E (the unconfined test's gauges, ISRM average)";
    } else {
      o_.E_target = curve_modulus(lowest.axial_strain, lowest.sigma_1, lowest.confining_pressure);
      o_.E_target_source = "the lowest confinement's curve, ISRM average (40-60% of the peak) in its strain measure";
    }
    if (!(o_.E_target > 0.0))
      throw dem::InputError("verify --suite measured: no modulus to fit in dataset " + d_.name +
                            " (its lowest-confinement curve has no points between 40% and 60% of its peak)");
    dem::Parameters p = s_.base;
    LoopRun r = run("fit", "start", p);
    measure_scatter(p, r);
    // Each rescale is kept only if it lowers chi2 (the model's E and peaks scatter between
    // realizations: a step read off one realization can overshoot), and moves by at most 2x.
    double E_model = E_mean_start_;  // the realizations' mean, the first step's best estimate
    bool moved = false;
    for (int k = 0; k < 2; ++k) {
      const double e = std::log(o_.E_target / E_model), c = mean_log_peak_ratio(r.residual);
      if (std::abs(e) < std::max(0.005, E_scatter_) && std::abs(c) < peak_tolerance()) break;
      dem::Parameters q = p;
      q.contact.E_c *= std::exp(std::clamp(e, -M_LN2, M_LN2));
      q = scaled_strength(q, std::exp(std::clamp(c, -M_LN2, M_LN2)));
      LoopRun t = run("fit", "E_c and strengths rescaled", q);
      if (!(t.all.value < r.all.value)) break;
      p = q;
      moved = true;
      E_model = model_E(t);
      r = std::move(t);
    }
    if (moved) measure_scatter(p, r);  // the scatter, and the null runs, at the fitted base
    o_.fitted = p;
    o_.base = r;
    specimen_E_ = compliance_reference_E(packing_, p, 1);
  }

  // The signature of a run against the base: per segment, what it changes over the segment's sd.
  std::vector<double> signature(const LoopRun& with) const {
    std::vector<double> s;
    for (std::size_t k = 0; k < with.residual.size(); ++k)
      for (std::size_t g = 0; g < 4; ++g) {
        const SegmentResidual &b = o_.base.residual[k].segment[g], &e = with.residual[k].segment[g];
        s.push_back(b.points > 0 && e.points > 0 ? (b.mean - e.mean) / b.sd : 0.0);
      }
    return s;
  }

  void trace() {
    const std::vector<double> r = residual_features(o_.base.residual);
    for (const EffectCandidate& c : effect_candidates()) {
      Scales k;
      const LoopRun t = at_value("trace", c, c.probe, k);
      CandidateScore sc{c.effect, c.parameter, c.probe, project(r, signature(t)), t.all.value};
      o_.ranking.push_back(sc);
      trace_runs_.emplace_back(c.effect, std::make_pair(k, t));
    }
    std::stable_sort(o_.ranking.begin(), o_.ranking.end(),
                     [](const CandidateScore& a, const CandidateScore& b) { return a.projection.explained > b.projection.explained; });
  }

  static std::string fmt(double v) {
    std::ostringstream os;
    os << std::setprecision(4) << v;
    return os.str();
  }

  // The base's two scales on top of the fitted base (E_c and the bond strengths c, T).
  struct Scales {
    double E = 1.0, strength = 1.0;
  };
  dem::Parameters scaled(const Scales& k) const {
    dem::Parameters q = scaled_strength(o_.fitted, k.strength);
    q.contact.E_c *= k.E;
    return q;
  }

  // One value of a candidate, the base re-fitted where the effect interacts with it: an effect
  // that softens the specimen or weakens it (microcracks, heterogeneous bonds) is compensated by
  // E_c and the strengths in a fit of the base, so its signature is what remains after the scales
  // are re-fitted. One rescale (when E or the peaks moved by more than their scatter), kept if it
  // lowers chi2, as in the base fit.
  LoopRun at_value(const std::string& stage, const EffectCandidate& c, double v, Scales& k) {
    const std::string what = c.effect + " " + c.parameter + " " + fmt(v);
    LoopRun r = run(stage, what + scales_label(k), with_effect(scaled(k), c, v, specimen_E_));
    const double e = std::log(o_.E_target / model_E(r)), lr = mean_log_peak_ratio(r.residual);
    Scales next = k;
    if (std::abs(e) > std::max(0.005, E_scatter_)) next.E *= std::exp(std::clamp(e, -M_LN2, M_LN2));
    if (std::abs(lr) > peak_tolerance()) next.strength *= std::exp(std::clamp(lr, -M_LN2, M_LN2));
    if (next.E == k.E && next.strength == k.strength) return r;
    LoopRun t = run(stage, what + scales_label(next), with_effect(scaled(next), c, v, specimen_E_));
    if (!(t.all.value < r.all.value)) return r;
    k = next;
    return t;
  }

  static std::string scales_label(const Scales& k) {
    std::string l;
    if (k.E != 1.0) l += ", E_c x" + fmt(k.E);
    if (k.strength != 1.0) l += ", strengths x" + fmt(k.strength);
    return l;
  }

  CandidateFit fit_candidate(const CandidateScore& sc) {
    const EffectCandidate& c = effect_candidate(sc.effect);
    auto to_u = [&](double v) { return c.log_scale ? std::log(v) : v; };
    auto from_u = [&](double u) { return c.log_scale ? std::exp(u) : u; };
    const double ulo = to_u(c.lo), uhi = to_u(c.hi), min_step = 0.02 * (uhi - ulo);
    struct Tried {
      double u, chi2;
      Scales scale;
      LoopRun run;
    };
    std::vector<Tried> tried;
    if (!c.log_scale) tried.push_back({ulo, o_.base.fit.value, Scales{}, o_.base});  // the effect off is the base
    // The trace's run at the probe is a value tried too.
    for (const auto& [effect, tr] : trace_runs_)
      if (effect == c.effect) tried.push_back({to_u(c.probe), tr.second.fit.value, tr.first, tr.second});
    Scales scale;
    auto try_u = [&](double u) {
      u = std::clamp(u, ulo, uhi);
      for (const Tried& t : tried)
        if (std::abs(t.u - u) < 0.5 * min_step) return false;
      // Start from the strength scale of the nearest value tried.
      double best_d = INFINITY;
      for (const Tried& t : tried)
        if (std::abs(t.u - u) < best_d) {
          best_d = std::abs(t.u - u);
          scale = t.scale;
        }
      LoopRun r = at_value("add", c, from_u(u), scale);
      tried.push_back({u, r.fit.value, scale, std::move(r)});
      return true;
    };
    // First value: where the trace's projection puts it (amplitude a of the probe's signature,
    // linear in the parameter for a first guess), then parabolic steps through the best three.
    const double a = std::max(sc.projection.amplitude, 0.05);
    const double u_probe = to_u(c.probe), u_start = c.log_scale ? u_probe + std::log(a) : ulo + a * (u_probe - ulo);
    try_u(u_start);
    for (int k = 1; k < s_.fit_evaluations; ++k) {
      std::vector<const Tried*> best;
      for (const Tried& t : tried) best.push_back(&t);
      std::sort(best.begin(), best.end(), [](const Tried* x, const Tried* y) { return x->chi2 < y->chi2; });
      double next = NAN;
      if (best.size() >= 3) {
        const double x0 = best[0]->u, x1 = best[1]->u, x2 = best[2]->u;
        const double f0 = best[0]->chi2, f1 = best[1]->chi2, f2 = best[2]->chi2;
        const double den = (x1 - x0) * (f1 - f2) - (x1 - x2) * (f1 - f0);
        const double num = (x1 - x0) * (x1 - x0) * (f1 - f2) - (x1 - x2) * (x1 - x2) * (f1 - f0);
        if (std::abs(den) > 0.0) next = x1 - 0.5 * num / den;
        // A vertex that is a maximum, or far outside the points tried, is replaced by a step.
        const double span = std::max({x0, x1, x2}) - std::min({x0, x1, x2});
        if (!std::isfinite(next) || std::abs(next - x0) > 2.0 * span) next = NAN;
      }
      if (!std::isfinite(next)) {
        // Step from the best point away from the second best, by the distance between them.
        const double step = best.size() >= 2 ? best[0]->u - best[1]->u : 0.25 * (uhi - ulo);
        next = best[0]->u + (std::abs(step) > min_step ? step : (step >= 0 ? min_step : -min_step));
      }
      if (!try_u(next) && !try_u(best[0]->u + min_step) && !try_u(best[0]->u - min_step)) break;
    }
    const auto best = std::min_element(tried.begin(), tried.end(), [](const Tried& x, const Tried& y) { return x.chi2 < y.chi2; });
    CandidateFit f;
    f.effect = c.effect;
    f.parameter = c.parameter;
    f.value = from_u(best->u);
    f.strength_scale = best->scale.strength;
    f.E_scale = best->scale.E;
    f.run = best->run;
    for (const Tried& t : tried) f.path.emplace_back(from_u(t.u), t.chi2);
    std::sort(f.path.begin(), f.path.end());
    // 1-sd from the curvature of chi2 at the best value (Delta chi2 = 1), through its neighbours.
    std::vector<const Tried*> by_u;
    for (const Tried& t : tried) by_u.push_back(&t);
    std::sort(by_u.begin(), by_u.end(), [](const Tried* x, const Tried* y) { return x->u < y->u; });
    for (std::size_t i = 1; i + 1 < by_u.size(); ++i) {
      if (by_u[i] != &*best) continue;
      const double x0 = by_u[i - 1]->u, x1 = by_u[i]->u, x2 = by_u[i + 1]->u;
      const double f0 = by_u[i - 1]->chi2, f1 = by_u[i]->chi2, f2 = by_u[i + 1]->chi2;
      const double curvature = 2.0 * ((f2 - f1) / (x2 - x1) - (f1 - f0) / (x1 - x0)) / (x2 - x0);
      if (curvature > 0.0) {
        const double su = std::sqrt(2.0 / curvature);
        f.sigma = c.log_scale ? f.value * su : su;
      }
    }
    return f;
  }

  void add() {
    const int n = o_.base.all.segments;
    for (const CandidateScore& sc : o_.ranking) {
      if (static_cast<int>(o_.fits.size()) >= s_.candidates_to_fit) break;
      if (sc.projection.explained <= 0.0) continue;
      CandidateFit f = fit_candidate(sc);
      std::vector<LoopRun> null = realizations_;
      const Scales k{f.E_scale, f.strength_scale};
      if (k.E != 1.0 || k.strength != 1.0) null.push_back(run("add", "base" + scales_label(k), scaled(k)));
      judge_candidate(f, null, n, !held_.empty());
      const bool sufficient = f.accepted && f.within_noise;
      o_.fits.push_back(std::move(f));
      if (sufficient && s_.stop_at_first_sufficient) break;
    }
    const CandidateFit* chosen = nullptr;
    for (const CandidateFit& f : o_.fits)
      if (f.accepted && (!chosen || f.bic < chosen->bic)) chosen = &f;
    if (chosen && chosen->within_noise) {
      o_.verdict = "explained";
      o_.effect = chosen->effect;
      o_.value = chosen->value;
      o_.sigma = chosen->sigma;
    } else {
      o_.verdict = "unexplained";
    }
  }

  LoopOutcome finish() {
    o_.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    return o_;
  }

  const Dataset& d_;
  const dem::Particles& packing_;
  const LoopSettings& s_;
  History& history_;
  std::function<void(const std::string&)> say_;
  std::vector<std::size_t> scored_;   // dataset indices of the tests with curves, by confinement
  std::vector<std::size_t> held_;     // positions in scored_ held out from the add step's fits
  std::vector<double> pressures_;
  bool gauge_ = false, E_from_gauge_ = false;
  double specimen_E_ = 0.0, E_scatter_ = 0.0, E_mean_start_ = 0.0;
  std::vector<LoopRun> realizations_;  // the base's, at the fitted base (the first is o_.base)
  std::vector<std::pair<std::string, std::pair<Scales, LoopRun>>> trace_runs_;  // effect: its run at the probe
  std::vector<std::vector<double>> model_var_;  // per scored test, per measured point (Pa^2)
  std::vector<double> peak_var_;                // per scored test (Pa^2)
  double run_time_ = 0.0;
  int fresh_ = 0;
  LoopOutcome o_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace

void judge_candidate(CandidateFit& f, const std::vector<LoopRun>& null, int segments, bool has_held_out) {
  if (null.empty()) throw std::invalid_argument("judge_candidate: no null run");
  f.null_chi2 = f.null_held_out_chi2 = INFINITY;
  for (const LoopRun& b : null) {
    f.null_chi2 = std::min(f.null_chi2, b.all.value);
    f.null_held_out_chi2 = std::min(f.null_held_out_chi2, b.held_out.value);
  }
  f.bic = f.run.all.value + std::log(static_cast<double>(segments));  // k = 1 parameter more than the base
  f.delta_bic = f.bic - f.null_chi2;
  f.held_out_better = !has_held_out || f.run.held_out.value < f.null_held_out_chi2;
  f.within_noise = f.run.all.value <= chi_square_95(f.run.all.segments);
  f.accepted = f.delta_bic < 0.0 && f.held_out_better;
}

LoopOutcome run_measured_loop(const Dataset& data, const dem::Particles& packing, const LoopSettings& s, History& history,
                              const std::function<void(const std::string&)>& say) {
  return Loop(data, packing, s, history, say).run();
}

}  // namespace calibration
