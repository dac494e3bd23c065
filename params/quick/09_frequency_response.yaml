# notebooks/09_frequency_response.py, quick profile (tests, make figures PROFILE=quick)
alpha: 0.5
Vd: 0.01
f: 0.3
dampings: [0.001, 0.01]
omega_range: [0.2, 3.0]
response_starts: 8
steps_per_period: 128
max_points: 80
max_step: 0.05
linear_fs: [0.004, 0.002]
linear_omegas: [0.6, 1.3]
sweep_omegas: 40
sweep_periods: 200
sweep_keep: 8
integrity_c: 0.01
integrity_omegas: 2
integrity_range: [0.5, 1.4]
integrity_grid: 12
integrity_periods: 300
x_range: [-0.8, 0.8]
v_range: [-0.8, 0.8]
chart_f_range: [0.2, 0.4]
chart_f_step: 0.1
scan_points: 21
atlas_omega_range: [1.1, 1.45]
atlas_f_range: [0.05, 0.45]
atlas_omegas: 3
atlas_fs: 3
atlas_grid: 10
atlas_periods: 40
atlas_steps_per_period: 64
atlas_x_range: [-0.41, 0.55]
atlas_v_range: [-0.41, 0.41]
