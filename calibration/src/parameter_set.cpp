#include "calibration/parameter_set.hpp"

#include "dem/input.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace calibration {

void write_parameter_set(const std::filesystem::path& file, const dem::Parameters& p, const std::string& header) {
  const nlohmann::json all = nlohmann::json::parse(dem::parameters_as_json(p));
  std::ostringstream y;
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) y << "# " << line << "\n";
  for (const char* section : {"specimen", "contact"}) {
    y << section << ":\n";
    // A JSON scalar is valid YAML (strings quoted, numbers in their shortest exact form).
    for (const auto& [key, value] : all.at(section).items()) y << "  " << key << ": " << value.dump() << "\n";
  }
  std::ofstream out(file);
  out << y.str();
  if (!out) throw std::runtime_error("calibrate: could not write " + file.string());
}

std::vector<std::string> quick_specimen_overrides() {
  // The probe past the quick specimen's seating toe (verification/elastic_probe.hpp): at the default
  // 6e-4 it read the seating of the rough ends, E 14.7 GPa and nu -0.009 against 82.8 GPa and 0.220 past the toe.
  return {"specimen.particles=300", "specimen.diameter_mm=8", "specimen.height_mm=16", "specimen.porosity=0.44",
          "specimen.max_overlap_ratio=0.08", "test.probe_strain=0.008"};
}

}  // namespace calibration
