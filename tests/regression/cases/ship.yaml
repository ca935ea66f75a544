# Regression case: the supply vessel alone in an irregular sea with wind and current, 60 s.
name: reg-ship
simulation: {duration: 60.0, dt: 0.05, seed: 2, output_every: 10}
vessel: {database: supply80}
environment:
  waves: {spectrum: jonswap, hs: 3.0, tp: 8.7, direction_deg: 60, n_frequencies: 10}
  wind: {speed: 13.79, direction_deg: 30, spectrum: norsok, n_frequencies: 10}
  current: {speed: 0.5, direction_deg: 90}
outputs: {plots: false}
