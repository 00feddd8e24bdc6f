# Ipopt options for the CLI tests: stop after three iterations
max_iter: 3
mu_strategy: adaptive
tol: 1.0e-9
