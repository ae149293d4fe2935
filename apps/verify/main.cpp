// verify: the verification harness of rockdem.
//   verify --suite elastic [--quick] [--set key=value]... [--only GROUP,...] [--threads N] --out DIR
// runs the elastic suite (issue 5) case group by case group, prints a line per case, writes
// DIR/report.json, DIR/report.md and DIR/report.html (with SVG plots), and exits 1 when a case
// fails (2 on bad input). --set overrides apply to every case that uses the key; the references
// follow (e.g. --set contact.ks_kn=0.3 re-runs the suite at another stiffness ratio).
// Groups: verify::case_groups() (suite.hpp), also listed by --help.
//   verify --suite measured --data DATASET --out DIR [--quick] [--resume] [--jobs J] [--input YAML]
//          [--fit-ks-kn] [--set key=value]...
// runs the measured-data loop (calibration/measured_loop.hpp) on a dataset (data/README.md): fit,
// residual, trace, add, from the input's parameters (--input, e.g. examples/ldb_calibrated.yaml;
// default: the paper's); every model run goes to DIR/history.jsonl as it finishes (--resume
// continues a killed loop), the report to DIR/report.{json,md,html}. Exit 0 whatever the verdict
// (explained, unexplained or nothing added: each is a result), 2 on bad input.
#include "report.hpp"
#include "suite.hpp"

#include "calibration/dataset.hpp"
#include "calibration/history.hpp"
#include "calibration/job_pool.hpp"
#include "calibration/measured_loop.hpp"
#include "calibration/strength_calibration.hpp"
#include "coupling/fem_platen.hpp"
#include "dem/packing.hpp"
#include "dem/input.hpp"

#include <CLI/CLI.hpp>
#include <omp.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

namespace {

int run_measured(const std::string& data_dir, const std::string& out, bool quick, bool resume, int jobs,
                 const std::vector<std::string>& overrides, const std::string& input_file, const std::string& realizations,
                 bool fit_ks_kn) {
  namespace fs = std::filesystem;
  if (data_dir.empty()) throw dem::InputError("--suite measured needs --data DATASET");
  const calibration::Dataset data = calibration::read_dataset(data_dir);
  calibration::LoopSettings s = calibration::loop_settings(quick, overrides, calibration::jobs_or_cores(jobs), input_file);
  s.realizations = calibration::parse_realizations(realizations);
  s.fit_ks_kn = fit_ks_kn;
  const dem::Particles packing = dem::make_specimen(s.base);
  fs::create_directories(out);
  calibration::History history(fs::path(out) / "history.jsonl",
                               s.as_json(data, calibration::packing_fingerprint(packing)), resume);
  std::cerr << "measured-data loop: " << data.name << ", " << data.tests.size() << " tests, " << packing.size() << " spheres, "
            << s.jobs << " jobs" << std::endl;
  const calibration::LoopOutcome o = calibration::run_measured_loop(
      data, packing, s, history, [](const std::string& line) { std::cerr << line << std::endl; });
  calibration::write_loop_report(out, data, o);
  std::cout << "verdict: " << o.verdict;
  if (o.verdict == "explained") std::cout << " by " << o.effect << " (" << o.value << ")";
  std::cout << "; wrote " << out << "/report.{json,md,html}" << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"verify: verification suites of rockdem (Wang & Tonon 2009 bonded-sphere DEM)"};
  std::string group_names, group_help;
  for (const verify::CaseGroup& g : verify::case_groups()) {
    group_names += (group_names.empty() ? "" : ", ") + std::string(g.name);
    group_help += "\n  " + std::string(g.name) + ": " + g.what;
  }
  app.footer("Case groups of --suite elastic, in the order they run:" + group_help);
  std::string suite_name = "elastic", out = "verify-out", only;
  std::vector<std::string> overrides;
  bool quick = false;
  int threads = 0;
  app.add_option("--suite", suite_name, "suite to run: elastic (the verification cases) or measured (the measured-data loop)")
      ->check(CLI::IsMember({"elastic", "measured"}));
  const std::string default_realizations = calibration::realizations_name(calibration::LoopSettings{}.realizations);
  std::string data_dir, input_file, realizations = default_realizations;
  bool resume = false, fit_ks_kn = false;
  int jobs = 0;
  app.add_option("--data", data_dir, "measured: the dataset directory (data/<name>) or its dataset.yaml");
  app.add_option("--input", input_file, "measured: a rockdem input (YAML) the base model starts from, e.g. "
                                        "examples/ldb_calibrated.yaml (default: the paper's parameters)")
      ->check(CLI::ExistingFile);
  app.add_flag("--resume", resume, "measured: continue the loop in --out from its history.jsonl");
  app.add_option("--realizations", realizations,
                 "measured: how the model's own scatter is sampled: strength-scaling (every bond's strengths x 1.001, "
                 "0.999, 1.002; replays the early failures) or bond-order (per-bond factors of CV 0.01; reorders them)")
      ->capture_default_str();
  app.add_flag("--fit-ks-kn", fit_ks_kn,
               "measured: fit K_s/K_n in the base fit too (a search on ln K_s/K_n over [0.02, 1], E_c and the bond "
               "strengths re-fitted at each value; default: the input's). Fitted ahead of the trace it can take up an "
               "effect's stiffness signature (blind end non-flatness, end friction, bond moments: README)");
  app.add_option("--jobs", jobs, "measured: tests at once (default: the number of cores)")->check(CLI::Range(1, 1024));
  app.add_flag("--quick", quick, "lower fidelity: 2 seeds, a cross instead of the full Liao grid, no size study (CI)");
  app.add_option("--set", overrides, "override an input key: section.key=value (repeatable)");
  app.add_option("--only", only, "comma-separated groups to run (" + group_names + ")");
  app.add_option("--out,-o", out, "output directory")->capture_default_str();
  app.add_option("--threads", threads, "threads (default: all cores)")->check(CLI::Range(1, 1024));
  CLI11_PARSE(app, argc, argv);
  try {
    if (suite_name == "measured") return run_measured(data_dir, out, quick, resume, jobs, overrides, input_file, realizations, fit_ks_kn);
    if (!data_dir.empty() || resume || !input_file.empty() || realizations != default_realizations || fit_ks_kn)
      throw dem::InputError("--data, --input, --resume, --realizations and --fit-ks-kn belong to --suite measured (the elastic suite's references "
                            "follow --set)");
    verify::Context ctx;
    ctx.p = dem::read_parameters("", overrides);
    ctx.quick = quick;
    if (threads > 0) omp_set_num_threads(threads);
    std::set<std::string> groups;
    for (const verify::CaseGroup& g : verify::case_groups()) groups.insert(g.name);
    if (!only.empty()) {
      groups.clear();
      std::stringstream list(only);
      for (std::string g; std::getline(list, g, ',');) {
        const auto& all = verify::case_groups();
        if (std::none_of(all.begin(), all.end(), [&](const verify::CaseGroup& c) { return g == c.name; }))
          throw dem::InputError("--only: unknown group '" + g + "' (valid: " + group_names + ")");
        groups.insert(g);
      }
    }
    ctx.deformable_platens = coupling::fem_platens();
    const auto t0 = std::chrono::steady_clock::now();
    verify::Suite suite;
    bool have_specimens = false;
    for (const verify::CaseGroup& g : verify::case_groups()) {
      if (!groups.count(g.name)) continue;
      if (g.needs_specimens && !have_specimens) {
        std::cerr << "== specimens" << std::endl;
        verify::specimen_setup(ctx);
        have_specimens = true;
      }
      std::cerr << "== " << g.name << std::endl;
      g.run(suite, ctx);
    }
    verify::write_reports(out, suite_name, suite, ctx, verify::since(t0));
    const std::size_t n = suite.cases().size();
    std::cout << n - suite.failed() << " of " << n << " cases pass; wrote " << out << "/report.{json,md,html}" << std::endl;
    return suite.failed() == 0 ? 0 : 1;
  } catch (const dem::InputError& e) {
    std::cerr << "verify: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "verify: " << e.what() << "\n";
    return 1;
  }
}
