# Test fixture: a free-floating flexible tube (contract example) plus an undriven pendulum
# arm and a spin-up driven rotor. Expect: loads; free joint initial state in body axes.
name: free_tube
bodies:
  beam: {model: models/tube.yaml}
  arm:
    kind: rigid
    geometry: {length: 0.2 m, section: {circle: {diameter: 10 mm}}}
    material: {youngs_modulus: 210 GPa, density: 7850 kg/m^3}
  rotor: {kind: rigid, mass: 1 kg, inertia: [0.01, 0.02, 0.02]}
joints:
  float: {type: free, parent: world, child: beam}
  hinge: {type: revolute, axis: -z, parent: float, child: arm}
  motor: {type: revolute, axis: x, parent: world, child: rotor}
  slide: {type: prismatic, axis: y, parent: world}
drivers:
  motor: {spin_up: {final_speed: 300 rad/s, duration: 0.1 s}}
initial:
  beam: {q_f: {y.1: 2 mm}, q_f_dot: {y.2: 0.1 m/s}}
  float:
    position: [0, 0, 1 m]
    velocity: {linear: [0, 0.5 m/s, 0], angular: [300 rad/s, 0, 2 rad/s]}
  hinge: {q: 30 deg, v: 60 rpm}
solver: {t_end: 0.1 s, output_step: 1 ms}
