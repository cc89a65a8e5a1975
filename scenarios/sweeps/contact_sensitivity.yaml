# Contact-parameter sensitivity of the paper's scenario 1 (still water): the paper leaves
# the node-contact law's parameters open (docs/paper_data.md: E_spr, s_spr or R_MAX, mu, c_DAMP).
# How much do the launch's outcomes (peak specific force, peak contact force, the time
# the module leaves the ramp, the water entry) depend on them? A seeded Monte Carlo set,
# each parameter over a factor ~2 around the default of drake_launch/scenario/schema.py
# (stiffness 5e6 N/m, R_MAX 3e5 N, damping 4e4 N s/m, friction 0.05): 100 launches. The
# parameter panels give each one's Spearman rank correlation with the outcome.
#
#   drake-launch sweep scenarios/sweeps/contact_sensitivity.yaml --workers 2
#   drake-launch sweep-plot runs/contact_sensitivity_sweep --color peak_contact_force.value_N
#
# Takes 1.8 min on 2 local workers of this 2-core machine (107 s, with other work on it:
# load ~4.8; ~1.9 s per launch in its worker).
scenario: ../scenario1_still_water.yaml
name: contact_sensitivity
description: >-
  Scenario 1: contact.stiffness, contact.max_force (R_MAX), contact.damping and
  contact.friction sampled around their defaults, 100 launches of 10 s.
monte_carlo:
  count: 100
  seed: 2026
  parameters:
    contact.stiffness: {log_uniform: [2.5e+6, 1.0e+7]}   # E_spr per node [N/m]
    contact.max_force: {log_uniform: [1.5e+5, 6.0e+5]}   # R_MAX per node [N]
    contact.damping: {log_uniform: [2.0e+4, 8.0e+4]}     # c_DAMP per node [N s/m]
    contact.friction: {uniform: [0.025, 0.10]}           # rolling friction mu
