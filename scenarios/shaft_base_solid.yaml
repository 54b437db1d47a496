# The main job (shaft_base.yaml: the seed paper's Fig. 5, shaft at 2250 rpm on a base shaken in y at 1000 Hz,
# q0 = 0.25 mm on the first two bending modes in y) with the shaft as a solid of quadratic tetrahedra
# (models/seed_shaft_solid.yaml, 4 modes: mode.1/mode.3 bend in y, mode.2/mode.4 in z).
# Expect: the motion of shaft_base.yaml to within the solid's own physics: its first two frequencies are
# 1.0 % and 1.3 % below the Euler-Bernoulli beam's (the faceted section, shear and rotary inertia, the mesh;
# tests/test_solid.py accounts for each), so the modal histories drift apart in phase over the 0.5 s.
# Exact propagation, as for the analytic model.
name: shaft_base_solid
description: Seed paper Fig. 5 with the shaft as a solid of quadratic tetrahedra - 2250 rpm, base at 1000 Hz
bodies:
  shaft: {model: ../models/seed_shaft_solid.yaml}
joints:                                   # world -> base (prismatic y) -> spin (revolute x) -> shaft
  base: {type: prismatic, axis: y, parent: world}
  spin: {type: revolute, axis: x, parent: base, child: shaft}
drivers:
  base: {harmonic: {amplitude: 1.27e-5 m, frequency: 1000 Hz}}
  spin: {speed: 2250 rpm}
initial:
  shaft: {q_f: {mode.1: 0.25e-3 m, mode.3: 0.25e-3 m}}
solver: {t_end: 0.5 s, output_step: 1e-4 s, rtol: 1e-9}
outputs: {points: {middle: {body: shaft, at: [0.5 m, 0, 0]}}, plots: true, animation: true}
