# Test fixture: an initial value for a coordinate the shaft does not have (bending: 2).
name: bad_initial
bodies:
  shaft: {model: models/shaft.yaml}
joints:
  spin: {type: revolute, axis: x, parent: world, child: shaft}
initial:
  shaft:
    q_f: {y.1: 1 mm, y.3: 1 mm}
solver: {t_end: 0.5 s, output_step: 1e-4 s}
