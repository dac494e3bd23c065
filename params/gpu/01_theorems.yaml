# notebooks/01_theorems.py, gpu profile (make figures PROFILE=gpu: the paper's scale on a GPU machine)
omega: 1.3
delta: 0.3
alpha: 0.5
cubic: 1.0
lam_max: 0.8
lam_points: 48
grid_points: 41
periods: 500
orbit_guesses: 20
alphas_period: [0.0, 0.5, 3.0]
period_points: 80
deltas: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
c_small: 0.01
