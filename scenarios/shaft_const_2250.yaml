# Seed paper Fig. 3 (ab): simply supported shaft spinning at a constant 2250 rpm (235.6 rad/s),
# released from a deflection q0 = 0.25 mm of the fundamental (y.1) and second (y.2) in-plane modes, at rest
# in the shaft frame. Units: SI unless written; elastic coordinates in m (plots in mm), shaft-frame values.
# Expect (closed form, eq. 42): each mode k whirls at |w_n,k - w| and w_n,k + w in the shaft frame
# (w_n,1 = 255.86 rad/s, w_n,2 = 1023.46 rad/s): y.1 at 20.2 and 491.5 rad/s, y.2 at 787.8 and 1259.1 rad/s.
# Bounded at every speed (Coriolis coupling). Shaft-frame amplitude q0*max(1, w/w_n): y.1 0.250 mm, y.2 0.250 mm
# (the paper's sentence that the amplitude equals the initial deflection holds only below w_n; see README).
# z (out of plane) follows 90 degrees out of phase; axial.1 stays zero.
name: shaft_const_2250
description: Seed paper Fig. 3 - simply supported shaft at a constant 2250 rpm, q0 = 0.25 mm on y.1 and y.2
bodies:
  shaft: {model: ../models/seed_shaft.yaml}
joints:                                   # world -> base (prismatic y) -> spin (revolute x) -> shaft
  base: {type: prismatic, axis: y, parent: world}
  spin: {type: revolute, axis: x, parent: base, child: shaft}
drivers:
  base: {speed: 0 m/s}                    # the base stands still
  spin: {speed: 2250 rpm}
initial:
  shaft: {q_f: {y.1: 0.25e-3 m, y.2: 0.25e-3 m}}
solver: {t_end: 0.5 s, output_step: 1e-4 s, rtol: 1e-9}
outputs: {plots: true, animation: true}
