# The seed shaft's Campbell diagram WITHOUT Coriolis coupling: bending in one plane only
# (bending_directions: [y], section 8.1), shaft frame, 0-25000 rpm:
# `flexmb modes scenarios/campbell_single_plane.yaml --out runs/campbell_single_plane`.
# Units: speeds in rpm, frequencies in rad/s, growth rates in 1/s. (Runnable in time at 2000 rpm: stable.)
# Expect: centrifugal softening alone, K_e = xi - w^2 m_e: each mode's frequency sqrt(w_n,k^2 - w^2) falls
# to zero at w = w_n,k (2443, 9773, 21990 rpm) and above it the mode diverges with growth rate
# sqrt(w^2 - w_n,k^2) (e.g. 182.3 1/s at 3000 rpm for y.1). Compare campbell_seed.yaml: with both planes
# the Coriolis coupling keeps every growth rate at zero.
name: campbell_single_plane
description: seed shaft Campbell diagram without Coriolis coupling (bending in y only) - diverges above w_n
bodies:
  shaft:
    model: ../models/seed_shaft.yaml
    shapes: {beam_modes: {bending: 3, bending_directions: [y]}}
joints:
  spin: {type: revolute, axis: x, parent: world, child: shaft}
drivers:
  spin: {speed: 2000 rpm}
initial:
  shaft: {q_f: {y.1: 0.25e-3 m}}
solver: {t_end: 0.05 s, output_step: 1e-4 s, rtol: 1e-9}
modes: {speeds: "0:25000:201 rpm", frame: body}
