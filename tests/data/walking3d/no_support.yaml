# A contact schedule without a single footstep: nothing to stand on.
model: point_mass_3d
gait:
  steps: 0
