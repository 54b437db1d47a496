# Test fixture: the model file does not exist.
name: missing_model
bodies:
  shaft:
    model: models/no_such_shaft.yaml
joints:
  spin: {type: revolute, axis: x, parent: world, child: shaft}
solver: {t_end: 0.5 s, output_step: 1e-4 s}
