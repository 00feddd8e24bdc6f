# One walk of the §3.4 study (figure 3.6), scheme com_polyhedron_toes:
# §3.3: the same, the rear foot turning about its toe as its CoP passes the toe joint, (3.12), (3.17).
# HRP-2-like robot (herdt2010's defaults), 10 s forward at 0.6 m/s from rest, the CoM height
# predefined around 0.80 m with redirection speed 0.05 m/s (3.22). The three walk_*.yaml files
# differ only in reachability.constraints; sweeps/section_3_4.yaml runs the whole grid.
name: walk_com_polyhedron_toes
duration: 10.0
robot:
  com_height: 0.80               # c^z(t_r) [m]
vertical:
  redirection_speed: 0.05        # |ċ^z(t_r)| [m/s]
reachability:
  constraints: com_polyhedron_toes
references:
  - {start: 0.0}                 # standing during the initial double support
  - {start: 0.8, vx: 0.6}        # [m/s]
