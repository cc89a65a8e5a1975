# The paper's scenario no. 1 (scenario1_still_water.yaml) with the BEM hydrodynamic model.
# Keys not given here take the defaults of drake_launch/scenario/schema.py, which are the
# paper's tables (module length 12.3 m, see docs/paper_data.md) and justified choices where the
# paper is silent. `drake-launch show scenarios/scenario1_bem.yaml` prints them all.
name: scenario1_bem
description: >-
  Paper, scenario no. 1 with BEM hydrodynamics: ramp hinge 7.0 m above still water, ramp
  at 26 deg at t = 0, module released from rest on the ramp with its trailing end at the
  hinge.
# BEM hydrodynamics for the module and the pontoon (Capytaine coefficients shipped in
# models/bem/): A-infinity as added mass, the radiation memory of B(omega) as a
# state-space system, added mass and memory scaled with the wetted area (eq. 18).
module:
  hydrodynamic_model: bem
pontoon:
  hydrodynamic_model: bem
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
