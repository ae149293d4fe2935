// When a laboratory test has passed its peak: the rule that ends axial loading.
//
// The stress must have fallen below test.stop_stress_fraction of the peak deviator after the
// specimen is damaged (0.5% of its bonds broken since axial loading began), and stayed there over
// a further axial strain of test.stop_strain_span. Why the span: a small, weak specimen sheds load
// in bursts long before its peak. Measured (issue 13, stop 26): the measured-data loop's fitted
// base of blind case 11 (300 spheres, T 14.7 MPa) dips from 9.1 to 6.3 MPa at 0.086% strain after
// 21 bonds break, and climbs back above 70% of 9.1 MPa within one history row (6e-6 strain); with
// the first row below the fraction as the stop, 12 of 16 realizations (strengths x 1 + k 1e-4)
// ended there, at a "peak" of 9.1 MPa, while loaded on they peak at 32-39 MPa at 0.19-0.24%.
// A post-peak drop stays down. 2e-4 of strain is 80 us at the default 2.5/s, some 10-25 axial
// wave transits of the default and the 300-sphere specimens: a burst's stress wave has settled.
// The default is still 0 (the old rule): with 2e-4 the measured-data loop's test
// MeasuredLoop.NamesAPlantedMachineComplianceRecoversItAndCutsTheError failed (stop 26), and the
// loop's results have to be re-validated with it before it becomes the default.
// Compression only: in the direct tension and Brazilian tests the first drop is the failure (a
// split disc carries load again once the platens crush its halves; that is not its strength).
#pragma once

namespace dem {

// One history row after the peak (strain > the strain at the peak), its deviator and the peak's:
// whether the test has passed its peak. fraction: of the peak deviator; span: the axial strain the
// deviator must stay below it (0: the first row below stops, the rule before stop 26). Rows before
// the specimen is damaged never count. below_since: the strain at which the deviator last went
// below the fraction, -1 while it is above (the caller keeps it, and checkpoints it).
inline bool passed_peak(double strain, double deviator, double peak_deviator, bool damaged, double fraction, double span,
                        double& below_since) {
  if (!(damaged && deviator < fraction * peak_deviator)) {
    below_since = -1.0;
    return false;
  }
  if (below_since < 0.0) below_since = strain;
  return strain - below_since >= span;
}

}  // namespace dem
