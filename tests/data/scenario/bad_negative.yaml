# Test fixture: a negative length given next to model: (overrides the model's length), and a
# second body whose model file holds a negative diameter.
name: bad_negative
bodies:
  shaft:
    model: models/shaft.yaml
    geometry: {length: -1 m}
  other: {model: models/bad_shaft.yaml}
joints:
  spin: {type: revolute, axis: x, parent: world, child: shaft}
  pin: {type: fixed, parent: spin, child: other}
solver: {t_end: 0.5 s, output_step: 1e-4 s}
