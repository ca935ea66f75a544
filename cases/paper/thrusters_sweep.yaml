# Fig. 12: the same ship, full tank and sea with the thrusters on and off, 3 realisations each.
#   slosh sweep cases/paper/thrusters_sweep.yaml -o outputs/paper/thrusters
case: supply80_dp.yaml
seeds: 3
axes:
  thrusters.enabled: [true, false]
