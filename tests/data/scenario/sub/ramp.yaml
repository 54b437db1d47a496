# Test fixture in a subfolder: the model path is relative to this file. Exponential spin-up
# (seed eqs. 45-46) of the shaft with a rigid hub fixed to its end, under gravity.
name: shaft_ramp
bodies:
  shaft: {model: ../models/shaft.yaml}
  hub:
    kind: rigid
    mass: 2 kg
    com: [10 mm, 0, 0]
    inertia: [[0.002, 0, 0], [0, 0.001, 0], [0, 0, 0.001 kg m^2]]
joints:
  spin: {type: revolute, axis: [2, 0, 0], parent: world, child: shaft}
  tip:
    type: fixed
    parent: spin
    child: hub
    origin: {position: [1 m, 0, 0], rotation: {axis: z, angle: 90 deg}}
drivers:
  spin: {ramp_exp: {final_speed: 10000 rpm, tau: 12 1/s}, initial: 0.5 rad}
gravity: [0, 0, -9.81 m/s^2]
solver: {t_end: 2 s, output_step: 10 ms, atol: 1e-12, method: dop853}
