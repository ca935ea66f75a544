# Fig. 5 with several realisations: the §5.2 baseline solved coupled (ship and liquid together)
# and uncoupled (simulation.coupled: false, the paper's s_con = 0: the ship's motion drives the
# tank, the tank's loads do not act on the ship, whose loaded mass holds the liquid as a rigid
# mass), 3 realisations each: the free-surface pressure and the motions of both.
#   slosh sweep cases/paper/coupling_sweep.yaml -o outputs/paper/coupling
case: supply80_sweep_base.yaml
seeds: 3
axes:
  simulation.coupled: [true, false]
