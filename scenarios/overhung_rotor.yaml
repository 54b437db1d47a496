# An overhung rotor: a 0.7 m steel shaft of 40 mm diameter on two short isotropic bearings (5e7 N/m, 500 N s/m
# each, translation only) at 0 and 0.5 m, carrying a 25 kg disk with a 1 g m unbalance on its 0.2 m overhang
# (at 0.7 m), spinning at a constant 1500 rpm, below the overhung mode (295 rad/s, 2800 rpm, at rest).
# Timoshenko elements, reduced by Craig-Bampton with the bearing nodes as interfaces (4 per bending plane) and
# the 6 lowest fixed-interface modes; rigid axially and in torsion. Units: SI; speeds in rpm.
# Expect: the disk's gyroscopic moment splits the overhung mode into backward and forward whirl (flexmb modes
# scenarios/overhung_rotor.yaml --frame inertial: 284 / 305 rad/s at 1000 rpm); the time run (exact
# propagation in the non-rotating frame, 0.2 s from rest) shows the disk's unbalance response, about 25 um,
# with the free whirl the start excites, decaying through the bearings' damping. Exact propagation costs next
# to nothing: the measurements, the results file, the animation and the plots are the run's time
# (`flexmb check --build` counts them).
name: overhung_rotor
description: overhung rotor - disk on a 0.2 m overhang beyond two bearings, 1500 rpm, unbalance
bodies:
  rotor:
    kind: flexible
    material: {youngs_modulus: 211e9 Pa, shear_modulus: 81.2e9 Pa, density: 7810 kg/m^3}
    shapes:
      beam_fe:
        theory: timoshenko
        segments: [{length: 0.7 m, section: {circle: {diameter: 0.04 m}}, elements: 7}]
        disks:
          - {at: 0.7 m, mass: 25 kg, polar_inertia: 0.20 kg*m^2, diametral_inertia: 0.11 kg*m^2, offset: [0.04 mm, 0]}
        reduction: {method: craig_bampton, interfaces: [0 m, 0.5 m], modes: 6}
joints:
  spin: {type: revolute, axis: x, parent: world, child: rotor}
drivers:
  spin: {speed: 1500 rpm}
forces:
  left:  {type: bushing, body1: rotor, at1: [0, 0, 0], body2: world, at2: [0, 0, 0],
          stiffness: [0 N/m, 5e7 N/m, 5e7 N/m], damping: [0, 500 N*s/m, 500 N*s/m]}
  right: {type: bushing, body1: rotor, at1: [0.5 m, 0, 0], body2: world, at2: [0.5 m, 0, 0],
          stiffness: [0 N/m, 5e7 N/m, 5e7 N/m], damping: [0, 500 N*s/m, 500 N*s/m]}
outputs:
  points:
    disk: {body: rotor, at: [0.7 m, 0, 0]}
    journal: {body: rotor, at: [0.5 m, 0, 0]}
modes: {speeds: "0:12000:121 rpm", frame: inertial}
solver: {t_end: 0.2 s, output_step: 1e-4 s, rtol: 1e-8}
