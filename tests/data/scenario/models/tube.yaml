# Test fixture model: a free-free aluminium tube, bending in y only.
kind: flexible
geometry:
  length: 500 mm
  section: {annulus: {outer_diameter: 30 mm, inner_diameter: 26 mm}}
material: {youngs_modulus: 70 GPa, density: 2700 kg/m^3}
shapes:
  beam_modes: {boundary: free-free, axial: 0, bending: 3, bending_directions: [y], rotary_inertia: linear}
