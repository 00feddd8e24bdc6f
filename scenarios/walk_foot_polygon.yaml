# One walk of the §3.4 study (figure 3.6), scheme foot_polygon:
# chapter 2's scheme: the landing polygon (2.62), blind to the legs' reach.
# HRP-2-like robot (herdt2010's defaults), 10 s forward at 0.6 m/s from rest, the CoM height
# predefined around 0.80 m with redirection speed 0.05 m/s (3.22). The three walk_*.yaml files
# differ only in reachability.constraints; sweeps/section_3_4.yaml runs the whole grid.
name: walk_foot_polygon
duration: 10.0
robot:
  com_height: 0.80               # c^z(t_r) [m]
vertical:
  redirection_speed: 0.05        # |ċ^z(t_r)| [m/s]
reachability:
  constraints: foot_polygon
references:
  - {start: 0.0}                 # standing during the initial double support
  - {start: 0.8, vx: 0.6}        # [m/s]
