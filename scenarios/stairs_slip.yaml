# Compliant stair climbing, thesis §4.3.2 (figure 4.4): stairs.yaml with the SLIP term (4.43),
# k = 2000 kg/s², β = 4e-2. The target is gravity-compensated: the spring's acceleration pattern
# alone, c̈ − (k/m)(l0/‖c − p‖ − 1)(c − p). As printed, (4.43) also keeps g in the target, and the
# spring then carries the weight only when compressed by m g / k ≈ 0.25 m: the β term pulls the
# CoM down to 0.50 m above the surface and the force peaks grow (824 N against 583 N without
# compliance) instead of shrinking as in figure 4.4 (scenarios/README.md, "SLIP target").
# Every value is stated, even where it equals the default, because this file is the reference.
name: stairs_slip
model: point_mass_3d              # or contact_force_edges ((4.9)–(4.11)), point_mass_acceleration_3d (app. D), multi_particle (§4.2.1)

robot:
  mass: 50.0                      # m [kg]
  gravity: 9.81                   # g [m/s²]
  leg_length: 1.0                 # l0 [m]
  foot_length: 0.20               # m
  foot_width: 0.10                # m
  max_force_factor: 2.0           # a corner carries at most 2 m g (4.41)
  friction: 0.5                   # μ (contact_force_edges only)
  min_leg_length: 0.7             # m: footsteps nearer to the CoM are unreachable
  max_leg_length: 1.1             # m: farther ones too, and a CoM this far from its foot fell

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
  slip: 4.0e-2                    # β (4.43)

slip:
  stiffness: 2000.0               # k [kg/s²]
  target: gravity_compensated     # or as_printed

solver:
  name: rti                       # ipopt, sqp or rti (stride run --solver)
  iterations: 2                   # SQP iterations per sample (§4.3.2)
  integrator: erk                 # erk (RK4) or cvodes
  erk_substeps: 2                 # RK4 steps per sample

plant_substeps: 10                # the plant's RK4 steps per sample, one trajectory row each
