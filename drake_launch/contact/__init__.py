"""Contact between the module and the ramp and ship decks (paper eqs. 6–9), and the ramp's
end stop.

- `nodes.py`: pure functions and the data of node-on-patch contact.
- `node_contact.py`: `NodeContact`, the LeafSystem of all node/patch pairs.
- `ramp_stop.py`: `RampStop`, the one-sided spring-damper at the hinge's angle limits.
"""
