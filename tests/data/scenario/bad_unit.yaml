# Test fixture: a speed with the wrong unit (kg).
name: bad_unit
bodies:
  shaft: {model: models/shaft.yaml}
joints:
  spin: {type: revolute, axis: x, parent: world, child: shaft}
drivers:
  spin:
    speed: 2250 kg
solver: {t_end: 0.5 s, output_step: 1e-4 s}
