# Seed paper Fig. 4 (ab): the shaft spun up from rest as w(t) = Vs (1 - exp(-tau t)), Vs = 2250 rpm,
# tau = 12 1/s (eqs. 45-46), released from q0 = 0.25 mm on y.1 and y.2 (shaft frame, at rest).
# Units: SI unless written; elastic coordinates in m (plots in mm).
# Expect: the start is a plain planar vibration at w_n,k (the shaft is at rest), so the amplitude stays
# about the initial deflection (0.25 mm) while the speed ramps; the angular acceleration couples y and z
# (eq. 43, -alpha*m_e terms) and the roots follow eq. 44 at each instant. Compare with shaft_const_2250.yaml
# (Fig. 3): above w_n the ramp gives a much smaller fundamental-mode amplitude than the constant-speed start.
name: shaft_ramp_2250
description: Seed paper Fig. 4 - shaft spun up as Vs (1 - exp(-12 t)), Vs = 2250 rpm, q0 = 0.25 mm on y.1 and y.2
bodies:
  shaft: {model: ../models/seed_shaft.yaml}
joints:                                   # world -> base (prismatic y) -> spin (revolute x) -> shaft
  base: {type: prismatic, axis: y, parent: world}
  spin: {type: revolute, axis: x, parent: base, child: shaft}
drivers:
  base: {speed: 0 m/s}
  spin: {ramp_exp: {final_speed: 2250 rpm, tau: 12 1/s}}
initial:
  shaft: {q_f: {y.1: 0.25e-3 m, y.2: 0.25e-3 m}}
solver: {t_end: 0.5 s, output_step: 1e-4 s, rtol: 1e-9}
outputs: {plots: true, animation: true}
