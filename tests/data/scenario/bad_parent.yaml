# Test fixture: a joint whose parent is a misspelt joint name.
name: bad_parent
bodies:
  shaft: {model: models/shaft.yaml}
joints:
  base: {type: prismatic, axis: y, parent: world}
  spin: {type: revolute, axis: x, parent: bsae, child: shaft}
solver: {t_end: 0.5 s, output_step: 1e-4 s}
