# The seed paper's shaft (1 m, 20 mm, steel) as a solid of quadratic tetrahedra: a cylinder mesh of 40 cells
# along and 4 x 4 across (mapped onto the circle; its faceted section has 2.6 % less area than the circle's),
# its end faces pinned (every node of each face held in y and z, as Exudyn's own FFRF shaft example does), the
# centre of the face at x = 0 held axially; reduced to its 4 lowest modes (the first two bending pairs, y then z).
kind: flexible
material: {youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3, poisson_ratio: 0.3}
shapes:
  fe_solid:
    mesh: {cylinder: {length: 1 m, diameter: 0.020 m, cells_along: 40, cells_across: 4}}
    element: quadratic
    supports:
      - {at: [0, 0, 0], radius: 10.1 mm, directions: [y, z]}
      - {at: [1 m, 0, 0], radius: 10.1 mm, directions: [y, z]}
      - {at: [0, 0, 0], radius: 0.1 mm, directions: [x]}
    reduction: {method: modes, modes: 4}
