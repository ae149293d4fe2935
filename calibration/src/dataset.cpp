#include "calibration/dataset.hpp"


#include "dem/input.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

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

// CSV with '#' comments and a header naming axial_strain and axial_stress_MPa, and optionally
// lateral_strain and volumetric_strain.
void read_curve(const fs::path& file, MeasuredTest& t, bool deviator) {
  std::ifstream in(file);
  if (!in) throw InputError("dataset: cannot read '" + file.string() + "'");
  std::string line;
  int strain_col = -1, stress_col = -1, lateral_col = -1, volumetric_col = -1, number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (!header) {
      header = true;
      for (int k = 0; k < static_cast<int>(cells.size()); ++k) {
        if (cells[k] == "axial_strain") strain_col = k;
        else if (cells[k] == "axial_stress_MPa") stress_col = k;
        else if (cells[k] == "lateral_strain") lateral_col = k;
        else if (cells[k] == "volumetric_strain") volumetric_col = k;
        else
          throw InputError("dataset: '" + file.string() + "' unknown column '" + cells[k] +
                           "' (valid: axial_strain, axial_stress_MPa, lateral_strain, volumetric_strain)");
      }
      if (strain_col < 0 || stress_col < 0)
        throw InputError("dataset: '" + file.string() + "' needs a header with axial_strain and axial_stress_MPa");
      continue;
    }
    auto cell = [&](int col) {
      double v = NAN;
      try {
        if (col < static_cast<int>(cells.size())) v = std::stod(cells[col]);
      } catch (const std::exception&) {
      }
      if (!std::isfinite(v))
        throw InputError("dataset: '" + file.string() + "' line " + std::to_string(number) +
                         ": a missing or non-finite number (every row needs every column of the header)");
      return v;
    };
    t.axial_strain.push_back(cell(strain_col));
    t.sigma_1.push_back(cell(stress_col) * 1e6 + (deviator ? t.confining_pressure : 0.0));
    if (lateral_col >= 0) t.lateral_strain.push_back(cell(lateral_col));
    if (volumetric_col >= 0) t.volumetric_strain.push_back(cell(volumetric_col));
  }
  if (t.sigma_1.size() < 2) throw InputError("dataset: '" + file.string() + "' has fewer than two points");
  t.peak_sigma_1 = *std::max_element(t.sigma_1.begin(), t.sigma_1.end());
}

// A map's keys against the ones it may have: an unknown key is a typo, never ignored.
void known_keys(const YAML::Node& n, std::initializer_list<const char*> valid, const std::string& where) {
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    if (std::none_of(valid.begin(), valid.end(), [&](const char* v) { return key == v; })) {
      std::string list;
      for (const char* v : valid) list += (list.empty() ? "" : ", ") + std::string(v);
      throw InputError("dataset: " + where + " unknown key '" + key + "' (valid: " + list + ")");
    }
  }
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
  const std::string where = "'" + path.string() + "'";
  try {
    if (!y.IsMap()) throw InputError("dataset: " + where + " is not a map of keys");
    known_keys(y, {"name", "rock", "source", "units", "stress_measure", "strain_measure", "uncertainty", "specimen",
                   "digitization_error", "laboratory", "treatment", "known", "hoek_brown", "tests"},
               where);
    d.name = y["name"].as<std::string>();
    d.rock = y["rock"] ? y["rock"].as<std::string>() : "";
    d.stress_measure = y["stress_measure"].as<std::string>();
    if (d.stress_measure != "deviator" && d.stress_measure != "sigma_1")
      throw InputError("dataset: '" + path.string() + "' stress_measure '" + d.stress_measure +
                       "': valid deviator | sigma_1");
    if (y["strain_measure"]) {
      const std::string m = y["strain_measure"].as<std::string>();
      if (m == "platen" || m == "ram") d.strain_measure = StrainMeasure::platen;
      else if (m == "gauge") d.strain_measure = StrainMeasure::gauge;
      else if (m == "unknown") d.strain_measure = StrainMeasure::unknown;
      else throw InputError("dataset: " + where + " strain_measure '" + m + "': valid platen | ram | gauge | unknown");
    }
    auto positive = [&](const YAML::Node& m, const char* key, double scale, const std::string& section) {
      if (!m[key]) return static_cast<double>(NAN);
      const double v = m[key].as<double>();
      if (!std::isfinite(v) || !(v > 0.0))
        throw InputError("dataset: " + where + " " + section + "." + key + " " + std::to_string(v) + ": valid (0, inf)");
      return v * scale;
    };
    if (const YAML::Node u = y["uncertainty"]) {
      if (!u.IsMap()) throw InputError("dataset: " + where + " uncertainty must be a map {stress_MPa, strain}");
      known_keys(u, {"stress_MPa", "strain", "lateral_strain"}, where + " uncertainty:");
      d.uncertainty.stress = positive(u, "stress_MPa", 1e6, "uncertainty");
      d.uncertainty.strain = positive(u, "strain", 1.0, "uncertainty");
      d.uncertainty.lateral_strain = positive(u, "lateral_strain", 1.0, "uncertainty");  // NaN: not stated
    }
    if (const YAML::Node sp = y["specimen"]) {
      if (!sp.IsMap()) throw InputError("dataset: " + where + " specimen must be a map {diameter_mm, height_mm}");
      known_keys(sp, {"diameter_mm", "height_mm"}, where + " specimen:");
      d.specimen_diameter = positive(sp, "diameter_mm", 1e-3, "specimen");
      d.specimen_height = positive(sp, "height_mm", 1e-3, "specimen");
    }
    if (const YAML::Node lab = y["laboratory"]) {
      if (!lab.IsMap()) throw InputError("dataset: '" + path.string() + "' laboratory must be a map of values");
      // (ucs_MPa, phi_deg, c_MPa: the published Mohr-Coulomb values, kept for the reader; the
      // envelope's points are what calibration reads.)
      known_keys(lab, {"E_GPa", "nu", "direct_tension_MPa", "brazilian_MPa", "ucs_MPa", "phi_deg", "c_MPa"},
                 where + " laboratory:");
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
      if (!n.IsMap()) throw InputError("dataset: " + where + " each test must be a map {confining_MPa, file | peak_MPa, ...}");
      known_keys(n, {"confining_MPa", "type", "file", "peak_MPa", "points", "use"}, where + " a test:");
      const double p = n["confining_MPa"].as<double>();
      if (!std::isfinite(p) || p < 0.0)
        throw InputError("dataset: '" + path.string() + "' confining_MPa " + std::to_string(p) + ": valid [0, inf)");
      t.confining_pressure = p * 1e6;
      const std::string type = n["type"] ? n["type"].as<std::string>() : (p > 0.0 ? "triaxial" : "uniaxial");
      if (type != "uniaxial" && type != "triaxial")
        throw InputError("dataset: " + where + " type '" + type + "': valid uniaxial | triaxial");
      if ((type == "uniaxial") != (p == 0.0))
        throw InputError("dataset: " + where + " a " + type + " test at confining_MPa " + std::to_string(p) +
                         ": uniaxial needs 0, triaxial more than 0");
      t.type = type == "uniaxial" ? dem::TestKind::uniaxial : dem::TestKind::triaxial;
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

namespace {
// The `laboratory:` line of a dataset ("" when no value is given), to 10 significant digits.
std::string laboratory_yaml(const LaboratoryValues& lab) {
  std::vector<std::string> values;
  auto put = [&](const char* key, double v) {
    if (!std::isfinite(v)) return;
    std::ostringstream os;
    os.precision(10);
    os << key << ": " << v;
    values.push_back(os.str());
  };
  put("E_GPa", lab.E * 1e-9);
  put("nu", lab.nu);
  put("direct_tension_MPa", lab.direct_tension * 1e-6);
  put("brazilian_MPa", lab.brazilian * 1e-6);
  if (values.empty()) return "";
  std::string line = "laboratory: {";
  for (std::size_t i = 0; i < values.size(); ++i) line += (i ? ", " : "") + values[i];
  return line + "}\n";
}
}  // namespace

void write_dataset(const std::string& dir_in, const Dataset& d, const std::string& source, const std::string& comment,
                   const std::string& extra_yaml) {
  const fs::path dir(dir_in);
  fs::create_directories(dir);
  std::ostringstream y;
  y.precision(10);
  std::stringstream lines(comment);
  for (std::string line; std::getline(lines, line);) y << "# " << line << "\n";
  y << "name: " << d.name << "\nrock: " << d.rock << "\nsource: " << source << "\nstress_measure: sigma_1\n"
    << "strain_measure: " << (d.strain_measure == StrainMeasure::gauge ? "gauge" : "platen") << "\n";
  if (std::isfinite(d.uncertainty.stress) && std::isfinite(d.uncertainty.strain)) {
    y << "uncertainty: {stress_MPa: " << d.uncertainty.stress * 1e-6 << ", strain: " << d.uncertainty.strain;
    if (std::isfinite(d.uncertainty.lateral_strain)) y << ", lateral_strain: " << d.uncertainty.lateral_strain;
    y << "}\n";
  }
  if (std::isfinite(d.specimen_diameter) && std::isfinite(d.specimen_height))
    y << "specimen: {diameter_mm: " << d.specimen_diameter * 1e3 << ", height_mm: " << d.specimen_height * 1e3 << "}\n";
  y << laboratory_yaml(d.laboratory) << extra_yaml;
  y << "tests:\n";
  for (const MeasuredTest& t : d.tests) {
    y << "  - {confining_MPa: " << t.confining_pressure * 1e-6
      << ", type: " << (t.type == dem::TestKind::triaxial ? "triaxial" : "uniaxial");
    if (!t.axial_strain.empty()) {
      std::ostringstream name;
      name << "p" << std::lround(t.confining_pressure * 1e-6) << ".csv";
      std::ofstream c(dir / name.str());
      c.precision(10);
      const bool lateral = t.lateral_strain.size() == t.axial_strain.size();
      c << "axial_strain,axial_stress_MPa" << (lateral ? ",lateral_strain" : "") << "\n";
      for (std::size_t i = 0; i < t.axial_strain.size(); ++i) {
        c << t.axial_strain[i] << "," << t.sigma_1[i] * 1e-6;
        if (lateral) c << "," << t.lateral_strain[i];
        c << "\n";
      }
      if (!c) throw std::runtime_error("cannot write " + (dir / name.str()).string());
      y << ", file: " << name.str();
    } else {
      y << ", peak_MPa: " << t.peak_sigma_1 * 1e-6;
    }
    y << ", use: " << (t.in_envelope ? "envelope" : "excluded") << "}\n";
  }
  std::ofstream out(dir / "dataset.yaml");
  out << y.str();
  if (!out) throw std::runtime_error("cannot write " + (dir / "dataset.yaml").string());
}

}  // namespace calibration
