# A free-free steel tube, 1 m long, 50 mm outer and 40 mm inner diameter: a flexible body for
# free-floating examples (its elastic modes are orthogonal to its rigid-body motion).
kind: flexible
geometry: {length: 1 m, section: {annulus: {outer_diameter: 50 mm, inner_diameter: 40 mm}}}
material: {youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3}
shapes:
  beam_modes:
    boundary: free-free
    axial: 1
    bending: 2
    rotary_inertia: linear
