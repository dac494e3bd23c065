# notebooks/01_theorems.py, quick profile (tests, make figures PROFILE=quick)
omega: 1.3
delta: 0.3
alpha: 0.5
cubic: 1.0
lam_max: 0.8
lam_points: 12
grid_points: 11
periods: 100
orbit_guesses: 15
alphas_period: [0.0, 3.0]
period_points: 8
deltas: [0.0, 0.4, 0.8]
c_small: 0.01
