#include "dem/uniaxial_test.hpp"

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

TestResult run_uniaxial_compression(Simulation& sim, const Parameters& p, TestObserver* observer) {
  const auto t0 = std::chrono::steady_clock::now();
  Particles& s = sim.particles();
  double z_lo = 1e300, z_hi = -1e300;
  for (std::size_t i = 0; i < s.size(); ++i) {
    z_lo = std::min(z_lo, s.position[i].z() - s.radius[i]);
    z_hi = std::max(z_hi, s.position[i].z() + s.radius[i]);
  }
  const double radius = 0.5 * p.specimen.diameter;
  TestResult r;
  r.height0 = z_hi - z_lo;
  r.area0 = pi * radius * radius;
  r.n_particles = s.size();
  r.n_bonds_initial = sim.n_bonds();

  const double e = p.contact.E_c, a = p.contact.ks_kn, mu = p.platens.friction;
  const std::size_t bottom = sim.add_wall(make_plane(Vec3(0, 0, z_lo), Vec3::UnitZ(), e, a, mu));
  const std::size_t top = sim.add_wall(make_plane(Vec3(0, 0, z_hi), -Vec3::UnitZ(), e, a, mu));
  sim.update_time_step();
  sim.walls()[top].velocity = Vec3(0, 0, -p.test.strain_rate * r.height0);
  r.time_step = sim.time_step();

  const std::vector<std::int32_t> boundary = lateral_boundary_particles(s, radius);
  const std::int64_t interval = std::max(1, p.output.history_interval);
  const double frame_strain = p.output.vtk_frames > 0 ? p.test.max_strain / p.output.vtk_frames : 0.0;
  double next_frame = 0.0;
  double peak = 0.0, strain_at_peak = 0.0;
  const std::int64_t ci_threshold = std::max<std::int64_t>(1, static_cast<std::int64_t>(0.005 * r.n_bonds_initial));
  std::vector<StressStrainPoint> curve;

  if (observer) observer->on_start(sim, r);
  const std::int64_t step0 = sim.step_count();
  while (true) {
    sim.step();
    const std::int64_t k = sim.step_count() - step0;
    const double strain = (z_hi - sim.walls()[top].point.z()) / r.height0;
    const bool sample = k % interval == 0;
    std::string stop;
    if (strain >= p.test.max_strain) stop = "max_strain";
    if (!sample && stop.empty()) continue;

    const std::vector<Wall>& w = sim.walls();
    HistoryRow row;
    row.step = sim.step_count();
    row.time = sim.time();
    row.axial_strain = strain;
    row.stress_top = w[top].force_on_wall.z() / r.area0;
    row.stress_bottom = -w[bottom].force_on_wall.z() / r.area0;
    row.lateral_strain = lateral_strain(s, boundary, radius);
    row.volumetric_strain = strain - 2.0 * row.lateral_strain;
    row.n_tensile = sim.n_failures(FailureMode::tensile);
    row.n_shear = sim.n_failures(FailureMode::shear);
    row.n_residual = sim.n_failures(FailureMode::residual);
    const Energy en = sim.energy();
    row.kinetic_energy = en.translational + en.rotational;
    row.unbalanced_force_ratio = sim.unbalanced_force_ratio();
    r.history.push_back(row);
    const double stress = 0.5 * (row.stress_top + row.stress_bottom);
    curve.push_back({strain, stress, row.lateral_strain});
    if (r.crack_initiation_stress == 0.0 && row.n_tensile + row.n_shear >= ci_threshold)
      r.crack_initiation_stress = stress;
    if (stress > peak) {
      peak = stress;
      strain_at_peak = strain;
    }
    // A stress drop counts as post-peak only once the specimen is damaged: the stress wave of the
    // first steps can dip below an early, tiny maximum.
    const bool damaged = row.n_tensile + row.n_shear >= ci_threshold;
    if (stop.empty() && damaged && peak > 0.0 && strain > strain_at_peak &&
        stress < p.test.stop_stress_fraction * peak)
      stop = "post_peak";
    if (observer) {
      observer->on_sample(sim, row, std::min(1.0, strain / p.test.max_strain));
      if (frame_strain > 0.0 && (strain >= next_frame || !stop.empty())) {
        observer->on_frame(sim, strain);
        next_frame += frame_strain;
      }
    }
    if (!stop.empty()) {
      r.stop_reason = stop;
      break;
    }
  }
  r.macro = macro_properties(curve);
  r.steps = sim.step_count() - step0;
  r.n_bonds_final = sim.n_bonds();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (observer) observer->on_finish(sim, r);
  return r;
}

}  // namespace dem
