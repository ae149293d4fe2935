// The laboratory tests (Sections 3.2, 4.4) in one table: each a named sequence of stages with its
// set-up, the direction its axial stage loads and what its peak is. LaboratoryTest
// (dem/laboratory_test.hpp) runs the stages; the input (test.type), the summary and the program
// take the names from here. A new test is a row here, and a stage of its own if it needs one.
//   stage confinement   lateral pressure ramped to p and held with both platens servo-controlled to
//                       the same stress, until balanced (Section 3.2)
//   stage axial loading the top platen driven (dem/axial_loading.hpp: by velocity or by increments)
//                       while the lateral boundary holds p
#pragma once

#include "dem/parameters.hpp"

#include <vector>

namespace dem {

// How the packed cylinder is mounted between the platens.
enum class SpecimenSetup {
  cylinder,        // axis along z, ends on the platens
  brazilian_disc,  // axis along y, loaded across a diameter (dem/bonded_specimen.hpp)
};

// What the peak of the axial stage is.
enum class PeakMeasure {
  compressive,      // sigma_1 at the peak of the deviator (and the deviator itself)
  tensile,          // direct tension: the peak tensile platen stress
  indirect_tensile, // Brazilian: the peak of 2 P / (pi D t)
  none,             // no axial stage
};

struct TestProtocol {
  TestKind kind;
  const char* name;  // test.type
  const char* description;
  bool confinement;         // runs the confinement stage first
  bool axial_loading;       // runs the axial loading stage
  double axial_direction;   // +1: the platens approach (compression); -1: they separate
  bool glued_platens;       // the end spheres glued to the platens, unbreakable (Section 4.4)
  SpecimenSetup setup;
  PeakMeasure peak;
};

// Every test, in the order of TestKind.
const std::vector<TestProtocol>& test_protocols();
const TestProtocol& test_protocol(TestKind kind);

}  // namespace dem
