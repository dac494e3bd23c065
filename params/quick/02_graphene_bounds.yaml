# notebooks/02_graphene_bounds.py, quick profile (tests, make figures PROFILE=quick)
omega: 1.3
alpha: 0.5
alpha_points: 6
alpha_max: 3.0
lemma_c: 0.05
lemma_lams: 2
lemma_deltas: [0.3, 0.9]
lemma_alphas: [0.2, 3.0]
diagram_delta: 0.3
diagram_deltas: 5
diagram_lams: 12
periods: 50
pull_in_grid: 24
c_small: 0.01
