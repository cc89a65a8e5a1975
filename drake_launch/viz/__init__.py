"""Meshcat playback of a launch.

What lives here:

- `playback.py`: pure functions that draw a `LaunchResult` in Drake's own Meshcat
  (`pydrake.geometry.Meshcat`): the module's hull, the ramp with its pontoon, the ship's
  stern and the water surface (a grid that follows the waves in a rough sea), optionally
  the contact and hydrodynamic force vectors as arrows; the whole launch as a Meshcat
  animation, and its self-contained static HTML export (`playback.html`).
- `recorded.py`: a recorded run read back from an output folder (`trajectory.npz` and
  `scenario_resolved.yaml`, written by `drake_launch.output.write`), for
  `drake-launch play DIR`.
"""
