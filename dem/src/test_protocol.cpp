#include "dem/test_protocol.hpp"

#include <stdexcept>

namespace dem {

const std::vector<TestProtocol>& test_protocols() {
  using S = SpecimenSetup;
  using P = PeakMeasure;
  static const std::vector<TestProtocol> all = {
      {TestKind::uniaxial, "uniaxial", "bottom platen fixed, top platen driven down; no lateral boundary",
       false, true, +1.0, false, S::cylinder, P::compressive},
      {TestKind::triaxial, "triaxial", "confinement to p, then axial loading at constant p",
       true, true, +1.0, false, S::cylinder, P::compressive},
      {TestKind::tension, "tension", "end spheres glued to the platens, top platen pulled up (Section 4.4)",
       false, true, -1.0, true, S::cylinder, P::tensile},
      {TestKind::hydrostatic, "hydrostatic", "the confinement stage alone: bulk modulus p / volumetric strain",
       true, false, +1.0, false, S::cylinder, P::none},
      {TestKind::brazilian, "brazilian", "the cylinder as a disc compressed across a diameter: 2 P / (pi D t)",
       false, true, +1.0, false, S::brazilian_disc, P::indirect_tensile},
  };
  return all;
}

const TestProtocol& test_protocol(TestKind kind) {
  for (const TestProtocol& t : test_protocols())
    if (t.kind == kind) return t;
  throw std::logic_error("test_protocol: a TestKind without a row in the table");
}

}  // namespace dem
