# figures.energy.baseline that is not a value of its series axis.
scenario: ../../../scenarios/walk_com_polyhedron.yaml
grid:
  reachability.constraints: [com_polyhedron, com_polyhedron_toes]
figures:
  energy: {series: reachability.constraints, baseline: foot_polygon}
multibody: true
