#include "calibration/measured_loop.hpp"

#include "calibration/effect_candidates.hpp"
#include "calibration/model_scatter.hpp"
#include "calibration/modulus_evidence.hpp"
#include "calibration/parameter_set.hpp"
#include "calibration/strength_calibration.hpp"
#include "dem/effects.hpp"
#include "dem/engine_revision.hpp"
#include "dem/input.hpp"
#include "dem/measurement.hpp"

#include <Eigen/Core>
#include <Eigen/QR>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace calibration {

namespace {
// A parameter value in a run's label, to 4 significant digits.
std::string label_number(double v) {
  std::ostringstream os;
  os << std::setprecision(4) << v;
  return os.str();
}

dem::Parameters scaled_strength(const dem::Parameters& p, double scale) {
  dem::Parameters q = p;
  q.contact.cohesion *= scale;
  q.contact.tensile_strength *= scale;
  return q;
}

const dem::Effect& catalogue_effect(const std::string& name) {
  for (const auto& e : dem::effect_catalogue())
    if (e->name() == name) return *e;
  throw std::logic_error("measured loop: the catalogue has no effect " + name);
}
}  // namespace

std::optional<double> unconfined_gauge_nu(const LoopRun& r) {
  if (r.points.empty() || r.points.front().confining_pressure != 0.0) return std::nullopt;
  const EnvelopePoint& e = r.points.front();
  if (!(e.E_gauge > 0.0) || !std::isfinite(e.E_gauge) || !std::isfinite(e.nu_gauge)) return std::nullopt;
  return e.nu_gauge;
}

using json = nlohmann::json;

json LoopSettings::as_json(const Dataset& d, const std::string& packing) const {
  json tests = json::array();
  for (const MeasuredTest& t : d.tests)
    tests.push_back({{"p_Pa", t.confining_pressure}, {"peak_Pa", t.peak_sigma_1}, {"points", t.sigma_1.size()}});
  json j = {{"loop", "measured"},
          {"dataset", d.name},
          {"tests", tests},
          {"packing", packing},
          {"base_parameters", json::parse(dem::parameters_as_json(base))},
          {"candidates_to_fit", candidates_to_fit},
          {"fit_evaluations", fit_evaluations},
          {"stop_at_first_sufficient", stop_at_first_sufficient},
          {"extra", extra},
          {"engine_revision", dem::engine_revision_of(base)}};
  // (A history of the default realizations has no such key: those written before it existed resume.)
  if (realizations != Realizations::strength_scaling) j["realizations"] = realizations_name(realizations);
  if (fit_ks_kn) j["fit_ks_kn"] = true;  // (likewise)
  return j;
}

bool names_a_value(const CandidateFit& f) { return f.accepted && std::isfinite(f.sigma); }

Realizations parse_realizations(const std::string& name) {
  if (name == "strength-scaling") return Realizations::strength_scaling;
  if (name == "bond-order") return Realizations::bond_order;
  throw dem::InputError("--realizations '" + name + "': give strength-scaling or bond-order");
}

std::string realizations_name(Realizations r) {
  return r == Realizations::bond_order ? "bond-order" : "strength-scaling";
}

std::vector<std::pair<std::string, dem::Parameters>> realization_parameters(const dem::Parameters& p, Realizations kind) {
  std::vector<std::pair<std::string, dem::Parameters>> out;
  if (kind == Realizations::strength_scaling) {
    for (double f : {1.001, 0.999, 1.002}) out.emplace_back("strengths x" + label_number(f), scaled_strength(p, f));
    return out;
  }
  // A heterogeneity the parameters already draw (the effect's own test of being on) is redrawn
  // with other seeds; else the smallest jitter that reorders the early failures is drawn.
  const dem::Effect& bonds = catalogue_effect("bond_strength");
  const std::vector<dem::EffectKey> keys = bonds.keys();
  const dem::EffectSettings settings(p, bonds.name(), keys);
  const bool drawn = bonds.active(settings);
  const double seed = settings["seed"];
  for (int r = 1; r <= 3; ++r) {
    dem::Parameters q = p;
    const double s = drawn ? seed + r : r;
    if (!drawn) q.effects[bonds.name() + ".lognormal_cv"] = bond_order_cv;
    q.effects[bonds.name() + ".seed"] = s;
    out.emplace_back("bond order, seed " + label_number(s), q);
  }
  return out;
}

std::vector<std::string> loop_overrides(bool quick, const std::vector<std::string>& overrides) {
  std::vector<std::string> all = quick ? quick_specimen_overrides() : std::vector<std::string>{};
  all.push_back("test.max_strain=0.03");
  all.insert(all.end(), overrides.begin(), overrides.end());
  return all;
}

LoopSettings loop_settings(bool quick, const std::vector<std::string>& overrides, int jobs,
                           const std::string& input_file) {
  LoopSettings s;
  const std::vector<std::string> all = loop_overrides(quick, overrides);
  s.base = dem::read_parameters(input_file, all);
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
  const bool lateral = e.lateral_strain.size() == e.curve.size();
  for (std::size_t i = 0; i < e.curve.size(); ++i) {
    const double x = gauge ? e.gauge_axial_strain[i] : e.curve[i].first;
    if (!c.strain.empty() && !(x > c.strain.back())) continue;
    c.strain.push_back(x);
    c.sigma_1.push_back(e.curve[i].second);
    if (lateral) c.lateral.push_back(e.lateral_strain[i]);
  }
  return c;
}

// A measured test as a curve, with its lateral strain when the dataset gives one.
Curve measured_curve(const MeasuredTest& t) { return {t.axial_strain, t.sigma_1, t.lateral_strain}; }

double mean_log_peak_ratio(const std::vector<CurveResidual>& r) {
  double s = 0.0;
  for (const CurveResidual& t : r) s += std::log(t.measured_peak / t.computed_peak);
  return s / static_cast<double>(r.size());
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
    double full_lateral = 0.0;
    for (std::size_t i : scored_)
      for (double v : d.tests[i].lateral_strain) full_lateral = std::max(full_lateral, std::abs(v));
    if (full_lateral > 0.0)
      o_.uncertainty_lateral_strain = std::isfinite(d.uncertainty.lateral_strain) ? d.uncertainty.lateral_strain
                                      : std::isfinite(d.uncertainty.strain)        ? d.uncertainty.strain
                                                                                   : 0.01 * full_lateral;
    o_.dataset = d.name;
    o_.strain_measure = gauge_ ? "gauge" : "platen";
    o_.realizations = s.realizations;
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
  // base), trace up to two per candidate, add ~2 per fit evaluation and per the parabola's value,
  // the base at its scales and three realizations at the fitted value; with fit_ks_kn, ~2 per
  // value of its search and three realizations at the value.
  int planned() const {
    return 9 + (s_.fit_ks_kn ? (s_.fit_evaluations + 1) * 2 + 3 : 0) + 2 * static_cast<int>(effect_candidates().size()) +
           s_.candidates_to_fit * ((s_.fit_evaluations + 1) * 2 + 4);
  }

  LoopRun run(const std::string& stage, const std::string& label, const dem::Parameters& p) {
    // A run of a newer arithmetic than the history's base (dem::engine_revision_of: a candidate
    // with bond moments on a base without) carries its revision in its name.
    const int revision = dem::engine_revision_of(p);
    const std::string name = "run:" + digest(dem::parameters_as_json(p) + json(pressures_).dump() +
                                             (revision > dem::engine_revision_of(s_.base) ? " engine revision " + std::to_string(revision) : ""));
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
    o_.run_wall_s += r.wall_s;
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

  // The model's scatter at one set of parameters, as a point's variance uses it (measured by
  // `scatter_of`; empty before the first measurement: the stated uncertainties alone).
  struct Noise {
    ModelScatter curves;
    double gauge_log_var = NAN, curve_log_var = NAN;  // of ln E: the unconfined gauge E, a curve's slope
    double gauge_nu_var = NAN;                         // of the unconfined gauge nu
    // The degrees of freedom of the two gauge variances (the realizations that read one, less 1).
    double gauge_log_dof = NAN, gauge_nu_dof = NAN;
  };

  void score(LoopRun& r) const { score(r, noise_, gauge_); }
  void score(LoopRun& r, const Noise& noise) const { score(r, noise, gauge_); }
  // (gauge: the computed curves read on the specimen, else from the platens)
  void score(LoopRun& r, const Noise& noise, bool gauge) const {
    r.residual.clear();
    for (std::size_t k = 0; k < scored_.size(); ++k) {
      const MeasuredTest& t = d_.tests[scored_[k]];
      PointErrors errors{o_.uncertainty_stress, o_.uncertainty_strain, {}, 0.0, o_.uncertainty_lateral_strain, {}};
      if (!noise.curves.point_variance.empty()) {
        errors.model_variance = noise.curves.point_variance[k];
        errors.peak_model_variance = noise.curves.peak_variance[k];
      }
      if (!noise.curves.lateral_point_variance.empty()) errors.lateral_model_variance = noise.curves.lateral_point_variance[k];
      r.residual.push_back(curve_residual(measured_curve(t), model_curve(r.points[k], gauge), t.confining_pressure, errors));
    }
    r.terms.clear();
    r.term_held_out.clear();
    const auto add_term = [&r](double chi2, bool held) {
      r.terms.push_back(chi2);
      r.term_held_out.push_back(held);
    };
    for (std::size_t k = 0; k < r.residual.size(); ++k) {
      const bool held = std::find(held_.begin(), held_.end(), k) != held_.end();
      for (const SegmentResidual& g : r.residual[k].segment) add_term(g.points > 0 ? g.chi2 : NAN, held);
      for (const SegmentResidual& g : r.residual[k].lateral) add_term(g.points > 0 ? g.chi2 : NAN, held);
    }
    // One more observation of the unconfined test (never held out), z its reading over its sd.
    const auto add_z = [&add_term](double z) { add_term(z * z, false); };
    // The laboratory E: its reading against the gauge E over its sd, the two specimens' scatter
    // (modulus_evidence.hpp). (A run whose gauge read no modulus, E_gauge NaN or 0, has no such term.)
    // Each as its normal score: its sd is the realizations', of few degrees of freedom
    // (normal_score_of_t).
    r.lab_modulus_z = NAN;
    const double E_gauge = r.points.front().E_gauge;
    if (E_from_gauge_ && std::isfinite(noise.gauge_log_var) && noise.gauge_log_var > 0.0 && std::isfinite(E_gauge) && E_gauge > 0.0)
      r.lab_modulus_z = normal_score_of_t(std::log(o_.E_target / E_gauge) / std::sqrt(specimens_in_residual * noise.gauge_log_var),
                                          noise.gauge_log_dof);
    add_z(r.lab_modulus_z);
    // So is the laboratory nu, which no rescale of the base moves (modulus_evidence.hpp).
    r.lab_poisson_z = nu_from_gauge_ ? normal_score_of_t(laboratory_poisson_z(d_.laboratory.nu, unconfined_gauge_nu(r).value_or(NAN),
                                                                              noise.gauge_nu_var, specimens_in_residual),
                                                         noise.gauge_nu_dof)
                                     : NAN;
    add_z(r.lab_poisson_z);
    r.all = chi_square_of(r, Chi2Tests::all);
    r.fit = chi_square_of(r, Chi2Tests::fit);
    r.held_out = chi_square_of(r, Chi2Tests::held_out);
  }

  // The peaks' own noise as a relative tolerance on their mean ratio: below it a re-fit of the
  // strengths would chase noise.
  double peak_tolerance() const {
    double mean_peak = 0.0, var = 0.0;
    for (std::size_t k = 0; k < scored_.size(); ++k) {
      mean_peak += d_.tests[scored_[k]].peak_sigma_1;
      var += o_.uncertainty_stress * o_.uncertainty_stress + (noise_.curves.peak_variance.empty() ? 0.0 : noise_.curves.peak_variance[k]);
    }
    const double n = static_cast<double>(scored_.size());
    return std::sqrt(var / n) / (mean_peak / n) / std::sqrt(n);
  }

  // Three more realizations of the run `start` at p, of the kind the settings name
  // (realization_parameters); `start` first.
  std::vector<LoopRun> realizations(const std::string& stage, const std::string& what, const dem::Parameters& p, const LoopRun& start) {
    std::vector<LoopRun> runs{start};
    for (const auto& [label, q] : realization_parameters(p, s_.realizations)) runs.push_back(run(stage, what + "scatter: " + label, q));
    return runs;
  }

  // The scatter of realizations: the curves' pooled over tests and points per segment and counted
  // for both specimens, measured and computed (calibration/model_scatter.hpp); the moduli's
  // (calibration/modulus_evidence.hpp): the unconfined test's gauge E, and the curves' slopes
  // pooled over the tests (each test's variance of ln E has the same degrees of freedom: their mean).
  Noise scatter_of(const std::vector<LoopRun>& runs) const { return scatter_of(runs, gauge_); }
  Noise scatter_of(const std::vector<LoopRun>& runs, bool gauge_reading) const {
    Noise n;
    std::vector<Curve> measured;
    for (std::size_t i : scored_) measured.push_back(measured_curve(d_.tests[i]));
    std::vector<std::vector<Curve>> curves;
    for (const LoopRun& r : runs) {
      curves.emplace_back();
      for (const EnvelopePoint& e : r.points) curves.back().push_back(model_curve(e, gauge_reading));
    }
    n.curves = pooled_model_scatter(measured, pressures_, curves, specimens_in_residual);
    std::vector<double> gauge, nu;
    for (const LoopRun& r : runs) {
      gauge.push_back(r.points.front().E_gauge);
      nu.push_back(unconfined_gauge_nu(r).value_or(NAN));
    }
    const SampleMoments gauge_log = log_moments(gauge), gauge_nu = poisson_ratio_moments(nu);
    n.gauge_log_var = E_from_gauge_ ? gauge_log.variance : NAN;
    n.gauge_nu_var = nu_from_gauge_ ? gauge_nu.variance : NAN;
    n.gauge_log_dof = gauge_log.dof();
    n.gauge_nu_dof = gauge_nu.dof();
    double v = 0.0;
    int tests = 0;
    for (std::size_t k = 0; k < scored_.size(); ++k) {
      std::vector<double> E;
      for (const LoopRun& r : runs) E.push_back(model_curve_modulus(r, k, gauge_reading));
      const double vk = log_moments(E).variance;
      if (std::isfinite(vk)) {
        v += vk;
        ++tests;
      }
    }
    n.curve_log_var = tests > 0 ? v / tests : NAN;
    return n;
  }

  // The model's own scatter at p, from `start` (the run at p) and three more realizations; every
  // realization, `start` included, is then scored against it: they are the base's null runs.
  void measure_scatter(const dem::Parameters& p, LoopRun& start) {
    std::vector<LoopRun> runs = realizations("fit", "", p, start);
    noise_ = scatter_of(runs);
    o_.scatter_relative_sd.clear();
    for (double v : noise_.curves.relative_variance) o_.scatter_relative_sd.push_back(std::sqrt(v));
    o_.scatter_peak_sd.clear();
    for (double v : noise_.curves.peak_variance) o_.scatter_peak_sd.push_back(std::sqrt(v / specimens_in_residual));
    o_.scatter_E_relative = std::sqrt(noise_.gauge_log_var);
    o_.scatter_curve_E_relative = std::sqrt(noise_.curve_log_var);
    o_.scatter_nu_sd = std::sqrt(noise_.gauge_nu_var);
    realizations_ = std::move(runs);
    o_.base_realization_chi2.clear();
    for (LoopRun& r : realizations_) {
      score(r);
      o_.base_realization_chi2.push_back(r.all.value);
    }
    start = realizations_.front();
    // A run's own line scored it with the scatter measured before it (none, at the start: no term
    // of the laboratory E and nu); the realizations are the base's null runs, scored with theirs.
    say_chi2("the realizations with their scatter", o_.base_realization_chi2, start.all.segments);
  }

  void say_chi2(const std::string& what, const std::vector<double>& chi2, int segments) const {
    if (!say_) return;
    std::ostringstream os;
    os << std::setprecision(4) << "[fit] " << what << ": chi2";
    for (std::size_t k = 0; k < chi2.size(); ++k) os << (k ? ", " : " ") << chi2[k];
    os << " over " << segments << " segments";
    say_(os.str());
  }

  // A dataset that does not say how its axial strain was measured is read as the platens' (the
  // ram's displacement over the specimen's height, what a laboratory reports when it names
  // nothing); the start's realizations are then scored in both readings, each with its own
  // scatter, so the report says which one the curves favour. No decision reads it: a reading is
  // the dataset's to state (strain_measure), not the fit's to choose.
  // The platens' reading is the loop's own: measure_scatter has just scored the realizations in it.
  void check_strain_reading() {
    o_.strain_reading_check.push_back({"platen", o_.base_realization_chi2, realizations_.front().all.segments});
    const Noise noise = scatter_of(realizations_, true);
    StrainReadingCheck gauge{"gauge", {}, 0};
    for (LoopRun r : realizations_) {
      score(r, noise, true);
      gauge.chi2.push_back(r.all.value);
      gauge.segments = r.all.segments;
    }
    say_chi2("strain reading check, gauge (platen: the line above)", gauge.chi2, gauge.segments);
    o_.strain_reading_check.push_back(std::move(gauge));
  }

  // The slope of test k's computed curve over the measured curve's linear segment (the stress range
  // between toe_end_fraction and linear_end_fraction of its peak deviator), or over the same
  // fractions of its own peak when that is lower (computed_curve_modulus).
  double model_curve_modulus(const LoopRun& r, std::size_t k) const { return model_curve_modulus(r, k, gauge_); }
  double model_curve_modulus(const LoopRun& r, std::size_t k, bool gauge) const {
    const Curve c = model_curve(r.points[k], gauge);
    const double p = pressures_[k];
    return computed_curve_modulus(c.strain, c.sigma_1, p, toe_end_fraction, linear_end_fraction, d_.tests[scored_[k]].peak_sigma_1 - p).E;
  }

  // The step on ln E_c that the moduli ask for, from the mean of `runs` (realizations at one set of
  // parameters, or one run): the laboratory E against the unconfined test's gauge E and every
  // curve's slope against the computed one's, each with the measured specimen's scatter and the
  // mean's (the model's variance times 1 + 1/n), a slope's own standard error besides.
  ModulusStep modulus_step(const std::vector<const LoopRun*>& runs) const {
    const double n = static_cast<double>(runs.size());
    std::vector<ModulusReading> readings;
    if (E_from_gauge_) {
      double l = 0.0;
      for (const LoopRun* r : runs) l += std::log(o_.E_target / r->points.front().E_gauge);
      readings.push_back({l / n, noise_.gauge_log_var * (1.0 + 1.0 / n)});
    }
    // Curves read from the ram carry the machine and the ends besides the specimen: beside a
    // gauge reading they are no evidence on E_c alone (they would let E_c absorb a compliance).
    if (E_from_gauge_ && !gauge_) return combine_modulus_readings(readings);
    for (std::size_t k = 0; k < scored_.size(); ++k) {
      double l = 0.0;
      for (const LoopRun* r : runs) l += std::log(measured_modulus_[k].E / model_curve_modulus(*r, k));
      const double se = measured_modulus_[k].relative_se;
      readings.push_back({l / n, noise_.curve_log_var * (1.0 + 1.0 / n) + se * se});
    }
    return combine_modulus_readings(readings);
  }

  // The base's two scales' next factors from `runs` (the rule of step 1): E_c by the moduli's step
  // when it exceeds its sd, c and T by the mean ratio of measured to computed peaks when it exceeds
  // the peaks' noise; each by at most 2x. {1, 1}: nothing resolved.
  std::pair<double, double> rescale_factors(const std::vector<const LoopRun*>& runs) const {
    const ModulusStep e = modulus_step(runs);
    double c = 0.0;
    for (const LoopRun* r : runs) c += mean_log_peak_ratio(r->residual);
    c /= static_cast<double>(runs.size());
    return {std::abs(e.log_step) > std::max(0.005, e.sd) ? std::exp(std::clamp(e.log_step, -M_LN2, M_LN2)) : 1.0,
            std::abs(c) > peak_tolerance() ? std::exp(std::clamp(c, -M_LN2, M_LN2)) : 1.0};
  }

  void fit_base() {
    const MeasuredTest& lowest = d_.tests[scored_.front()];
    E_from_gauge_ = std::isfinite(d_.laboratory.E) && lowest.confining_pressure == 0.0;
    nu_from_gauge_ = std::isfinite(d_.laboratory.nu) && lowest.confining_pressure == 0.0;
    if (E_from_gauge_) {
      o_.E_target = d_.laboratory.E;
      o_.E_target_source = gauge_ ? "laboratory E (the unconfined test's gauges, ISRM average), with every curve's slope over its linear segment"
                                  : "laboratory E (the unconfined test's gauges, ISRM average; the ram-strain curves are no evidence on E_c beside it)";
    } else {
      o_.E_target = curve_modulus(lowest.axial_strain, lowest.sigma_1, lowest.confining_pressure).E;
      o_.E_target_source = "every curve's slope over its linear segment in its strain measure (shown: the lowest confinement's ISRM average)";
    }
    bool any_modulus = false;
    for (std::size_t i : scored_) {
      const MeasuredTest& t = d_.tests[i];
      measured_modulus_.push_back(curve_modulus(t.axial_strain, t.sigma_1, t.confining_pressure, toe_end_fraction, linear_end_fraction));
      any_modulus = any_modulus || measured_modulus_.back().E > 0.0;
    }
    if (!E_from_gauge_ && !any_modulus)
      throw dem::InputError("verify --suite measured: no modulus to fit in dataset " + d_.name + ": no laboratory E, and no curve has two points between " +
                            label_number(100 * toe_end_fraction) + "% and " + label_number(100 * linear_end_fraction) + "% of its peak deviator");
    dem::Parameters p = s_.base;
    LoopRun r = run("fit", "start", p);
    measure_scatter(p, r);
    if (d_.strain_measure == StrainMeasure::unknown) check_strain_reading();
    // Each rescale is kept only if it lowers chi2 (the model's moduli and peaks scatter between
    // realizations: a step read off one realization can overshoot), and moves by at most 2x. The
    // first step reads the mean of the four realizations.
    std::vector<const LoopRun*> from;
    for (const LoopRun& x : realizations_) from.push_back(&x);
    bool moved = false;
    for (int k = 0; k < 2; ++k) {
      const auto [fe, fc] = rescale_factors(from);
      if (fe == 1.0 && fc == 1.0) break;
      dem::Parameters q = p;
      q.contact.E_c *= fe;
      q = scaled_strength(q, fc);
      LoopRun t = run("fit", "E_c and strengths rescaled", q);
      if (!lower_chi_square(t, r, Chi2Tests::all)) break;
      p = q;
      moved = true;
      r = std::move(t);
      from = {&r};
    }
    if (moved) measure_scatter(p, r);  // the scatter, and the null runs, at the fitted base
    if (s_.fit_ks_kn) fit_stiffness_ratio(p, r);
    o_.fitted = p;
    o_.base = r;
    specimen_E_ = compliance_reference_E(packing_, p, 1);
  }

  // Step 1's K_s/K_n (fit_ks_kn): the add step's search on u = ln(K_s/K_n) over every test's chi2
  // (what the scales were fitted on; with the laboratory nu's term, the one term no scale moves),
  // from p (the run r), each value's scales re-fitted by up to two rescales and warm-started from
  // its neighbours': E follows E_c and K_s/K_n together (Eq. 7). Moves p and r to the value
  // chosen, and measures the scatter there when it is not the start.
  void fit_stiffness_ratio(dem::Parameters& p, LoopRun& r) {
    StiffnessRatioFit& f = o_.stiffness_ratio;
    f.searched = true;
    f.start = p.contact.ks_kn;
    f.chi2_start = r.all.value;
    const SampleMoments m = sample_moments(o_.base_realization_chi2);
    f.chi2_scatter_sd = std::sqrt(m.variance);
    const dem::Parameters from = p;
    auto at_ratio = [&](double ratio, const Scales& k) {
      dem::Parameters q = scaled_strength(from, k.strength);
      q.contact.E_c *= k.E;
      q.contact.ks_kn = ratio;
      return q;
    };
    std::vector<Tried> tried{{std::log(f.start), r.all.value, Scales{}, r}};
    const Tried& best = tried[search(
        tried, NAN, std::log(stiffness_ratio_lo), std::log(stiffness_ratio_hi), f.chi2_scatter_sd, s_.fit_evaluations,
        [&](double u, Scales& k) {
          const double ratio = std::exp(u);
          return rescaled("fit", "K_s/K_n " + label_number(ratio), k, 2, [&](const Scales& s) { return at_ratio(ratio, s); });
        },
        Chi2Tests::all, &f.at_vertex)];
    f.chi2_start = tried.front().chi2;  // compared with the other values', as the path
    f.path_segments = best.segments;
    std::vector<std::pair<double, double>> search_points;
    for (const Tried& t : tried) {
      f.path.emplace_back(std::exp(t.u), t.chi2);
      search_points.emplace_back(t.u, t.chi2);
    }
    std::sort(f.path.begin(), f.path.end());
    f.value = std::exp(best.u);
    f.chi2_value = best.chi2;
    f.E_scale = best.scale.E;
    f.strength_scale = best.scale.strength;
    const double s0 = std::isfinite(f.chi2_scatter_sd) ? f.chi2_scatter_sd : 0.0;
    f.sigma = f.value * searched_value_sd(search_points, best.u, best.chi2, s0);  // an sd in ln(K_s/K_n), near the value
    f.interval = searched_value_interval(search_points, best.u, best.chi2, s0);
    f.interval.lo = std::exp(f.interval.lo);
    f.interval.hi = std::exp(f.interval.hi);
    if (best.u == tried.front().u) return;
    p = at_ratio(f.value, best.scale);
    r = best.run;
    measure_scatter(p, r);
  }

  // The signature of a run against the base: per segment, what it changes over the segment's sd.
  std::vector<double> signature(const LoopRun& with) const {
    std::vector<double> s;
    // In the order of residual_features: each test's segments, then its lateral segments.
    const auto change = [](const SegmentResidual& b, const SegmentResidual& e) {
      return b.points > 0 && e.points > 0 ? (b.mean - e.mean) / b.sd : 0.0;
    };
    for (std::size_t k = 0; k < with.residual.size(); ++k) {
      for (std::size_t g = 0; g < 4; ++g) s.push_back(change(o_.base.residual[k].segment[g], with.residual[k].segment[g]));
      for (std::size_t g = 0; g < 3; ++g) s.push_back(change(o_.base.residual[k].lateral[g], with.residual[k].lateral[g]));
    }
    if (std::isfinite(o_.base.lab_modulus_z)) s.push_back(o_.base.lab_modulus_z - with.lab_modulus_z);
    if (std::isfinite(o_.base.lab_poisson_z))
      s.push_back(std::isfinite(with.lab_poisson_z) ? o_.base.lab_poisson_z - with.lab_poisson_z : 0.0);
    return s;
  }

  void trace() {
    std::vector<double> r = residual_features(o_.base.residual);
    if (std::isfinite(o_.base.lab_modulus_z)) r.push_back(o_.base.lab_modulus_z);
    if (std::isfinite(o_.base.lab_poisson_z)) r.push_back(o_.base.lab_poisson_z);
    for (const EffectCandidate& c : effect_candidates()) {
      Scales k;
      const LoopRun t = at_value("trace", c, c.probe, k, 1);
      CandidateScore sc{c.effect, c.parameter, c.probe, project(r, signature(t)), t.all.value};
      o_.ranking.push_back(sc);
      trace_runs_.emplace_back(c.effect, std::make_pair(k, t));
    }
    std::stable_sort(o_.ranking.begin(), o_.ranking.end(),
                     [](const CandidateScore& a, const CandidateScore& b) { return a.projection.explained > b.projection.explained; });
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

  // The run of make(k), re-fitted by up to `rescales` rescales of the scales k by the base fit's
  // rule (each when the moduli or the peaks ask for more than their scatter), each kept only if it
  // lowers chi2; k is the start in, the scales kept out.
  LoopRun rescaled(const std::string& stage, const std::string& what, Scales& k, int rescales,
                   const std::function<dem::Parameters(const Scales&)>& make) {
    LoopRun r = run(stage, what + scales_label(k), make(k));
    for (int i = 0; i < rescales; ++i) {
      const auto [fe, fc] = rescale_factors({&r});
      if (fe == 1.0 && fc == 1.0) break;
      const Scales next{k.E * fe, k.strength * fc};
      LoopRun t = run(stage, what + scales_label(next), make(next));
      if (!lower_chi_square(t, r, Chi2Tests::all)) break;
      k = next;
      r = std::move(t);
    }
    return r;
  }

  // One value of a candidate, the base re-fitted where the effect interacts with it: an effect
  // that softens the specimen or weakens it (microcracks, heterogeneous bonds) is compensated by
  // E_c and the strengths in a fit of the base, so its signature is what remains after the scales
  // are re-fitted.
  LoopRun at_value(const std::string& stage, const EffectCandidate& c, double v, Scales& k, int rescales) {
    return rescaled(stage, c.effect + " " + c.parameter + " " + label_number(v), k, rescales,
                    [&](const Scales& s) { return with_effect(scaled(s), c, v, specimen_E_); });
  }

  static std::string scales_label(const Scales& k) {
    std::string l;
    if (k.E != 1.0) l += ", E_c x" + label_number(k.E);
    if (k.strength != 1.0) l += ", strengths x" + label_number(k.strength);
    return l;
  }

  // A value a 1-D search tried: its coordinate u, the chi2 it minimises, the scales re-fitted there.
  struct Tried {
    double u, chi2;
    Scales scale;
    LoopRun run;
    int segments = 0;  // the terms chi2 sums: those every value tried has
  };

  // The add step's search (and the base fit's on K_s/K_n) on u in [ulo, uhi], from the values in
  // `tried`: u_start first (NaN: none), then `evaluations` values by next_search_values with its
  // wall at twice chi2's scatter `chi2_sd`, then, once that scatter reaches Delta chi2's unit, the
  // vertex of parabola_minimum. at(u, k) runs u with the scales k (a warm start in, re-fitted
  // out); what is minimised is the chi2 of `tests`, every value's compared with all the values
  // tried (comparable_chi_square: restated as each value is added). Returns the index in `tried`
  // of the value chosen: the vertex's run (at_vertex true), else the least chi2.
  std::size_t search(std::vector<Tried>& tried, double u_start, double ulo, double uhi, double chi2_sd, int evaluations,
                     const std::function<LoopRun(double, Scales&)>& at, Chi2Tests tests, bool* at_vertex = nullptr) {
    // Values closer than min_step to one tried are not tried: the chi2 of a chaotic specimen is
    // noisy (the base's realizations differ by several units), so near values tell nothing apart.
    const double min_step = 0.05 * (uhi - ulo);
    // The scales at a new value start from those tried on either side, ln(scale) linear in u
    // between them (the nearest one's beyond them): the compensation of an effect by E_c and the
    // strengths grows with the effect.
    auto warm_start = [&](double u) {
      const Tried *below = nullptr, *above = nullptr;
      for (const Tried& t : tried) {
        if (t.u <= u && (!below || t.u > below->u)) below = &t;
        if (t.u >= u && (!above || t.u < above->u)) above = &t;
      }
      if (!below || !above || above->u == below->u) return (below ? below : above)->scale;
      const double w = (u - below->u) / (above->u - below->u);
      auto mix = [w](double x, double y) { return std::exp((1.0 - w) * std::log(x) + w * std::log(y)); };
      return Scales{mix(below->scale.E, above->scale.E), mix(below->scale.strength, above->scale.strength)};
    };
    auto restate = [&] {
      std::vector<const LoopRun*> runs;
      for (const Tried& t : tried) runs.push_back(&t.run);
      const std::vector<ChiSquare> c = comparable_chi_square(runs, tests);
      for (std::size_t i = 0; i < tried.size(); ++i) {
        tried[i].chi2 = c[i].value;
        tried[i].segments = c[i].segments;
      }
    };
    restate();
    auto try_u = [&](double u) {
      u = std::clamp(u, ulo, uhi);
      for (const Tried& t : tried)
        if (std::abs(t.u - u) < 0.5 * min_step) return false;
      Scales scale = warm_start(u);
      LoopRun r = at(u, scale);
      tried.push_back({u, NAN, scale, std::move(r)});
      restate();
      return true;
    };
    const double wall = std::isfinite(chi2_sd) ? 2.0 * chi2_sd : 0.0;
    auto search_points = [&] {
      std::vector<std::pair<double, double>> points;
      for (const Tried& t : tried) points.emplace_back(t.u, t.chi2);
      return points;
    };
    int left = evaluations;
    if (std::isfinite(u_start)) {
      try_u(u_start);
      --left;
    }
    for (; left > 0; --left) {
      bool done = false;
      for (double u : next_search_values(search_points(), ulo, uhi, min_step, wall))
        if (try_u(u)) {
          done = true;
          break;
        }
      if (!done) break;
    }
    // The value chosen: where the least-squares parabola through the best and the values beside it
    // puts chi2's least, once chi2 scatters by Delta chi2's unit or more (parabola_minimum), run
    // there; else (or within min_step / 2 of a value tried: that value) the least chi2.
    auto best = std::min_element(tried.begin(), tried.end(), [](const Tried& x, const Tried& y) { return x.chi2 < y.chi2; });
    if (const std::optional<double> v = chi2_sd >= 1.0 ? parabola_minimum(search_points()) : std::nullopt) {
      try_u(*v);
      best = std::min_element(tried.begin(), tried.end(), [&](const Tried& x, const Tried& y) { return std::abs(x.u - *v) < std::abs(y.u - *v); });
      if (at_vertex) *at_vertex = true;
    }
    return static_cast<std::size_t>(best - tried.begin());
  }

  CandidateFit fit_candidate(const CandidateScore& sc) {
    const EffectCandidate& c = effect_candidate(sc.effect);
    const double ulo = c.to_u(c.lo), uhi = c.to_u(c.hi);
    std::vector<Tried> tried;
    if (!c.log_scale) tried.push_back({ulo, o_.base.fit.value, Scales{}, o_.base});  // the effect off is the base
    // The trace's run at the probe is a value tried too.
    for (const auto& [effect, tr] : trace_runs_)
      if (effect == c.effect) tried.push_back({c.to_u(c.probe), tr.second.fit.value, tr.first, tr.second});
    // The search's wall height: twice chi2's scatter between the base's realizations.
    const double chi2_sd = chi2_scatter(realizations_, noise_).sd;
    // First value: where the trace's projection puts it (amplitude a of the probe's signature,
    // linear in the parameter for a first guess); then next_search_values.
    const double a = std::max(sc.projection.amplitude, 0.05);
    const double u_probe = c.to_u(c.probe), u_start = c.log_scale ? u_probe + std::log(a) : ulo + a * (u_probe - ulo);
    const Tried& best = tried[search(
        tried, u_start, ulo, uhi, chi2_sd, s_.fit_evaluations,
        [&](double u, Scales& k) { return at_value("add", c, c.from_u(u), k, 2); }, Chi2Tests::fit)];
    CandidateFit f;
    f.effect = c.effect;
    f.parameter = c.parameter;
    f.value = c.from_u(best.u);
    f.strength_scale = best.scale.strength;
    f.E_scale = best.scale.E;
    f.run = best.run;
    for (const Tried& t : tried) {
      f.path.emplace_back(c.from_u(t.u), t.chi2);
      f.search.emplace_back(t.u, t.chi2);
    }
    std::sort(f.path.begin(), f.path.end());
    f.path_segments = best.segments;
    set_sigma(f, chi2_sd, best.chi2);  // the base's scatter until its own is measured
    return f;
  }

  // The mean and sd of the fit tests' chi2 over realizations, each scored with `noise` (the search's).
  struct Chi2Scatter {
    double mean = NAN, sd = NAN;
  };
  Chi2Scatter chi2_scatter(std::vector<LoopRun> runs, const Noise& noise) const {
    std::vector<const LoopRun*> scored;
    for (LoopRun& r : runs) {
      score(r, noise);
      scored.push_back(&r);
    }
    std::vector<double> chi2;
    for (const ChiSquare& c : comparable_chi_square(scored, Chi2Tests::fit)) chi2.push_back(c.value);
    const auto m = sample_moments(chi2);
    return {m.mean, std::sqrt(m.variance)};  // sd NaN for fewer than two
  }

  // f.sigma from its search with chi2's scatter `s` about `reference` (chi2 expected at the
  // value), in the parameter's units: fitted_value_sd, or half the profile_interval where chi2
  // stays within 1 + s of the reference, whichever is wider; NaN (not bounded) as the former.
  void set_sigma(CandidateFit& f, double s, double reference) const {
    const EffectCandidate& c = effect_candidate(f.effect);
    auto to_value = [&](double su) { return c.log_scale ? f.value * su : su; };  // an sd in u, near the value
    const double s0 = std::isfinite(s) ? s : 0.0;
    f.chi2_scatter_sd = s;
    f.chi2_reference = reference;
    f.sigma_curvature = to_value(curvature_sd(f.search));
    const double u_value = c.to_u(f.value);
    const double u_chosen = std::min_element(f.search.begin(), f.search.end(), [&](const auto& x, const auto& y) {
                              return std::abs(x.first - u_value) < std::abs(y.first - u_value);
                            })->first;
    f.sigma = to_value(searched_value_sd(f.search, u_chosen, reference, s0));
    ProfileInterval in = searched_value_interval(f.search, u_chosen, reference, s0);
    in.lo = c.from_u(in.lo);
    in.hi = c.from_u(in.hi);
    f.interval = in;
  }

  // Whether the residual an accepted candidate leaves is noise, asked with its own noise: the
  // scatter of three more realizations at its fitted value with the selected run (an effect can
  // change the model's chaos: 30% of the bonds open doubles the pre-peak scatter and triples the
  // gauge E's, /tmp/s17/truth03). Its acceptance against the base stays judged with the base's
  // scatter, the same for both, so a noisier model gains nothing there.
  void own_scatter(CandidateFit& f) {
    const EffectCandidate& c = effect_candidate(f.effect);
    const dem::Parameters p = with_effect(scaled({f.E_scale, f.strength_scale}), c, f.value, specimen_E_);
    std::vector<LoopRun> runs = realizations("add", c.effect + " " + label_number(f.value) + " ", p, f.run);
    // The gauge E's variance has the three degrees of freedom of one test's four values, and its
    // estimate swings widely (case03 of /tmp/blind/run9: sd 53% at the fitted base, 0.3% at the
    // fitted microcracks): pooled with the base's (equal degrees of freedom), the same gauge.
    Noise own = scatter_of(runs);
    // The same for the gauge nu. A term the base's chi2 has, its own has (the base's variance where
    // its own realizations read too few), and none the base's has not: the same segments, the
    // same 95% point.
    // Pooled, the two estimates' degrees of freedom add up.
    const auto pool = [](double& var, double& dof, double base_var, double base_dof) {
      if (!std::isfinite(base_var)) {
        var = dof = NAN;
      } else if (std::isfinite(var)) {
        var = 0.5 * (var + base_var);
        dof += base_dof;
      } else {
        var = base_var;
        dof = base_dof;
      }
    };
    pool(own.gauge_log_var, own.gauge_log_dof, noise_.gauge_log_var, noise_.gauge_log_dof);
    pool(own.gauge_nu_var, own.gauge_nu_dof, noise_.gauge_nu_var, noise_.gauge_nu_dof);
    f.own_scatter_chi2.clear();
    for (LoopRun& r : runs) {
      score(r, own);
      f.own_scatter_chi2.push_back(r.all.value);
    }
    f.within_noise = within_own_noise(f.own_scatter_chi2, runs.front().all.segments);
    // chi2's own scatter at the value and its mean there, each realization scored as the search
    // scored its values.
    const Chi2Scatter at_value = chi2_scatter(runs, noise_);
    set_sigma(f, at_value.sd, at_value.mean);
  }

  void add() {
    for (const CandidateScore& sc : o_.ranking) {
      if (static_cast<int>(o_.fits.size()) >= s_.candidates_to_fit) break;
      if (sc.projection.explained <= 0.0) continue;
      CandidateFit f = fit_candidate(sc);
      std::vector<LoopRun> null = realizations_;
      const Scales k{f.E_scale, f.strength_scale};
      if (k.E != 1.0 || k.strength != 1.0) null.push_back(run("add", "base" + scales_label(k), scaled(k)));
      judge_candidate(f, null, !held_.empty());
      if (f.accepted) own_scatter(f);
      const bool sufficient = names_a_value(f) && f.within_noise;
      o_.fits.push_back(std::move(f));
      if (sufficient && s_.stop_at_first_sufficient) break;
    }
    const CandidateFit* chosen = nullptr;
    for (const CandidateFit& f : o_.fits)
      if (names_a_value(f) && (!chosen || f.bic < chosen->bic)) chosen = &f;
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
  bool gauge_ = false, E_from_gauge_ = false, nu_from_gauge_ = false;
  double specimen_E_ = 0.0;
  Noise noise_;  // the model's scatter at the fitted base
  std::vector<CurveModulus> measured_modulus_;  // per scored test, over its linear segment
  std::vector<LoopRun> realizations_;  // the base's, at the fitted base (the first is o_.base)
  std::vector<std::pair<std::string, std::pair<Scales, LoopRun>>> trace_runs_;  // effect: its run at the probe
  double run_time_ = 0.0;
  int fresh_ = 0;
  LoopOutcome o_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace

namespace {
// The values tried (u, chi2) in order of u, and the index of the least chi2 among them.
std::pair<std::vector<std::pair<double, double>>, std::size_t> sorted_by_u(std::vector<std::pair<double, double>> tried) {
  std::sort(tried.begin(), tried.end());
  std::size_t ib = 0;
  for (std::size_t i = 1; i < tried.size(); ++i)
    if (tried[i].second < tried[ib].second) ib = i;
  return {std::move(tried), ib};
}
}  // namespace

std::vector<double> next_search_values(const std::vector<std::pair<double, double>>& tried, double ulo, double uhi,
                                       double min_step, double wall) {
  if (tried.empty()) throw std::invalid_argument("next_search_values: nothing tried");
  if (!(wall >= 0.0)) throw std::invalid_argument("next_search_values: the wall height must be >= 0");
  const auto [by_u, ib] = sorted_by_u(tried);
  const double ub = by_u[ib].first, fb = by_u[ib].second;
  // One value: a quarter of the range towards its farther bound.
  if (by_u.size() < 2) return {std::clamp(ub + (ub - ulo > uhi - ub ? -1.0 : 1.0) * 0.25 * (uhi - ulo), ulo, uhi)};
  std::vector<double> next;
  // A side is closed by a value whose chi2 stands `wall` above the least, or by the range's bound.
  bool wall_low = false, wall_high = false;
  for (std::size_t i = 0; i < by_u.size(); ++i)
    if (by_u[i].second >= fb + wall && i != ib) (i < ib ? wall_low : wall_high) = true;
  const double span = by_u.back().first - by_u.front().first;
  const bool open_low = !wall_low && by_u.front().first > ulo + 0.5 * min_step;
  const bool open_high = !wall_high && by_u.back().first < uhi - 0.5 * min_step;
  if (open_low || open_high) {
    // Outward beyond the last value tried on the open side (on both: towards the best's lower
    // neighbour, where chi2 falls), by the larger of that value's distance to the next, min_step
    // and half the span tried.
    bool low = open_low;
    if (open_low && open_high) {
      const double f_below = ib > 0 ? by_u[ib - 1].second : INFINITY, f_above = ib + 1 < by_u.size() ? by_u[ib + 1].second : INFINITY;
      low = f_below < f_above;
    }
    const std::size_t n = by_u.size();
    const double end = low ? by_u.front().first : by_u.back().first;
    const double d = low ? by_u[1].first - end : end - by_u[n - 2].first;
    next.push_back(end + (low ? -1.0 : 1.0) * std::max({d, min_step, 0.5 * span}));
  } else {
    // Bracketed, or the best at a bound of the range with one neighbour (refined towards it).
    const double ul = ib > 0 ? by_u[ib - 1].first : ub, ur = ib + 1 < by_u.size() ? by_u[ib + 1].first : ub;
    if (ib > 0 && ib + 1 < by_u.size()) {
      const double x0 = ul, x1 = ub, x2 = ur;
      const double f0 = by_u[ib - 1].second, f1 = fb, f2 = by_u[ib + 1].second;
      const double den = (x1 - x0) * (f1 - f2) - (x1 - x2) * (f1 - f0);
      const double num = (x1 - x0) * (x1 - x0) * (f1 - f2) - (x1 - x2) * (x1 - x2) * (f1 - f0);
      if (den != 0.0) {
        const double v = x1 - 0.5 * num / den;
        if (v > x0 && v < x2) next.push_back(v);
      }
    }
    const double mid_l = 0.5 * (ul + ub), mid_r = 0.5 * (ub + ur);
    if (ub - ul >= ur - ub) {
      next.push_back(mid_l);
      next.push_back(mid_r);
    } else {
      next.push_back(mid_r);
      next.push_back(mid_l);
    }
  }
  for (double& u : next) u = std::clamp(u, ulo, uhi);
  return next;
}

double curvature_sd(const std::vector<std::pair<double, double>>& tried) {
  const auto [by_u, ib] = sorted_by_u(tried);
  if (ib == 0 || ib + 1 >= by_u.size()) return NAN;
  const auto [x0, f0] = by_u[ib - 1];
  const auto [x1, f1] = by_u[ib];
  const auto [x2, f2] = by_u[ib + 1];
  const double curvature = 2.0 * ((f2 - f1) / (x2 - x1) - (f1 - f0) / (x1 - x0)) / (x2 - x0);
  return curvature > 0.0 ? std::sqrt(2.0 / curvature) : NAN;
}

std::optional<double> parabola_minimum(const std::vector<std::pair<double, double>>& tried) {
  if (tried.size() < 4) return std::nullopt;
  const auto [by_u, ib] = sorted_by_u(tried);
  if (ib == 0 || ib + 1 >= by_u.size()) return std::nullopt;
  // The best, its two neighbours and the nearer of the next value below and the next above.
  std::size_t first = ib - 1, last = ib + 1;
  const double ub = by_u[ib].first;
  const bool below = first > 0, above = last + 1 < by_u.size();
  if (below && (!above || ub - by_u[first - 1].first <= by_u[last + 1].first - ub))
    --first;
  else
    ++last;
  // chi2 = a + b x + c x^2 in x = (u - u_best) / h, h the half-width: columns of like size.
  const double h = 0.5 * (by_u[last].first - by_u[first].first);
  Eigen::Matrix<double, 4, 3> A;
  Eigen::Vector4d f;
  for (std::size_t i = 0; i < 4; ++i) {
    const double x = (by_u[first + i].first - ub) / h;
    A.row(static_cast<Eigen::Index>(i)) << 1.0, x, x * x;
    f(static_cast<Eigen::Index>(i)) = by_u[first + i].second;
  }
  const Eigen::Vector3d abc = A.colPivHouseholderQr().solve(f);
  if (!(abc(2) > 0.0)) return std::nullopt;
  const double v = ub - 0.5 * abc(1) / abc(2) * h;
  if (!(v > by_u[first].first && v < by_u[last].first)) return std::nullopt;
  return v;
}

double fitted_value_sd(const std::vector<std::pair<double, double>>& tried, double chi2_scatter_sd) {
  if (!(chi2_scatter_sd >= 0.0)) throw std::invalid_argument("fitted_value_sd: the scatter of chi2 must be >= 0");
  return curvature_sd(tried) * std::sqrt(1.0 + chi2_scatter_sd);
}

ProfileInterval profile_interval(const std::vector<std::pair<double, double>>& tried, double u_chosen, double threshold) {
  std::vector<std::pair<double, double>> by_u = tried;
  std::sort(by_u.begin(), by_u.end());
  const auto chosen = std::find_if(by_u.begin(), by_u.end(), [&](const auto& t) { return t.first == u_chosen; });
  if (chosen == by_u.end()) throw std::invalid_argument("profile_interval: the chosen value was not tried");
  std::size_t first = static_cast<std::size_t>(chosen - by_u.begin()), last = first;
  for (std::size_t i = 0; i < by_u.size(); ++i)
    if (by_u[i].second <= threshold) {
      first = std::min(first, i);
      last = std::max(last, i);
    }
  // From an end inside (chi2 at or below the threshold) towards the value beyond it (above).
  auto crossing = [&](std::size_t in, std::size_t out) {
    const auto [u_in, f_in] = by_u[in];
    const auto [u_out, f_out] = by_u[out];
    if (!(f_in <= threshold)) return u_in;  // the chosen value itself above it
    return u_in + (u_out - u_in) * (threshold - f_in) / (f_out - f_in);
  };
  ProfileInterval p;
  p.lo_open = first == 0;
  p.hi_open = last + 1 == by_u.size();
  p.lo = p.lo_open ? by_u[first].first : crossing(first, first - 1);
  p.hi = p.hi_open ? by_u[last].first : crossing(last, last + 1);
  return p;
}

ProfileInterval searched_value_interval(const std::vector<std::pair<double, double>>& tried, double u_chosen, double reference,
                                        double chi2_scatter_sd) {
  return profile_interval(tried, u_chosen, reference + 1.0 + chi2_scatter_sd);
}

double searched_value_sd(const std::vector<std::pair<double, double>>& tried, double u_chosen, double reference, double chi2_scatter_sd) {
  const double curvature = fitted_value_sd(tried, chi2_scatter_sd);
  if (!std::isfinite(curvature)) return NAN;
  return std::max(curvature, searched_value_interval(tried, u_chosen, reference, chi2_scatter_sd).half_width());
}

namespace {

// Whether term i is one of `tests`.
bool selected(const std::vector<bool>& held, std::size_t i, Chi2Tests tests) {
  return tests == Chi2Tests::all || (tests == Chi2Tests::held_out) == held[i];
}

// The sum of `terms` of `tests` (held: which are a held-out test's), a term it lacks read from
// `in_place_of` (NaN there too: the term is not counted).
ChiSquare sum_of_terms(const std::vector<double>& terms, const std::vector<bool>& held, const std::vector<double>& in_place_of,
                       Chi2Tests tests) {
  ChiSquare c;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    if (!selected(held, i, tests)) continue;
    const double t = std::isfinite(terms[i]) ? terms[i] : in_place_of[i];
    if (!std::isfinite(t)) continue;
    c.value += t;
    ++c.segments;
  }
  return c;
}

}  // namespace

ChiSquare chi_square_of(const LoopRun& r, Chi2Tests tests) {
  if (r.term_held_out.size() != r.terms.size()) throw std::invalid_argument("chi_square_of: a run's terms and their held-out flags differ in number");
  return sum_of_terms(r.terms, r.term_held_out, r.terms, tests);  // a term it lacks is NaN in its place too
}

std::vector<ChiSquare> comparable_chi_square(const std::vector<const LoopRun*>& runs, Chi2Tests tests) {
  std::vector<ChiSquare> out;
  if (runs.empty()) return out;
  const std::size_t n = runs.front()->terms.size();
  std::vector<double> worst(n, NAN);  // of each term, over the runs that have it
  for (const LoopRun* r : runs) {
    if (r->terms.size() != n || r->term_held_out != runs.front()->term_held_out)
      throw std::invalid_argument("comparable_chi_square: runs with different terms (" + std::to_string(r->terms.size()) + " against " +
                                  std::to_string(n) + ")");
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(r->terms[i])) worst[i] = std::isfinite(worst[i]) ? std::max(worst[i], r->terms[i]) : r->terms[i];
  }
  for (const LoopRun* r : runs) out.push_back(sum_of_terms(r->terms, r->term_held_out, worst, tests));
  return out;
}

bool lower_chi_square(const LoopRun& a, const LoopRun& b, Chi2Tests tests) {
  const std::vector<ChiSquare> c = comparable_chi_square({&a, &b}, tests);
  return c[0].value < c[1].value;
}

void judge_candidate(CandidateFit& f, const std::vector<LoopRun>& null, bool has_held_out) {
  if (null.empty()) throw std::invalid_argument("judge_candidate: no null run");
  std::vector<const LoopRun*> runs{&f.run};
  for (const LoopRun& b : null) runs.push_back(&b);
  const std::vector<ChiSquare> all = comparable_chi_square(runs, Chi2Tests::all), held = comparable_chi_square(runs, Chi2Tests::held_out);
  f.null_chi2 = f.null_held_out_chi2 = INFINITY;
  for (std::size_t k = 1; k < runs.size(); ++k) {
    f.null_chi2 = std::min(f.null_chi2, all[k].value);
    f.null_held_out_chi2 = std::min(f.null_held_out_chi2, held[k].value);
  }
  f.bic = all.front().value + std::log(static_cast<double>(all.front().segments));  // k = 1 parameter more than the base
  f.delta_bic = f.bic - f.null_chi2;
  f.held_out_better = !has_held_out || held.front().value < f.null_held_out_chi2;
  f.within_noise = f.run.all.value <= chi_square_95(f.run.all.segments);
  f.accepted = f.delta_bic < 0.0 && f.held_out_better;
}

double own_scatter_mean(const std::vector<double>& own_scatter_chi2) {
  if (own_scatter_chi2.empty()) throw std::invalid_argument("within_own_noise: no realization");
  double mean = 0.0;
  for (double c : own_scatter_chi2) mean += c;
  return mean / static_cast<double>(own_scatter_chi2.size());
}

bool within_own_noise(const std::vector<double>& own_scatter_chi2, int segments) {
  return own_scatter_mean(own_scatter_chi2) <= chi_square_95(segments);
}

LoopOutcome run_measured_loop(const Dataset& data, const dem::Particles& packing, const LoopSettings& s, History& history,
                              const std::function<void(const std::string&)>& say) {
  return Loop(data, packing, s, history, say).run();
}

}  // namespace calibration
