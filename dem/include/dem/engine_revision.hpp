// Which arithmetic of the engine made a result.
//
// A laboratory test past crack initiation is chaotic: a change of the engine that moves a force at
// round-off (the order of a sum, a fast path of the law) makes a new realization of every test
// with failures, whose peaks differ by as much as the scatter between packings (stop 37: the
// 400-sphere uniaxial test of scripts/compare-builds.sh 103.9 -> 117.2 MPa; before any failure,
// where pairs touch after bonding, the elastic suite moves at round-off). Results of one
// revision reproduce bit for bit; across revisions only statistically. The evaluation histories
// of calibrate and verify --suite measured carry the revision, so --resume never appends runs of
// one revision to a history of another.
//   1: up to stop 36.
//   2: broken contacts and separated pairs in the vectorised kernel (contact_kernel.hpp, stop 37).
//   3: the bonds' moment springs in the vectorised kernel (stop 39). Only runs with the effect
//      bond_moments on changed; every other run is revision 2's bit for bit, so a history of
//      revision 2 without bond moments goes on (engine_revision_of).
#pragma once

#include "dem/parameters.hpp"

namespace dem {

inline constexpr int engine_revision = 3;  // the newest

// The revision whose arithmetic a run with these parameters has: the last one that changed such
// runs. A history is stamped with its base parameters' revision, and a run whose revision is
// newer than its history's stamp is named with its own (calibration/measured_loop.cpp), so a
// resumed history never reads back a run of an older arithmetic.
inline int engine_revision_of(const Parameters& p) {
  const auto on = [&p](const char* key) {
    const auto it = p.effects.find(key);
    return it != p.effects.end() && it->second > 0.0;
  };
  return on("bond_moments.bending_stiffness_factor") || on("bond_moments.twisting_stiffness_factor") ? 3 : 2;
}

}  // namespace dem
