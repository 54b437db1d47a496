# A flexible double pendulum released from horizontal under gravity: two steel beams, 1 m and 0.8 m long, of a
# 20 x 5 mm section (the 5 mm side in the plane of motion x-z), each clamped at the joint it hangs on with 3
# bending modes per direction and 1 axial mode (2 x 7 elastic coordinates); the upper beam turns about y at the
# world origin, the lower one about y on a revolute joint at the upper beam's tip point (it moves and turns with
# the bent tip). Released from rest, horizontal, undeformed; no damping. Units: SI; angles in rad.
# Expect: both links swing down, the lower one whipping about the elbow; the beams bend in the plane of motion
# (z coordinates) by millimetres and hardly out of it (y coordinates stay at round-off: nothing excites them);
# total energy constant to the integrator's tolerance (no work, no dissipation). The run is accuracy-limited:
# about 1e4 steps of DOP853 per simulated second, a minute or so of wall time (`flexmb check --build` says how
# long before it starts).
name: double_pendulum
description: flexible double pendulum (two steel beams 1 m and 0.8 m, 20 x 5 mm) released from horizontal under gravity
bodies:
  upper:
    kind: flexible
    geometry: {length: 1 m, section: {rectangle: {width: 20 mm, height: 5 mm}}}
    material: {youngs_modulus: 2.1e11 Pa, density: 7850 kg/m^3}
    shapes: {beam_modes: {boundary: clamped-free, axial: 1, bending: 3, bending_directions: [y, z]}}
  lower:
    kind: flexible
    geometry: {length: 0.8 m, section: {rectangle: {width: 20 mm, height: 5 mm}}}
    material: {youngs_modulus: 2.1e11 Pa, density: 7850 kg/m^3}
    shapes: {beam_modes: {boundary: clamped-free, axial: 1, bending: 3, bending_directions: [y, z]}}
joints:
  shoulder: {type: revolute, axis: y, parent: world, child: upper}
  elbow: {type: revolute, axis: y, parent: upper, at: [1 m, 0, 0], child: lower}      # on the upper beam's tip
gravity: [0, 0, -9.81 m/s^2]
outputs: {points: {elbow: {body: upper, at: [1 m, 0, 0]}, tip: {body: lower, at: [0.8 m, 0, 0]}}}
solver: {t_end: 1 s, output_step: 1e-3 s, rtol: 1e-8}
