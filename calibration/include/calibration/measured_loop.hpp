// The measured-data loop (issue 13): fit the base model to a dataset, find the residual and its
// structure, trace it to an effect of the catalogue by the signature each effect produces when the
// model runs with it, add the best candidates with their parameter fitted, and keep one only if it
// earns its place. `verify --suite measured` runs it and writes the report.
//
// 1. Fit. The base model's two scales, each by the rule the model obeys exactly or nearly so:
//    E_c by the moduli's evidence (every stiffness is proportional to E_c at fixed K_s/K_n, Eqs.
//    7-8): the laboratory E when the dataset gives one (the unconfined test's gauges, ISRM average
//    over 40-60% of the peak) against the computed gauge E, and every curve's slope over its linear
//    segment against the computed curve's, each weighted by its variance
//    (calibration/modulus_evidence.hpp); the bond strengths c and T together by the mean ratio of
//    measured to computed peaks (a bond fails at a force, Eqs. 4-5: scaling both strengths scales
//    the peak). phi stays the input's, and K_s/K_n unless asked (fit_ks_kn): their misfit is part of
//    the residual. At most
//    two rescales, each by at most 2x and kept only if it lowers chi2 (the moduli and the peaks
//    scatter between realizations: the first step reads the mean of the four below).
//    Before the fit, the model's own scatter at the start: three more realizations under changes
//    of the bond strengths (x 1 +- 0.001, 1.002) that no measurement resolves; a 300-sphere
//    specimen is chaotic (a 0.6% change moved one peak by 10%), so this scatter, pooled over the
//    tests and counted for both specimens (calibration/model_scatter.hpp), is part of every
//    point's variance, and the fit moves a scale only when the mismatch exceeds it. When the fit
//    moved the scales, three more realizations at the fitted base measure the scatter there.
//    The laboratory E is one more term of chi2: ln(E_lab / gauge E) over the two specimens' scatter.
//    With fit_ks_kn, then K_s/K_n (Eqs. 7-8: it sets nu and, with E_c, E; the paper fixes it by nu
//    alone, Sec. 4.1): the add step's 1-D search on ln(K_s/K_n) over every test's chi2, the lab nu's
//    term among them, the scales re-fitted at each value by up to two steps of the rule above, and
//    the scatter measured again at the value chosen. (LdB, stop 40: the paper's 0.085 halves E from
//    p = 0 to 30 MPa where the rock keeps it, verification/results/stage2_study.md.)
// 2. Residual: calibration/curve_residual.hpp, per test and segment, against the stated
//    uncertainty and the model's scatter; significant when chi2 lies above its 95% point for that
//    many segments.
// 3. Trace: each candidate (calibration/effect_candidates.hpp) run at its probe value with the
//    base's two scales re-fitted (an effect that softens or weakens the specimen is partly
//    absorbed by E_c and the strengths in any fit of the base: its signature is what is left); its
//    signature is what it changes per segment, and it scores by the fraction of the residual's
//    structure it explains (calibration::project), 0 when it pushes the wrong way.
// 4. Add: the best `candidates_to_fit` fitted one at a time: a 1-D search on the fit tests that
//    brackets the least chi2 before it refines it and ends at the vertex of a least-squares
//    parabola through the best and its neighbours (parabola_minimum), the scales at each value
//    started from those of the values tried beside it and re-fitted by up to two steps of the rule of step 1 (the joint
//    fit of the effect with the base where they interact); judged by
//    the Bayesian information criterion over segments, chi2 + k ln n (the segment is the
//    observation: residuals along a curve are correlated), and by the held-out tests (every second
//    confinement, never used to choose the value), both against the base at its fairest (the
//    best of its realizations at the fitted base and of the base at the candidate's scales: a
//    search that keeps the best of its values keeps the best of as many realizations, and a
//    candidate must not win by the extra re-fit of the scales alone), all with the base's scatter.
//    Every comparison of chi2 between runs (the rescales, the searches, the judgement) reads every
//    term any compared run has, one a run lacks counted as the worst reading of it among the
//    others (comparable_chi_square): a run whose gauge read no modulus, or whose curve stops short
//    of a segment, would otherwise win by observing less.
//    The value's sd is chi2's curvature along the search widened by chi2's own scatter between
//    realizations (fitted_value_sd), or half the span of the values tried that chi2 does not tell
//    from it (profile_interval) where chi2 is flatter than its curvature says (searched_value_sd). A candidate is attributed only when it lowers the BIC, does not worsen the held-out tests, and
//    leaves a residual its own noise explains (chi2 with the scatter of four realizations at its
//    value below the 95% point: an effect can change the model's chaos); otherwise the loop says
//    "unexplained" and shows the best partial candidate.
// Every model run is a job of (parameters, packing, pressures) recorded in the history as it
// finishes: a resumed loop replays the same decisions and runs only what is missing.
#pragma once

#include "calibration/curve_residual.hpp"
#include "calibration/dataset.hpp"
#include "calibration/envelope.hpp"
#include "calibration/history.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace calibration {

// How the loop makes another realization of one parameter set, the model's own scatter (step 1).
// strength_scaling: the bond strengths x 1.001, 0.999, 1.002. A uniform scaling of every bond's
//   strength replays the specimen's early failures, the same bonds in the same order at 1.001 x
//   the strain (measured at stop 30, unconfined test of the 300-sphere specimen: the first 100
//   failures 98-99% the same bonds, rank correlation 0.997-1.000; the gauge window, 40-60% of the
//   peak, holds its failures 18-63), so its realizations differ in where the window falls, not in
//   what breaks in it: a lower bound on the scatter of two specimens.
// bond_order: each bond's strengths times its own log-normal factor of unit mean and CV 0.01
//   (effect bond_strength, seeds 1, 2, 3; where that effect is on, its own draw with three other
//   seeds). The mean strength moves by 0.01 / sqrt(bonds), ~0.03%, yet the early failures are
//   reordered (the first 100: 62-91% the same bonds, rank correlation 0.64-0.91), as between two
//   specimens of one rock; the spread it gives still grows with the CV (stop 29), so it too is a
//   lower bound, a larger one.
enum class Realizations { strength_scaling, bond_order };
inline constexpr double bond_order_cv = 0.01;
Realizations parse_realizations(const std::string& name);  // "strength-scaling" | "bond-order"; InputError otherwise
std::string realizations_name(Realizations r);

// The three realizations of p beside p itself, with their labels, as the loop runs them.
std::vector<std::pair<std::string, dem::Parameters>> realization_parameters(const dem::Parameters& p, Realizations kind);

struct LoopSettings {
  dem::Parameters base;              // the start: the input's parameters
  Realizations realizations = Realizations::strength_scaling;  // the model's own scatter (above)
  int jobs = 1;                      // tests at once
  int candidates_to_fit = 2;         // the best-ranked candidates the add step fits
  int fit_evaluations = 5;           // values of a candidate's parameter tried (each 1-2 envelopes)
  // Stop fitting candidates at the first that is accepted and leaves a residual within the noise
  // (in rank order: the simplest sufficient explanation; --quick), instead of fitting all
  // candidates_to_fit and keeping the lowest BIC.
  bool stop_at_first_sufficient = false;
  // Fit K_s/K_n too (verify --fit-ks-kn): after the two scales, a search on ln(K_s/K_n) over
  // stiffness_ratio_range with the scales re-fitted at each value (fit_stiffness_ratio below).
  bool fit_ks_kn = false;
  nlohmann::json extra;              // what else the runs depend on (overrides, quick)
  nlohmann::json as_json(const Dataset& d, const std::string& packing) const;
};

// The input of the loop's (and make-dataset's) tests: the input's keys (`overrides`) on top of
// the tests to 3% axial strain (to the peak at every confinement, as calibrate runs them) and, with
// `quick`, the 300-sphere specimen (calibration/parameter_set.hpp).
std::vector<std::string> loop_overrides(bool quick, const std::vector<std::string>& overrides);
// The loop's settings for `verify --suite measured [--quick] [--input YAML]`: the base starts from
// the input file's parameters (e.g. the calibrated examples/ldb_calibrated.yaml, with its
// interaction range; "": the paper's), then the overrides; --quick tries 4 values per candidate
// and stops at the first sufficient one.
LoopSettings loop_settings(bool quick, const std::vector<std::string>& overrides, int jobs,
                           const std::string& input_file = "");

// One model run: an envelope at the dataset's confinements and what it scores against the data.
struct LoopRun {
  std::string stage;                 // fit | trace | add
  std::string label;                 // what was run
  std::vector<EnvelopePoint> points;
  std::vector<CurveResidual> residual;  // per scored test, in the dataset's order
  ChiSquare all, fit, held_out;     // the laboratory E's and nu's terms in all and fit (when scored)
  // ln(laboratory E / the unconfined test's gauge E) over its sd (NaN: no laboratory E, or before the
  // model's scatter is known): one more term of chi2 (calibration/modulus_evidence.hpp).
  double lab_modulus_z = NAN;
  // (laboratory nu - the unconfined test's gauge nu) over its sd: another term of chi2, the same way.
  double lab_poisson_z = NAN;
  // Every term of chi2 in one order for all of a loop's runs (per scored test its four segments,
  // then its three lateral ones; then the laboratory E's and nu's), NaN where this run has none (a
  // segment with no point compared, a gauge that read no modulus), and which are a held-out
  // test's: what runs are compared over (comparable_chi_square). all, fit and held_out are their sums.
  std::vector<double> terms;
  std::vector<bool> term_held_out;
  double wall_s = 0.0;
  bool reused = false;               // read back from the history
};

// Which of a run's chi2 terms a sum reads: every test's, the fit tests', the held-out tests' (the
// laboratory terms are the unconfined test's, never held out: in all and fit).
enum class Chi2Tests { all, fit, held_out };
// The sum of a run's own terms of `tests`, and how many.
ChiSquare chi_square_of(const LoopRun& r, Chi2Tests tests);
// Each run's chi2 over the terms of `tests` that any of `runs` has, a term a run lacks counted as
// the worst (largest) reading of it among the runs that have it. A sum of fewer terms reads
// lower, so a run that makes fewer of the observations must not win by it: a run whose gauge read
// no modulus has no laboratory terms (blind case 16, stop 41: K_s/K_n 0.601 with the strengths
// x0.294 read 240.2 over 12 segments where its neighbours read 14), and one whose curve stops
// short of a segment has no term there. Dropping such a term from every run instead would throw
// away what the others observe, and the laboratory nu is what tells K_s/K_n apart (stop 42: on
// case 16 the search then chose 0.226 +- 0.042 for the planted 0.3; with the worst reading, 0.310
// +- 0.064). A term no run has is not counted. Where the runs have the same terms, each run's
// own sum to the last bit. Throws when the runs' term orders differ.
std::vector<ChiSquare> comparable_chi_square(const std::vector<const LoopRun*>& runs, Chi2Tests tests);
// Whether `a` has the lower chi2 of the two by comparable_chi_square: a term one lacks counts as
// the other's, so the two are compared over the terms both have.
bool lower_chi_square(const LoopRun& a, const LoopRun& b, Chi2Tests tests);

// The unconfined test's gauge nu (ISRM average over 40-60% of the peak: d lateral / d axial, above
// 0.5 where the specimen dilates there), when the run's lowest test is unconfined and its gauges
// read a modulus: what the laboratory nu's term of chi2 and the report read.
std::optional<double> unconfined_gauge_nu(const LoopRun& r);

// The values of u a search cannot tell from the chosen one: the span of every value tried whose
// chi2 lies at or below `threshold` (with u_chosen, itself tried), each end carried by linear
// interpolation to where chi2 crosses the threshold on the way to the next value tried beyond it;
// an end with no value beyond it that rises above the threshold is open (lo_open, hi_open: the
// last value tried there, the search's range's bound or not). The loop reads it with threshold =
// the chosen value's chi2 + 1 + s (Delta chi2's unit widened by chi2's scatter, as fitted_value_sd
// reads the curvature), and states half its width when that exceeds fitted_value_sd: chi2 can be
// flat over much more than the curvature at the least says. (Blind end friction 0.5, stop 30:
// chi2 9.3 at 0.30, 15.2 at the chosen 0.316, 15.9 at 0.42, 16.8 at the bound 0.6, s 1.4: the
// curvature through the lucky 9.3 and the effect off (74.5) read 0.036, and 0.5 stood 5 sd off.)
// Throws when u_chosen was not tried. (profile_interval is declared with curvature_sd below.)
struct ProfileInterval {
  double lo = NAN, hi = NAN;
  bool lo_open = false, hi_open = false;
  double half_width() const { return 0.5 * (hi - lo); }
};

// The range of the base fit's K_s/K_n search, a bound of the contact law, not of a rock: above 1 a
// contact would be stiffer in shear than in compression (elastic spheres in Mindlin's solution have
// 2(1 - nu)/(2 - nu), 0.8-0.9 for minerals); below 0.02 a contact carries practically no shear, and
// Eq. 8 (the paper's fit of nu) flattens at 0.34-0.37.
inline constexpr double stiffness_ratio_lo = 0.02, stiffness_ratio_hi = 1.0;

// The base fit's K_s/K_n (LoopSettings::fit_ks_kn): the values tried with their chi2 (every test,
// as the scales are fitted), the one chosen, its sd and the values chi2 does not tell from it (as a
// candidate's: searched_value_sd with chi2's scatter between the start's realizations), and the
// scales re-fitted there relative to those before the search.
struct StiffnessRatioFit {
  bool searched = false;
  double start = NAN, value = NAN, sigma = NAN;
  ProfileInterval interval;
  double chi2_start = NAN, chi2_value = NAN, chi2_scatter_sd = NAN;
  double E_scale = 1.0, strength_scale = 1.0;
  std::vector<std::pair<double, double>> path;  // (K_s/K_n, chi2 over every test), by K_s/K_n
  int path_segments = 0;  // the terms path's chi2 (and chi2_value) sum: any value tried has (comparable_chi_square)
  // Whether value is parabola_minimum's vertex (run there, or the value tried within half the
  // search's least step of it) rather than the least chi2 tried: its run is one realization, so
  // its chi2 can stand above the least (blind case 1, stop 42: 25.7 at the vertex 0.060 against
  // 8.9 at the start's 0.085, whose realizations read 8.9-18.3).
  bool at_vertex = false;
};

struct CandidateScore {
  std::string effect, parameter;
  double probe = 0.0;
  Projection projection;
  double chi2_at_probe = 0.0;
};

struct CandidateFit {
  std::string effect, parameter;
  double value = 0.0;
  // 1-sd of the value (NaN: not bounded): searched_value_sd of the search with the model's scatter
  // of chi2 at the value (its own realizations when accepted, else the base's).
  double sigma = NAN;
  double sigma_curvature = NAN;      // the part of the data's noise alone (Delta chi2 = 1)
  double chi2_scatter_sd = NAN;      // the sd of chi2 on the fit tests between realizations
  // The values the search does not tell from the chosen one (profile_interval, in the parameter's
  // units), at chi2 = chi2_reference + 1 + chi2_scatter_sd: the chosen run's chi2, or the mean
  // over its realizations once they are run. sigma is at least half its width.
  ProfileInterval interval;
  double chi2_reference = NAN;
  double strength_scale = 1.0;       // of c and T at the value, relative to the base fit
  double E_scale = 1.0;              // of E_c at the value, relative to the base fit
  LoopRun run;                       // at the fitted value
  // The base without the effect at its fairest: the lowest chi2 of the base's realizations at the
  // fitted base and of the base at this fit's scales (what the candidate's extra re-fit of the
  // scales gives the base alone). The candidate is compared with it, not with the base run:
  // choosing the best of a search's values picks the best of as many realizations.
  double null_chi2 = 0.0, null_held_out_chi2 = 0.0;
  double bic = 0.0, delta_bic = 0.0; // chi2 + ln n against the null's chi2 (negative: better)
  bool held_out_better = false;
  bool within_noise = false;         // chi2 below its 95% point (with its own scatter when accepted)
  // An accepted candidate's chi2 with its own scatter (four realizations at its value, the
  // selected run first): the residual it leaves is noise when their mean is below the 95% point
  // (within_own_noise).
  std::vector<double> own_scatter_chi2;
  bool accepted = false;
  std::vector<std::pair<double, double>> path;  // (value, chi2 on the fit tests)
  std::vector<std::pair<double, double>> search;  // the same in the search's coordinate u
  int path_segments = 0;  // the terms path's chi2 sum: any value tried has (comparable_chi_square)
};

// The start's realizations scored in one strain reading, with that reading's own scatter (chi2 of
// every test, the laboratory terms included; one value a realization).
struct StrainReadingCheck {
  std::string reading;  // platen | gauge
  std::vector<double> chi2;
  int segments = 0;
};

struct LoopOutcome {
  std::string dataset;
  double uncertainty_stress = 0.0, uncertainty_strain = 0.0;  // as used (stated or assumed)
  // One sd of a lateral strain reading: the dataset's uncertainty.lateral_strain, else its axial
  // strain's, else 1% of the lateral full scale; 0 when no test has a lateral strain.
  double uncertainty_lateral_strain = 0.0;
  bool uncertainty_stated = true;
  std::string strain_measure;        // platen | gauge
  // For a dataset whose strain_measure is unknown (read as platen): the start scored in both
  // readings, platen first; empty otherwise.
  std::vector<StrainReadingCheck> strain_reading_check;
  Realizations realizations = Realizations::strength_scaling;  // how its scatter was measured
  double E_target = 0.0;             // Pa, the laboratory E (else the lowest curve's, shown only)
  std::string E_target_source;
  dem::Parameters fitted;            // the base after step 1
  StiffnessRatioFit stiffness_ratio; // step 1's K_s/K_n search (searched: false unless asked)
  // The model's own scatter at the fitted base (four realizations there, pooled over tests:
  // calibration/model_scatter.hpp): one realization's sd relative to the deviator per segment
  // (toe, linear, pre_peak, peak), the sd of each test's peak (Pa) and of E (relative). Twice its
  // variance enters every point's (the measured specimen and the computed one).
  std::vector<double> scatter_relative_sd;
  std::vector<double> scatter_peak_sd;
  double scatter_E_relative = NAN;        // of the unconfined gauge E (ln E's sd; NaN without a laboratory E)
  double scatter_curve_E_relative = NAN;  // of a curve's slope, pooled over the tests
  double scatter_nu_sd = NAN;             // of the unconfined gauge nu (NaN without a laboratory nu)
  std::vector<double> base_realization_chi2;  // of the realizations at the fitted base
  LoopRun base;
  double chi2_95 = 0.0;              // for the base's segments
  bool significant = false;
  std::vector<CandidateScore> ranking;  // best first
  std::vector<CandidateFit> fits;
  std::string verdict;               // nothing_added | explained | unexplained
  std::string effect;                // the attributed effect ("" unless explained)
  double value = NAN, sigma = NAN;
  std::vector<std::size_t> held_out; // indices of the held-out tests
  int runs = 0, reused = 0;
  double wall_s = 0.0;      // of this loop's read, the runs made and those read back
  double run_wall_s = 0.0;  // every run's own wall time as its history records it: what the loop cost
};

// The add step's next value of a candidate's parameter, from the values tried (u, chi2 on the fit
// tests; u the search coordinate: the parameter, or its log), in [ulo, uhi], in order of preference
// (the caller tries the first not within min_step / 2 of one tried). While the least chi2 lies at an
// end of the values tried, a step outward by the larger of its distance to the next, min_step and
// half the span tried (the bracket grows geometrically: a parabola through noisy points on one side
// of a minimum extrapolates their noise); once bracketed, the vertex of the parabola through the
// best and its two neighbours when it lies between them, then the middles of the wider and of the
// narrower interval beside the best (at a bound of the range: the middle towards its neighbour).
// A side of the best counts as closed only by a value whose chi2 stands `wall` above the least (or
// by the range's bound): chi2 is itself noisy (sd s between realizations at one value), and a
// neighbour within a few s of the least is no wall, so the search steps outward beyond the last
// value on that side (both open: towards the lower neighbour). The loop passes 2 s. (Blind
// compliance 0.5 with test.stop_strain_span 2e-4, stop 27: with wall 0 the search tried 0.38
// (chi2 79.5), 0.23 and 0.26 around the probe 0.3 (61.9, its own realizations 62-128) and never
// went past 0.38.) wall 0: any neighbour closes its side.
std::vector<double> next_search_values(const std::vector<std::pair<double, double>>& tried, double ulo, double uhi,
                                       double min_step, double wall = 0.0);

// The 1-sd of the value a search chose (the least chi2 of `tried`, (u, chi2) as above), in u: the
// curvature C of chi2 there, through the best and its neighbours on either side, read by Delta
// chi2 = 1 (sqrt(2 / C): the data's noise), widened by the scatter of chi2 itself (sd s between
// realizations of the model at one value: a 300-sphere specimen is chaotic). Every value the
// search tries is another realization, so the least chi2 picks at random among the values whose
// expected chi2 lies within about s of the minimum, |u - u*| < sqrt(2 s / C); the two add in
// variance: sqrt(2 (1 + s) / C). (On a noisy parabola searched by next_search_values, five
// values, it covers the chosen value's error at one sd 69% of the time at s = 4, where the
// curvature alone covers it 42% (tested); over Delta chi2 = 1 widths of 0.3-1x the search's
// least step and s up to 9, 58-96% against 22-66%.)
// NaN when the best has no neighbour on one side or the curvature is not positive.
double curvature_sd(const std::vector<std::pair<double, double>>& tried);
double fitted_value_sd(const std::vector<std::pair<double, double>>& tried, double chi2_scatter_sd);
ProfileInterval profile_interval(const std::vector<std::pair<double, double>>& tried, double u_chosen, double threshold);
// The sd the loop states for the value u_chosen of a search (tried as above): fitted_value_sd with
// chi2's scatter s, or half of searched_value_interval when that is wider: the profile_interval at
// reference + 1 + s, reference the chi2 expected at the value; NaN (not bounded) where
// fitted_value_sd is.
ProfileInterval searched_value_interval(const std::vector<std::pair<double, double>>& tried, double u_chosen, double reference,
                                        double chi2_scatter_sd);
double searched_value_sd(const std::vector<std::pair<double, double>>& tried, double u_chosen, double reference, double chi2_scatter_sd);

// Where a search's values put the least chi2 when chi2 scatters between realizations (sd s at one
// value): the vertex of the least-squares parabola through the best of `tried` ((u, chi2) as
// above), its two neighbours and the nearer of the next value below and above, when the best has
// a neighbour on either side, the curvature is positive and the vertex lies between the outermost
// of the four. The least chi2 is the least of as many realizations, so a lucky value wins as often
// as the best one: blind microcracks 0.3, stop 28, kept the probe 0.2 (chi2 13.2; its own
// realizations 20.8-28.8) and never tried 0.3. Four points average what three interpolate. On a
// noisy parabola searched as the loop searches it errs less than the least chi2 for s >= 2 (4-14%
// less at s = 4 and 9), also where chi2 grows linearly past a knee; at s = 0 up to 11% more
// there; fitted_value_sd, read at the least of the values with the vertex's run among them, covers
// the vertex's error at one sd 54-92% of the time (tested). The loop uses it when its chi2 scatter
// is at least 1, Delta chi2's unit.
std::optional<double> parabola_minimum(const std::vector<std::pair<double, double>>& tried);

// The add step's judgement of a fitted candidate `f` (its run at the fitted value; one parameter
// more than the base) against `null`, the base's runs it must beat (its realizations at the fitted
// base, the base at the candidate's scales): fills null_chi2 and null_held_out_chi2 (the lowest of
// the null runs'), bic = chi2 + ln(segments), delta_bic against the null's chi2, held_out_better
// (always, without held-out tests), within_noise (chi2 at most its 95% point) and accepted
// (delta_bic < 0 and held_out_better). The candidate and the null runs are compared by
// comparable_chi_square, and segments is the number of terms it counts; within_noise reads the
// candidate's own terms.
void judge_candidate(CandidateFit& f, const std::vector<LoopRun>& null, bool has_held_out);

// Whether the residual an accepted candidate leaves is noise: the chi2 expected at its value, the
// mean of its realizations' chi2 with their own scatter (`own_scatter_chi2`, the selected run
// first), at most one realization's 95% point for `segments`. Not the selected run's alone: the
// search kept it as the least of as many chaotic realizations as it tried values, so its chi2 is
// biased low (stop 32: end friction on the LdB quick curves read 29.9 there and 48.7, 53.0, 34.4
// on its three fresh realizations, against 38.9). The realizations share the measured curve's
// noise, so their mean does not average it away: the threshold stays one realization's.
bool within_own_noise(const std::vector<double>& own_scatter_chi2, int segments);
// The mean within_own_noise compares (throws on no realization); the report prints it.
double own_scatter_mean(const std::vector<double>& own_scatter_chi2);

// Whether an accepted candidate names a value: its sd is bounded by the search. A least chi2 on
// its range's bound (the LdB curves with realizations that reorder the early failures: end
// friction at 0.6, the top of steel on rock, with E_c x 1.99, stop 30) says the data ask for more
// of the effect than its range holds, or for something else, not what its value is; such a
// candidate is shown as the best partial one and the verdict stays "unexplained".
bool names_a_value(const CandidateFit& f);

// Runs (or resumes, from `history`) the loop; `say` gets a line per model run with its stage and
// an ETA. Throws dem::InputError when the dataset has no curve to compare.
LoopOutcome run_measured_loop(const Dataset& data, const dem::Particles& packing, const LoopSettings& s, History& history,
                              const std::function<void(const std::string&)>& say = {});

nlohmann::json to_json(const LoopOutcome& o);
// DIR/report.json, report.md and report.html (curves before and after over the data, residuals,
// the ranking, the fits).
void write_loop_report(const std::string& dir, const Dataset& data, const LoopOutcome& o);

}  // namespace calibration
