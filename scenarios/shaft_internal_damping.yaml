# Rotating (internal, material) damping destabilises a shaft above its first critical speed. The seed shaft
# with internal damping ratio 0.02 (stiffness-proportional, acting on the strain rate in the rotating
# shaft) and external damping ratio 0.005 (stationary, mass-proportional, acting on the inertial velocity),
# both at the first mode, spinning at 4000 rpm, released from 0.01 mm on y.1.
# `flexmb run scenarios/shaft_internal_damping.yaml` (time) and
# `flexmb modes scenarios/shaft_internal_damping.yaml --out runs/shaft_internal_damping` (stability map).
# Units: SI unless written; elastic coordinates in m (plots in mm); growth rates in 1/s.
# Expect: stable below and unstable above W = w_n,1 (1 + zeta_e/zeta_i) = 255.86 * 1.25 rad/s = 3054 rpm
# (Crandall 1983; Genta 2005); at 4000 rpm the forward whirl grows at about 2.0 1/s (x55 in 2 s), so it
# grows visibly in time; with internal damping alone the onset would be the critical speed 2443 rpm.
name: shaft_internal_damping
description: seed shaft with internal (rotating) and external damping at 4000 rpm - unstable above 3054 rpm
bodies:
  shaft:
    model: ../models/seed_shaft.yaml
    damping: {internal: {ratio: 0.02}, external: {ratio: 0.005}}
joints:
  spin: {type: revolute, axis: x, parent: world, child: shaft}
drivers:
  spin: {speed: 4000 rpm}
initial:
  shaft: {q_f: {y.1: 0.01e-3 m}}
solver: {t_end: 2 s, output_step: 2e-4 s, rtol: 1e-8}
modes: {speeds: "0:6000:121 rpm", frame: inertial}
