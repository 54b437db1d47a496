# Test fixture model that tries to include another model (not supported).
model: shaft.yaml
kind: flexible
