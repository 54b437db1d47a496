# Seed paper section 10, low-level disturbance: shaft at 2250 rpm on a base shaken in y at 60 Hz, Vb = 1.27e-5 m
# (the paper's '0.005 in' is 1.27e-4 m; its trends match 1.27e-5 m, used here), q0 = 0.25 mm on y.1 and y.2.
# Units: SI unless written; elastic coordinates in m (plots in mm).
# Expect: a small additional vibration superimposed on the free whirl of Fig. 3(a, b) (the paper: about 10 %
# at 2250 rpm, no visible effect from 5000 rpm on; try --set drivers.spin.speed='5000 rpm').
name: shaft_base_60hz
description: Seed paper section 10 - shaft at 2250 rpm on a base shaken at 60 Hz, 1.27e-5 m
bodies:
  shaft: {model: ../models/seed_shaft.yaml}
joints:                                   # world -> base (prismatic y) -> spin (revolute x) -> shaft
  base: {type: prismatic, axis: y, parent: world}
  spin: {type: revolute, axis: x, parent: base, child: shaft}
drivers:
  base: {harmonic: {amplitude: 1.27e-5 m, frequency: 60 Hz}}
  spin: {speed: 2250 rpm}
initial:
  shaft: {q_f: {y.1: 0.25e-3 m, y.2: 0.25e-3 m}}
solver: {t_end: 0.5 s, output_step: 1e-4 s, rtol: 1e-9}
outputs: {plots: true, animation: true}
