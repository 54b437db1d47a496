# Campbell diagram of the seed shaft (multibody FFR body, Euler-Bernoulli: rotary_inertia none), 3 bending
# modes per direction, 0-25000 rpm: `flexmb modes scenarios/campbell_seed.yaml --out runs/campbell_seed`
# (the speeds and the inertial frame come from the `modes:` section; --speeds/--frame override them).
# Units: speeds in rpm, frequencies in rad/s (plots in Hz). Also runnable in time (10000 rpm, q0 on y.1).
# Expect: in the inertial frame each mode k whirls forward and backward at w_n,k = 255.86, 1023.46,
# 2302.78 rad/s at every speed (Coriolis coupling keeps the shaft stable: all growth rates 0), critical
# speeds where the 1x line crosses the forward branches: 2443, 9773, 21990 rpm. In the shaft frame
# (--frame body) the same modes appear at |w_n,k - w| and w_n,k + w (eq. 42).
name: campbell_seed
description: seed shaft Campbell diagram, multibody, Euler-Bernoulli, 3 modes per plane
bodies:
  shaft:
    model: ../models/seed_shaft.yaml
    shapes: {beam_modes: {bending: 3}}
joints:
  spin: {type: revolute, axis: x, parent: world, child: shaft}
drivers:
  spin: {speed: 10000 rpm}
initial:
  shaft: {q_f: {y.1: 0.25e-3 m}}
solver: {t_end: 0.05 s, output_step: 1e-4 s, rtol: 1e-9}
modes: {speeds: "0:25000:201 rpm", frame: inertial}
