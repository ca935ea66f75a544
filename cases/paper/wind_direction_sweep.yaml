# §5.2.2: the mean wind direction 0 ... 180 deg by 45 deg, waves and current at 90 deg. The waves
# of one seed are the same at every wind direction (docs/environment.md: each random input has
# its own stream), so one realisation pair shows the wind's part alone; 2 realisations.
#   slosh sweep cases/paper/wind_direction_sweep.yaml -o outputs/paper/wind_direction
case: supply80_sweep_base.yaml
seeds: 2
axes:
  environment.wind.direction_deg: {start: 0, stop: 180, step: 45}
