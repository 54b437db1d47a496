kind: flexible
geometry: {length: 1 m, section: {circle: {diameter: 0.020 m}}}   # or {annulus: {outer_diameter: …, inner_diameter: …}}
material: {youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3}
shapes:
  beam_modes:
    boundary: pinned-pinned        # also clamped-free, clamped-clamped, free-free
    axial: 1
    bending: 2                     # per transverse direction
    rotary_inertia: none           # none | linear (the paper's S_t, eq. 34)
