# The seed shaft as the CLASSICAL gyroscopic Rayleigh beam of eq. (5) (formulation: classical), on the
# same modes, inertial frame, 0-25000 rpm: `flexmb modes scenarios/campbell_classical.yaml --out
# runs/campbell_classical`. Units: speeds in rpm, frequencies in rad/s (plots in Hz).
# Expect: identical to campbell_rotary_consistent.yaml (the test suite checks both against the closed-form
# Rayleigh whirl speeds to 1e-9); the classical model knows no angular acceleration terms and is limited
# to a body spinning about its own axis. Overlay all variants with
# `flexmb modes scenarios/campbell_rotary_linear.yaml --compare bodies.shaft.shapes.beam_modes.rotary_inertia=consistent --compare bodies.shaft.formulation=classical --out runs/rotary`.
name: campbell_classical
description: seed shaft Campbell diagram, classical gyroscopic Rayleigh beam (eq. 5), 3 modes per plane
bodies:
  shaft:
    model: ../models/seed_shaft.yaml
    formulation: classical
    shapes: {beam_modes: {bending: 3, rotary_inertia: consistent}}
joints:
  spin: {type: revolute, axis: x, parent: world, child: shaft}
drivers:
  spin: {speed: 10000 rpm}
initial:
  shaft: {q_f: {y.1: 0.25e-3 m}}
solver: {t_end: 0.05 s, output_step: 1e-4 s, rtol: 1e-9}
modes: {speeds: "0:25000:201 rpm", frame: inertial}
