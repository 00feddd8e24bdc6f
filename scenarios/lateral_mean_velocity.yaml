# Thesis §2.3.2, figure 2.5 (right): regulating the mean velocity over two steps (2.29) instead
# of the instantaneous velocity (2.26), which during lateral walking reaches only about 2/3 of
# the reference. (2.29) needs a horizon of at least four steps: 32 samples = 3.2 s.
# Everything not stated is the herdt2010 default (HRP-2, 0.8 s steps).
# Weights: γ = 1 with a weak instantaneous term (0.05) that damps the sway in the mean term's
# null space (§2.3.2); without it a reference beyond the polygon's cap makes the robot fall.
duration: 14.0                   # s

horizon:
  sample_time: 0.1               # T [s]
  samples: 32                    # N: 3.2 s = four steps

weights:
  velocity: 0.05                 # (2.26), weak: damps the sway in the mean term's null space
  jerk: 1.0e-6                   # α (2.27)
  cop_centring: 1.0e-6           # β (2.28)
  mean_velocity: 1.0             # γ (2.29)

references:
  - {start: 0.0}                 # stand still during the initial double support
  - {start: 0.8, vy: 0.1}        # 0.1 m/s to the left from the first step (within the polygon)
  - {start: 12.0}                # stop
