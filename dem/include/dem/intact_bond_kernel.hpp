// The step's forces of intact bonds in their elastic range, vectorised across contacts.
//
// In a bonded specimen before failure nearly every contact is an intact bond far from its
// strength, with a contact normal that turns by far less than a milliradian per step. For those
// the law of contact_law.hpp reduces to straight-line arithmetic: Eq. 1, Eq. 2 with the
// small-angle forms of the shear-vector carry (the same series contact_law.hpp switches to below
// its thresholds), and the strength checks of Eqs. 4-5 as tests only. Written on plain doubles
// (no Eigen temporaries) and without branches, the compiler evaluates it eight contacts at a time
// (AVX-512) with gathers of the sphere data; blocks of eight with only 8-byte values in the body
// keep it at eight lanes (see the loop).
//
// Every contact the kernel cannot finish keeps its history and is flagged: not intact, a strength
// reached (a failure to handle), a rotation above the small-angle thresholds, dashpots on. The
// caller runs the full law (apply_contact_law) on the flagged ones, so the physics stays in
// contact_law.hpp and the kernel is only its fast path; both agree to round-off (tested).
#pragma once

#include "dem/contact_list.hpp"
#include "dem/particles.hpp"

#include <cstdint>

namespace dem {

// Contacts [k0, k1) of `c`. For each: either its new shear displacement, normal, force_on_b,
// moment_direction, distance and failure (none) are written and needs_full_law[k] = 0,
// or its history (shear displacement, normal, state) is left as it was, needs_full_law[k] = 1,
// and its outputs (force_on_b ... failure) hold scratch values the full law must overwrite.
// Returns whether a finished contact's overlap passed overlap_limit (as the full path's check).
bool intact_bond_forces(const Particles& s, ContactList& c, std::int64_t k0, std::int64_t k1, double dt,
                        double overlap_limit, std::uint8_t* needs_full_law);

}  // namespace dem
