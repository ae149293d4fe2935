// calibrate: the micro parameters that make the model reproduce a measured rock (Section 4).
//   calibrate --target DATASET --out DIR [--stage elastic|strength|all] [--budget N] [--batch Q] [--jobs J]
//             [--optimizer gp|direct-l|crs2] [--start controls|input|lhs] [--noise-packings R] [--resume]
//             [--quick] [--input YAML] [--set key=value]... [--packing FILE]
// Deformability (Section 4.1, --stage elastic or all): E_c and K_s/K_n for the target's E and nu
// (its laboratory: map, or --E-GPa/--nu) by the Liao sweep and fit (calibration/deformability.hpp),
// written to DIR/elastic.json; with all, the strength stage runs with them.
// Strength (Section 4.2): c, phi and T minimising Eq. 9 over the target's envelope (its tests with
// use: envelope), the other parameters from the input (--input, e.g. examples/ldb_calibrated.yaml,
// then --set; defaults: the paper's). Every evaluation is
// appended to DIR/history.jsonl as it finishes; --resume continues a killed calibration without
// running a finished evaluation again. DIR/result.json holds the best point. Under
// `mpirun -n K calibrate ...` an envelope's tests are spread over the K ranks (each with --jobs
// threads); every rank replays the same optimiser on the same results, rank 0 writes the files, and
// the history is the same whatever K.
#include "calibration/dataset.hpp"
#include "calibration/deformability.hpp"
#include "calibration/history.hpp"
#include "calibration/job_pool.hpp"
#include "calibration/parameter_set.hpp"
#include "calibration/report.hpp"
#include "calibration/strength_calibration.hpp"
#include "dem/input.hpp"
#include "dem/packing.hpp"
#include "dem/run_summary.hpp"

#include <CLI/CLI.hpp>
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

namespace fs = std::filesystem;
using calibration::Evaluation;

namespace {

std::vector<double> pair_of(const std::vector<double>& v, const std::string& what) {
  if (v.size() != 2 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !(v[1] >= v[0]))
    throw dem::InputError("calibrate: " + what + " needs two numbers lo,hi with lo <= hi (lo = hi fixes the parameter)");
  return v;
}

// A value not measured (NaN) is null in the JSON files.
nlohmann::json or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

std::string describe(const calibration::Point& x) {
  std::ostringstream os;
  os << std::setprecision(4) << "c " << x[0] * 1e-6 << " MPa, phi " << x[1] * 180.0 / M_PI << " deg, T " << x[2] * 1e-6
     << " MPa";
  if (x.size() > 3) os << ", lambda " << x[3];
  return os.str();
}

// Every rank's results to every rank: each sends the entries it owns (calibration::JobRanks::owns).
void exchange_results(std::vector<nlohmann::json>& results, const std::string& error, int rank, int size) {
  nlohmann::json mine = {{"error", error}, {"results", nlohmann::json::array()}};
  for (std::size_t i = static_cast<std::size_t>(rank); i < results.size(); i += static_cast<std::size_t>(size))
    mine["results"].push_back({{"index", i}, {"result", results[i]}});
  const std::string text = mine.dump();
  int length = static_cast<int>(text.size());
  std::vector<int> lengths(size), offsets(size, 0);
  MPI_Allgather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (int r = 1; r < size; ++r) offsets[r] = offsets[r - 1] + lengths[r - 1];
  std::string all(static_cast<std::size_t>(offsets[size - 1] + lengths[size - 1]), ' ');
  MPI_Allgatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, MPI_COMM_WORLD);
  for (int r = 0; r < size; ++r) {
    const nlohmann::json theirs = nlohmann::json::parse(all.substr(offsets[r], lengths[r]));
    const std::string why = theirs.at("error").get<std::string>();
    if (!why.empty()) throw std::runtime_error(r == rank ? why : "rank " + std::to_string(r) + ": " + why);
    if (r == rank) continue;
    for (const auto& e : theirs.at("results")) results[e.at("index").get<std::size_t>()] = e.at("result");
  }
}

struct MpiSession {
  MpiSession(int& argc, char**& argv) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  ~MpiSession() { MPI_Finalize(); }
  int rank = 0, size = 1;
};

int run(int argc, char** argv, const MpiSession& mpi);

}  // namespace

int main(int argc, char** argv) {
  MpiSession mpi(argc, argv);
  return run(argc, argv, mpi);
}

namespace {
int run(int argc, char** argv, const MpiSession& mpi) {
  const bool root = mpi.rank == 0;
  static std::ostringstream quiet;
  std::ostream& say = root ? std::cerr : quiet;  // only rank 0 speaks
  CLI::App app{"calibrate: micro strength parameters (c, phi, T) of the bonded-sphere model from a measured "
               "failure envelope (Wang & Tonon 2009, Section 4.2, Eq. 9)"};
  std::string target, out = "calibration-out", stage = "strength", packing_file, optimizer = "gp", input_file;
  std::vector<std::string> overrides;
  int budget = 40, batch = 2, jobs = 0, design = 8;
  bool resume = false, quick = false;
  double tolerance = 0.05;
  std::vector<double> c_range{20, 1000}, phi_range{0, 80}, t_range{5, 100};
  app.add_option("--target", target, "dataset directory or its dataset.yaml (data/<name>)");
  app.add_option("--out,-o", out, "output directory (history.jsonl, result.json, packing.csv)")->capture_default_str();
  app.add_option("--stage", stage, "elastic (E_c, K_s/K_n from E, nu), strength (c, phi, T from the envelope) or all (both, in order)")
      ->check(CLI::IsMember({"strength", "elastic", "all"}))->capture_default_str();
  std::string start = "controls";
  int noise_packings = 3;
  double E_GPa = NAN, nu_target = NAN;
  app.add_option("--start", start, "controls (T from the tensile test, c and phi by Newton steps on the envelope's "
                                   "intercept and slope), input (the input's c, phi, T [, lambda] as the first envelope, "
                                   "then space-filling) or lhs (space-filling only)")
      ->check(CLI::IsMember({"controls", "input", "lhs"}))->capture_default_str();
  int replicates = 1;
  app.add_option("--replicates", replicates, "packings every evaluation runs the envelope on: Eq. 9 of their mean peaks "
                                             "(the packing noise / sqrt(R); R > 1 sets --noise-packings 1)")
      ->check(CLI::Range(1, 20))->capture_default_str();
  app.add_option("--noise-packings", noise_packings, "packings the objective's scatter is measured over at the start's "
                                                     "best point (1: not measured)")
      ->check(CLI::Range(1, 20))->capture_default_str();
  app.add_option("--E-GPa", E_GPa, "target Young's modulus of the elastic stage (default: the dataset's laboratory.E_GPa)");
  app.add_option("--nu", nu_target, "target Poisson's ratio of the elastic stage (default: the dataset's laboratory.nu)");
  std::vector<double> lambda_range;
  app.add_option("--lambda-range", lambda_range,
                 "elastic stage: where K_s/K_n cannot reach the target nu, calibrate the interaction range lambda "
                 "within lo,hi (K_s/K_n held at contact.ks_kn; default: not calibrated)")
      ->delimiter(',')->expected(2);
  std::vector<double> strength_lambda;
  app.add_option("--strength-lambda", strength_lambda,
                 "strength stage: the interaction range lambda as a fourth parameter within lo,hi (the lever of the "
                 "envelope's slope), E_c following it so that the elastic probe's E stays the base's (default: fixed)")
      ->delimiter(',')->expected(2);
  app.add_option("--budget", budget, "envelopes at most")->check(CLI::Range(1, 100000))->capture_default_str();
  app.add_option("--start-design", design, "space-filling envelopes before the first proposal")->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--optimizer", optimizer, "gp (batch Bayesian, on Eigen) or the NLopt baselines direct-l, crs2")
      ->check(CLI::IsMember({"gp", "direct-l", "crs2"}))->capture_default_str();
  app.add_option("--batch", batch, "points proposed at once")->check(CLI::Range(1, 64))->capture_default_str();
  app.add_option("--jobs", jobs, "tests at once (default: the number of cores)")->check(CLI::Range(1, 1024));
  app.add_option("--tolerance", tolerance, "Eq. 9 value that ends the search (the paper: 0.05)")->check(CLI::Range(0.0, 10.0))->capture_default_str();
  app.add_option("--c-MPa", c_range, "bounds of the cohesion c: lo,hi (lo = hi fixes it)")->delimiter(',')->expected(2);
  app.add_option("--phi-deg", phi_range, "bounds of the friction angle phi: lo,hi (0,0: the paper's phi = 0 variant)")->delimiter(',')->expected(2);
  app.add_option("--T-MPa", t_range, "bounds of the tensile strength T: lo,hi (lo = hi fixes it)")->delimiter(',')->expected(2);
  app.add_option("--input", input_file, "a rockdem input (YAML) whose parameters the calibration starts from; --set "
                                        "overrides it (default: the paper's parameters)")
      ->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "an input key for every test: section.key=value (repeatable)");
  app.add_option("--packing", packing_file, "the packing CSV to calibrate on (default: made from the input)")->check(CLI::ExistingFile);
  std::string make_target;
  std::vector<double> target_pressures{0, 4, 10, 15, 20, 30};
  app.add_option("--make-target", make_target,
                 "instead of calibrating, write a dataset into DIR: the envelope the model computes with the input's "
                 "parameters (--set) at --pressures-MPa, a target with known answers");
  app.add_option("--pressures-MPa", target_pressures, "confinements of --make-target")->delimiter(',');
  app.add_flag("--resume", resume, "continue the calibration in --out from its history.jsonl");
  app.add_flag("--quick", quick, "the 300-sphere specimen of the tests (minutes, not hours)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (target.empty() == make_target.empty())
      throw dem::InputError("calibrate: give --target DATASET (calibrate) or --make-target DIR (write a dataset)");
    pair_of(c_range, "--c-MPa");
    pair_of(phi_range, "--phi-deg");
    pair_of(t_range, "--T-MPa");
    if (!strength_lambda.empty()) {
      pair_of(strength_lambda, "--strength-lambda");
      if (!(strength_lambda[0] >= 1.0 && strength_lambda[1] <= 2.0))
        throw dem::InputError("calibrate: --strength-lambda lo,hi needs 1 <= lo <= hi <= 2 (the interaction range's range)");
    }
    calibration::InteractionRangeLever lever;
    if (!lambda_range.empty()) {
      if (!(lambda_range[0] >= 1.0 && lambda_range[0] < lambda_range[1] && lambda_range[1] <= 2.0))
        throw dem::InputError("calibrate: --lambda-range lo,hi needs 1 <= lo < hi <= 2 (the interaction range's range)");
      lever = {true, lambda_range[0], lambda_range[1]};
    }
    if (c_range[0] <= 0.0 || phi_range[0] < 0.0 || phi_range[1] >= 90.0 || t_range[0] <= 0.0)
      throw dem::InputError("calibrate: bounds must keep c > 0, 0 <= phi < 90 deg, T > 0");
    // Everything that can be refused is checked before a file is written.
    const calibration::Dataset data = target.empty() ? calibration::Dataset{} : calibration::read_dataset(target);
    const bool elastic_stage = stage != "strength", strength_stage = stage != "elastic";
    if (std::isnan(E_GPa)) E_GPa = data.laboratory.E * 1e-9;
    if (std::isnan(nu_target)) nu_target = data.laboratory.nu;
    if (!target.empty() && elastic_stage && (!(E_GPa > 0.0) || !(nu_target > -1.0 && nu_target < 0.5)))
      throw dem::InputError("calibrate: --stage " + stage + " needs the target's E (> 0 GPa) and nu (in (-1, 0.5)): give "
                            "them in the dataset's laboratory: {E_GPa, nu} or as --E-GPa and --nu");
    if (!target.empty()) calibration::check_budget(budget, design, optimizer);
    if (replicates > 1 && app.count("--noise-packings") == 0) noise_packings = 1;  // the replicates are the scatter
    calibration::check_replicates(replicates, noise_packings);
    // An envelope point is a peak: the tests run to 3% axial strain unless the input says otherwise
    // (the default 1% stopped the quick specimen's tests at p >= 20 MPa before their peak).
    // (test.stop_stress_fraction stays at its 0.7: 0.9 would end the tests 12-16% sooner, but on the
    // quick specimen the p = 15 MPa test at the paper's point drops 10% below a first peak of 209
    // MPa and then rises to 245.)
    auto given = [&](const std::string& key) {
      return std::any_of(overrides.begin(), overrides.end(), [&](const std::string& o) { return o.rfind(key + "=", 0) == 0; });
    };
    const bool input_sets_max_strain =
        !input_file.empty() && dem::read_parameters(input_file).test.max_strain != dem::Parameters{}.test.max_strain;
    if (!given("test.max_strain") && !input_sets_max_strain) overrides.insert(overrides.begin(), "test.max_strain=0.03");
    if (quick) {
      const std::vector<std::string> q = calibration::quick_specimen_overrides();
      overrides.insert(overrides.begin(), q.begin(), q.end());
    }
    dem::Parameters base = dem::read_parameters(input_file, overrides);
    const fs::path dir(out);
    fs::create_directories(dir);
    dem::Particles packing;
    const fs::path saved = dir / "packing.csv";
    // A saved packing through make_specimen, which also gives the spheres their masses.
    auto from_file = [&](const std::string& file) {
      dem::Parameters q = base;
      q.specimen.file = file;
      return dem::make_specimen(q);
    };
    if (!packing_file.empty()) {
      packing = from_file(packing_file);
    } else if (resume && fs::exists(saved)) {
      packing = from_file(saved.string());
    } else {
      packing = dem::make_specimen(base, nullptr, [&](const std::string& m) { say << m << "\n"; });
    }
    if (root && (!fs::exists(saved) || !packing_file.empty())) dem::save_packing(saved.string(), packing, base.specimen);
    calibration::JobRanks ranks{mpi.rank, mpi.size,
                                [&](std::vector<nlohmann::json>& results, const std::string& error) {
                                  exchange_results(results, error, mpi.rank, mpi.size);
                                }};
    jobs = calibration::jobs_or_cores(jobs);
    if (!make_target.empty()) {
      std::vector<double> pressures;
      for (double p : target_pressures) {
        if (!(p >= 0.0)) throw dem::InputError("calibrate: --pressures-MPa must be >= 0");
        pressures.push_back(p * 1e6);
      }
      const auto points = calibration::computed_envelope(base, packing, pressures, jobs, {}, ranks);
      // What a laboratory would report beside the curves, measured on the model: the elastic
      // stage's E and nu, and the direct tensile strength the controls start uses.
      calibration::LaboratoryValues lab;
      const calibration::ElasticPoint elastic =
          calibration::elastic_sweep(packing, base, {{base.contact.E_c, base.contact.ks_kn}}, jobs, ranks).front();
      lab.E = elastic.E;
      lab.nu = elastic.nu;
      lab.direct_tension = calibration::tensile_strength(base, packing, dem::TestKind::tension);
      calibration::Dataset target;
      target.name = "synthetic_" + fs::path(make_target).filename().string();
      target.rock = "model";
      target.laboratory = lab;
      target.strain_measure = calibration::StrainMeasure::platen;
      for (const calibration::EnvelopePoint& e : points) {
        calibration::MeasuredTest t;
        t.confining_pressure = e.confining_pressure;
        t.type = calibration::compression_kind(e.confining_pressure);
        for (const auto& [strain, stress] : e.curve) {
          t.axial_strain.push_back(strain);
          t.sigma_1.push_back(stress);
        }
        target.tests.push_back(std::move(t));
      }
      std::ostringstream known;
      known.precision(17);
      known << "known: {c_MPa: " << base.contact.cohesion * 1e-6 << ", phi_deg: " << base.contact.friction_angle * 180.0 / M_PI
            << ", T_MPa: " << base.contact.tensile_strength * 1e-6 << ", E_c_GPa: " << base.contact.E_c * 1e-9
            << ", ks_kn: " << base.contact.ks_kn << "}\n";
      if (root)
        calibration::write_dataset(make_target, target,
                                   "computed by calibrate --make-target on the packing " + calibration::packing_fingerprint(packing),
                                   "A target the model made itself (calibrate --make-target): its answers are known.\n"
                                   "laboratory: E, nu from the elastic probe (verify's Liao measure); direct tension: the peak of a tension test",
                                   known.str());
      if (root) std::cout << "wrote " << (fs::path(make_target) / "dataset.yaml").string() << " (" << points.size()
                << " tests at " << describe({base.contact.cohesion, base.contact.friction_angle, base.contact.tensile_strength})
                << ")\n";
      return 0;
    }

    if (elastic_stage) {
      nlohmann::json elastic_settings = {
          {"target", data.name}, {"E_target_Pa", E_GPa * 1e9}, {"nu_target", nu_target},
          {"base_parameters", nlohmann::json::parse(dem::parameters_as_json(base))},
          {"packing", calibration::packing_fingerprint(packing)}};
      if (lever.enabled) elastic_settings["lambda_range"] = lambda_range;
      const fs::path file = dir / "elastic.json";
      nlohmann::json result;
      if (fs::exists(file)) {
        if (!resume)
          throw dem::InputError("calibrate: " + file.string() + " exists; give --resume to continue, or another --out");
        std::ifstream in(file);
        result = nlohmann::json::parse(in, nullptr, false);
        if (result.is_discarded() || result.value("settings", nlohmann::json()) != elastic_settings)
          throw dem::InputError("calibrate: " + file.string() + " was written with other settings; use another --out");
        say << "resuming: the elastic stage in " << file.string() << " is done\n";
      } else {
        say << "elastic stage: Liao sweep of K_s/K_n on " << packing.size() << " spheres for E " << E_GPa << " GPa, nu "
            << nu_target << "\n";
        auto told = [&](const calibration::ElasticPoint& e) {
          say << std::setprecision(4) << "  E_c " << e.E_c * 1e-9 << " GPa, K_s/K_n " << e.ks_kn << ": E " << e.E * 1e-9
              << " GPa, nu " << e.nu << " (" << std::setprecision(3) << e.wall_s << " s)\n";
        };
        auto repack = [&](const dem::Parameters& q) { return dem::make_specimen(q); };
        const calibration::DeformabilityOutcome d =
            calibration::calibrate_deformability(packing, base, E_GPa * 1e9, nu_target, jobs, ranks, told, repack, lever);
        result = calibration::to_json(d);
        result["settings"] = elastic_settings;
        if (root) dem::write_json_file(file, result);
      }
      base.contact.E_c = result.at("E_c_Pa").get<double>();
      base.contact.ks_kn = result.at("ks_kn").get<double>();
      base.contact.interaction_range = result.at("interaction_range").get<double>();
      say << std::setprecision(4) << "elastic stage: E_c " << base.contact.E_c * 1e-9 << " GPa, K_s/K_n "
          << base.contact.ks_kn << ", lambda " << base.contact.interaction_range << " -> E " << result["check"]["E_Pa"].get<double>() * 1e-9 << " GPa, nu "
          << result["check"]["nu"].get<double>()
          << (result["feasible"].get<bool>() ? "" : " (nu out of reach: " + result["reason"].get<std::string>() + ")")
          << "\n";
      if (root && !strength_stage)
        std::cout << "wrote " << file.string() << " (E error " << 100.0 * result["E_error_relative"].get<double>()
                  << "%, nu error " << result["nu_error"].get<double>() << ")\n";
      if (!strength_stage) return 0;
      if (base.contact.ks_kn == 0.0)
        say << "warning: K_s/K_n 0 leaves the bonds without shear springs, so c and phi cannot act in the strength "
               "stage (Eq. 5 needs a shear force); --lambda-range reaches nu with the input's K_s/K_n instead\n";
    }

    calibration::StrengthCalibrationSettings s;
    s.target = data.name;
    for (const calibration::MeasuredTest* t : data.envelope()) {
      s.pressures.push_back(t->confining_pressure);
      s.measured_sigma_1.push_back(t->peak_sigma_1);
    }
    s.lower = {c_range[0] * 1e6, phi_range[0] * M_PI / 180.0, t_range[0] * 1e6};
    s.upper = {c_range[1] * 1e6, phi_range[1] * M_PI / 180.0, t_range[1] * 1e6};
    if (!strength_lambda.empty()) s.with_interaction_range(strength_lambda[0], strength_lambda[1]);
    s.budget = budget;
    s.start_design = design;
    s.batch = batch;
    s.tolerance = tolerance;
    s.optimizer = optimizer;
    s.start = start;
    s.noise_packings = noise_packings;
    s.replicates = replicates;
    if (std::isfinite(data.laboratory.direct_tension)) {
      s.target_tensile = data.laboratory.direct_tension;
      s.tensile_test = dem::TestKind::tension;
    } else if (std::isfinite(data.laboratory.brazilian)) {
      s.target_tensile = data.laboratory.brazilian;
      s.tensile_test = dem::TestKind::brazilian;
    }
    s.base = base;
    s.packing_fingerprint = calibration::packing_fingerprint(packing);
    s.extra = {{"overrides", overrides}, {"quick", quick}};
    // Rank 0 checks and starts (or repairs) the history before the others read it.
    std::unique_ptr<calibration::History> history_on_root;
    int started = 1;
    std::string why;
    if (root) try {
        history_on_root = std::make_unique<calibration::History>(dir / "history.jsonl", s.as_json(), resume);
      } catch (const dem::InputError& e) {
        started = 0;
        why = e.what();
      }
    MPI_Bcast(&started, 1, MPI_INT, 0, MPI_COMM_WORLD);  // the others wait for rank 0's history
    if (!started) {
      if (root) throw dem::InputError(why);
      return 2;
    }
    calibration::History history = root ? std::move(*history_on_root)
                                        : calibration::History(dir / "history.jsonl", s.as_json(), resume, false);
    if (!history.evaluations().empty())
 say << "resuming: " << history.evaluations().size() << " evaluations in " << (dir / "history.jsonl").string()
                << "\n";
    say << "calibrate: " << data.name << ", " << s.pressures.size() << " confinements, " << packing.size()
              << " spheres, budget " << budget << " envelopes, " << jobs << " jobs" << (mpi.size > 1 ? " on each of " + std::to_string(mpi.size) + " MPI ranks" : "") << "\n";
    const auto t0 = std::chrono::steady_clock::now();
    int done_here = 0;
    const std::size_t already = history.evaluations().size();
    auto progress = [&](const Evaluation& e, const Evaluation& best) {
      ++done_here;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double eta = elapsed / done_here * (budget - static_cast<int>(already) - done_here);
      say << std::setprecision(4) << "evaluation " << e.index + 1 << "/" << budget << ": " << describe(e.x)
                << " -> Eq. 9 " << e.objective << " (" << std::setprecision(3) << e.wall_s << " s); best "
                << std::setprecision(4) << best.objective << " at evaluation " << best.index + 1 << "; ETA "
                << std::setprecision(3) << eta << " s (upper bound)\n";
    };
    auto replicate = [&](int k) { return calibration::replicate_packing(base, k); };
    const calibration::StrengthCalibrationOutcome r =
        calibration::calibrate_strength(s, packing, history, jobs, progress, ranks, replicate);
    if (!root) return r.converged ? 0 : 4;
    const dem::Parameters best = calibration::strength_parameters(base, r.best.x, packing, jobs);
    dem::write_json_file(dir / "result.json",
                         {{"target", data.name},
                          {"stage", "strength"},
                          {"best", {{"c_MPa", r.best.x[0] * 1e-6}, {"phi_deg", r.best.x[1] * 180.0 / M_PI},
                                    {"T_MPa", r.best.x[2] * 1e-6}, {"interaction_range", best.contact.interaction_range},
                                    {"E_c_GPa", best.contact.E_c * 1e-9}, {"objective_eq9", r.best.objective},
                                    {"evaluation", r.best.index}, {"points", calibration::points_to_json(r.best.points)},
                                    {"replicates", replicates},
                                    // the envelope Eq. 9 scored: packing 0's points with the mean peaks
                                    {"mean_envelope", calibration::points_to_json(calibration::mean_envelope(r.best))}}},
                          {"evaluations", r.evaluations},
                          {"converged", r.converged},
                          {"on_bounds", calibration::parameters_on_bounds(s, r.best.x)},
                          {"start", {{"kind", start},
                                     {"tensile_test", s.tensile_test == dem::TestKind::brazilian ? "brazilian" : "tension"},
                                     {"target_tensile_MPa", or_null(s.target_tensile * 1e-6)},
                                     {"tensile_at_base_MPa", or_null(r.tensile_at_base * 1e-6)},
                                     {"T_start_MPa", or_null(r.T_start * 1e-6)},
                                     {"controls_evaluations", r.controls_evaluations}}},
                          {"noise", {{"packings", noise_packings}, {"objectives", r.noise_objectives},
                                     {"sd", or_null(r.noise_sd)}, {"sd_ln", or_null(r.noise_sd_ln)}}},
                          {"tolerance", tolerance},
                          {"settings", s.as_json()}});
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    calibration::write_calibration_report(dir, s, history, r, wall, jobs);
    {
      std::ostringstream header;
      header << std::setprecision(4) << "Calibrated by `calibrate` against " << data.name << ": Eq. 9 " << r.best.objective
             << " at evaluation " << r.best.index + 1 << " of " << r.evaluations << " ("
             << (r.converged ? "within" : "NOT within") << " the tolerance " << tolerance << ").\n"
             << "On the packing " << s.packing_fingerprint << " (" << (dir / "packing.csv").string()
             << "): a packing is part of its calibration (Sec. 4.3); other seeds give the packing scatter.\n"
             << "Use: rockdem run THIS_FILE [--set specimen.file=PACKING] [--set test.type=...]";
      calibration::write_parameter_set(dir / "calibrated.yaml", best, header.str());
    }
    for (const std::string& b : calibration::parameters_on_bounds(s, r.best.x))
      std::cout << "warning: the best point has " << b << ": the target may be out of reach within the bounds\n";
    std::cout << "best: " << describe(r.best.x) << ", Eq. 9 = " << r.best.objective << " after " << r.evaluations
              << " envelopes (" << (r.converged ? "within" : "NOT within") << " the tolerance " << tolerance << ")\n"
              << "wrote " << (dir / "result.json").string() << ", " << (dir / "report.md").string() << "\n";
    return r.converged ? 0 : 4;
  } catch (const dem::InputError& e) {
    const std::string m = e.what();
    say << (m.rfind("calibrate:", 0) == 0 ? "" : "calibrate: ") << m << "\n";
    return 2;
  } catch (const std::exception& e) {
    say << "calibrate: " << e.what() << "\n";
    return 1;
  }
}
}  // namespace
