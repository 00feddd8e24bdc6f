# SQP to convergence, but at most 3 iterations per sample: the first sample that needs more
# fails at t = 3.9 s and applies the previous plan, shifted; from that worse start the next ones
# fail too, and at the 10th in a row (a plan of N = 10 stages bridges 9) the run stops at 4.8 s
# with status solver_failed. summary.json: failed_samples, solver_status_counts, first_failure.
model: point_mass_3d
step_heights: [0.0, 0.0, 0.0, 0.04, 0.06, 0.08]
weights: {leg_length: 2.0}
solver: {name: sqp, iterations: 0, max_iterations: 3}
