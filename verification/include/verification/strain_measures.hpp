// Strain of a particle assembly measured from the particles themselves, beside the platen strain
// (issue 5, case 2): the least-squares (best-fit) affine map of a set of displacements,
//   minimise sum_p | u_p - (a + H x_p) |^2        (particle centres in a sub-volume), or
//   minimise sum_c | du_c - H l_c |^2             (contacts: relative displacement against branch vector),
// and the strain is the symmetric part of H. For contacts H = (sum du l^T)(sum l l^T)^-1 (Liao et
// al. 1997's best-fit strain of the contact displacements); for particles the same with positions
// taken about their centroid, which removes a. A rigid rotation has antisymmetric H: zero strain.
// Tension positive. Needs at least three non-coplanar points or branch vectors.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace verification {

// Particle centres x0 (reference, m) and their displacements u (m).
Eigen::Matrix3d best_fit_strain(const std::vector<Eigen::Vector3d>& x0, const std::vector<Eigen::Vector3d>& u);

// Branch vectors l (reference, m, from a to b) and relative displacements du = u_b - u_a (m).
Eigen::Matrix3d contact_best_fit_strain(const std::vector<Eigen::Vector3d>& l, const std::vector<Eigen::Vector3d>& du);

}  // namespace verification
