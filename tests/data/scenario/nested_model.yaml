# Test fixture: a model file that itself uses model: (rejected: one level only).
name: nested_model
bodies:
  shaft: {model: models/nested.yaml}
joints:
  spin: {type: revolute, axis: x, parent: world, child: shaft}
solver: {t_end: 0.5 s, output_step: 1e-4 s}
