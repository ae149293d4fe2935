// make-dataset: a measured-looking dataset made by the model, for testing the measured-data loop
// blind (issue 13).
//   make-dataset --out DIR --key FILE [--effect NAME=VALUE]... [--set key=value]... [--test-set key=value]...
//                [--pressures-MPa 0,10,20] [--noise-fraction 0.01] [--noise-seed S] [--points N]
//                [--strain-measure platen|gauge] [--load-cell-offset-MPa X] [--confining-label-factor F]
//                [--lateral-strain] [--quick] [--jobs J]
// Runs the envelope's tests (uniaxial at p = 0, triaxial above) with the input's parameters and the
// effects asked for, resamples each loading curve as a digitizer would (--points evenly along the
// curve's length, both axes scaled by their full scale), adds Gaussian noise of --noise-fraction of
// full scale to both coordinates of every point (the size of real digitized data: about 1%), and
// writes DIR in the dataset format of data/README.md. Nothing in DIR names an effect, a distortion
// or the parameters: they go to the key FILE (JSON), which must lie outside DIR.
// --test-set sets an input key after the specimen is packed: the packing is the one the base
// parameters make (the loop's, when the rest of the input is its), the tests run with the key. The
// packing stage runs the contact law (Sec. 2.1), so --set contact.ks_kn=0.3 packs another specimen
// as well as mis-setting the test (blind case 16); --test-set contact.ks_kn=0.3 mis-sets only the
// test (case 17). specimen.* keys shape the packing and are refused here.
// --effect NAME=VALUE sets an effect by its loop parameter (calibration/effect_candidates.hpp:
// e.g. machine_compliance=0.3 is k_specimen / k_machine 0.3); --set effects.* sets any effect key.
// Distortions outside the catalogue: --load-cell-offset-MPa adds X to every stress (a load cell
// zeroed wrongly); --confining-label-factor F writes F x the true confinement as the test's label.
// --lateral-strain adds each curve's lateral strain (the boundary spheres', expansion positive) with
// noise of the same fraction of its own full scale, stated as uncertainty.lateral_strain.
// laboratory: E and nu from the unconfined test's internal gauges (ISRM average, 40-60% of peak),
// when the pressures include 0.
#include "calibration/dataset.hpp"
#include "calibration/effect_candidates.hpp"
#include "calibration/envelope.hpp"
#include "calibration/job_pool.hpp"
#include "calibration/measured_loop.hpp"
#include "calibration/strength_calibration.hpp"
#include "calibration/synthetic_dataset.hpp"
#include "dem/effects.hpp"
#include "dem/input.hpp"
#include "dem/run_summary.hpp"
#include "dem/packing.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"make-dataset: a dataset the model made, with effects and distortions nobody declares in it (the "
               "measured-data loop's blind tests)"};
  std::string out, key, strain_measure = "platen";
  std::vector<std::string> overrides, test_overrides, effects;
  std::vector<double> pressures_MPa{0, 10, 20};
  double noise_fraction = 0.01, load_cell_offset_MPa = 0.0, label_factor = 1.0;
  int points = 60, jobs = 0;
  std::uint64_t noise_seed = 1;
  bool quick = false;
  app.add_option("--out,-o", out, "dataset directory to write")->required();
  app.add_option("--key", key, "JSON file for what made the dataset (outside --out)")->required();
  app.add_option("--effect", effects, "an effect by its loop parameter: NAME=VALUE (repeatable; make-dataset --help-effects)");
  app.add_option("--set", overrides, "an input key: section.key=value (repeatable)");
  app.add_option("--test-set", test_overrides,
                 "an input key set after the specimen is packed (the base's packing, the tests with it): section.key=value "
                 "(repeatable; not specimen.*)");
  app.add_option("--pressures-MPa", pressures_MPa, "confinements, MPa")->delimiter(',')->capture_default_str();
  app.add_option("--noise-fraction", noise_fraction, "noise sd as a fraction of full scale, both axes")
      ->check(CLI::Range(0.0, 0.2))->capture_default_str();
  app.add_option("--noise-seed", noise_seed, "seed of the noise")->capture_default_str();
  app.add_option("--points", points, "digitized points per curve")->check(CLI::Range(10, 100000))->capture_default_str();
  app.add_option("--strain-measure", strain_measure, "platen (ram displacement) or gauge (on the specimen)")
      ->check(CLI::IsMember({"platen", "gauge"}))->capture_default_str();
  app.add_option("--load-cell-offset-MPa", load_cell_offset_MPa, "added to every stress (a distortion outside the catalogue)")
      ->check(CLI::Range(-1000.0, 1000.0));
  app.add_option("--confining-label-factor", label_factor, "the label is this x the true confinement (a distortion)")
      ->check(CLI::Range(0.1, 10.0));
  bool lateral = false;
  app.add_flag("--lateral-strain", lateral, "write each curve's lateral strain too (a lateral gauge)");
  app.add_flag("--quick", quick, "the 300-sphere specimen of the tests");
  app.add_option("--jobs", jobs, "tests at once (default: the number of cores)")->check(CLI::Range(1, 1024));
  bool list = false;
  app.add_flag("--help-effects", list, "list the effects --effect takes, with their parameters and ranges");
  CLI11_PARSE(app, argc, argv);
  try {
    if (list) {
      for (const calibration::EffectCandidate& c : calibration::effect_candidates())
        std::cout << c.effect << "=" << c.parameter << " in [" << c.lo << ", " << c.hi << "]: " << c.why_range << "\n";
      return 0;
    }
    const fs::path dir = fs::absolute(out), key_file = fs::absolute(key);
    if (key_file.lexically_normal().string().rfind(dir.lexically_normal().string() + "/", 0) == 0)
      throw dem::InputError("make-dataset: --key " + key + " lies inside --out " + out + ": the key must stay outside the dataset");
    if (fs::exists(dir / "dataset.yaml"))
      throw dem::InputError("make-dataset: " + (dir / "dataset.yaml").string() + " exists; choose another --out");
    if (pressures_MPa.empty()) throw dem::InputError("make-dataset: --pressures-MPa needs at least one confinement");
    std::vector<double> pressures;
    for (double p : pressures_MPa) {
      if (!std::isfinite(p) || p < 0.0) throw dem::InputError("make-dataset: --pressures-MPa " + std::to_string(p) + ": valid [0, 1000]");
      pressures.push_back(p * 1e6);
    }
    overrides = calibration::loop_overrides(quick, overrides);  // the loop's own test settings
    for (const std::string& t : test_overrides)
      if (t.rfind("specimen.", 0) == 0)
        throw dem::InputError("make-dataset: --test-set " + t + ": a specimen key shapes the packing; give it with --set");
    // The packing from the input without the test's keys, the tests with them.
    const dem::Parameters packed = dem::read_parameters("", overrides);
    std::vector<std::string> all_overrides = overrides;
    all_overrides.insert(all_overrides.end(), test_overrides.begin(), test_overrides.end());
    dem::Parameters p = dem::read_parameters("", all_overrides);
    jobs = calibration::jobs_or_cores(jobs);
    // Every --effect checked before anything runs: (candidate, value).
    std::vector<std::pair<const calibration::EffectCandidate*, double>> planted;
    for (const std::string& e : effects) {
      const auto eq = e.find('=');
      if (eq == std::string::npos) throw dem::InputError("make-dataset: --effect " + e + ": expected NAME=VALUE");
      const calibration::EffectCandidate& c = calibration::effect_candidate(e.substr(0, eq));
      double v = NAN;
      try {
        v = std::stod(e.substr(eq + 1));
      } catch (const std::exception&) {
      }
      if (!(v >= c.lo && v <= c.hi))
        throw dem::InputError("make-dataset: --effect " + e + ": " + c.parameter + " valid [" + std::to_string(c.lo) + ", " +
                              std::to_string(c.hi) + "]");
      for (const auto& [other, w] : planted)
        if (other->catalogue_effect() == c.catalogue_effect())
          throw dem::InputError("make-dataset: --effect " + e + ": " + other->effect + " already sets effect " +
                                c.catalogue_effect() + "; plant one of them");
      planted.emplace_back(&c, v);
    }
    const dem::Particles packing = dem::make_specimen(packed);
    nlohmann::json key_json = {{"effects", nlohmann::json::object()}, {"overrides", overrides}, {"test_overrides", test_overrides}};
    if (!planted.empty()) {
      const double E = calibration::compliance_reference_E(packing, p, jobs);  // what the compliance ratio is against
      key_json["specimen_E_Pa"] = E;
      for (const auto& [c, v] : planted) {
        p = calibration::with_effect(p, *c, v, E);
        key_json["effects"][c->effect] = {{c->parameter, v}};
      }
    }
    std::cerr << "make-dataset: " << pressures.size() << " tests on " << packing.size() << " spheres" << std::endl;
    calibration::SyntheticOptions o;
    o.pressures = pressures;
    o.noise_fraction = noise_fraction;
    o.noise_seed = noise_seed;
    o.points = points;
    o.gauge = strain_measure == "gauge";
    o.load_cell_offset = load_cell_offset_MPa * 1e6;
    o.confining_label_factor = label_factor;
    o.lateral = lateral;
    const calibration::Dataset d = calibration::synthetic_dataset(dir.filename().string(), p, packing, o, jobs);
    key_json["noise"] = {{"fraction_of_full_scale", noise_fraction}, {"seed", noise_seed}, {"points", points}};
    key_json["distortions"] = {{"load_cell_offset_MPa", load_cell_offset_MPa}, {"confining_label_factor", label_factor}};
    key_json["true_pressures_MPa"] = pressures_MPa;
    key_json["active_effects"] = dem::active_effects(p);
    key_json["packing"] = calibration::packing_fingerprint(packing);
    key_json["parameters"] = nlohmann::json::parse(dem::parameters_as_json(p));
    calibration::write_dataset(dir.string(), d, "computed by make-dataset (what made it is in a separate key)",
                               "A dataset the model made (make-dataset); its origin is kept apart from it.");
    dem::write_json_file(key_file, key_json);
    std::cout << "wrote " << (dir / "dataset.yaml").string() << " (" << d.tests.size() << " tests) and the key "
              << key_file.string() << "\n";
    return 0;
  } catch (const dem::InputError& e) {
    const std::string m = e.what();
    std::cerr << (m.rfind("make-dataset:", 0) == 0 ? "" : "make-dataset: ") << m << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "make-dataset: " << e.what() << "\n";
    return 1;
  }
}
