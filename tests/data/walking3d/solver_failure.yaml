# Ipopt stopped after 3 iterations fails every sample; after more failed samples in a row than
# the horizon can bridge with its previous plan the run stops, with status solver_failed.
model: point_mass_3d
gait: {steps: 4}
solver:
  name: ipopt
  ipopt: {max_iter: 3}
