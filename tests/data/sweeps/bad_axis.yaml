# A grid key the scenario does not have: named with the run before anything runs.
scenario: ../../../scenarios/walk_com_polyhedron.yaml
grid:
  references[1].vx: [0.3]
  robot.com_heigth: [0.8]
