#include "dem/axial_loading.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

namespace {

class VelocityLoading : public AxialLoading {
public:
  VelocityLoading(double strain_rate, std::int64_t interval) : strain_rate_(strain_rate), interval_(interval) {}
  const char* name() const override { return "velocity"; }
  void begin(Simulation& sim, const Platens& platens, double h0, double direction) override {
    sim.walls()[platens.top].velocity = Vec3(0, 0, -direction * strain_rate_ * h0);
    step0_ = sim.step_count();
  }
  bool advance(Simulation& sim, const Platens&, LateralBoundary& lateral, double pressure) override {
    lateral.hold_pressure(sim, pressure);
    sim.step();
    return (sim.step_count() - step0_) % interval_ == 0;
  }
  void save_state(StateWriter& w) const override { w.value(step0_); }
  void load_state(StateReader& r) override { r.value(step0_); }

private:
  double strain_rate_;
  std::int64_t interval_;
  std::int64_t step0_ = 0;
};

class IncrementalLoading : public AxialLoading {
public:
  explicit IncrementalLoading(const TestParameters& t) : t_(t) {}
  const char* name() const override { return "incremental"; }
  void begin(Simulation& sim, const Platens& platens, double h0, double direction) override {
    sim.walls()[platens.top].velocity = Vec3::Zero();
    direction_ = direction;
    increment_ = t_.strain_increment * h0;
    max_increment_ = 5.0 * t_.strain_increment * h0;
  }
  bool advance(Simulation& sim, const Platens& platens, LateralBoundary& lateral, double pressure) override {
    sim.translate_wall(platens.top, Vec3(0, 0, -direction_ * increment_));
    const Wall& top = sim.walls()[platens.top];
    const Wall& bottom = sim.walls()[platens.bottom];
    int held = 0;
    bool balanced = false;
    while (held < t_.max_hold_steps) {
      lateral.hold_pressure(sim, pressure);
      sim.step();
      ++held;
      const double st = top.force_on_wall.z(), sb = -bottom.force_on_wall.z();
      const double mean = 0.5 * std::abs(st + sb);
      if (held >= 10 && mean > 0.0 && std::abs(st - sb) < t_.balance_tolerance * mean) {
        balanced = true;
        break;
      }
    }
    ++increments_;
    if (!balanced) ++unbalanced_;
    if (balanced && held < 100) increment_ = std::min(1.5 * increment_, max_increment_);
    return true;
  }
  std::int64_t increments() const override { return increments_; }
  std::int64_t unbalanced_increments() const override { return unbalanced_; }
  void save_state(StateWriter& w) const override {
    w.value(direction_);
    w.value(increment_);
    w.value(max_increment_);
    w.value(increments_);
    w.value(unbalanced_);
  }
  void load_state(StateReader& r) override {
    r.value(direction_);
    r.value(increment_);
    r.value(max_increment_);
    r.value(increments_);
    r.value(unbalanced_);
  }

private:
  TestParameters t_;
  double direction_ = 1.0;
  double increment_ = 0.0, max_increment_ = 0.0;  // m
  std::int64_t increments_ = 0, unbalanced_ = 0;
};

}  // namespace

std::unique_ptr<AxialLoading> make_axial_loading(const Parameters& p) {
  if (p.test.loading == LoadingMode::incremental) return std::make_unique<IncrementalLoading>(p.test);
  return std::make_unique<VelocityLoading>(p.test.strain_rate, std::max(1, p.output.history_interval));
}

}  // namespace dem
