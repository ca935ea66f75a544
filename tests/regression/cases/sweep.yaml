# Regression sweep: the tank case over its filling and forcing period (2 x 2); its summary is
# the reference.
case: tank.yaml
axes:
  tanks.0.fill: [0.3, 0.5]
  tanks.0.motion.period: [1.3, 1.7]
