// Input files: YAML (JSON parses too), sections specimen / contact / integration / test / platens /
// output / effects (each effect's keys declared by the effect, dem/effects.hpp), every key with its unit in its name, converted to the SI fields of dem::Parameters.
// Unknown keys, wrong types and out-of-range values throw InputError naming the key, the value and
// the valid range. `--set section.key=value` overrides are applied on top of the file.
#pragma once

#include "dem/parameters.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace dem {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct KeyDescription {
  std::string key;      // section.name
  std::string type;     // real, integer, choice, string
  std::string range;    // human-readable valid range
  std::string default_value;
  std::string help;
};

// Reads an input file (empty path: defaults only) and applies the overrides ("section.key=value").
Parameters read_parameters(const std::string& path, const std::vector<std::string>& overrides = {});

// Every key the input accepts, for --help and the README.
std::vector<KeyDescription> describe_keys();

// The parameters as a YAML/JSON-compatible map in input units (recorded in summary.json).
std::string parameters_as_json(const Parameters& p);

}  // namespace dem
