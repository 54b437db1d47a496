# Test fixture model with a bad value: a negative diameter (the error must name this file).
kind: flexible
geometry:
  length: 1 m
  section: {circle: {diameter: -20 mm}}
material: {youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3}
shapes:
  beam_modes: {boundary: pinned-pinned, axial: 1, bending: 2}
