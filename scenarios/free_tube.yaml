# A free-floating flexible body: the steel tube of models/tube.yaml on a free-flyer joint (reference
# position, orientation and elastic coordinates all unknown, fully coupled), thrown with a spin of
# 300 rad/s about its axis, a slow tumble of 2 rad/s and 0.5 m/s sideways, bent 2 mm in its first
# free-free mode. No gravity, no forces. Units: SI unless written; velocities in body axes.
# Expect: the tube vibrates at its first free-free bending frequency (about 1.86e3 rad/s, split by the
# spin into whirl branches) while its frame drifts and tumbles; linear and angular momentum and the
# total energy stay constant (the test suite checks them to 1e-7 relative; this run reaches ~1e-12).
name: free_tube
description: Free-floating spinning tube (free flyer + free-free modes), bent 2 mm in y.1, no forces
bodies:
  tube: {model: ../models/tube.yaml}
joints:
  float: {type: free, parent: world, child: tube}
initial:
  tube: {q_f: {y.1: 2 mm}}
  float:
    velocity: {linear: [0, 0.5 m/s, 0], angular: [300 rad/s, 0, 2 rad/s]}
solver: {t_end: 0.05 s, output_step: 1e-4 s, rtol: 1e-9}
outputs: {plots: true, animation: true}
