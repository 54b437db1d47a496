# Test fixture: the contract's shaft_base scenario (seed paper Fig. 5), joints deliberately
# written child-first to check the topological order. Expect: loads, everything SI.
name: shaft_base
description: simply supported shaft, 2250 rpm, 1000 Hz base excitation
bodies:
  shaft:
    model: models/shaft.yaml
    material: {density: 7800 kg/m^3}
joints:
  spin: {type: revolute, axis: x, parent: base, child: shaft}
  base: {type: prismatic, axis: y, parent: world}
drivers:
  base: {harmonic: {amplitude: 0.005 in, frequency: 1000 Hz}}
  spin: {speed: 2250 rpm}
initial:
  shaft: {q_f: {y.1: 0.25e-3 m, y.2: 0.25 mm}}
solver: {t_end: 0.5 s, output_step: 1e-4 s, rtol: 1e-9}
outputs: {plots: true, animation: false}
