# Test fixture: a YAML syntax error (unclosed flow mapping) on line 4.
name: bad_syntax
bodies:
  shaft: {model: models/shaft.yaml
joints: {}
