# A stepped two-disk rotor (models/stepped_rotor.yaml) on anisotropic, damped bearings (2e7 N/m horizontally,
# 1.2e7 N/m vertically, 2000 N s/m) at its journals, spinning at a constant 6000 rpm with its unbalance.
# Expect: the bearings' anisotropy makes the rotating-frame equations periodic, so flexmb modes uses the
# non-rotating formulation (--frame inertial): the first bending pair split into 280.1 and 295.4 rad/s (44.6,
# 47.0 Hz), lightly damped (the stiff bearings hardly move); critical speeds 2675 (the split pair's lower mode, a
# nearly linear whirl in z), 2821, 7870 and 9160 rpm; the unbalance response peaks sharply at 2821 rpm, about
# 4.9 mm on the disks in y (2 mm in z at 2674 rpm) (flexmb modes
# scenarios/stepped_rotor.yaml --unbalance --out DIR: campbell.png, bode.png). The time run (exact propagation
# in the non-rotating frame) starts from rest: the 0.09 mm elliptical unbalance whirl of the disks at 6000 rpm
# plus the slowly decaying free whirl the start excites.
name: stepped_rotor
description: stepped two-disk rotor on anisotropic bearings, 6000 rpm, unbalance
bodies:
  rotor: {model: ../models/stepped_rotor.yaml}
joints:
  spin: {type: revolute, axis: x, parent: world, child: rotor}
drivers:
  spin: {speed: 6000 rpm}
forces:
  left:  {type: bushing, body1: rotor, at1: [0, 0, 0], body2: world, at2: [0, 0, 0],
          stiffness: [0 N/m, 2e7 N/m, 1.2e7 N/m], damping: [0, 2000 N*s/m, 2000 N*s/m]}
  right: {type: bushing, body1: rotor, at1: [1.2 m, 0, 0], body2: world, at2: [1.2 m, 0, 0],
          stiffness: [0 N/m, 2e7 N/m, 1.2e7 N/m], damping: [0, 2000 N*s/m, 2000 N*s/m]}
outputs:
  points:
    disk1: {body: rotor, at: [0.4 m, 0, 0]}
    disk2: {body: rotor, at: [0.8 m, 0, 0]}
    journal: {body: rotor, at: [0, 0, 0]}
modes: {speeds: "0:15000:151 rpm", frame: inertial}
solver: {t_end: 0.2 s, output_step: 1e-4 s, rtol: 1e-8}
