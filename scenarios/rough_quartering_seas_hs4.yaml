# Stern-quartering seas: a JONSWAP sea (Hs 4 m, Tp 9 s, s = 10) running forward and to starboard at 30 deg off the ship's course, ship sailing at 1 m/s; release at 12 s.
# The ship's motion is prescribed by the displacement RAOs of a 150 m box ship computed with
# Capytaine (rao/box_ship_150m.csv, rao/make_box_ship_rao.py). The sea grows over
# waves.ramp_time; the hook holds the module on the ramp until initial.module.release_time.
# Keys not given take the defaults of drake_launch/scenario/schema.py.
name: rough_quartering_seas_hs4
description: >-
  Stern-quartering seas: a JONSWAP sea (Hs 4 m, Tp 9 s, s = 10) running forward and to starboard at 30 deg off the ship's course, ship sailing at 1 m/s; release at 12 s.
seed: 2026
ship:
  motion: rao
  rao_table: rao/box_ship_150m.csv
  rao_origin: [-75.0, 0.0, -3.0]    # the box ship's centre of gravity in the ship frame S
  forward_speed: 1.0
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
    hs: 4.0
    tp: 9.0
    gamma: 3.3
    direction_deg: 150.0            # travel direction from +x_W (aft) towards +y_W
    spreading_s: 10.0
    directions: 5
    components: 200
wind:
  speed: 15.0
  direction_deg: 150.0
  drag_coefficient: 1.0
simulation:
  duration: 25.0
