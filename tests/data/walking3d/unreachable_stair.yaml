# A 40 cm stair: from the CoM standing over footstep 1, footstep 2's surface is 0.6 m away,
# nearer than robot.min_leg_length (0.7 m) lets the leg fold.
model: point_mass_3d
step_heights: [0.0, 0.0, 0.4]
