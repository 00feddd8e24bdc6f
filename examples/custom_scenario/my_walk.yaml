# A user's own walking scenario (examples/custom_scenario): HRP-2 of herdt2010 (every key not
# given is herdt2010's), walking forward faster, then slower, then stopping. See stride's
# scenarios/README.md for every key.
name: my_walk
duration: 16.0                     # s

references:
  - {start: 0.0}                   # stand during the initial double support
  - {start: 0.8, vx: 0.3}          # from the first step: 0.3 m/s forward
  - {start: 6.4, vx: 0.15}         # then 0.15 m/s
  - {start: 12.0}                  # stop
