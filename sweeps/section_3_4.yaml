# The simulation series of thesis §3.4: every combination of the CoM height at the redirection
# instants c^z(t_r) in [0.8, 0.9] m, the redirection speed |ċ^z(t_r)| in [0, 0.1] m/s (3.22) and
# the forward reference in [0.1, 0.8] m/s (3.23), each walked for 10 s by the three schemes:
# chapter 2's landing polygon, the CoM polyhedra (3.8)–(3.9), and those with toes (3.17).
# 6 x 3 x 8 x 3 = 432 runs, each also judged by the biped's inverse dynamics (multibody: true).
# `stride sweep sweeps/section_3_4.yaml` (or under mpirun -n K).
name: section_3_4
scenario: ../scenarios/walk_com_polyhedron.yaml
grid:
  robot.com_height: [0.80, 0.82, 0.84, 0.86, 0.88, 0.90]
  vertical.redirection_speed: [0.0, 0.05, 0.1]
  references[1].vx: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]
  reachability.constraints: [foot_polygon, com_polyhedron, com_polyhedron_toes]
figures:
  velocity:          # figure 3.5: attained sagittal velocity against the reference
    x: references[1].vx
    series: reachability.constraints
  trajectories:      # figure 3.6: CoM, CoP and feet of the three schemes at one high reference
    series: reachability.constraints
    at: {robot.com_height: 0.80, vertical.redirection_speed: 0.05, "references[1].vx": 0.6}
  energy:            # figure 3.4: (3.24) and (3.25) on the biped against the realised velocity
    series: reachability.constraints
    baseline: com_polyhedron   # energy.md: toes against the same walks without
multibody: true      # judge every run by the biped's inverse dynamics (energy, true CoP)
