# The seed shaft's Campbell diagram with rotary inertia 'linear', inertial frame, 0-25000 rpm:
# `flexmb modes scenarios/campbell_rotary_linear.yaml --out runs/campbell_rotary_linear`.
# Units: speeds in rpm, frequencies in rad/s (plots in Hz).
# Expect: 'linear' is the paper's S_t (eq. 34): it adds the rotary-inertia mass rho*I*int(phi'^2) and the
# gyroscopic coupling, so forward whirl speeds rise and backward ones fall with speed, but it drops the
# centrifugal stiffening rho*I*w^2*psi^2 of tilted sections: compared with the consistent model and the
# classical Rayleigh shaft its whirl speeds are too low by about 1.3 % for mode 1 at 25000 rpm.
name: campbell_rotary_linear
description: seed shaft Campbell diagram, multibody, rotary inertia linear, 3 modes per plane
bodies:
  shaft:
    model: ../models/seed_shaft.yaml
    shapes: {beam_modes: {bending: 3, rotary_inertia: linear}}
joints:
  spin: {type: revolute, axis: x, parent: world, child: shaft}
drivers:
  spin: {speed: 10000 rpm}
initial:
  shaft: {q_f: {y.1: 0.25e-3 m}}
solver: {t_end: 0.05 s, output_step: 1e-4 s, rtol: 1e-9}
modes: {speeds: "0:25000:201 rpm", frame: inertial}
