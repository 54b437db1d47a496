# Test fixture model: the seed paper's simply supported shaft (contract example), SI plus units.
kind: flexible
geometry: {length: 1 m, section: {circle: {diameter: 0.020 m}}}
material: {youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3}
shapes:
  beam_modes:
    boundary: pinned-pinned
    axial: 1
    bending: 2
    rotary_inertia: none
