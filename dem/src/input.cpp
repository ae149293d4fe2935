#include "dem/test_protocol.hpp"
#include "dem/input.hpp"

#include "dem/effects.hpp"

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

namespace dem {

namespace {

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// A mutable copy of the defaults, read by the key table to print default values.
Parameters& default_parameters() {
  static Parameters d;
  return d;
}

// One input key: how to read it into Parameters and how to print it back, in input units.
struct Key {
  KeyDescription d;
  std::function<void(Parameters&, const YAML::Node&, const std::string& raw)> set;
  std::function<nlohmann::json(const Parameters&)> get;
};

[[noreturn]] void bad(const std::string& key, const std::string& value, const std::string& why) {
  throw InputError("input key '" + key + "' = '" + value + "': " + why);
}

double as_real(const std::string& key, const YAML::Node& n, const std::string& raw) {
  if (!n.IsScalar()) bad(key, raw, "expected a finite number");
  double v;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    bad(key, raw, "expected a finite number");
  }
  if (!std::isfinite(v)) bad(key, raw, "must be a finite number");
  return v;
}

// Real key stored in SI as input value * scale, valid on [lo, hi] (open at lo if lo_open).
template <class F>
Key real_key(const std::string& key, double lo, double hi, bool lo_open, double scale, F field,
             const std::string& help) {
  Key k;
  std::string range = (lo_open ? "(" : "[") + fmt(lo) + ", " + (std::isinf(hi) ? "inf)" : fmt(hi) + "]");
  k.d = {key, "real", range, fmt(field(default_parameters()) / scale), help};
  k.set = [=](Parameters& p, const YAML::Node& n, const std::string& raw) {
    const double v = as_real(key, n, raw);
    if (v < lo || (lo_open && v == lo) || v > hi) bad(key, raw, "out of range, valid " + range);
    field(p) = v * scale;
  };
  k.get = [=](const Parameters& p) { return nlohmann::json(field(const_cast<Parameters&>(p)) / scale); };
  return k;
}

template <class F>
Key int_key(const std::string& key, long lo, long hi, F field, const std::string& help) {
  Key k;
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  k.d = {key, "integer", range, std::to_string(static_cast<long>(field(default_parameters()))), help};
  k.set = [=](Parameters& p, const YAML::Node& n, const std::string& raw) {
    const double v = as_real(key, n, raw);
    if (v != std::floor(v)) bad(key, raw, "expected an integer");
    if (v < lo || v > hi) bad(key, raw, "out of range, valid " + range);
    field(p) = static_cast<std::remove_reference_t<decltype(field(p))>>(v);
  };
  k.get = [=](const Parameters& p) { return nlohmann::json(field(const_cast<Parameters&>(p))); };
  return k;
}

template <class E, class F>
Key choice_key(const std::string& key, std::vector<std::pair<std::string, E>> choices, F field,
               const std::string& help) {
  Key k;
  std::string range, def;
  const Parameters defaults;
  for (const auto& [name, value] : choices) {
    range += (range.empty() ? "" : " | ") + name;
    if (value == field(const_cast<Parameters&>(defaults))) def = name;
  }
  k.d = {key, "choice", range, def, help};
  k.set = [=](Parameters& p, const YAML::Node& n, const std::string& raw) {
    if (!n.IsScalar()) bad(key, raw, "expected one of " + range);
    const std::string v = n.as<std::string>();
    for (const auto& [name, value] : choices)
      if (v == name) {
        field(p) = value;
        return;
      }
    bad(key, raw, "expected one of " + range);
  };
  k.get = [=](const Parameters& p) {
    for (const auto& [name, value] : choices)
      if (value == field(const_cast<Parameters&>(p))) return nlohmann::json(name);
    return nlohmann::json(nullptr);
  };
  return k;
}

// An effect's key: stored in Parameters::effects under "effect.key", in SI.
Key effect_key(const std::string& effect, const EffectKey& e) {
  Key k;
  const std::string key = "effects." + effect + "." + e.name, slot = effect + "." + e.name;
  const std::string range = "[" + fmt(e.lo) + ", " + fmt(e.hi) + "]";
  k.d = {key, e.integer ? "integer" : "real", range, fmt(e.default_value), e.help};
  k.set = [=](Parameters& p, const YAML::Node& n, const std::string& raw) {
    const double v = as_real(key, n, raw);
    if (e.integer && v != std::floor(v)) bad(key, raw, "expected an integer");
    if (v < e.lo || v > e.hi) bad(key, raw, "out of range, valid " + range);
    p.effects[slot] = v * e.to_si;
  };
  k.get = [=](const Parameters& p) {
    const auto it = p.effects.find(slot);
    return nlohmann::json(it != p.effects.end() ? it->second / e.to_si : e.default_value);
  };
  return k;
}

const std::vector<Key>& keys() {
  static const std::vector<Key> all = [] {
    std::vector<Key> k;
    // specimen
    k.push_back(choice_key<PackingKind>("specimen.packing", {{"random", PackingKind::random}, {"fcc", PackingKind::fcc}},
        [](Parameters& p) -> PackingKind& { return p.specimen.packing; },
        "random: radius expansion (Sec. 2.1); fcc: face-centred cubic lattice of equal spheres"));
    k.push_back(int_key("specimen.particles", 2, 10000000, [](Parameters& p) -> int& { return p.specimen.particles; },
        "number of spheres"));
    k.push_back(real_key("specimen.diameter_mm", 0, 1e4, true, 1e-3, [](Parameters& p) -> double& { return p.specimen.diameter; },
        "specimen (cylinder) diameter"));
    k.push_back(real_key("specimen.height_mm", 0, 1e4, true, 1e-3, [](Parameters& p) -> double& { return p.specimen.height; },
        "specimen height"));
    k.push_back(real_key("specimen.porosity", 0.30, 0.70, false, 1.0, [](Parameters& p) -> double& { return p.specimen.porosity; },
        "packing porosity; a random sphere packing cannot be denser than about 0.30"));
    k.push_back(int_key("specimen.seed", 0, 2147483647L, [](Parameters& p) -> std::uint64_t& { return p.specimen.seed; },
        "random seed of the packing"));
    {
      Key f;
      f.d = {"specimen.file", "string", "path to a packing CSV", "", "load this packing instead of generating one"};
      f.set = [](Parameters& p, const YAML::Node& n, const std::string& raw) {
        if (!n.IsScalar()) bad("specimen.file", raw, "expected a file path");
        p.specimen.file = n.as<std::string>();
      };
      f.get = [](const Parameters& p) { return nlohmann::json(p.specimen.file); };
      k.push_back(f);
    }
    k.push_back(real_key("specimen.radius_ratio", 1.0, 5.0, false, 1.0, [](Parameters& p) -> double& { return p.specimen.radius_ratio; },
        "r_max / r_min of the truncated Gaussian radii"));
    k.push_back(real_key("specimen.density_kg_m3", 0, 1e5, true, 1.0, [](Parameters& p) -> double& { return p.specimen.density; },
        "sphere density"));
    k.push_back(real_key("specimen.packing_friction", 0, 1, false, 1.0, [](Parameters& p) -> double& { return p.specimen.packing_friction; },
        "friction coefficient of the unbonded packing DEM"));
    k.push_back(real_key("specimen.equilibrium_force_ratio", 0, 1, true, 1.0, [](Parameters& p) -> double& { return p.specimen.equilibrium_force_ratio; },
        "packing equilibrium: mean unbalanced force / mean contact force below this"));
    k.push_back(real_key("specimen.max_overlap_ratio", 0, 0.5, true, 1.0, [](Parameters& p) -> double& { return p.specimen.max_overlap_ratio; },
        "packing equilibrium: largest overlap / smaller radius below this"));
    k.push_back(real_key("specimen.fcc_radius_mm", 0, 1e3, false, 1e-3, [](Parameters& p) -> double& { return p.specimen.fcc_radius; },
        "sphere radius of the fcc packing (0: chosen from specimen.particles)"));
    // contact
    k.push_back(real_key("contact.E_c_GPa", 0, 1e4, true, 1e9, [](Parameters& p) -> double& { return p.contact.E_c; },
        "particle Young's modulus, K_n = pi E_c D_eq / 4"));
    k.push_back(real_key("contact.ks_kn", 0, 10, false, 1.0, [](Parameters& p) -> double& { return p.contact.ks_kn; },
        "shear to normal stiffness ratio K_s / K_n"));
    k.push_back(real_key("contact.interaction_range", 1.0, 2.0, false, 1.0, [](Parameters& p) -> double& { return p.contact.interaction_range; },
        "lambda: pairs closer than lambda (Ra + Rb) are bonded"));
    k.push_back(real_key("contact.tensile_MPa", 0, 1e5, false, 1e6, [](Parameters& p) -> double& { return p.contact.tensile_strength; },
        "contact tensile strength T (Eq. 4)"));
    k.push_back(real_key("contact.cohesion_MPa", 0, 1e5, false, 1e6, [](Parameters& p) -> double& { return p.contact.cohesion; },
        "contact cohesion c (Eq. 5)"));
    k.push_back(real_key("contact.friction_deg", 0, 89.9, false, pi / 180.0, [](Parameters& p) -> double& { return p.contact.friction_angle; },
        "contact friction angle phi (Eq. 5)"));
    k.push_back(real_key("contact.residual_friction_ratio", 0, 1, false, 1.0, [](Parameters& p) -> double& { return p.contact.residual_friction_ratio; },
        "phi_r / phi after shear failure"));
    k.push_back(choice_key<NewContactDistance>("contact.new_contact_distance",
        {{"interaction_range", NewContactDistance::interaction_range}, {"sum_of_radii", NewContactDistance::sum_of_radii}},
        [](Parameters& p) -> NewContactDistance& { return p.contact.new_contact_distance; },
        "D_eq of contacts formed after packing: lambda (Ra + Rb) (paper) or Ra + Rb"));
    k.push_back(real_key("contact.damping_normal", 0, 1, false, 1.0, [](Parameters& p) -> double& { return p.contact.damping_normal; },
        "normal contact dashpot, fraction of critical"));
    k.push_back(real_key("contact.damping_shear", 0, 1, false, 1.0, [](Parameters& p) -> double& { return p.contact.damping_shear; },
        "shear contact dashpot, fraction of critical"));
    // integration
    k.push_back(real_key("integration.local_damping", 0, 1, false, 1.0, [](Parameters& p) -> double& { return p.integration.local_damping; },
        "Cundall local (non-viscous) damping coefficient, 0 = off"));
    k.push_back(real_key("integration.timestep_safety", 0, 1, true, 1.0, [](Parameters& p) -> double& { return p.integration.timestep_safety; },
        "time step as a fraction of the critical estimate"));
    k.push_back(real_key("integration.density_scaling", 1, 1e8, false, 1.0, [](Parameters& p) -> double& { return p.integration.density_scaling; },
        "mass multiplier (quasi-static speed-up; reported in every output)"));
    k.push_back(real_key("integration.overlap_limit", 0, 1, true, 1.0, [](Parameters& p) -> double& { return p.integration.overlap_limit; },
        "instability if a contact's (D_eq - d) / D_eq exceeds this"));
    // test
    std::vector<std::pair<std::string, TestKind>> tests;
    for (const TestProtocol& t : test_protocols()) tests.emplace_back(t.name, t.kind);
    k.push_back(choice_key<TestKind>("test.type", tests,
        [](Parameters& p) -> TestKind& { return p.test.type; },
        "laboratory test (Sections 3.2, 4.4); brazilian: the specimen cylinder as a disc (diameter specimen.diameter_mm, "
        "thickness specimen.height_mm) compressed across a diameter, tensile strength 2 P / (pi D t)"));
    k.push_back(real_key("test.confining_MPa", 0, 1e4, false, 1e6, [](Parameters& p) -> double& { return p.test.confining_pressure; },
        "confining pressure (triaxial)"));
    k.push_back(real_key("test.strain_rate_per_s", 0, 1e4, true, 1.0, [](Parameters& p) -> double& { return p.test.strain_rate; },
        "axial strain rate of the platen"));
    k.push_back(real_key("test.max_strain", 0, 0.5, true, 1.0, [](Parameters& p) -> double& { return p.test.max_strain; },
        "stop at this axial strain"));
    k.push_back(real_key("test.stop_stress_fraction", 0, 1, false, 1.0, [](Parameters& p) -> double& { return p.test.stop_stress_fraction; },
        "stop once the stress falls below this fraction of the peak"));
    k.push_back(real_key("test.stop_strain_span", 0, 0.1, false, 1.0, [](Parameters& p) -> double& { return p.test.stop_strain_span; },
        "axial strain over which the stress must stay below test.stop_stress_fraction of the peak before a compression test stops (0: at once; a weak specimen's early bursts recover)"));
    k.push_back(real_key("test.probe_strain", 0, 0.05, false, 1.0, [](Parameters& p) -> double& { return p.test.probe_strain; },
        "axial strain to which the elastic probe (calibrate's elastic stage, verify) closes the platens, seated at half of it; past the ends' seating toe (0: test.max_strain below 0.5%, else 6e-4)"));
    k.push_back(choice_key<LoadingMode>("test.loading", {{"velocity", LoadingMode::velocity}, {"incremental", LoadingMode::incremental}},
        [](Parameters& p) -> LoadingMode& { return p.test.loading; },
        "axial loading: constant platen velocity, or displacement increments held to platen balance (Sec. 3.2)"));
    k.push_back(real_key("test.strain_increment", 0, 0.01, true, 1.0, [](Parameters& p) -> double& { return p.test.strain_increment; },
        "incremental loading: first axial strain increment (enlarged x1.5 when balance comes fast)"));
    k.push_back(real_key("test.balance_tolerance", 0, 1, true, 1.0, [](Parameters& p) -> double& { return p.test.balance_tolerance; },
        "incremental loading: accept an increment when |top - bottom| / mean platen stress is below"));
    k.push_back(int_key("test.max_hold_steps", 1, 100000000, [](Parameters& p) -> int& { return p.test.max_hold_steps; },
        "incremental loading: accept an increment unbalanced after this many steps"));
    k.push_back(choice_key<LateralBoundaryKind>("test.lateral_boundary",
        {{"membrane", LateralBoundaryKind::membrane}, {"servo_wall", LateralBoundaryKind::servo_wall}},
        [](Parameters& p) -> LateralBoundaryKind& { return p.test.lateral_boundary; },
        "confinement by the membrane (Sec. 3.1) or a rigid cylinder servo-controlled to the pressure"));
    k.push_back(int_key("test.membrane_interval_steps", 1, 100000000, [](Parameters& p) -> int& { return p.test.membrane_interval; },
        "steps between re-identifications of the membrane boundary spheres (Sec. 3.1)"));
    k.push_back(choice_key<bool>("test.membrane_area", {{"initial", false}, {"current", true}},
        [](Parameters& p) -> bool& { return p.test.membrane_current_area; },
        "A_b of Eq. 6: the initial lateral area (paper) or the current, bulged one"));
    // platens
    k.push_back(choice_key<PlatenKind>("platens.type", {{"rigid", PlatenKind::rigid}, {"fem", PlatenKind::fem}},
        [](Parameters& p) -> PlatenKind& { return p.platens.type; }, "rigid walls or deformable FEM (steel) platens"));
    k.push_back(real_key("platens.friction", 0, 10, false, 1.0, [](Parameters& p) -> double& { return p.platens.friction; },
        "Coulomb friction coefficient of the platen-sphere contact"));
    using Interface = PlatenParameters::Interface;
    k.push_back(choice_key<Interface>("platens.interface",
        {{"sliding", Interface::sliding}, {"glued", Interface::glued}, {"bilateral", Interface::bilateral}},
        [](Parameters& p) -> Interface& { return p.platens.interface; },
        "sliding (frictionless/Coulomb), glued (end spheres bonded; tension tests always), bilateral (glued normal, no shear)"));
    k.push_back(real_key("platens.E_GPa", 0, 1e4, true, 1e9, [](Parameters& p) -> double& { return p.platens.E; },
        "FEM platen Young's modulus"));
    k.push_back(real_key("platens.nu", -1, 0.5, true, 1.0, [](Parameters& p) -> double& { return p.platens.nu; },
        "FEM platen Poisson's ratio"));
    k.push_back(real_key("platens.diameter_mm", 0, 1e4, false, 1e-3, [](Parameters& p) -> double& { return p.platens.diameter; },
        "FEM platen diameter (0: the specimen's; at least the specimen's)"));
    k.push_back(real_key("platens.thickness_mm", 0, 1e4, true, 1e-3, [](Parameters& p) -> double& { return p.platens.thickness; },
        "FEM platen thickness"));
    k.push_back(int_key("platens.element_degree", 1, 2, [](Parameters& p) -> int& { return p.platens.element_degree; },
        "FEM platen elements: 1 (Q1) or 2 (Q2)"));
    k.push_back(int_key("platens.refinements", 0, 5, [](Parameters& p) -> int& { return p.platens.refinements; },
        "FEM platen mesh: global refinements of the coarse cylinder"));
    k.push_back(int_key("platens.update_interval_steps", 1, 100000, [](Parameters& p) -> int& { return p.platens.update_interval; },
        "steps between updates of the FEM platen surface from the sphere forces"));
    {
      Key f;
      f.d = {"platens.mesh_file", "string", "path to a Gmsh .msh (meshes/)", "",
             "FEM platen mesh read with deal.II's GridIn (coarse; refined platens.refinements times); its size replaces diameter_mm/thickness_mm"};
      f.set = [](Parameters& p, const YAML::Node& n, const std::string& raw) {
        if (!n.IsScalar()) bad("platens.mesh_file", raw, "expected a file path");
        p.platens.mesh_file = n.as<std::string>();
      };
      f.get = [](const Parameters& p) { return nlohmann::json(p.platens.mesh_file); };
      k.push_back(f);
    }
    // output
    k.push_back(int_key("output.vtk_frames", 0, 100000, [](Parameters& p) -> int& { return p.output.vtk_frames; },
        "VTK snapshots over a test (0 = none)"));
    k.push_back(int_key("output.history_interval_steps", 1, 100000000, [](Parameters& p) -> int& { return p.output.history_interval; },
        "steps between history.csv rows"));
    k.push_back(int_key("output.checkpoint_interval_steps", 0, 2000000000L, [](Parameters& p) -> std::int64_t& { return p.output.checkpoint_interval; },
        "steps between checkpoints (DIR/checkpoint.bin, for --resume DIR; 0 = none)"));
    // effects (dem/effects.hpp): each effect declares its own keys
    for (const auto& effect : effect_catalogue())
      for (const EffectKey& e : effect->keys()) k.push_back(effect_key(effect->name(), e));
    return k;
  }();
  return all;
}

const Key* find_key(const std::string& name) {
  for (const Key& k : keys())
    if (k.d.key == name) return &k;
  return nullptr;
}

std::string known_keys_in(const std::string& section) {
  std::string out;
  for (const Key& k : keys())
    if (k.d.key.rfind(section + ".", 0) == 0) out += (out.empty() ? "" : ", ") + k.d.key.substr(section.size() + 1);
  return out;
}

void apply(Parameters& p, const std::string& name, const YAML::Node& value, const std::string& raw) {
  const Key* k = find_key(name);
  if (!k) {
    const std::string section = name.substr(0, name.find('.'));
    const std::string known = known_keys_in(section);
    if (known.empty())
      throw InputError("unknown input section '" + section +
                       "' (valid: specimen, contact, integration, test, platens, output, effects)");
    throw InputError("unknown input key '" + name + "' (valid in " + section + ": " + known + ")");
  }
  k->set(p, value, raw);
}

}  // namespace

Parameters read_parameters(const std::string& path, const std::vector<std::string>& overrides) {
  Parameters p;
  if (!path.empty()) {
    YAML::Node root;
    try {
      root = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
      throw InputError("input file '" + path + "' cannot be opened");
    } catch (const YAML::Exception& e) {
      throw InputError("input file '" + path + "' is not valid YAML/JSON: " + e.msg + " (line " +
                       std::to_string(e.mark.line + 1) + ")");
    }
    if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    if (!root.IsMap()) throw InputError("input file '" + path + "': expected a map of sections");
    for (const auto& sec : root) {
      const std::string section = sec.first.as<std::string>();
      if (!sec.second.IsMap())
        throw InputError("input section '" + section + "' in '" + path + "': expected a map of keys");
      for (const auto& kv : sec.second) {
        const std::string name = section + "." + kv.first.as<std::string>();
        std::string raw = kv.second.IsScalar() ? kv.second.as<std::string>() : std::string("<not a scalar>");
        apply(p, name, kv.second, raw);
      }
    }
  }
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || o.find('.') == std::string::npos || o.find('.') > eq)
      throw InputError("--set '" + o + "': expected section.key=value");
    const std::string name = o.substr(0, eq), raw = o.substr(eq + 1);
    YAML::Node v;
    try {
      v = YAML::Load(raw);
    } catch (const YAML::Exception&) {
      v = YAML::Node(raw);
    }
    if (!v.IsScalar()) v = YAML::Node(raw);
    apply(p, name, v, raw);
  }
  if (p.specimen.packing == PackingKind::random && p.specimen.file.empty() && p.specimen.particles < 10)
    throw InputError("input key 'specimen.particles' = '" + std::to_string(p.specimen.particles) +
                     "': a random packing needs at least 10 spheres");
  if (p.platens.diameter != 0.0 && p.platens.diameter < p.specimen.diameter)
    throw InputError("input key 'platens.diameter_mm' = '" + std::to_string(p.platens.diameter * 1e3) +
                     "': a platen must be at least as wide as the specimen (specimen.diameter_mm = " +
                     std::to_string(p.specimen.diameter * 1e3) + "), or 0 for the same");
  if (const std::string why = invalid_effects(p); !why.empty()) throw InputError(why);
  if (!p.platens.mesh_file.empty() && !std::ifstream(p.platens.mesh_file))
    throw InputError("input key 'platens.mesh_file' = '" + p.platens.mesh_file +
                     "': the file cannot be opened (valid: a Gmsh .msh of a platen, e.g. meshes/platen_d16_t10.msh)");
  return p;
}

std::vector<KeyDescription> describe_keys() {
  std::vector<KeyDescription> out;
  for (const Key& k : keys()) out.push_back(k.d);
  return out;
}

std::string parameters_as_json(const Parameters& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const Key& k : keys()) {
    const std::string section = k.d.key.substr(0, k.d.key.find('.'));
    j[section][k.d.key.substr(section.size() + 1)] = k.get(p);
  }
  return j.dump();
}

}  // namespace dem
