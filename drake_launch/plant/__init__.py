"""The multibody plant and the Diagram: SDFormat rendering, bodies, joints, wiring.

- `sdf.py` renders the SDFormat model of ship, ramp, pontoon and module from a scenario.
- `ports.py` holds the small helpers every force LeafSystem uses (pose arrays, force
  lists, `declare_force_outputs`); `wrench_sum.py` sums the systems' wrenches per body.
- `launch_diagram.py` has `make_launch_diagram(scenario)`: the one function that builds
  the Diagram.
"""
