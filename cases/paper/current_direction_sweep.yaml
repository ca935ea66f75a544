# §5.2.2: the mean current direction 0 ... 180 deg by 45 deg, waves and wind at 90 deg; as the
# wind sweep, the same waves at every direction of one seed; 2 realisations.
#   slosh sweep cases/paper/current_direction_sweep.yaml -o outputs/paper/current_direction
case: supply80_sweep_base.yaml
seeds: 2
axes:
  environment.current.direction_deg: {start: 0, stop: 180, step: 45}
