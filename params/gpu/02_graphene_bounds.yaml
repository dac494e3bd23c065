# notebooks/02_graphene_bounds.py, gpu profile (make figures PROFILE=gpu: the paper's scale on a GPU machine)
omega: 1.3
alpha: 0.5
alpha_points: 40
alpha_max: 3.0
lemma_c: 0.05
lemma_lams: 8
lemma_deltas: [0.1, 0.3, 0.5, 0.7, 0.9]
lemma_alphas: [0.1, 0.2, 0.5, 1.5, 3.0]
diagram_delta: 0.3
diagram_deltas: 40
diagram_lams: 80
periods: 300
pull_in_grid: 160
c_small: 0.01
