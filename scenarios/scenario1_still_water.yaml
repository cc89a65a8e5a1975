# The paper's scenario no. 1: launching in still water.
# Keys not given here take the defaults of drake_launch/scenario/schema.py, which are the
# paper's tables (module length 12.3 m, see docs/paper_data.md) and justified choices where the
# paper is silent. `drake-launch show scenarios/scenario1_still_water.yaml` prints them all.
name: scenario1_still_water
description: >-
  Paper, scenario no. 1: ramp hinge 7.0 m above still water, ramp at 26 deg at t = 0,
  module released from rest on the ramp with its trailing end at the hinge.
# The paper's hydrodynamic model (strip theory, eq. 18, no radiation damping), kept
# explicitly: new scenarios default to the BEM model (scenario1_bem.yaml is this launch
# with it).
module:
  hydrodynamic_model: paper
pontoon:
  hydrodynamic_model: paper
ship:
  motion: fixed
  hinge_height: 7.0          # H_RF [m]
initial:
  ramp_angle_deg: 26.0       # alpha_R at t = 0
  module:
    placement: on_ramp
    station: 0.0             # trailing end at the hinge: the whole module on the ramp
waves:
  regular:
    height: 0.0              # H_W: still water
effects:
  hydrostatics: true
  drag: true
  contact: true
  waves: false
simulation:
  duration: 10.0
