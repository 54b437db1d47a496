# Test fixture: a misspelt key in the solver mapping (rtoll for rtol).
name: bad_unknown_key
bodies:
  shaft: {model: models/shaft.yaml}
joints:
  spin: {type: revolute, axis: x, parent: world, child: shaft}
drivers:
  spin: {speed: 2250 rpm}
solver:
  t_end: 0.5 s
  output_step: 1e-4 s
  rtoll: 1e-9
