// The step's forces of the contacts whose law is straight-line arithmetic, vectorised across contacts.
//
// In a bonded specimen most contacts, at any time, are either intact bonds far from their strength
// or broken contacts pressed together (compression only, Coulomb friction), each with a contact
// normal that turns by far less than a milliradian per step. For those the law of contact_law.hpp
// reduces to straight-line arithmetic: Eq. 1, Eq. 2 with the small-angle forms of the shear-vector
// carry (the same series contact_law.hpp switches to below its thresholds), the strength checks of
// Eqs. 4-5 as tests only, and for a broken contact the Coulomb slide at its limit (Sec. 2.3) or,
// opened, no force. With the effect bond_moments a bond's bending and twisting springs are
// advanced as advance_bond_moment does (the same small-angle carry as u_s's), and their rim loads
// enter the strength tests (stop 39: before, every contact of such a run took the scalar full
// law, and its laboratory tests cost 2-2.7x as much). Written on plain doubles (no Eigen temporaries) and without branches, the
// compiler evaluates it eight contacts at a time (AVX-512) with gathers of the sphere data; blocks
// of eight with only 8-byte values in the body keep it at eight lanes (see the loop).
//
// Why broken contacts too (issue 13): a laboratory test spends most of its steps after crack
// initiation, when most bonds have failed (the LdB set at p = 10 MPa: 10,730 of 16,124 by the
// stop), and the full law on each of them had cost as much as the kernel on every contact.
//
// Every contact the kernel cannot finish keeps its history and is flagged: a strength reached (a
// failure to handle), a change of state (a tension-broken contact's first slip, Sec. 5 stage III;
// an opened contact past its release distance; a separated pair that touches), a rotation above
// the small-angle thresholds, rolling resistance on a broken contact. A separated pair out of
// touch is finished here (no force, history kept). The caller runs the full law
// (apply_contact_law) on the flagged ones, so the physics stays in contact_law.hpp and the kernel
// is only its fast path; both agree to round-off (tested).
//
// A block without a broken contact (every block before crack initiation, unless a pair has come
// within its new-contact distance) runs the intact-bond kernel alone, as before stop 37 bit for
// bit: the broken contacts' selects cost ~8% of a step where nothing needs them. Its separated
// pairs then go to the full law, which leaves them at once.
#pragma once

#include "dem/contact_list.hpp"
#include "dem/particles.hpp"

#include <cstdint>

namespace dem {

// What the kernel needs beyond the list's own constants.
struct ContactKernelSettings {
  double dt = 0.0;                 // s
  double overlap_limit = 0.0;      // (D_eq - d) / D_eq past which a contact overlaps too far
  double release_factor = 1.0;     // new_contact_distance_factor: a new contact's D_eq over R_A + R_B
  bool broken_contacts = true;     // false: broken contacts go to the full law (rolling resistance)
  bool bond_moments = false;       // the list's bonds carry moment springs (effect bond_moments)
};

// Contacts [k0, k1) of `c`. For each: either its new shear displacement, normal, force_on_b,
// moment_direction, distance and failure (none) are written and needs_full_law[k] = 0 (a
// separated pair out of touch keeps its history and distance, with zero force), or its history
// (shear displacement, normal, state) is left as it was, needs_full_law[k] = 1, and its outputs
// (force_on_b ... failure) hold scratch values the full law must overwrite. Returns whether a
// finished contact's overlap passed the limit (as the full path's check).
bool contact_kernel_forces(const Particles& s, ContactList& c, std::int64_t k0, std::int64_t k1,
                           const ContactKernelSettings& settings, std::uint8_t* needs_full_law);

}  // namespace dem
