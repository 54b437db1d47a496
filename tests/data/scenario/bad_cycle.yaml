# Test fixture: joints whose parents form a cycle, and a name clash with 'world'.
name: bad_cycle
bodies:
  shaft: {model: models/shaft.yaml}
joints:
  a: {type: revolute, axis: x, parent: b, child: shaft}
  b: {type: revolute, axis: x, parent: a}
  world: {type: fixed, parent: a}
solver: {t_end: 0.5 s, output_step: 1e-4 s}
