// The elastic suite's shared pieces: a case (what is compared, against what, with which
// tolerance), the suite that judges and prints them, and the context the case groups share (the
// input, the packings of several seeds, the frictionless-platen DEM moduli that define the
// continuum of the later groups, and the plots of the HTML report).
#pragma once

#include "dem/parameters.hpp"
#include "dem/particles.hpp"
#include "verification/elastic_probe.hpp"
#include "verification/svg_plot.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <string>
#include <vector>

namespace verify {

enum class Judge { relative, absolute, lower_bound, upper_bound, info };

struct Case {
  std::string name, quantity;
  double reference = 0.0;
  std::string reference_source;
  double measured = 0.0;
  double tolerance = 0.0;  // relative or absolute; unused for bounds and info
  Judge judge = Judge::relative;
  bool pass = false;
  double wall_s = 0.0;
};

std::string judge_name(Judge j);

class Suite {
public:
  void add(Case c, double wall_s = 0.0);
  const std::vector<Case>& cases() const { return cases_; }
  int failed() const;

private:
  std::vector<Case> cases_;
};

// One packing seed with its bond fabric and its frictionless rigid-platen elastic response.
struct Specimen {
  std::uint64_t seed = 0;
  dem::Particles packing;
  verification::BondFabric fabric;  // at the input's E_c and K_s/K_n
  verification::ElasticProbeResult frictionless;
};

struct Context {
  dem::Parameters p;
  bool quick = false;
  dem::DeformablePlatenFactory deformable_platens;  // platens.type: fem (coupling/)
  std::vector<Specimen> specimens;  // specimens[0] is the input's seed
  std::vector<std::pair<std::string, verification::Plot>> plots;  // (file stem, plot)
  nlohmann::json data = nlohmann::json::object();  // tables behind the plots, per group
  // Mean and sample standard deviation of the frictionless E and nu over the seeds.
  double E_mean() const;
  double E_std() const;
  double nu_mean() const;
  double nu_std() const;
  // The packing scatter a DEM-vs-reference case is judged with: twice the sample standard
  // deviation over the seeds, at least 2% relative on E and 0.01 absolute on nu.
  double tolerance_E() const;
  double tolerance_nu() const;
};

double since(std::chrono::steady_clock::time_point t0);

// The case groups, in the order the suite runs them.
void lattice_cases(Suite& suite, Context& ctx);
void specimen_setup(Context& ctx);  // packings and frictionless probes (no cases)
void micromechanics_cases(Suite& suite, Context& ctx);
void continuum_cases(Suite& suite, Context& ctx);
void liao_cases(Suite& suite, Context& ctx);
void confined_cases(Suite& suite, Context& ctx);
void size_cases(Suite& suite, Context& ctx);

// The case groups in the order they run: the table behind --only, the help text and the order.
struct CaseGroup {
  const char* name;
  void (*run)(Suite&, Context&);
  bool needs_specimens;  // runs after specimen_setup (the packings and frictionless probes)
  const char* what;
};
inline const std::vector<CaseGroup>& case_groups() {
  static const std::vector<CaseGroup> groups = {
      {"lattice", lattice_cases, false, "FCC closed forms"},
      {"micromechanics", micromechanics_cases, true, "Voigt bound, static estimate, three strain measures"},
      {"continuum", continuum_cases, true, "FEM references and the DEM against them"},
      {"liao", liao_cases, true, "Eqs 7-8 sweep, fits and inversion"},
      {"confined", confined_cases, true, "hydrostatic, membrane vs rigid wall"},
      {"size", size_cases, true, "Fig. 14a and packing scatter"},
  };
  return groups;
}

}  // namespace verify
