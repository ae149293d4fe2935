#include "verification/elastic_probe.hpp"

#include "dem/bonded_specimen.hpp"
#include "dem/laboratory_test.hpp"
#include "dem/measurement.hpp"
#include "verification/strain_measures.hpp"

#include <chrono>
#include <cmath>

namespace verification {

namespace {

// The central sub-volume of the specimen (reference positions).
std::vector<char> central_region(const dem::Particles& s, double radius) {
  double z_lo = 1e300, z_hi = -1e300;
  for (std::size_t i = 0; i < s.size(); ++i) {
    z_lo = std::min(z_lo, s.reference_position[i].z());
    z_hi = std::max(z_hi, s.reference_position[i].z());
  }
  const double z_mid = 0.5 * (z_lo + z_hi), quarter = 0.25 * (z_hi - z_lo);
  std::vector<char> in(s.size(), 0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Eigen::Vector3d& x = s.reference_position[i];
    in[i] = std::abs(x.z() - z_mid) < quarter && std::hypot(x.x(), x.y()) < 0.6 * radius;
  }
  return in;
}

StrainMeasure from_tensor(const Eigen::Matrix3d& eps, double stress) {
  StrainMeasure m;
  m.axial = -eps(2, 2);
  m.lateral = 0.5 * (eps(0, 0) + eps(1, 1));
  m.E = m.axial != 0.0 ? stress / m.axial : 0.0;
  m.nu = m.axial != 0.0 ? m.lateral / m.axial : 0.0;
  return m;
}

// Best-fit strains of the particles and of the bonds in the central sub-volume.
void fit_strains(const dem::Simulation& sim, double radius, Eigen::Matrix3d& particle, Eigen::Matrix3d& contact,
                 std::size_t& n_particles, std::size_t& n_contacts) {
  const dem::Particles& s = sim.particles();
  const std::vector<char> in = central_region(s, radius);
  std::vector<Eigen::Vector3d> x0, u, l, du;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (in[i]) {
      x0.push_back(s.reference_position[i]);
      u.push_back(s.position[i] - s.reference_position[i]);
    }
  const dem::ContactList& c = sim.contacts();
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c.state[k] != dem::BondState::bonded || !in[c.a[k]] || !in[c.b[k]]) continue;
    l.push_back(s.reference_position[c.b[k]] - s.reference_position[c.a[k]]);
    du.push_back((s.position[c.b[k]] - s.reference_position[c.b[k]]) - (s.position[c.a[k]] - s.reference_position[c.a[k]]));
  }
  particle = best_fit_strain(x0, u);
  contact = contact_best_fit_strain(l, du);
  n_particles = x0.size();
  n_contacts = l.size();
}

// Section 4.1: "the identification of deformability parameters is carried out under non-failure
// condition". The strengths are lifted out of reach so no bond breaks in the probes, whatever
// E_c and K_s/K_n are swept to (at 1.5 E_c the default bonds start failing near 6e-4).
void without_failure(dem::Parameters& p) {
  p.contact.tensile_strength = 1e30;
  p.contact.cohesion = 1e30;
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

dem::Parameters elastic_probe_parameters(dem::Parameters p) {
  without_failure(p);
  p.test.type = dem::TestKind::uniaxial;
  p.test.confining_pressure = 0.0;
  p.output.vtk_frames = 0;
  if (p.test.probe_strain > 0.0) p.test.max_strain = p.test.probe_strain;
  else if (p.test.max_strain >= 5e-3) p.test.max_strain = 6e-4;
  p.test.strain_rate = std::max(p.test.strain_rate, 10.0);
  return p;
}

ElasticProbeResult elastic_compression(const dem::Particles& packing, dem::Parameters p,
                                       const dem::DeformablePlatenFactory& deformable, double equilibrium_ratio,
                                       std::int64_t max_hold_steps) {
  const auto t0 = std::chrono::steady_clock::now();
  p = elastic_probe_parameters(p);
  const double seat_strain = 0.5 * p.test.max_strain;
  dem::Parameters seat = p;
  seat.test.max_strain = seat_strain;
  auto sim = dem::make_bonded_simulation(packing, seat);
  dem::LaboratoryTest test(*sim, seat, deformable);
  const dem::TestResult loading = test.run();
  ElasticProbeResult r;
  for (const dem::HistoryRow& row : loading.history) {
    r.curve_strain.push_back(row.axial_strain);
    r.curve_stress.push_back(0.5 * (row.stress_top + row.stress_bottom));
  }
  // Walls 0 and 1 are the protocol's bottom and top platens.
  std::vector<dem::Wall>& w = sim->walls();
  const double area = loading.area0, radius = 0.5 * p.specimen.diameter, h0 = loading.height0;
  auto hold = [&]() {
    w[1].velocity.setZero();
    for (std::int64_t k = 0; k < max_hold_steps; k += 100) {
      sim->run(100);
      r.hold_steps += 100;
      const double top = w[1].force_on_wall.z() / area, bottom = -w[0].force_on_wall.z() / area;
      r.unbalanced_force_ratio = sim->unbalanced_force_ratio();
      if (r.unbalanced_force_ratio < equilibrium_ratio && std::abs(top - bottom) < 0.5e-3 * std::abs(top + bottom)) break;
    }
    return 0.5 * (w[1].force_on_wall.z() - w[0].force_on_wall.z()) / area;
  };
  const dem::Particles& s = sim->particles();
  const auto boundary = dem::lateral_boundary_particles(s, radius);
  auto height = [&]() { return w[1].point.z() - w[0].point.z(); };
  // State A: seated at half the strain, in equilibrium; its positions become the reference.
  const double stress_a = hold();
  const double h_a = height();
  sim->particles().reference_position = s.position;
  const dem::AxialGauge gauge = dem::axial_gauge(s, 0.5);
  // State B: the platens close by as much again, then equilibrium.
  const double target = h0 * (1.0 - p.test.max_strain);
  w[1].velocity = Eigen::Vector3d(0, 0, -p.test.strain_rate * h0);
  while (height() > target) {
    sim->step();
    ++r.loading_steps;
    if (r.loading_steps % std::max(1, p.output.history_interval) == 0) {
      r.curve_strain.push_back((h0 - height()) / h0);
      r.curve_stress.push_back(0.5 * (w[1].force_on_wall.z() - w[0].force_on_wall.z()) / area);
    }
  }
  r.loading_steps += loading.steps;
  const double stress_b = hold();
  r.axial_stress = stress_b;
  const double d_stress = stress_b - stress_a;
  Eigen::Matrix3d e_platen = Eigen::Matrix3d::Zero();
  e_platen(2, 2) = -(h_a - height()) / h0;
  // The boundary spheres' radial strain counts from their positions at A (the reference now).
  e_platen(0, 0) = e_platen(1, 1) = dem::lateral_strain(s, boundary);
  r.platen = from_tensor(e_platen, d_stress);
  Eigen::Matrix3d e_gauge = Eigen::Matrix3d::Zero();
  e_gauge(2, 2) = -dem::gauge_axial_strain(s, gauge);
  e_gauge(0, 0) = e_gauge(1, 1) = dem::lateral_strain(s, boundary, gauge.z_lower, gauge.z_upper);
  r.gauge = from_tensor(e_gauge, d_stress);
  Eigen::Matrix3d e_particle, e_contact;
  fit_strains(*sim, radius, e_particle, e_contact, r.n_fit_particles, r.n_fit_contacts);
  r.particle_fit = from_tensor(e_particle, d_stress);
  r.contact_fit = from_tensor(e_contact, d_stress);
  r.bonds_broken = static_cast<std::int64_t>(loading.n_bonds_initial) - static_cast<std::int64_t>(sim->n_bonds());
  r.wall_s = since(t0);
  return r;
}

ConfinedResult confined_compression(const dem::Particles& packing, dem::Parameters p, double pressure,
                                    const dem::DeformablePlatenFactory& deformable) {
  const auto t0 = std::chrono::steady_clock::now();
  without_failure(p);
  p.test.type = dem::TestKind::hydrostatic;
  p.output.vtk_frames = 0;
  ConfinedResult r;
  r.pressure = pressure;
  r.balanced = true;
  double ev[2] = {0.0, 0.0}, ev_fit[2] = {0.0, 0.0};
  const double level[2] = {0.5 * pressure, pressure};
  // Two tests from the same unloaded packing, to p / 2 and to p: the increment between them leaves
  // out the seating of the rough ends and sides, as the uniaxial probe does.
  for (int k = 0; k < 2; ++k) {
    p.test.confining_pressure = level[k];
    auto sim = dem::make_bonded_simulation(packing, p);
    dem::LaboratoryTest test(*sim, p, deformable);
    const dem::TestResult t = test.run();
    r.balanced = r.balanced && t.stop_reason == "confined";
    if (!t.history.empty()) ev[k] = t.history.back().volumetric_strain;
    Eigen::Matrix3d e_particle, e_contact;
    std::size_t np = 0, nc = 0;
    fit_strains(*sim, 0.5 * p.specimen.diameter, e_particle, e_contact, np, nc);
    ev_fit[k] = -e_particle.trace();
    r.steps += t.steps;
  }
  r.volumetric_strain = ev[1] - ev[0];
  r.volumetric_strain_fit = ev_fit[1] - ev_fit[0];
  r.bulk_modulus = r.volumetric_strain > 0.0 ? 0.5 * pressure / r.volumetric_strain : 0.0;
  r.wall_s = since(t0);
  return r;
}

BondFabric bond_fabric(const dem::Particles& packing, const dem::Parameters& p) {
  const auto sim = dem::make_bonded_simulation(packing, p);
  const dem::ContactList& c = sim->contacts();
  const dem::Particles& s = sim->particles();
  BondFabric f;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c.state[k] != dem::BondState::bonded) continue;
    const Eigen::Vector3d d = s.position[c.b[k]] - s.position[c.a[k]];
    f.normals.push_back(d.normalized());
    f.lengths.push_back(d.norm());
    f.kn.push_back(c.kn(k));
    f.ks.push_back(c.ks(k));
  }
  f.volume = dem::pi * 0.25 * p.specimen.diameter * p.specimen.diameter * p.specimen.height;
  return f;
}

}  // namespace verification
