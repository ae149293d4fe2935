#include "calibration/report.hpp"

#include "verification/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace calibration {

namespace {
const char* names[] = {"c", "phi", "T", "lambda"};
double shown(int k, double v) { return k == 1 ? v * 180.0 / M_PI : k == 3 ? v : v * 1e-6; }
const char* unit(int k) { return k == 1 ? "deg" : k == 3 ? "" : "MPa"; }
}  // namespace

std::vector<std::string> parameters_on_bounds(const StrengthCalibrationSettings& s, const Point& x) {
  std::vector<std::string> out;
  for (int k = 0; k < static_cast<int>(s.lower.size()); ++k) {
    const double w = s.upper[k] - s.lower[k];  // 0 for a fixed parameter: never reported
    std::ostringstream os;
    os << std::setprecision(4);
    if (x[k] - s.lower[k] < 0.01 * w) os << names[k] << " at its lower bound " << shown(k, s.lower[k]) << " " << unit(k);
    else if (s.upper[k] - x[k] < 0.01 * w) os << names[k] << " at its upper bound " << shown(k, s.upper[k]) << " " << unit(k);
    else continue;
    out.push_back(os.str());
  }
  return out;
}

void write_calibration_report(const std::filesystem::path& dir, const StrengthCalibrationSettings& s,
                              const History& history, const StrengthCalibrationOutcome& r, double wall_s, int jobs) {
  const Evaluation& best = r.best;
  double evaluations_wall_s = 0.0;
  for (const Evaluation& e : history.evaluations()) evaluations_wall_s += e.wall_s;
  verification::Plot envelope{"Failure envelope (Fig. 11): target and computed at the best point",
                              "confining pressure p (MPa)", "peak sigma_1 (MPa)", {}};
  verification::PlotSeries target{"target: " + s.target, {}, {}, true, false};
  // With replicates the envelope scored is the mean over the packings.
  const std::vector<EnvelopePoint> scored = mean_envelope(best);
  const std::string over = best.replicate_points.empty() ? std::string()
                                                         : " (mean of " + std::to_string(1 + best.replicate_points.size()) + " packings)";
  verification::PlotSeries computed{"computed, best point" + over, {}, {}, true, true};
  for (std::size_t i = 0; i < s.pressures.size(); ++i) {
    target.x.push_back(s.pressures[i] * 1e-6);
    target.y.push_back(s.measured_sigma_1[i] * 1e-6);
    computed.x.push_back(scored[i].confining_pressure * 1e-6);
    computed.y.push_back(scored[i].peak_sigma_1 * 1e-6);
  }
  envelope.series = {target, computed};
  verification::Plot path{"Optimiser path: Eq. 9 per evaluation", "evaluation", "Eq. 9", {}};
  verification::PlotSeries each{"each evaluation", {}, {}, true, false}, so_far{"best so far", {}, {}, false, false};
  double running = INFINITY;
  for (const Evaluation& e : history.evaluations()) {
    running = std::min(running, e.objective);
    each.x.push_back(e.index + 1);
    each.y.push_back(e.objective);
    so_far.x.push_back(e.index + 1);
    so_far.y.push_back(running);
  }
  path.series = {each, so_far};
  const std::string svg_envelope = verification::svg_chart(envelope), svg_path = verification::svg_chart(path);
  std::ofstream(dir / "envelope.svg") << svg_envelope;
  std::ofstream(dir / "optimiser_path.svg") << svg_path;

  std::ostringstream md;
  md << std::setprecision(4);
  md << "# Strength calibration: " << s.target << "\n\n"
     << "Eq. 9 over " << s.pressures.size() << " confinements; optimiser " << s.optimizer << " (start design "
     << s.start_design << ", batch " << s.batch << "), budget " << s.budget << " envelopes, tolerance " << s.tolerance
     << "; packing " << s.packing_fingerprint << ".\n\n"
     << "**Best (evaluation " << best.index + 1 << "): c " << shown(0, best.x[0]) << " MPa, phi " << shown(1, best.x[1])
     << " deg, T " << shown(2, best.x[2]) << " MPa";
  if (best.x.size() > 3) md << ", lambda " << shown(3, best.x[3]) << " (E_c following it, E held at the base's)";
  md << ", Eq. 9 = " << best.objective << "** ("
     << (r.converged ? "within" : "not within") << " the tolerance) after " << r.evaluations
     << " envelopes (the paper: 95 with SNOBFIT); the envelopes took " << evaluations_wall_s / 60.0
     << " min of wall time in all with " << jobs << " jobs (this invocation: " << wall_s / 60.0
     << " min, a resume counts only its own).\n\n";
  if (s.optimizer == "gp") {
    md << "Start: " << s.start;
    if (s.start == "controls") {
      md << " (" << r.controls_evaluations << " envelopes";
      if (std::isfinite(r.tensile_at_base))
        md << "; T " << r.T_start * 1e-6 << " MPa from the "
           << (s.tensile_test == dem::TestKind::brazilian ? "Brazilian" : "direct tension") << " test: "
           << r.tensile_at_base * 1e-6 << " MPa at the input's T " << s.base.contact.tensile_strength * 1e-6
           << " MPa against the target's " << s.target_tensile * 1e-6 << " MPa";
      md << ")";
    }
    if (s.start == "input") md << " (the input's c, phi, T" << (s.lower.size() > 3 ? ", lambda" : "") << " first, then the space-filling design)";
    md << ".";
    if (!r.noise_objectives.empty()) {
      md << " Packing scatter at the start's best point over " << r.noise_objectives.size()
         << " packings: Eq. 9 =";
      for (const double f : r.noise_objectives) md << " " << f;
      md << " (standard deviation " << r.noise_sd << "; the GP's noise is floored at it).";
    }
    md << "\n\n";
  }
  const std::vector<std::string> bounds = parameters_on_bounds(s, best.x);
  if (!bounds.empty()) {
    md << "The best point lies on the box:";
    for (const std::string& b : bounds) md << " " << b << ";";
    md << " the target may be out of reach within these bounds for this packing.\n\n";
  }
  md << "| p (MPa) | target sigma_1 (MPa) | computed" << over << " (MPa) | relative error | E (GPa) | nu | stop |\n|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < s.pressures.size(); ++i) {
    const EnvelopePoint& e = scored[i];  // E, nu and the stop: the calibration's packing
    md << "| " << s.pressures[i] * 1e-6 << " | " << s.measured_sigma_1[i] * 1e-6 << " | " << e.peak_sigma_1 * 1e-6
       << " | " << (e.peak_sigma_1 - s.measured_sigma_1[i]) / s.measured_sigma_1[i] << " | " << e.E * 1e-9 << " | "
       << e.nu << " | " << e.stop_reason << " |\n";
  }
  md << "\n![envelope](envelope.svg)\n\n![optimiser path](optimiser_path.svg)\n\n"
     << "Every evaluation: `history.jsonl` (SI units); the best: `result.json`.\n";
  std::ofstream(dir / "report.md") << md.str();
  std::ofstream html(dir / "report.html");
  html << "<!doctype html><html><head><meta charset=\"utf-8\"><title>Strength calibration: " << s.target
       << "</title></head><body><pre>" << md.str() << "</pre>" << svg_envelope << svg_path << "</body></html>\n";
}

}  // namespace calibration
