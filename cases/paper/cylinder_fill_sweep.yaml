# Fig. 11: the ship's roll against the filling beta of the R = 6 m cylindrical tank (beta = liquid
# height / tank height, 0.2 ... 1.0 by 0.2; 1.0 is the closed full tank), 3 realisations each.
#   slosh sweep cases/paper/cylinder_fill_sweep.yaml -o outputs/paper/cylinder_fill
case: supply80_cylinder.yaml
seeds: 3
axes:
  tanks.0.fill: [0.2, 0.4, 0.6, 0.8, 1.0]
