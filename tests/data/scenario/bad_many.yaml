# Test fixture: several problems at once; every one must be reported in one error.
name: bad_many
colour: blue
bodies:
  shaft: {model: models/shaft.yaml}
joints:
  spin: {type: revolute, axis: x, parent: world, child: shaft}
  tip: {type: fixed, axis: x, parent: spin, child: hubb}
drivers:
  spin: {speed: fast}
solver:
  output_step: 1e-4 s
  method: rk4
