# Head seas: a JONSWAP sea (Hs 3 m, Tp 8 s, cos-2s spreading s = 10) running aft onto the ship sailing at 2 m/s; the module is released into the developed sea at 12 s.
# The ship's motion is prescribed by the displacement RAOs of a 150 m box ship computed with
# Capytaine (rao/box_ship_150m.csv, rao/make_box_ship_rao.py). The sea grows over
# waves.ramp_time; the hook holds the module on the ramp until initial.module.release_time.
# Keys not given take the defaults of drake_launch/scenario/schema.py.
name: rough_head_seas_hs3
description: >-
  Head seas: a JONSWAP sea (Hs 3 m, Tp 8 s, cos-2s spreading s = 10) running aft onto the ship sailing at 2 m/s; the module is released into the developed sea at 12 s.
seed: 2026
ship:
  motion: rao
  rao_table: rao/box_ship_150m.csv
  rao_origin: [-75.0, 0.0, -3.0]    # the box ship's centre of gravity in the ship frame S
  forward_speed: 2.0
  hinge_height: 7.0
initial:
  ramp_angle_deg: 26.0
  module:
    placement: on_ramp
    station: 0.2             # trailing end 0.2 m past the hinge: clear of the deck edge
    release_time: 12.0
effects:
  waves: true
  wind: true
waves:
  sea: spectrum
  ramp_time: 10.0
  spectrum:
    kind: jonswap
    hs: 3.0
    tp: 8.0
    gamma: 3.3
    direction_deg: 0.0            # travel direction from +x_W (aft) towards +y_W
    spreading_s: 10.0
    directions: 5
    components: 200
wind:
  speed: 15.0
  direction_deg: 0.0
  drag_coefficient: 1.0
simulation:
  duration: 25.0
