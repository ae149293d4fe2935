#include "dem/laboratory_test.hpp"

#include "dem/membrane.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace dem {

std::unique_ptr<Simulation> make_bonded_simulation(Particles s, const Parameters& p) {
  s.velocity.assign(s.size(), Vec3::Zero());
  s.angular_velocity.assign(s.size(), Vec3::Zero());
  s.reference_position = s.position;
  ContactList bonds = bond_within_interaction_range(p.contact, s);
  return std::make_unique<Simulation>(std::move(s), std::move(bonds), p);
}

Eigen::Matrix3d average_stress(const Simulation& sim, const std::vector<char>& in_region, double volume) {
  const Particles& s = sim.particles();
  const ContactList& c = sim.contacts();
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c.state[k] == BondState::separated || !in_region[c.a[k]] || !in_region[c.b[k]]) continue;
    const Vec3 l = s.position[c.b[k]] - s.position[c.a[k]];
    sigma -= l * c.force_on_b[k].transpose();  // a stretched bond pulls b towards a: tension > 0
  }
  return sigma / volume;
}

namespace {

struct Frame {
  std::size_t bottom = 0, top = 0;
  double radius = 0.0;  // nominal specimen radius
  double area0 = 0.0;   // nominal cross-section
};

Frame add_platens(Simulation& sim, const Parameters& p, bool glued) {
  const Particles& s = sim.particles();
  double z_lo = 1e300, z_hi = -1e300, r_mean = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    z_lo = std::min(z_lo, s.position[i].z() - s.radius[i]);
    z_hi = std::max(z_hi, s.position[i].z() + s.radius[i]);
    r_mean += s.radius[i];
  }
  r_mean /= static_cast<double>(s.size());
  Frame f;
  f.radius = 0.5 * p.specimen.diameter;
  f.area0 = pi * f.radius * f.radius;
  const double e = p.contact.E_c, a = p.contact.ks_kn, mu = p.platens.friction;
  Wall bottom = make_plane(Vec3(0, 0, z_lo), Vec3::UnitZ(), e, a, mu);
  Wall top = make_plane(Vec3(0, 0, z_hi), -Vec3::UnitZ(), e, a, mu);
  if (glued) {  // Section 4.4: the specimen-platen interface must not fail
    const double reach = (p.contact.interaction_range - 1.0) * r_mean;
    bottom.glue(s, reach);
    top.glue(s, reach);
  }
  f.bottom = sim.add_wall(std::move(bottom));
  f.top = sim.add_wall(std::move(top));
  return f;
}

double gap(const Simulation& sim, const Frame& f) {
  return sim.walls()[f.top].point.z() - sim.walls()[f.bottom].point.z();
}

// Fills a history row; `strain_ref_height` and the reference positions define the strains.
HistoryRow sample(const Simulation& sim, const Frame& f, int stage, double pressure, double strain_ref_height,
                  const std::vector<std::int32_t>& boundary) {
  const std::vector<Wall>& w = sim.walls();
  const Particles& s = sim.particles();
  HistoryRow row;
  row.stage = stage;
  row.step = sim.step_count();
  row.time = sim.time();
  row.confining_pressure = pressure;
  const double h = gap(sim, f);
  row.axial_strain = (strain_ref_height - h) / strain_ref_height;
  row.stress_top = w[f.top].force_on_wall.z() / f.area0;
  row.stress_bottom = -w[f.bottom].force_on_wall.z() / f.area0;
  row.lateral_strain = lateral_strain(s, boundary, f.radius);
  row.volumetric_strain = row.axial_strain - 2.0 * row.lateral_strain;
  const double r_now = f.radius * (1.0 + row.lateral_strain);
  static thread_local std::vector<char> everyone;
  everyone.assign(s.size(), 1);
  const Eigen::Matrix3d sigma = average_stress(sim, everyone, pi * r_now * r_now * h);
  row.love_axial_stress = -sigma(2, 2);
  row.love_lateral_stress = -0.5 * (sigma(0, 0) + sigma(1, 1));
  row.n_tensile = sim.n_failures(FailureMode::tensile);
  row.n_shear = sim.n_failures(FailureMode::shear);
  row.n_residual = sim.n_failures(FailureMode::residual);
  const Energy en = sim.energy();
  row.kinetic_energy = en.translational + en.rotational;
  row.unbalanced_force_ratio = sim.unbalanced_force_ratio();
  return row;
}

// Section 3.2: "the confining pressure is first applied to all boundary particles (all-around
// pressure) to reach an equilibrium state". The membrane pressure is ramped to p while both platens
// are servo-controlled to the same stress; then p is held until both platens carry p within 1% and
// the assembly is in equilibrium.
void confine(Simulation& sim, const Frame& f, Membrane& membrane, const Parameters& p, TestResult& r,
             TestObserver* observer) {
  const double target = p.test.confining_pressure;
  const double h0 = gap(sim, f);
  const double dt = sim.time_step();
  // Servo gain: a stress error is corrected by about 0.2% per step through a specimen of modulus
  // ~E_c, slow enough for the specimen to follow.
  const double gain = 2e-3 * h0 / (p.contact.E_c * dt);
  const std::int64_t ramp = std::max<std::int64_t>(
      2000, static_cast<std::int64_t>(3.0 * target / p.contact.E_c / p.test.strain_rate / dt));
  const std::int64_t max_hold = 200000;
  const std::int64_t interval = std::max(1, p.output.history_interval);
  const std::vector<std::int32_t>* boundary = &membrane.boundary();
  std::vector<Wall>& w = sim.walls();
  int balanced_checks = 0;
  for (std::int64_t k = 1; k <= ramp + max_hold; ++k) {
    const double pk = target * std::min(1.0, static_cast<double>(k) / ramp);
    membrane.set_pressure(pk);
    const double s_top = w[f.top].force_on_wall.z() / f.area0;
    const double s_bot = -w[f.bottom].force_on_wall.z() / f.area0;
    w[f.top].velocity = Vec3(0, 0, -gain * (pk - s_top));
    w[f.bottom].velocity = Vec3(0, 0, gain * (pk - s_bot));
    sim.step();
    if (k % interval == 0) {
      HistoryRow row = sample(sim, f, 0, pk, h0, *boundary);
      r.history.push_back(row);
      if (observer) observer->on_sample(sim, row, std::min(1.0, static_cast<double>(k) / ramp) * 0.1);
      if (k >= ramp) {
        const bool ok = std::abs(row.stress_top - target) < 0.01 * target &&
                        std::abs(row.stress_bottom - target) < 0.01 * target && row.unbalanced_force_ratio < 1e-2;
        balanced_checks = ok ? balanced_checks + 1 : 0;
        if (balanced_checks >= 3) break;
      }
    }
  }
  w[f.top].velocity.setZero();
  w[f.bottom].velocity.setZero();
  r.confinement_steps = sim.step_count();
  if (balanced_checks < 3) r.stop_reason = "confinement_not_balanced";
  if (!r.history.empty()) {
    const HistoryRow& last = r.history.back();
    if (last.volumetric_strain > 0.0) r.bulk_modulus = target / last.volumetric_strain;
  }
}

}  // namespace

TestResult run_laboratory_test(Simulation& sim, const Parameters& p, TestObserver* observer) {
  const auto t0 = std::chrono::steady_clock::now();
  const TestKind kind = p.test.type;
  const bool tension = kind == TestKind::tension;
  const bool confined = kind == TestKind::triaxial || kind == TestKind::hydrostatic;
  Particles& s = sim.particles();
  TestResult r;
  r.n_particles = s.size();
  r.n_bonds_initial = sim.n_bonds();
  r.confining_pressure = confined ? p.test.confining_pressure : 0.0;
  const Frame f = add_platens(sim, p, tension);
  sim.update_time_step();
  r.time_step = sim.time_step();
  r.area0 = f.area0;
  const std::int64_t step0 = sim.step_count();
  if (observer) observer->on_start(sim, r);

  std::shared_ptr<Membrane> membrane;
  if (confined) {
    const double lateral_area = 2.0 * pi * f.radius * gap(sim, f);  // A_b: initial lateral area
    membrane = std::make_shared<Membrane>(0.0, lateral_area, p.test.membrane_interval, p.test.membrane_current_area);
    sim.add_hook(membrane);
    confine(sim, f, *membrane, p, r, observer);
    r.membrane_area = membrane->area_used();
  }

  if (kind != TestKind::hydrostatic) {
    // Axial loading: strains count from here, as in the laboratory curves.
    s.reference_position = s.position;
    const double h0 = gap(sim, f);
    r.height0 = h0;
    const double sign = tension ? -1.0 : 1.0;  // +1: compression
    sim.walls()[f.top].velocity = Vec3(0, 0, -sign * p.test.strain_rate * h0);
    const std::vector<std::int32_t> fixed_boundary = lateral_boundary_particles(s, f.radius);
    const std::int64_t interval = std::max(1, p.output.history_interval);
    const double frame_strain = p.output.vtk_frames > 0 ? p.test.max_strain / p.output.vtk_frames : 0.0;
    double next_frame = 0.0, peak = 0.0, strain_at_peak = 0.0, love_at_peak = 0.0;
    const std::int64_t bonds0 = static_cast<std::int64_t>(sim.n_bonds());
    const std::int64_t ci_threshold = std::max<std::int64_t>(1, static_cast<std::int64_t>(0.005 * bonds0));
    const std::int64_t failures0 = sim.n_failures(FailureMode::tensile) + sim.n_failures(FailureMode::shear);
    const double pressure = r.confining_pressure;
    std::vector<StressStrainPoint> curve;
    const std::int64_t axial0 = sim.step_count();
    const bool incremental = p.test.loading == LoadingMode::incremental;
    if (incremental) sim.walls()[f.top].velocity.setZero();
    double increment = p.test.strain_increment * h0;
    Wall& top = sim.walls()[f.top];
    const Wall& bottom = sim.walls()[f.bottom];
    while (true) {
      if (incremental) {
        // Section 3.2: "the top-end displacement is increased by a certain amount, and this
        // displacement is then kept constant until the system reaches equilibrium", judged by the
        // balance of the two platen stresses.
        sim.translate_wall(f.top, Vec3(0, 0, -sign * increment));
        int held = 0;
        bool balanced = false;
        while (held < p.test.max_hold_steps) {
          sim.step();
          ++held;
          const double st = top.force_on_wall.z(), sb = -bottom.force_on_wall.z();
          const double mean = 0.5 * std::abs(st + sb);
          if (held >= 10 && mean > 0.0 && std::abs(st - sb) < p.test.balance_tolerance * mean) {
            balanced = true;
            break;
          }
        }
        ++r.increments;
        if (!balanced) ++r.unbalanced_increments;
        if (balanced && held < 100) increment = std::min(1.5 * increment, 5.0 * p.test.strain_increment * h0);
      } else {
        sim.step();
      }
      const std::int64_t k = sim.step_count() - axial0;
      const double strain = sign * (h0 - gap(sim, f)) / h0;  // loading strain, positive
      std::string stop;
      if (strain >= p.test.max_strain) stop = "max_strain";
      if (!incremental && k % interval != 0 && stop.empty()) continue;

      const HistoryRow row = sample(sim, f, 1, pressure, h0, membrane ? membrane->boundary() : fixed_boundary);
      r.history.push_back(row);
      const double stress = sign * 0.5 * (row.stress_top + row.stress_bottom);  // loading stress, positive
      curve.push_back({strain, stress - (tension ? 0.0 : pressure), sign * row.lateral_strain});
      const std::int64_t broken = row.n_tensile + row.n_shear - failures0;
      if (r.crack_initiation_stress == 0.0 && broken >= ci_threshold) r.crack_initiation_stress = stress;
      if (stress > peak) {
        peak = stress;
        strain_at_peak = strain;
        love_at_peak = sign * row.love_axial_stress;
      }
      // A stress drop counts as post-peak only once the specimen is damaged: the stress wave of
      // the first steps can dip below an early, tiny maximum.
      if (stop.empty() && broken >= ci_threshold && strain > strain_at_peak &&
          stress - pressure < p.test.stop_stress_fraction * (peak - pressure))
        stop = "post_peak";
      if (observer) {
        observer->on_sample(sim, row, std::min(1.0, strain / p.test.max_strain));
        if (frame_strain > 0.0 && (strain >= next_frame || !stop.empty())) {
          observer->on_frame(sim, strain);
          next_frame += frame_strain;
        }
      }
      if (!stop.empty()) {
        if (r.stop_reason.empty()) r.stop_reason = stop;
        break;
      }
    }
    r.macro = macro_properties(curve);
    if (!tension) r.macro.peak_stress += pressure;  // sigma_1 at the peak of the deviator
    r.peak_deviator = tension ? 0.0 : peak - pressure;
    if (tension) r.tensile_strength = peak;
    if (peak > 0.0) r.love_platen_difference = (love_at_peak - peak) / peak;
  } else if (r.stop_reason.empty()) {
    r.stop_reason = "confined";
  }
  if (membrane) {
    r.membrane_gained = membrane->gained();
    r.membrane_lost = membrane->lost();
    r.membrane_particles = membrane->boundary().size();
    r.membrane_area = membrane->area_used();
  }
  r.steps = sim.step_count() - step0;
  r.n_bonds_final = sim.n_bonds();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (observer) observer->on_finish(sim, r);
  return r;
}

}  // namespace dem
