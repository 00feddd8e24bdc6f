# A list index the base scenario does not have.
scenario: ../../../scenarios/walk_com_polyhedron.yaml
grid:
  references[5].vx: [0.3]
