# A figure axis that is not a grid axis.
scenario: ../../../scenarios/walk_com_polyhedron.yaml
grid:
  references[1].vx: [0.3, 0.4]
figures:
  velocity: {x: robot.com_height, series: "references[1].vx"}
