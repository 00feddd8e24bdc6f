# Ipopt stopped after 3 iterations fails every sample; at the 10th failure in a row (a plan of
# N = 10 stages bridges 9) the run stops at 0.9 s, with status solver_failed.
model: point_mass_3d
gait: {steps: 4}
solver:
  name: ipopt
  ipopt: {max_iter: 3}
