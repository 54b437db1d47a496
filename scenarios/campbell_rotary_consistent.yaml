# The seed shaft's Campbell diagram with rotary inertia 'consistent', inertial frame, 0-25000 rpm:
# `flexmb modes scenarios/campbell_rotary_consistent.yaml --out runs/campbell_rotary_consistent`.
# Units: speeds in rpm, frequencies in rad/s (plots in Hz).
# Expect: 'consistent' keeps the second-order inward motion of tilted section points; the multibody shaft
# then equals the classical gyroscopic Rayleigh shaft (eq. 5) exactly: inertial whirl speeds w solve
# (rho*A + rho*I*k^2) w^2 -/+ 2 rho*I*k^2 W w - E*I*k^4 = 0 (k = n pi / l, W the speed); forward whirl
# stiffens, backward softens; critical speeds slightly above the Euler-Bernoulli 2443, 9773, 21990 rpm.
name: campbell_rotary_consistent
description: seed shaft Campbell diagram, multibody, rotary inertia consistent, 3 modes per plane
bodies:
  shaft:
    model: ../models/seed_shaft.yaml
    shapes: {beam_modes: {bending: 3, rotary_inertia: consistent}}
joints:
  spin: {type: revolute, axis: x, parent: world, child: shaft}
drivers:
  spin: {speed: 10000 rpm}
initial:
  shaft: {q_f: {y.1: 0.25e-3 m}}
solver: {t_end: 0.05 s, output_step: 1e-4 s, rtol: 1e-9}
modes: {speeds: "0:25000:201 rpm", frame: inertial}
