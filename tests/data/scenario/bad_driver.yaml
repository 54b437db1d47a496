# Test fixture: a misspelt driver kind (sped for speed).
name: bad_driver
bodies:
  shaft: {model: models/shaft.yaml}
joints:
  spin: {type: revolute, axis: x, parent: world, child: shaft}
drivers:
  spin: {sped: 2250 rpm}
solver: {t_end: 0.5 s, output_step: 1e-4 s}
