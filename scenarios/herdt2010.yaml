# The reference scenario of thesis §2.3 (figures 2.2–2.4): HRP-2 starts from rest in double
# support and walks for 20 s, one step every 0.8 s (0.7 s single + 0.1 s double support).
# Step k (k = 1, 2, …) spans [0.8 k, 0.8 (k + 1)] s: the first 0.8 s are the initial double
# support, so "the beginning of the first step" is t = 0.8 s, step 3 begins at 2.4 s, the
# middle of step 7 is 6 s, the beginning of step 15 is 12 s and the middle of step 22 is 18 s.
# Every value is stated, even where it equals the default, because this file is the reference.
name: herdt2010
duration: 20.0                   # s

robot:                           # HRP-2
  com_height: 0.814              # h [m], LIPM plane (2.39)
  gravity: 9.81                  # g [m/s²]
  sole_length: 0.2172            # m
  sole_width: 0.138              # m
  cop_margin: 0.03               # the CoP stays 3 cm inside the sole's edges (2.57)
  feet_distance: 0.2             # m, lateral distance of the feet at rest
  # Landing region of the right foot relative to the left support foot (2.62), figure 2.10;
  # counter-clockwise, mirrored for the left foot.
  foot_polygon: [[-0.28, -0.2], [-0.2, -0.3], [0.0, -0.4], [0.2, -0.3], [0.28, -0.2]]
  max_foot_speed: 1.0            # v_max [m/s] (2.25)
  max_trunk_foot_yaw: 0.5        # Δθ_max [rad] (2.31)
  max_trunk_foot_yaw_rate: 2.0   # Δθ̇_max [rad/s] (2.32)
  max_trunk_foot_yaw_accel: 10.0 # Δθ̈_max [rad/s²] (2.33)
  max_feet_yaw: 0.35             # |θ_left − θ_right| [rad]

gait:
  single_support: 0.7            # s
  double_support: 0.1            # s, one sample
  first_step: right              # the left foot supports steps 1, 3, … (see README: gait)
  start_delay: 0.8               # s standing before the first step (the QPs preview it)

horizon:
  sample_time: 0.1               # T [s] (2.35)
  samples: 16                    # N: 1.6 s = two steps

weights:                         # objective (2.47)
  velocity: 1.0                  # (2.26)
  jerk: 1.0e-6                   # α (2.27)
  cop_centring: 1.0e-6           # β (2.28)
  mean_velocity: 0.0             # γ (2.29), off here; see lateral_mean_velocity.yaml

controller:
  cop_mode: free
  baseline_cop_weight: 1000.0
  warm_start: true
  soft_constraint_penalty: 1.0e4
  max_qp_iterations: 1000

references:                      # trunk frame, piecewise constant
  - {start: 0.0}                 # stand still during the initial double support
  - {start: 0.8, vx: 0.3}        # 0.3 m/s forward from the beginning of the first step
  # 0.2 m/s to the right from the middle of step 7. More than the foot polygon allows
  # sideways (0.125 m/s): the loader warns, and the robot walks as fast as its feet allow.
  - {start: 6.0, vy: -0.2}
  - {start: 12.0, vx: 0.3}       # forward again from the beginning of step 15
  - {start: 18.0}                # stop from the middle of step 22

pushes:
  - {time: 2.4, dvy: 0.2}        # an impulse to the left at the beginning of step 3
