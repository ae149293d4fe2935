// The sphere assembly as a structure of arrays: one array per quantity, indexed by particle.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace dem {

using Vec3 = Eigen::Vector3d;

struct Particles {
  std::vector<Vec3> position;          // m
  std::vector<Vec3> velocity;          // m/s, at the half step t - dt/2 (leapfrog)
  std::vector<Vec3> angular_velocity;  // rad/s, at the half step
  std::vector<Vec3> force;             // N, at t
  std::vector<Vec3> torque;            // N m, at t
  std::vector<Vec3> reference_position;  // m, positions when the test started (for displacement)
  std::vector<double> radius;          // m
  std::vector<double> mass;            // kg (density scaling included)
  std::vector<double> inertia;         // kg m^2, 2/5 m R^2
  std::vector<std::uint8_t> prescribed;  // 1 = velocity imposed from outside, not integrated
  std::vector<std::int32_t> broken_bonds;  // number of bonds of this particle that have failed

  std::size_t size() const { return radius.size(); }

  void resize(std::size_t n) {
    position.assign(n, Vec3::Zero());
    velocity.assign(n, Vec3::Zero());
    angular_velocity.assign(n, Vec3::Zero());
    force.assign(n, Vec3::Zero());
    torque.assign(n, Vec3::Zero());
    reference_position.assign(n, Vec3::Zero());
    radius.assign(n, 0.0);
    mass.assign(n, 0.0);
    inertia.assign(n, 0.0);
    prescribed.assign(n, 0);
    broken_bonds.assign(n, 0);
  }

  // Solid spheres of the given density times the density-scaling factor.
  void set_masses(double density, double density_scaling);
};

}  // namespace dem
