# stairs.yaml at the size of the shipped MuJoCo biped (data/biped/hrp2_like.xml), so that
# `stride run --multibody` can judge a 3D plan by the biped following it (issue 17): its mass,
# l0 = 0.80 m (the biped's stretched legs hold its CoM at most 0.865 m high) and leg lengths to
# match; the footsteps and the stairs of stairs.yaml. Compare the models with --multibody and
# `model:` point_mass_3d, contact_force_edges or multi_particle.
name: stairs_biped
model: point_mass_3d              # or contact_force_edges ((4.9)–(4.11)), point_mass_acceleration_3d (app. D), multi_particle (§4.2.1)

robot:
  mass: 58.0                      # m [kg], the biped's
  gravity: 9.81                   # g [m/s²]
  leg_length: 0.80                # l0 [m], within the biped's reach (its CoM at most 0.865 m)
  foot_length: 0.20               # m
  foot_width: 0.10                # m
  max_force_factor: 2.0           # a corner carries at most 2 m g (4.41)
  friction: 0.5                   # μ (contact_force_edges only)
  min_leg_length: 0.6             # m: footsteps nearer to the CoM are unreachable
  max_leg_length: 0.9             # m: farther ones too, and a CoM this far from its foot fell
  leg_mass: 2.6                   # multi_particle: each leg particle, as `stride biped identify` fits it to the biped
  leg_particle_height: 0.361      # m: a leg's CoM above its sole, standing

gait:
  single_support: 0.7             # s, sampled
  double_support: 0.1             # s, not sampled
  step_length: 0.2                # m
  step_width: 0.2                 # m
  steps: 10                       # footsteps; the run lasts 10 × 0.7 s of sampled time
  first_support: left

# Surface height under footstep 0, 1, 2, …: flat for footsteps 0–2, stairs up at footsteps 3, 4
# and 5 (between the 2nd and the 6th step), then a landing.
step_heights: [0.0, 0.0, 0.0, 0.04, 0.06, 0.08]

sample_time: 0.1                  # T [s]
horizon: 10                       # N

weights:
  leg_length: 2.0                 # (4.35): (4.38) has no ½ on it, stride's costs are ½ w r²
  force_rate: 1.0e-8              # α (4.36)
  terminal: 1.0e3                 # γ (4.37)
  slip: 0.0                       # β (4.43): no compliance here, see stairs_slip.yaml

slip:
  stiffness: 2000.0               # k [kg/s²] (unused with slip weight 0)
  target: gravity_compensated

solver:
  name: rti                       # ipopt, sqp or rti (stride run --solver)
  iterations: 2                   # SQP iterations per sample (§4.3.2)
  integrator: erk                 # erk (RK4) or cvodes
  erk_substeps: 2                 # RK4 steps per sample

plant_substeps: 10                # the plant's RK4 steps per sample, one trajectory row each
