# Seed paper section 8.1: the shaft with bending in one plane only (bending_directions: [y]), so there is no
# Coriolis coupling to the out-of-plane motion, spinning at 3000 rpm, above its first critical speed
# w_n,1 = 255.86 rad/s (2443 rpm). Units: SI unless written; elastic coordinates in m.
# Expect: centrifugal softening makes K_e = xi - w^2 m_e < 0 and y.1 grows as q0 cosh(gamma t),
# gamma = sqrt(w^2 - w_n^2) = 182.3 1/s (a factor of about 4543 in 0.05 s): physically meaningless
# amplitudes, shown to demonstrate the instability. y.2 (w_n,2 = 9773 rpm) is still stable at 3000 rpm.
# Below 2443 rpm (try --set drivers.spin.speed='2000 rpm') the motion is bounded.
name: shaft_single_plane
description: Seed paper section 8.1 - single-plane shaft (no Coriolis coupling) at 3000 rpm diverges
bodies:
  shaft:
    model: ../models/seed_shaft.yaml
    shapes: {beam_modes: {bending_directions: [y]}}   # overrides the model's default [y, z]
joints:                                   # world -> base (prismatic y) -> spin (revolute x) -> shaft
  base: {type: prismatic, axis: y, parent: world}
  spin: {type: revolute, axis: x, parent: base, child: shaft}
drivers:
  base: {speed: 0 m/s}
  spin: {speed: 3000 rpm}
initial:
  shaft: {q_f: {y.1: 0.25e-3 m, y.2: 0.25e-3 m}}
solver: {t_end: 0.05 s, output_step: 1e-4 s, rtol: 1e-9}
outputs: {plots: true, animation: true}
