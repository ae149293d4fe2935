// Case 1 of the elastic suite, the contact law on two bonded spheres through the whole engine
// (kinematically driven, no damping), measured at the input parameters and compared by the suite
// with the paper's closed forms:
//   K_n = pi E_c D_eq / 4 (Eq. 1), from a normal approach;
//   K_s = (K_s/K_n) K_n (Eq. 2), from a tangential slide of the contact plane;
//   the tensile force at which the bond breaks, T A_c with A_c = pi ((Ra + Rb) / 2)^2 (Eq. 4),
//   found by stretching to 99.9% of it, then in steps of 1e-5 of the limit's elongation.
#pragma once

#include "dem/parameters.hpp"

namespace verification {

struct TwoSphereResult {
  double radius = 0.0, equilibrium_distance = 0.0;  // m
  double normal_stiffness = 0.0;   // N/m, measured force / approach
  double shear_stiffness = 0.0;    // N/m, measured tangential force / slide
  double tensile_break_force = 0.0;  // N, the last tensile force carried before the bond broke
  double break_step_force = 0.0;     // N, force increment per stretching step (resolution)
};

TwoSphereResult two_sphere_case(const dem::Parameters& p);

}  // namespace verification
