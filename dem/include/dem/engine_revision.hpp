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
#pragma once

namespace dem {

inline constexpr int engine_revision = 2;

}  // namespace dem
