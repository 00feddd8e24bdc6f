# A small sweep for the tests (tests/sweep.sh): two references, two schemes, 4 s walks.
name: quick
scenario: ../scenarios/walk_com_polyhedron.yaml
grid:
  duration: [4.0]
  references[1].vx: [0.3, 0.6]
  reachability.constraints: [foot_polygon, com_polyhedron_toes]
figures:
  velocity: {x: "references[1].vx", series: reachability.constraints}
  trajectories: {series: reachability.constraints, at: {"references[1].vx": 0.6}}
  energy: {series: reachability.constraints, baseline: foot_polygon}
multibody: true
