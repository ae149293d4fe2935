// The measured-data loop's report: report.json (every number), report.md (the tables) and
// report.html (the tables and SVG plots: curves before and after over the data, residuals).
#include "calibration/measured_loop.hpp"
#include "calibration/model_scatter.hpp"

#include "dem/run_summary.hpp"
#include "verification/svg_plot.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>

namespace calibration {

using json = nlohmann::json;

namespace {

json or_null(double v) { return std::isfinite(v) ? json(v) : json(); }

json residual_json(const CurveResidual& r) {
  json seg = json::object();
  for (CurveSegment s : scored_segments) {
    const SegmentResidual& g = r.segment[static_cast<std::size_t>(s)];
    seg[segment_name(s)] = {{"points", g.points}, {"mean_MPa", g.mean * 1e-6}, {"rms_MPa", g.rms * 1e-6},
                            {"sd_MPa", g.sd * 1e-6}, {"chi2", g.chi2}};
  }
  json j = {{"confining_MPa", r.confining_pressure * 1e-6}, {"segments", seg}, {"post_peak_points_not_scored", r.post_peak_points},
            {"measured_peak_MPa", r.measured_peak * 1e-6}, {"computed_peak_MPa", r.computed_peak * 1e-6},
            {"rms_pre_peak_MPa", r.rms * 1e-6}, {"rms_pre_peak_relative", r.rms_relative}};
  if (r.has_lateral()) {
    json lat = json::object();
    for (std::size_t g = 0; g < 3; ++g) {
      const SegmentResidual& l = r.lateral[g];
      lat[segment_name(static_cast<CurveSegment>(g))] = {
          {"points", l.points}, {"mean", l.mean}, {"rms", l.rms}, {"sd", l.sd}, {"chi2", l.chi2}};
    }
    j["lateral_strain_segments"] = lat;
    j["lateral_strain_rms_pre_peak"] = r.lateral_rms;
  }
  return j;
}

json run_json(const LoopRun& r) {
  json res = json::array();
  for (const CurveResidual& c : r.residual) res.push_back(residual_json(c));
  return {{"stage", r.stage}, {"label", r.label}, {"chi2_all", r.all.value}, {"segments_all", r.all.segments},
          {"chi2_fit_tests", r.fit.value}, {"chi2_held_out_tests", r.held_out.value}, {"residual", res},
          {"lab_modulus_z", std::isfinite(r.lab_modulus_z) ? json(r.lab_modulus_z) : json()},
          {"lab_poisson_z", std::isfinite(r.lab_poisson_z) ? json(r.lab_poisson_z) : json()},
          {"unconfined_gauge_nu", unconfined_gauge_nu(r) ? json(*unconfined_gauge_nu(r)) : json()}, {"wall_s", r.wall_s}};
}

std::string f4(double v) {
  std::ostringstream os;
  os << std::setprecision(4) << v;
  return os.str();
}

// "lo - hi", an open end (no value tried beyond it rose above the threshold) marked as such.
std::string interval_text(const ProfileInterval& in) {
  if (!std::isfinite(in.lo) || !std::isfinite(in.hi)) return "-";
  return f4(in.lo) + (in.lo_open ? " (open)" : "") + " - " + f4(in.hi) + (in.hi_open ? " (open)" : "");
}

// "mean (selected, the others)": what within_own_noise reads, and each realization's chi2.
std::string own_scatter_text(const std::vector<double>& chi2) {
  std::string t = f4(own_scatter_mean(chi2)) + " (";
  for (std::size_t k = 0; k < chi2.size(); ++k) t += (k ? ", " : "") + f4(chi2[k]);
  return t + ")";
}

// Pooled over the tests: the root of the mean square of one relative figure per test, in percent.
double pooled_percent(const LoopRun& r, double CurveResidual::*relative) {
  double s = 0.0;
  for (const CurveResidual& c : r.residual) s += c.*relative * c.*relative;
  return 100.0 * std::sqrt(s / static_cast<double>(r.residual.size()));
}

// The error a reader compares before and after: the rms of the pre-peak residual over all tests,
// relative to the measured peaks (percent).
double rms_percent(const LoopRun& r) { return pooled_percent(r, &CurveResidual::rms_relative); }

// The same error a right model is expected to leave, pooled the same way: what the stated errors
// and the model's scatter (two specimens: the measured one and the computed one) make at these
// points, chi2's noise. A cut beyond before / floor is noise, not the effect (a dataset made on the
// model's own packing shares a specimen with it and can read below the floor).
double floor_percent(const LoopRun& r) { return pooled_percent(r, &CurveResidual::noise_rms_relative); }

const CandidateFit* chosen_fit(const LoopOutcome& o) {
  // The attributed one, else the fit that left the least chi2 (the best partial candidate).
  const CandidateFit* best = nullptr;
  for (const CandidateFit& f : o.fits) {
    if (f.effect == o.effect) return &f;
    if (!best || f.run.all.value < best->run.all.value) best = &f;
  }
  return best;
}

}  // namespace

json to_json(const LoopOutcome& o) {
  json ranking = json::array(), fits = json::array();
  for (const CandidateScore& c : o.ranking)
    ranking.push_back({{"effect", c.effect}, {"parameter", c.parameter}, {"probe", c.probe},
                       {"explained_fraction", c.projection.explained}, {"amplitude", c.projection.amplitude},
                       {"chi2_at_probe", c.chi2_at_probe}});
  for (const CandidateFit& f : o.fits) {
    json path = json::array();
    for (const auto& [v, c] : f.path) path.push_back({v, c});
    fits.push_back({{"effect", f.effect}, {"parameter", f.parameter}, {"value", f.value}, {"sigma", or_null(f.sigma)},
                    {"sigma_curvature", or_null(f.sigma_curvature)}, {"chi2_scatter_sd", or_null(f.chi2_scatter_sd)},
                    {"profile_interval", {{"low", or_null(f.interval.lo)}, {"high", or_null(f.interval.hi)},
                                          {"low_open", f.interval.lo_open}, {"high_open", f.interval.hi_open},
                                          {"chi2_reference", or_null(f.chi2_reference)}}},
                    {"strength_scale", f.strength_scale}, {"E_c_scale", f.E_scale}, {"bic", f.bic}, {"delta_bic", f.delta_bic},
                    {"null_chi2", f.null_chi2}, {"null_held_out_chi2", f.null_held_out_chi2},
                    {"held_out_better", f.held_out_better}, {"within_noise", f.within_noise}, {"accepted", f.accepted},
                    {"own_scatter_chi2", f.own_scatter_chi2}, {"path_value_chi2_fit_tests", path}, {"path_segments", f.path_segments}, {"run", run_json(f.run)}, {"rms_percent", rms_percent(f.run)}, {"floor_rms_percent", floor_percent(f.run)}});
  }
  json held = json::array();
  for (std::size_t i : o.held_out) held.push_back(i);
  const CandidateFit* after = o.verdict == "explained" ? chosen_fit(o) : nullptr;
  return {{"dataset", o.dataset},
          {"verdict", o.verdict},
          {"effect", o.effect},
          {"value", or_null(o.value)},
          {"sigma", or_null(o.sigma)},
          {"uncertainty", {{"stress_MPa", o.uncertainty_stress * 1e-6}, {"strain", o.uncertainty_strain},
                           {"lateral_strain", o.uncertainty_lateral_strain > 0.0 ? json(o.uncertainty_lateral_strain) : json()},
                           {"stated", o.uncertainty_stated}}},
          {"strain_measure", o.strain_measure},
          {"strain_reading_check", [&] {
             json a = json::array();
             for (const StrainReadingCheck& c : o.strain_reading_check)
               a.push_back({{"reading", c.reading}, {"chi2_of_start_realizations", c.chi2}, {"segments", c.segments}});
             return a;
           }()},
          {"fit", {{"E_target_GPa", o.E_target * 1e-9}, {"E_target_source", o.E_target_source},
                   {"E_c_GPa", o.fitted.contact.E_c * 1e-9}, {"c_MPa", o.fitted.contact.cohesion * 1e-6},
                   {"T_MPa", o.fitted.contact.tensile_strength * 1e-6},
                   {"phi_deg", o.fitted.contact.friction_angle * 180.0 / M_PI}, {"ks_kn", o.fitted.contact.ks_kn},
                   {"ks_kn_search", [&] {
                      const StiffnessRatioFit& f = o.stiffness_ratio;
                      if (!f.searched) return json();
                      json path = json::array();
                      for (const auto& [v, chi2] : f.path) path.push_back({{"ks_kn", v}, {"chi2", chi2}});
                      return json{{"start", f.start}, {"value", f.value}, {"sigma", or_null(f.sigma)},
                                  {"interval", {or_null(f.interval.lo), or_null(f.interval.hi)}},
                                  {"interval_open", {f.interval.lo_open, f.interval.hi_open}},
                                  {"chi2_start", f.chi2_start}, {"chi2_value", f.chi2_value},
                                  {"chi2_scatter_sd", or_null(f.chi2_scatter_sd)}, {"E_c_scale", f.E_scale},
                                  {"strength_scale", f.strength_scale}, {"path", path}, {"path_segments", f.path_segments},
                                  {"chosen_at", f.at_vertex ? "parabola_vertex" : "least_chi2"}};
                    }()}}},
          {"model_scatter", {{"realizations", realizations_name(o.realizations)},
                             {"peak_sd_MPa", [&] {
                                json a = json::array();
                                for (double v : o.scatter_peak_sd) a.push_back(v * 1e-6);
                                return a;
                              }()},
                              {"relative_sd_by_segment", [&] {
                                json a = json::object();
                                for (std::size_t g = 0; g < o.scatter_relative_sd.size(); ++g)
                                  a[segment_name(scored_segments[g])] = o.scatter_relative_sd[g];
                                return a;
                              }()},
                              {"specimens_in_variance", specimens_in_residual},
                              {"base_realization_chi2", o.base_realization_chi2},
                              {"gauge_E_sd_relative", std::isfinite(o.scatter_E_relative) ? json(o.scatter_E_relative) : json()},
                              {"curve_E_sd_relative", std::isfinite(o.scatter_curve_E_relative) ? json(o.scatter_curve_E_relative) : json()},
                              {"gauge_nu_sd", std::isfinite(o.scatter_nu_sd) ? json(o.scatter_nu_sd) : json()}}},
          {"base", run_json(o.base)},
          {"chi2_95_base", o.chi2_95},
          {"residual_significant", o.significant},
          {"ranking", ranking},
          {"fits", fits},
          {"held_out_tests", held},
          {"error_before_rms_percent", rms_percent(o.base)},
          {"error_after_rms_percent", after ? json(rms_percent(after->run)) : json()},
          {"error_floor_before_rms_percent", floor_percent(o.base)},
          {"error_floor_after_rms_percent", after ? json(floor_percent(after->run)) : json()},
          {"chi2_before", o.base.all.value},
          {"chi2_after", after ? json(after->run.all.value) : json()},
          {"runs", o.runs},
          {"runs_from_history", o.reused},
          {"wall_s", o.wall_s}, {"run_wall_s", o.run_wall_s}};
}

void write_loop_report(const std::string& dir_in, const Dataset& data, const LoopOutcome& o) {
  const std::filesystem::path dir(dir_in);
  std::filesystem::create_directories(dir);
  const json j = to_json(o);
  dem::write_json_file(dir / "report.json", j);
  const CandidateFit* best = chosen_fit(o);
  const bool gauge = o.strain_measure == "gauge";

  std::ostringstream md;
  md << "# Measured-data loop: " << o.dataset << "\n\n";
  md << "**Verdict: " << o.verdict << "**";
  if (o.verdict == "explained")
    md << ": " << o.effect << " " << (best ? best->parameter : "") << " = " << f4(o.value)
       << " +- " << f4(o.sigma);  // (an attributed value's sd is bounded: names_a_value)
  md << "\n\n";
  md << "Uncertainty per point: stress " << f4(o.uncertainty_stress * 1e-6) << " MPa, strain " << f4(o.uncertainty_strain)
     << (o.uncertainty_stated ? " (stated by the dataset)" : " (not stated: 1% of full scale assumed)") << "; strain measure "
     << o.strain_measure << (o.strain_reading_check.empty() ? "" : " (the dataset does not say: read as the platens')") << ". " << o.runs
     << " model runs (" << o.reused << " from the history), " << f4(o.run_wall_s)
     << " s of wall time summed over the runs as each was made; this read " << f4(o.wall_s) << " s.\n\n";
  if (!o.strain_reading_check.empty()) {
    md << "Strain reading check (no decision reads it): chi2 of the start's realizations, each reading scored with its own scatter:";
    for (const StrainReadingCheck& c : o.strain_reading_check) {
      const SampleMoments m = sample_moments(c.chi2);
      md << " " << c.reading << " " << f4(m.mean) << " +- " << f4(std::sqrt(m.variance)) << " (";
      for (std::size_t k = 0; k < c.chi2.size(); ++k) md << (k ? ", " : "") << f4(c.chi2[k]);
      md << "; " << c.segments << " segments);";
    }
    md << " state strain_measure in the dataset to fit in the other reading.\n\n";
  }
  md << "## 1. Fit of the base model\n\nE target " << f4(o.E_target * 1e-9) << " GPa (" << o.E_target_source << "): E_c "
     << f4(o.fitted.contact.E_c * 1e-9) << " GPa; bond strengths c " << f4(o.fitted.contact.cohesion * 1e-6) << " MPa, T "
     << f4(o.fitted.contact.tensile_strength * 1e-6) << " MPa (scaled together to the peaks); phi "
     << f4(o.fitted.contact.friction_angle * 180.0 / M_PI) << " deg as the input's and K_s/K_n " << f4(o.fitted.contact.ks_kn)
     << (o.stiffness_ratio.searched ? " searched (below)" : " as the input's") << ".\n\n";
  if (const StiffnessRatioFit& f = o.stiffness_ratio; f.searched) {
    md << "K_s/K_n searched in ln over [" << f4(stiffness_ratio_lo) << ", " << f4(stiffness_ratio_hi)
       << "] on every test's chi2, the scales re-fitted at each value: " << f4(f.value) << " +- " << f4(f.sigma)
       << " (values chi2 does not tell from it: " << f4(f.interval.lo) << (f.interval.lo_open ? " (open)" : "") << " to "
       << f4(f.interval.hi) << (f.interval.hi_open ? " (open)" : "") << "), chi2 " << f4(f.chi2_value) << " against "
       << f4(f.chi2_start) << " at the start's " << f4(f.start) << " (chi2's sd between the start's realizations "
       << f4(f.chi2_scatter_sd) << "); E_c x" << f4(f.E_scale) << " and strengths x" << f4(f.strength_scale) << " there. "
       << (f.at_vertex ? "Chosen at the vertex of the least-squares parabola through the least chi2 tried and its neighbours "
                         "(run there, or the value tried within half the search's least step of it): each value's chi2 is one "
                         "realization's, so the least of them is biased low, and the run at the vertex may read above it."
                       : "Chosen at the least chi2 tried.")
       << " Tried (K_s/K_n: chi2"
       << (f.path_segments != o.base.all.segments
               ? " over the " + std::to_string(f.path_segments) + " terms any value read, one a value lacks counted as the worst reading of it"
               : "")
       << "):";
    for (const auto& [v, chi2] : f.path) md << " " << f4(v) << ": " << f4(chi2) << ";";
    md << "\n\n";
  }
  md << "The model's own scatter at the fitted base (four realizations "
     << (o.realizations == Realizations::bond_order
             ? "under per-bond strength factors of CV " + f4(bond_order_cv) + ", which reorder the early failures"
             : "under bond-strength changes of 0.1-0.2%, which replay the early failures")
     << ", pooled over the tests): sd relative to the deviator";
  for (std::size_t g = 0; g < o.scatter_relative_sd.size(); ++g)
    md << (g ? ", " : " ") << segment_name(scored_segments[g]) << " " << f4(100.0 * o.scatter_relative_sd[g]) << "%";
  md << "; peak sd";
  for (double v : o.scatter_peak_sd) md << " " << f4(v * 1e-6);
  md << " MPa (by confinement); sd of ln E " << (std::isfinite(o.scatter_E_relative) ? f4(100.0 * o.scatter_E_relative) + "% (unconfined gauges), " : "")
     << f4(100.0 * o.scatter_curve_E_relative) << "% (a curve's slope over its linear segment)"
     << (std::isfinite(o.scatter_nu_sd) ? "; sd of the unconfined gauge nu " + f4(o.scatter_nu_sd) : std::string()) << ". "
     << "A point's variance counts it twice (the measured specimen and the computed one); so do the laboratory E's and nu's terms of chi2.\n\n";
  md << "## 2. Residual of the base model (measured - computed sigma_1)\n\n"
     << "| p (MPa) | toe mean / rms (MPa) | linear | pre-peak | peak (MPa) | chi2 |\n|---|---|---|---|---|---|\n";
  for (const CurveResidual& r : o.base.residual) {
    double chi = 0.0;
    md << "| " << f4(r.confining_pressure * 1e-6);
    for (CurveSegment s : scored_segments) {
      const SegmentResidual& g = r.segment[static_cast<std::size_t>(s)];
      chi += g.points > 0 ? g.chi2 : 0.0;
      md << " | " << (g.points > 0 ? f4(g.mean * 1e-6) + (s == CurveSegment::peak ? "" : " / " + f4(g.rms * 1e-6)) : "-");
    }
    md << " | " << f4(chi) << " |\n";
  }
  bool lateral = false;
  for (const CurveResidual& r : o.base.residual) lateral = lateral || r.has_lateral();
  if (lateral) {
    md << "\nLateral strain (measured - computed, expansion positive; uncertainty " << f4(o.uncertainty_lateral_strain)
       << " a reading), mean / rms by segment:\n\n| p (MPa) | toe | linear | pre-peak | chi2 |\n|---|---|---|---|---|\n";
    for (const CurveResidual& r : o.base.residual) {
      double chi = 0.0;
      md << "| " << f4(r.confining_pressure * 1e-6);
      for (const SegmentResidual& l : r.lateral) {
        chi += l.points > 0 ? l.chi2 : 0.0;
        md << " | " << (l.points > 0 ? f4(l.mean) + " / " + f4(l.rms) : "-");
      }
      md << " | " << f4(chi) << " |\n";
    }
  }
  if (std::isfinite(o.base.lab_modulus_z))
    md << "\nLaboratory E against the unconfined test's gauge E: " << f4(o.base.lab_modulus_z) << " (normal score over the realizations' sd; one term of chi2).\n";
  if (std::isfinite(o.base.lab_poisson_z))
    md << "\nLaboratory nu " << f4(data.laboratory.nu) << " against the unconfined test's gauge nu " << f4(o.base.points.front().nu_gauge)
       << ": " << f4(o.base.lab_poisson_z) << " (normal score over the realizations' sd; one term of chi2; no rescale of the base moves nu).\n";
  md << "\nchi2 " << f4(o.base.all.value) << " over " << o.base.all.segments << " segments; its 95% point for noise alone "
     << f4(o.chi2_95) << ": the residual is " << (o.significant ? "significant" : "within the noise") << ".\n\n";
  if (!o.ranking.empty()) {
    md << "## 3. Trace: each candidate's signature (the model run with it at the probe value)\n\n"
       << "| effect | parameter | probe | explained fraction | amplitude | chi2 at probe |\n|---|---|---|---|---|---|\n";
    for (const CandidateScore& c : o.ranking)
      md << "| " << c.effect << " | " << c.parameter << " | " << f4(c.probe) << " | " << f4(c.projection.explained) << " | "
         << f4(c.projection.amplitude) << " | " << f4(c.chi2_at_probe) << " |\n";
    md << "\n## 4. Add: the best candidates fitted (held-out tests: ";
    for (std::size_t k = 0; k < o.held_out.size(); ++k)
      md << (k ? ", " : "") << "p " << f4(data.tests[o.held_out[k]].confining_pressure * 1e-6) << " MPa";
    md << (o.held_out.empty() ? "none (fewer than 3 tests)" : "") << ")\n\n"
       << "The null each candidate is judged against: the lowest chi2 of the base's realizations at the fitted base (";
    for (std::size_t k = 0; k < o.base_realization_chi2.size(); ++k) md << (k ? ", " : "") << f4(o.base_realization_chi2[k]);
    md << ") and of the base at the candidate's scales, both with the base's scatter. An accepted candidate's residual is "
       << "noise when the mean of its four realizations' chi2 at its value, each with their own scatter, is below the 95% "
       << "point (calibration::within_own_noise: the selected run alone is the search's least, biased low); it is attributed "
       << "only with a bounded sd (sd -: its least chi2 lies on its range's bound, and names no value). A value's sd is "
       << "the chi2 curvature's (Delta chi2 = 1) widened by the scatter of chi2 between realizations (sd s): x sqrt(1 + s) "
       << "(calibration::fitted_value_sd), or half the interval of the values tried whose chi2 lies within 1 + s of the "
       << "chi2 expected at the value (its run's, or its realizations' mean once run), when wider: a flat profile "
       << "(calibration::profile_interval; an end marked open had no value beyond it rise above that).\n\n"
       << "| effect | value | sd | interval | E_c x, strengths x | chi2 all (base " << f4(o.base.all.value) << ") | null chi2 all | chi2 held out (base "
       << f4(o.base.held_out.value) << ") | null held out | delta BIC | accepted | chi2 with its own scatter | within noise |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const CandidateFit& f : o.fits)
      md << "| " << f.effect << " | " << f4(f.value) << " | " << (std::isfinite(f.sigma) ? f4(f.sigma) : "-")
         << (std::isfinite(f.sigma_curvature) ? " (curvature " + f4(f.sigma_curvature) + ", s " + f4(f.chi2_scatter_sd) + ")" : std::string())
         << " | " << interval_text(f.interval) << " | " << f4(f.E_scale) << ", " << f4(f.strength_scale) << " | " << f4(f.run.all.value) << " | " << f4(f.null_chi2) << " | "
         << f4(f.run.held_out.value) << " | " << f4(f.null_held_out_chi2) << " | " << f4(f.delta_bic) << " | "
         << (f.accepted ? "yes" : "no") << " | " << (f.own_scatter_chi2.empty() ? "-" : own_scatter_text(f.own_scatter_chi2)) << " | "
         << (f.within_noise ? "yes" : "no") << " |\n";
  }
  md << "\n## Error before and after (rms of the pre-peak residual over the measured peak)\n\nbefore "
     << f4(rms_percent(o.base)) << "%";
  if (o.verdict == "explained" && best) md << ", after " << f4(rms_percent(best->run)) << "% (" << o.effect << ")";
  else if (best) md << "; best candidate " << best->effect << " " << f4(rms_percent(best->run)) << "% (not attributed)";
  md << ".\n\nThe floor, what a right model would leave at the same points (the square root of their mean "
        "variance: the stated errors and two specimens' scatter, as chi2 weighs them): before "
     << f4(floor_percent(o.base)) << "%";
  if (best) md << ", " << best->effect << " " << f4(floor_percent(best->run)) << "%";
  if (rms_percent(o.base) > floor_percent(o.base))
    md << ". An error at or below it is noise: a cut to the floor is " << f4(rms_percent(o.base) / floor_percent(o.base))
       << "x here, and an effect earns no credit beyond it (a dataset made on the model's own packing can read below "
          "it: its specimen is one of the model's).\n";
  else
    md << ". The error is at or below its floor: nothing is left for an effect to explain.\n";
  // Poisson's ratio is a measured quantity the curves do not carry (no lateral strain): beside the
  // error, what each fit leaves of it (its term is in chi2 above).
  if (std::isfinite(data.laboratory.nu) && unconfined_gauge_nu(o.base)) {
    md << "\nLaboratory nu " << f4(data.laboratory.nu) << " against the unconfined test's gauge nu (40-60% of the peak): base "
       << f4(*unconfined_gauge_nu(o.base));
    for (const CandidateFit& f : o.fits)
      if (unconfined_gauge_nu(f.run)) md << "; " << f.effect << " at " << f4(f.value) << ": " << f4(*unconfined_gauge_nu(f.run));
    md << (std::isfinite(o.base.lab_poisson_z) ? " (scored: one term of chi2).\n" : " (reported, not scored: no scatter of the gauge nu measured).\n");
  }

  // Plots: each test's curves before and after over the data, and the residual before and after.
  std::vector<std::string> svgs;
  const LoopRun* after = best ? &best->run : nullptr;
  std::size_t k = 0;
  for (const MeasuredTest& t : data.tests) {
    if (t.sigma_1.empty()) continue;
    if (k >= o.base.points.size()) break;
    verification::Plot p{"p = " + f4(t.confining_pressure * 1e-6) + " MPa", std::string("axial strain (") + o.strain_measure + ")",
                         "sigma_1 (MPa)", {}};
    verification::PlotSeries m{"measured", t.axial_strain, {}, true, false};
    for (double s : t.sigma_1) m.y.push_back(s * 1e-6);
    auto model = [&](const LoopRun& r, const std::string& label, bool dashed) {
      verification::PlotSeries s{label, {}, {}, false, dashed};
      const EnvelopePoint& e = r.points[k];
      for (std::size_t i = 0; i < e.curve.size(); ++i) {
        s.x.push_back(gauge ? e.gauge_axial_strain[i] : e.curve[i].first);
        s.y.push_back(e.curve[i].second * 1e-6);
      }
      return s;
    };
    p.series = {m, model(o.base, "base model (fitted)", true)};
    if (after) p.series.push_back(model(*after, "with " + best->effect, false));
    svgs.push_back(verification::svg_chart(p));
    ++k;
  }
  {
    verification::Plot p{"Residual by segment (mean / sd), every test in order", "segment (toe, linear, pre-peak, peak per test)",
                         "mean residual / sd", {}};
    auto series = [&](const LoopRun& r, const std::string& label, bool dashed) {
      verification::PlotSeries s{label, {}, {}, true, dashed};
      int x = 0;
      for (const CurveResidual& c : r.residual)
        for (const SegmentResidual& g : c.segment) {
          ++x;
          if (g.points == 0) continue;
          s.x.push_back(x);
          s.y.push_back(g.mean / g.sd);
        }
      return s;
    };
    p.series = {series(o.base, "base", false)};
    if (after) p.series.push_back(series(*after, "with " + best->effect, true));
    svgs.push_back(verification::svg_chart(p));
  }
  std::ofstream(dir / "report.md") << md.str();
  std::ostringstream html;
  html << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>Measured-data loop: " << o.dataset
       << "</title><style>body{font-family:sans-serif;max-width:1200px;margin:auto}table{border-collapse:collapse}"
          "td,th{border:1px solid #ccc;padding:2px 6px}</style></head><body><pre style=\"white-space:pre-wrap\">"
       << md.str() << "</pre>";
  for (const std::string& s : svgs) html << s << "\n";
  html << "</body></html>\n";
  std::ofstream(dir / "report.html") << html.str();
}

}  // namespace calibration
