# Fig. 8: the mean wave direction 0 ... 180 deg by 30 deg (0 following, 90 beam from port,
# 180 head sea; docs/environment.md), wind and current at 90 deg, 3 realisations each.
#   slosh sweep cases/paper/wave_direction_sweep.yaml -o outputs/paper/wave_direction
case: supply80_sweep_base.yaml
seeds: 3
axes:
  environment.waves.direction_deg: {start: 0, stop: 180, step: 30}
