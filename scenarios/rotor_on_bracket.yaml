# Friswell et al.'s two-disk rotor (models/friswell_rotor.yaml, as rotor_two_disks.yaml) with its right bearing on a
# flexible bracket instead of the ground: a steel plate 300 mm tall, 40 mm wide (along y) and 10 mm thick (along x),
# as quadratic tetrahedra, clamped at its foot and standing up under the bearing; the bearing (1 MN/m) acts between
# the rotor's end and the bracket's top, an interface point tied rigidly to the top face. Units SI.
# Expect: the bracket bends easily in y (3EI/h^3 = 1.2 MN/m, a spring in series with the bearing: 0.55 MN/m) and
# hardly at all in z (along its height): the right support becomes anisotropic, and each whirl pair of the rotor
# splits at rest into a y and a z mode (79.6 and 86.6 rad/s, against 86.66 for both on rigid ground; 249.7 and
# 274.2; 665.5 and 716.5); the bracket's own first mode, bending across its thickness (along the rotor's axis,
# where the bearing does not hold it), is at 599.7 rad/s and does not whirl. 'flexmb modes' (inertial frame: the
# bracket stands still, only the rotor's coordinates turn) gives the Campbell diagram to 4500 rpm; 'flexmb run'
# releases the rotor at 4000 rpm from 0.1 mm on its third y mode, propagated exactly in the non-rotating frame.
name: rotor_on_bracket
description: two-disk rotor (Friswell 5.9.1) with its right bearing on a flexible bracket (a solid body)
bodies:
  rotor: {model: ../models/friswell_rotor.yaml}
  bracket:
    kind: flexible
    material: {youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3, poisson_ratio: 0.3}
    shapes:
      fe_solid:
        mesh: {box: {size: [0.3 m, 0.04 m, 0.01 m], cells: [6, 4, 2]}}        # 50 mm cells: the ties catch the end faces only
        element: quadratic
        supports: [{at: [0, 0, 0], radius: 20.7 mm}]                     # the foot: clamped
        reduction:
          method: craig_bampton
          interfaces: [{at: [0.3 m, 0, 0], radius: 20.7 mm}]            # the top face, tied to the bearing
          modes: 4
joints:
  spin: {type: revolute, axis: x, parent: world, child: rotor}
  foot: {type: fixed, parent: world, child: bracket,                     # the bracket's x axis pointing up
         origin: {position: [1.5 m, 0, -0.3 m], rotation: {axis: y, angle: -90 deg}}}
drivers:
  spin: {speed: 4000 rpm}
forces:
  left:  {type: bushing, body1: rotor, at1: [0, 0, 0], body2: world, at2: [0, 0, 0],
          stiffness: [0 N/m, 1e6 N/m, 1e6 N/m]}
  right: {type: bushing, body1: rotor, at1: [1.5 m, 0, 0], body2: bracket, at2: [0.3 m, 0, 0],
          stiffness: [0 N/m, 1e6 N/m, 1e6 N/m]}
initial:
  rotor: {q_f: {y.3: 0.1 mm}}
modes: {speeds: "0:4500:46 rpm", frame: inertial}
outputs: {points: {bearing: {body: bracket, at: [0.3 m, 0, 0]}, disk: {body: rotor, at: [1.0 m, 0, 0]}},
          plots: true, animation: true}
solver: {t_end: 0.2 s, output_step: 2e-4 s}
