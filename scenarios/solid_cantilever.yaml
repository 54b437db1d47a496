# A steel bar 0.5 m long, 20 mm square, as quadratic tetrahedra (10 x 2 x 2 bricks, each six tetrahedra),
# clamped at its root face (every node within 14.2 mm of the face's centre: the face, not the next layer of
# nodes 25 mm in), hanging under its own weight and released from the undeformed shape; damped (20 % at the
# first mode) so that it settles. Units SI.
# Expect: the tip settles 8.37e-5 m below the root, the static deflection of the 6 modes (the full FE model's
# 8.366e-5 m to 2e-4); beam theory with shear, q L^4/(8 E I) + q L^2/(2 k G A), gives 8.57e-5 m: this coarse
# mesh (2 x 2 across) and the clamped face's Poisson restraint are 2.3 % stiffer (tests/test_solid.py). First
# bending pair 67.7 Hz (Euler-Bernoulli 67.0 Hz), exactly degenerate (the mesh is symmetric under y <-> z).
name: solid_cantilever
description: a solid steel bar clamped at one end, sagging under its weight (quadratic tetrahedra)
bodies:
  bar:
    kind: flexible
    material: {youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3, poisson_ratio: 0.3}
    shapes:
      fe_solid:
        mesh: {box: {size: [0.5 m, 0.02 m, 0.02 m], cells: [10, 2, 2]}}
        element: quadratic
        supports: [{at: [0, 0, 0], radius: 14.2 mm}]
        reduction: {method: modes, modes: 6}
    damping: {external: {ratio: 0.2}}
joints:
  root: {type: fixed, parent: world, child: bar}
gravity: [0, 0, -9.81 m/s^2]
outputs: {points: {tip: {body: bar, at: [0.5 m, 0, 0]}}, plots: true, animation: true}
solver: {t_end: 0.2 s, output_step: 5e-4 s}
