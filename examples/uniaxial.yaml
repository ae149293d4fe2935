# Unconfined compression of the default Lac du Bonnet specimen (Wang & Tonon 2009).
specimen:
  particles: 2500
  porosity: 0.42
  seed: 1
contact:
  E_c_GPa: 104.7
  ks_kn: 0.085
test:
  type: uniaxial
  strain_rate_per_s: 2.5
  max_strain: 0.01
output:
  vtk_frames: 20
