# Fig. 4b-d: the Kim et al. ship's roll with the tank 20 % and 50 % full, 3 realisations each
# (the frozen-liquid ship alongside in every run).
#   slosh sweep cases/paper/kim_fill_sweep.yaml -o outputs/paper/kim_fill
case: kim_ship.yaml
seeds: 3
axes:
  tanks.0.fill: [0.2, 0.5]
