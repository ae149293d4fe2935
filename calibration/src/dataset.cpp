#include "calibration/dataset.hpp"

#include "calibration/envelope.hpp"

#include "dem/input.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace calibration {

namespace fs = std::filesystem;
using dem::InputError;

std::vector<const MeasuredTest*> Dataset::envelope() const {
  std::vector<const MeasuredTest*> e;
  for (const MeasuredTest& t : tests)
    if (t.in_envelope) e.push_back(&t);
  std::sort(e.begin(), e.end(), [](auto a, auto b) { return a->confining_pressure < b->confining_pressure; });
  return e;
}

namespace {

// CSV with '#' comments and a header naming axial_strain and axial_stress_MPa.
void read_curve(const fs::path& file, MeasuredTest& t, bool deviator) {
  std::ifstream in(file);
  if (!in) throw InputError("dataset: cannot read '" + file.string() + "'");
  std::string line;
  int strain_col = -1, stress_col = -1, number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (strain_col < 0) {
      for (int k = 0; k < static_cast<int>(cells.size()); ++k) {
        if (cells[k] == "axial_strain") strain_col = k;
        if (cells[k] == "axial_stress_MPa") stress_col = k;
      }
      if (strain_col < 0 || stress_col < 0)
        throw InputError("dataset: '" + file.string() + "' needs a header with axial_strain and axial_stress_MPa");
      continue;
    }
    const int need = std::max(strain_col, stress_col);
    double e = NAN, s = NAN;
    try {
      if (static_cast<int>(cells.size()) > need) {
        e = std::stod(cells[strain_col]);
        s = std::stod(cells[stress_col]);
      }
    } catch (const std::exception&) {
    }
    if (!std::isfinite(e) || !std::isfinite(s))
      throw InputError("dataset: '" + file.string() + "' line " + std::to_string(number) + ": not two finite numbers");
    t.axial_strain.push_back(e);
    t.sigma_1.push_back(s * 1e6 + (deviator ? t.confining_pressure : 0.0));
  }
  if (t.sigma_1.size() < 2) throw InputError("dataset: '" + file.string() + "' has fewer than two points");
  t.peak_sigma_1 = *std::max_element(t.sigma_1.begin(), t.sigma_1.end());
}

}  // namespace

Dataset read_dataset(const std::string& path_in) {
  fs::path path(path_in);
  if (fs::is_directory(path)) path /= "dataset.yaml";
  if (!fs::exists(path)) throw InputError("dataset: '" + path.string() + "' does not exist");
  YAML::Node y;
  try {
    y = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    throw InputError("dataset: '" + path.string() + "' is not valid YAML (" + e.msg + ")");
  }
  Dataset d;
  try {
    d.name = y["name"].as<std::string>();
    d.rock = y["rock"] ? y["rock"].as<std::string>() : "";
    d.stress_measure = y["stress_measure"].as<std::string>();
    if (d.stress_measure != "deviator" && d.stress_measure != "sigma_1")
      throw InputError("dataset: '" + path.string() + "' stress_measure '" + d.stress_measure +
                       "': valid deviator | sigma_1");
    if (const YAML::Node lab = y["laboratory"]) {
      if (!lab.IsMap()) throw InputError("dataset: '" + path.string() + "' laboratory must be a map of values");
      auto value = [&](const char* key, double scale, double lo, double hi, const char* range) {
        if (!lab[key]) return static_cast<double>(NAN);
        const double v = lab[key].as<double>();
        if (!std::isfinite(v) || !(v > lo && v < hi))
          throw InputError("dataset: '" + path.string() + "' laboratory." + key + " " + std::to_string(v) + ": valid " + range);
        return v * scale;
      };
      d.laboratory.E = value("E_GPa", 1e9, 0.0, INFINITY, "(0, inf)");
      d.laboratory.nu = value("nu", 1.0, -1.0, 0.5, "(-1, 0.5)");
      d.laboratory.direct_tension = value("direct_tension_MPa", 1e6, 0.0, INFINITY, "(0, inf)");
      d.laboratory.brazilian = value("brazilian_MPa", 1e6, 0.0, INFINITY, "(0, inf)");
    }
    if (!y["tests"] || !y["tests"].IsSequence() || y["tests"].size() == 0)
      throw InputError("dataset: '" + path.string() + "' lists no tests");
    for (const YAML::Node& n : y["tests"]) {
      MeasuredTest t;
      const double p = n["confining_MPa"].as<double>();
      if (!std::isfinite(p) || p < 0.0)
        throw InputError("dataset: '" + path.string() + "' confining_MPa " + std::to_string(p) + ": valid [0, inf)");
      t.confining_pressure = p * 1e6;
      const std::string use = n["use"] ? n["use"].as<std::string>() : "envelope";
      if (use != "envelope" && use != "excluded")
        throw InputError("dataset: '" + path.string() + "' use '" + use + "': valid envelope | excluded");
      t.in_envelope = use == "envelope";
      if (n["file"]) {
        t.file = n["file"].as<std::string>();
        read_curve(path.parent_path() / t.file, t, d.stress_measure == "deviator");
      } else if (n["peak_MPa"]) {  // an envelope point without its curve (e.g. a published fit)
        const double peak = n["peak_MPa"].as<double>();
        if (!std::isfinite(peak) || peak <= 0.0)
          throw InputError("dataset: '" + path.string() + "' peak_MPa " + std::to_string(peak) + ": valid (0, inf)");
        t.peak_sigma_1 = peak * 1e6 + (d.stress_measure == "deviator" ? t.confining_pressure : 0.0);
      } else {
        throw InputError("dataset: '" + path.string() + "' a test needs a file (its curve) or peak_MPa");
      }
      d.tests.push_back(std::move(t));
    }
  } catch (const YAML::Exception& e) {
    throw InputError("dataset: '" + path.string() + "' lacks a key or has a wrong type (" + e.msg +
                     "; needs name, stress_measure and tests with confining_MPa and file or peak_MPa)");
  }
  if (d.envelope().empty()) throw InputError("dataset: '" + path.string() + "' has no test with use: envelope");
  return d;
}

void write_dataset(const std::string& dir_in, const std::string& name, const dem::Parameters& p,
                   const std::vector<EnvelopePoint>& points, const std::string& packing,
                   const LaboratoryValues& laboratory) {
  const fs::path dir(dir_in);
  fs::create_directories(dir);
  std::ofstream y(dir / "dataset.yaml");
  y.precision(17);
  y << "# A target the model made itself (calibrate --make-target): its answers are known.\n"
    << "name: " << name << "\nrock: model\n"
    << "source: computed with c " << p.contact.cohesion * 1e-6 << " MPa, phi " << p.contact.friction_angle * 180.0 / M_PI
    << " deg, T " << p.contact.tensile_strength * 1e-6 << " MPa on the packing " << packing << "\n"
    << "known: {c_MPa: " << p.contact.cohesion * 1e-6 << ", phi_deg: " << p.contact.friction_angle * 180.0 / M_PI
    << ", T_MPa: " << p.contact.tensile_strength * 1e-6 << ", E_c_GPa: " << p.contact.E_c * 1e-9
    << ", ks_kn: " << p.contact.ks_kn << "}\n";
  std::vector<std::string> lab;
  auto put = [&lab](const char* key, double v) {
    if (!std::isfinite(v)) return;
    std::ostringstream os;
    os.precision(17);
    os << key << ": " << v;
    lab.push_back(os.str());
  };
  put("E_GPa", laboratory.E * 1e-9);
  put("nu", laboratory.nu);
  put("direct_tension_MPa", laboratory.direct_tension * 1e-6);
  put("brazilian_MPa", laboratory.brazilian * 1e-6);
  if (!lab.empty()) {
    y << "# E, nu: the elastic probe (verify's Liao measure); direct tension: the peak of a tension test\nlaboratory: {";
    for (std::size_t i = 0; i < lab.size(); ++i) y << (i ? ", " : "") << lab[i];
    y << "}\n";
  }
  y << "stress_measure: sigma_1\ntests:\n";
  for (const EnvelopePoint& e : points) {
    const std::string file = "p" + std::to_string(static_cast<int>(std::lround(e.confining_pressure * 1e-6))) + ".csv";
    std::ofstream c(dir / file);
    c.precision(10);
    c << "# computed; confining pressure " << e.confining_pressure * 1e-6 << " MPa\naxial_strain,axial_stress_MPa\n";
    for (const auto& [strain, stress] : e.curve) c << strain << "," << stress * 1e-6 << "\n";
    y << "  - {confining_MPa: " << e.confining_pressure * 1e-6 << ", file: " << file << ", use: envelope}\n";
  }
}

}  // namespace calibration
