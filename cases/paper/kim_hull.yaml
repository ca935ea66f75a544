# The ship of the paper's coupled validation (Mitra et al. 2012 §5.1, after Kim et al. 2007 and
# Kim 2002): a 47.5 m x 13.7 m hull at 4.0 m draught. Only L, B and T are in the paper; every other
# value is a choice stated and justified in docs/paper.md, "Choices".
# Generated with:
#   slosh hydro cases/paper/kim_hull.yaml -o cases/paper/data/kim_hull.h5
name: kim_hull
hull:
  type: ship
  length: 47.5                 # paper §5.1
  beam: 13.7                   # paper §5.1
  draught: 4.0                 # paper §5.1
  depth: 6.0                   # chosen: the 2.4 m tank centred at the waterline fits inside
  block_coefficient: 0.65      # chosen: a full-bodied small ship
  lcb: 0.0
mass_properties:
  # mass omitted: rho * displaced volume (freely floating)
  kg: 4.3                      # chosen: GM ~ 1 m, roll period near the sea's peak period
  radii_of_gyration: [4.8, 11.9, 11.9]   # roll 0.35 B, pitch and yaw 0.25 L
  wind_area: [120.0, 240.0]    # chosen: frontal B x 9 m, lateral 0.5 L x 10 m
  current_area: [55.0, 190.0]  # underwater: B x T, L x T
mesh: {panel_size: 1.5, lid: true}   # coarse: a small database kept in the repository
frequencies: {omega_min: 0.2, omega_max: 2.0, n: 19}
headings_deg: [0, 30, 60, 90, 120, 150, 180]
rho: 1025.0
g: 9.81
drift_roll_damping: 0.05
