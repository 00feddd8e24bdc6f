# Walking while turning, like figure 2.7 (§2.4): 0.2 m/s forward with a yaw rate of 0.3 rad/s
# from the first step until t = 12 s, then stop. The feet and trunk orientations are decided
# before the translations, (2.30)–(2.33). Everything not stated is the herdt2010 default.
duration: 14.0                   # s

references:
  - {start: 0.0}                 # stand still during the initial double support
  - {start: 0.8, vx: 0.2, wz: 0.3}  # from the beginning of the first step (0.8 s)
  - {start: 12.0}                # stop
