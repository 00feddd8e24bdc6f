# A malformed options file for the CLI tests: a list where a value belongs
max_iter: 3
linear_solver:
  - mumps
