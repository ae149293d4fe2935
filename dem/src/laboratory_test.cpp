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

DeformablePlatenFactory& deformable_platen_factory() {
  static DeformablePlatenFactory f;
  return f;
}

double gap_between(const Simulation& sim, std::size_t top, std::size_t bottom) {
  return sim.walls()[top].point.z() - sim.walls()[bottom].point.z();
}

template <class IO, class R>
void result_io(IO& io, R& r) {
  io.tag("result");
  io.values(r.history);
  io.value(r.macro);
  io.value(r.confining_pressure);
  io.value(r.peak_deviator);
  io.value(r.tensile_strength);
  io.value(r.crack_initiation_stress);
  io.value(r.bulk_modulus);
  io.value(r.love_platen_difference);
  io.value(r.increments);
  io.value(r.unbalanced_increments);
  io.value(r.membrane_gained);
  io.value(r.membrane_lost);
  io.value(r.membrane_particles);
  io.value(r.membrane_area);
  io.value(r.steps);
  io.value(r.confinement_steps);
  io.value(r.wall_s);
  io.value(r.time_step);
  io.value(r.height0);
  io.value(r.gauge_length);
  io.value(r.area0);
  io.value(r.n_particles);
  io.value(r.n_bonds_initial);
  io.value(r.n_bonds_final);
  io.value(r.stop_reason);
}

template <class IO, class P>
void progress_io(IO& io, P& g) {
  io.tag("progress");
  io.value(g.stage);
  io.value(g.k);
  io.value(g.balanced_checks);
  io.value(g.step0);
  io.value(g.axial0);
  io.value(g.h0);
  io.value(g.next_frame);
  io.value(g.peak);
  io.value(g.strain_at_peak);
  io.value(g.love_at_peak);
  io.value(g.increment);
  io.value(g.bonds0);
  io.value(g.failures0);
  io.values(g.curve);
  io.values(g.fixed_boundary);
}

}  // namespace

LaboratoryTest::LaboratoryTest(Simulation& sim, const Parameters& p) : sim_(sim), p_(p) {
  const Particles& s = sim.particles();
  const TestKind kind = p.test.type;
  const bool tension = kind == TestKind::tension;
  const bool confined = kind == TestKind::triaxial || kind == TestKind::hydrostatic;
  double z_lo = 1e300, z_hi = -1e300, r_mean = 0.0, outer = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    z_lo = std::min(z_lo, s.position[i].z() - s.radius[i]);
    z_hi = std::max(z_hi, s.position[i].z() + s.radius[i]);
    outer = std::max(outer, std::hypot(s.position[i].x(), s.position[i].y()) + s.radius[i]);
    r_mean += s.radius[i];
  }
  r_mean /= static_cast<double>(s.size());
  mean_radius_ = r_mean;
  radius_ = 0.5 * p.specimen.diameter;
  area0_ = pi * radius_ * radius_;
  const double e = p.contact.E_c, a = p.contact.ks_kn, mu = p.platens.friction;
  Wall bottom = make_plane(Vec3(0, 0, z_lo), Vec3::UnitZ(), e, a, mu);
  Wall top = make_plane(Vec3(0, 0, z_hi), -Vec3::UnitZ(), e, a, mu);
  using Interface = PlatenParameters::Interface;
  if (tension || p.platens.interface != Interface::sliding) {  // Section 4.4: the interface must not fail
    const double reach = (p.contact.interaction_range - 1.0) * r_mean;
    bottom.glue(s, reach);
    top.glue(s, reach);
    bottom.glue_shear = top.glue_shear = tension || p.platens.interface == Interface::glued;
  }
  bottom_ = sim.add_wall(std::move(bottom));
  top_ = sim.add_wall(std::move(top));
  if (p.platens.type == PlatenKind::fem) {
    if (!deformable_platen_factory())
      throw std::runtime_error("platens.type: fem needs the FEM coupling, which this program does not link");
    for (const std::size_t w : {bottom_, top_}) {
      platen_hooks_.push_back(deformable_platen_factory()(sim, w, p));
      sim.add_hook(platen_hooks_.back());
    }
  }
  lateral_area0_ = 2.0 * pi * radius_ * (z_hi - z_lo);  // A_b: initial lateral area
  if (confined && p.test.lateral_boundary == LateralBoundary::membrane) {
    membrane_ = std::make_shared<Membrane>(0.0, lateral_area0_, p.test.membrane_interval, p.test.membrane_current_area);
    sim.add_hook(membrane_);
  } else if (confined) {
    // Frictionless, like the membrane; it starts at the outermost sphere surface.
    lateral_wall_ = sim.add_wall(make_cylinder(Vec3::Zero(), outer, e, a, 0.0));
    has_lateral_wall_ = true;
  }
  sim.update_time_step();
  TestResult& r = result_;
  r.n_particles = s.size();
  r.n_bonds_initial = sim.n_bonds();
  r.confining_pressure = confined ? p.test.confining_pressure : 0.0;
  r.time_step = sim.time_step();
  r.area0 = area0_;
  progress_.step0 = sim.step_count();
  progress_.stage = confined ? 0 : 1;
  progress_.h0 = gap_between(sim, top_, bottom_);
  if (!confined) begin_axial();
}

LaboratoryTest::~LaboratoryTest() = default;

const std::vector<std::int32_t>& LaboratoryTest::lateral_boundary() const {
  return membrane_ ? membrane_->boundary() : progress_.fixed_boundary;
}

// Fills a history row; the height `strain_ref_height` and the reference positions define the strains.
static HistoryRow sample_row(const Simulation& sim, std::size_t top, std::size_t bottom, double area0, double radius,
                             int stage, double pressure, double strain_ref_height,
                             const std::vector<std::int32_t>& boundary, const AxialGauge& gauge) {
  const std::vector<Wall>& w = sim.walls();
  const Particles& s = sim.particles();
  HistoryRow row;
  row.stage = stage;
  row.step = sim.step_count();
  row.time = sim.time();
  row.confining_pressure = pressure;
  const double h = gap_between(sim, top, bottom);
  row.axial_strain = (strain_ref_height - h) / strain_ref_height;
  row.stress_top = w[top].force_on_wall.z() / area0;
  row.stress_bottom = -w[bottom].force_on_wall.z() / area0;
  row.lateral_strain = lateral_strain(s, boundary);
  row.volumetric_strain = row.axial_strain - 2.0 * row.lateral_strain;
  row.gauge_axial_strain = gauge_axial_strain(s, gauge);
  row.gauge_lateral_strain = lateral_strain(s, boundary, gauge.z_lower, gauge.z_upper);
  const double r_now = radius * (1.0 + row.lateral_strain);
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

// The rigid lateral wall follows the confining pressure: its radius grows while the spheres press
// on it harder than p and shrinks while they press less (the servo of a conventional DEM triaxial
// cell, as in PFC). The gain makes one step correct a fifth of the stress error through the
// springs of the spheres touching the wall (at least one), with the step capped at 0.1% of a
// mean radius so that a wall out of contact closes in smoothly.
double LaboratoryTest::lateral_wall_stress() const {
  const Wall& w = sim_.walls()[lateral_wall_];
  return w.normal_force_sum / (2.0 * pi * w.radius * gap_between(sim_, top_, bottom_));
}

void LaboratoryTest::servo_lateral_wall(double pressure) {
  Wall& w = sim_.walls()[lateral_wall_];
  const double area = 2.0 * pi * w.radius * gap_between(sim_, top_, bottom_);
  const double k_wall = pi * p_.contact.E_c * mean_radius_ * std::max(1, w.n_contacts);  // mirror-sphere springs
  const double dt = sim_.time_step();
  const double step = std::clamp(0.2 * (lateral_wall_stress() - pressure) * area / k_wall, -1e-3 * mean_radius_,
                                 1e-3 * mean_radius_);
  w.radial_velocity = step / dt;
}

// Section 3.2: "the confining pressure is first applied to all boundary particles (all-around
// pressure) to reach an equilibrium state". The lateral pressure is ramped to p while both platens
// are servo-controlled to the same stress; then p is held until both platens carry p within 1% and
// the assembly is in equilibrium.
void LaboratoryTest::confine(TestObserver* observer) {
  Progress& g = progress_;
  TestResult& r = result_;
  const double target = p_.test.confining_pressure;
  const double dt = sim_.time_step();
  const double gain = 2e-3 * g.h0 / (p_.contact.E_c * dt);
  const std::int64_t ramp = std::max<std::int64_t>(
      2000, static_cast<std::int64_t>(3.0 * target / p_.contact.E_c / p_.test.strain_rate / dt));
  const std::int64_t max_hold = 200000;
  const std::int64_t interval = std::max(1, p_.output.history_interval);
  if (has_lateral_wall_ && g.fixed_boundary.empty())
    g.fixed_boundary = lateral_boundary_particles(sim_.particles(), radius_);
  std::vector<Wall>& w = sim_.walls();
  bool balanced = false;
  while (g.k < ramp + max_hold) {
    const std::int64_t k = ++g.k;
    const double pk = target * std::min(1.0, static_cast<double>(k) / ramp);
    if (membrane_) membrane_->set_pressure(pk);
    if (has_lateral_wall_) servo_lateral_wall(pk);
    const double s_top = w[top_].force_on_wall.z() / area0_;
    const double s_bot = -w[bottom_].force_on_wall.z() / area0_;
    w[top_].velocity = Vec3(0, 0, -gain * (pk - s_top));
    w[bottom_].velocity = Vec3(0, 0, gain * (pk - s_bot));
    sim_.step();
    if (k % interval != 0) continue;
    const HistoryRow row = sample_row(sim_, top_, bottom_, area0_, radius_, 0, pk, g.h0, lateral_boundary(), gauge_);
    r.history.push_back(row);
    if (observer) observer->on_sample(sim_, row, std::min(1.0, static_cast<double>(k) / ramp) * 0.1);
    if (k >= ramp) {
      const bool lateral_ok = !has_lateral_wall_ || std::abs(lateral_wall_stress() - target) < 0.01 * target;
      const bool ok = std::abs(row.stress_top - target) < 0.01 * target &&
                      std::abs(row.stress_bottom - target) < 0.01 * target && row.unbalanced_force_ratio < 1e-2 &&
                      lateral_ok;
      g.balanced_checks = ok ? g.balanced_checks + 1 : 0;
      if (g.balanced_checks >= 3) {
        balanced = true;
        break;
      }
    }
    if (observer) observer->on_safe_point(*this);
  }
  w[top_].velocity.setZero();
  w[bottom_].velocity.setZero();
  r.confinement_steps = sim_.step_count() - g.step0;
  if (!balanced) r.stop_reason = "confinement_not_balanced";
  if (!r.history.empty()) {
    const HistoryRow& last = r.history.back();
    if (last.volumetric_strain > 0.0) r.bulk_modulus = target / last.volumetric_strain;
  }
  if (p_.test.type == TestKind::hydrostatic) {
    if (r.stop_reason.empty()) r.stop_reason = "confined";
    g.stage = 2;
  } else {
    begin_axial();
  }
}

// Axial loading: strains count from here, as in the laboratory curves.
void LaboratoryTest::begin_axial() {
  Progress& g = progress_;
  Particles& s = sim_.particles();
  s.reference_position = s.position;
  gauge_ = axial_gauge(s, 0.5);
  g.stage = 1;
  g.h0 = gap_between(sim_, top_, bottom_);
  result_.height0 = g.h0;
  result_.gauge_length = gauge_.length;
  if (!membrane_) g.fixed_boundary = lateral_boundary_particles(s, radius_);
  g.bonds0 = static_cast<std::int64_t>(sim_.n_bonds());
  g.failures0 = sim_.n_failures(FailureMode::tensile) + sim_.n_failures(FailureMode::shear);
  g.axial0 = sim_.step_count();
  g.increment = p_.test.strain_increment * g.h0;
  const double sign = p_.test.type == TestKind::tension ? -1.0 : 1.0;  // +1: compression
  const bool incremental = p_.test.loading == LoadingMode::incremental;
  sim_.walls()[top_].velocity = incremental ? Vec3::Zero() : Vec3(0, 0, -sign * p_.test.strain_rate * g.h0);
}

void LaboratoryTest::load_axially(TestObserver* observer) {
  Progress& g = progress_;
  TestResult& r = result_;
  const bool tension = p_.test.type == TestKind::tension;
  const double sign = tension ? -1.0 : 1.0;
  const bool incremental = p_.test.loading == LoadingMode::incremental;
  const std::int64_t interval = std::max(1, p_.output.history_interval);
  const double frame_strain = p_.output.vtk_frames > 0 ? p_.test.max_strain / p_.output.vtk_frames : 0.0;
  const std::int64_t ci_threshold = std::max<std::int64_t>(1, static_cast<std::int64_t>(0.005 * g.bonds0));
  const double pressure = r.confining_pressure;
  const Wall& top = sim_.walls()[top_];
  const Wall& bottom = sim_.walls()[bottom_];
  while (true) {
    if (incremental) {
      // Section 3.2: "the top-end displacement is increased by a certain amount, and this
      // displacement is then kept constant until the system reaches equilibrium", judged by the
      // balance of the two platen stresses.
      sim_.translate_wall(top_, Vec3(0, 0, -sign * g.increment));
      int held = 0;
      bool balanced = false;
      while (held < p_.test.max_hold_steps) {
        if (has_lateral_wall_) servo_lateral_wall(pressure);
        sim_.step();
        ++held;
        const double st = top.force_on_wall.z(), sb = -bottom.force_on_wall.z();
        const double mean = 0.5 * std::abs(st + sb);
        if (held >= 10 && mean > 0.0 && std::abs(st - sb) < p_.test.balance_tolerance * mean) {
          balanced = true;
          break;
        }
      }
      ++r.increments;
      if (!balanced) ++r.unbalanced_increments;
      if (balanced && held < 100)
        g.increment = std::min(1.5 * g.increment, 5.0 * p_.test.strain_increment * g.h0);
    } else {
      if (has_lateral_wall_) servo_lateral_wall(pressure);
      sim_.step();
    }
    const std::int64_t k = sim_.step_count() - g.axial0;
    const double strain = sign * (g.h0 - gap_between(sim_, top_, bottom_)) / g.h0;  // loading strain, positive
    std::string stop;
    if (strain >= p_.test.max_strain) stop = "max_strain";
    if (!incremental && k % interval != 0 && stop.empty()) continue;

    const HistoryRow row = sample_row(sim_, top_, bottom_, area0_, radius_, 1, pressure, g.h0, lateral_boundary(), gauge_);
    r.history.push_back(row);
    const double stress = sign * 0.5 * (row.stress_top + row.stress_bottom);  // loading stress, positive
    g.curve.push_back({strain, stress - (tension ? 0.0 : pressure), sign * row.lateral_strain,
                       sign * row.gauge_axial_strain, sign * row.gauge_lateral_strain});
    const std::int64_t broken = row.n_tensile + row.n_shear - g.failures0;
    if (r.crack_initiation_stress == 0.0 && broken >= ci_threshold) r.crack_initiation_stress = stress;
    if (stress > g.peak) {
      g.peak = stress;
      g.strain_at_peak = strain;
      g.love_at_peak = sign * row.love_axial_stress;
    }
    // A stress drop counts as post-peak only once the specimen is damaged: the stress wave of
    // the first steps can dip below an early, tiny maximum.
    if (stop.empty() && broken >= ci_threshold && strain > g.strain_at_peak &&
        stress - pressure < p_.test.stop_stress_fraction * (g.peak - pressure))
      stop = "post_peak";
    if (observer) {
      observer->on_sample(sim_, row, std::min(1.0, strain / p_.test.max_strain));
      if (frame_strain > 0.0 && (strain >= g.next_frame || !stop.empty())) {
        observer->on_frame(sim_, strain);
        g.next_frame += frame_strain;
      }
    }
    if (!stop.empty()) {
      if (r.stop_reason.empty()) r.stop_reason = stop;
      break;
    }
    if (observer) observer->on_safe_point(*this);
  }
  r.macro = macro_properties(g.curve);
  if (!tension) r.macro.peak_stress += pressure;  // sigma_1 at the peak of the deviator
  r.peak_deviator = tension ? 0.0 : g.peak - pressure;
  if (tension) r.tensile_strength = g.peak;
  if (g.peak > 0.0) r.love_platen_difference = (g.love_at_peak - g.peak) / g.peak;
  g.stage = 2;
}

void LaboratoryTest::finish() {
  TestResult& r = result_;
  if (membrane_) {
    r.membrane_gained = membrane_->gained();
    r.membrane_lost = membrane_->lost();
    r.membrane_particles = membrane_->boundary().size();
    r.membrane_area = membrane_->area_used();
  }
  r.steps = sim_.step_count() - progress_.step0;
  r.n_bonds_final = sim_.n_bonds();
}

TestResult LaboratoryTest::run(TestObserver* observer) {
  const auto t0 = std::chrono::steady_clock::now();
  run_start_ = t0;
  if (observer && !resumed_) observer->on_start(sim_, result_);
  if (progress_.stage == 0) confine(observer);
  if (progress_.stage == 1) load_axially(observer);
  finish();
  result_.wall_s = wall_s_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (observer) observer->on_finish(sim_, result_);
  return result_;
}

void LaboratoryTest::save_state(StateWriter& w) const {
  w.tag("rockdem laboratory test v2");
  TestResult r = result_;
  r.wall_s = wall_s_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start_).count();
  result_io(w, r);
  progress_io(w, progress_);
  w.value(membrane_ != nullptr);
  if (membrane_) membrane_->save_state(w);
  sim_.save_state(w);
}

void LaboratoryTest::load_state(StateReader& r) {
  r.tag("rockdem laboratory test v2");
  result_io(r, result_);
  progress_io(r, progress_);
  bool has_membrane = false;
  r.value(has_membrane);
  if (has_membrane != (membrane_ != nullptr))
    throw std::runtime_error("checkpoint: it was written by a test with another lateral boundary");
  if (membrane_) membrane_->load_state(r);
  sim_.load_state(r);
  // The gauge is a function of the reference positions, which the simulation state carries.
  if (progress_.stage >= 1) gauge_ = axial_gauge(sim_.particles(), 0.5);
  wall_s_before_ = result_.wall_s;
  resumed_ = true;
}

void register_deformable_platens(DeformablePlatenFactory factory) { deformable_platen_factory() = std::move(factory); }

TestResult run_laboratory_test(Simulation& sim, const Parameters& p, TestObserver* observer) {
  LaboratoryTest test(sim, p);
  return test.run(observer);
}

}  // namespace dem
