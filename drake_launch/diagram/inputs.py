"""The files a scenario points at, read and checked before anything runs.

`check_inputs(scenario)` reads the wave component table or elevation record (when the
waves use one), the RAO table (ship.motion = rao) and the user hull meshes with the very
readers the Diagram uses (`waves.sea_states`, `ship.rao`, `geometry.hull`), which check
encoding, header, row lengths, finite values, ranges and monotonic time of a table and the
closure, size and face count of a mesh; it also checks the face count of the generated
boxes (from the panel sizes) and the module's centre of mass against a user hull. The
readers cache what they read, so building the Diagram afterwards reads nothing twice.

It lives here, above the scenario loader, because it uses the readers of higher layers
(ARCHITECTURE.md, "Layers"); `make_launch_diagram`, `run_launch` and every command of the
CLI call it right after loading the scenario. Every problem is a one-line `ScenarioError` naming the
scenario, the key and the file.
"""

from __future__ import annotations

import math
import weakref

import numpy as np

from drake_launch.errors import DrakeLaunchError, ScenarioError
from drake_launch.scenario import mass
from drake_launch.scenario.load import one_line
from drake_launch.scenario.schema import Scenario
from drake_launch.ship.rao import read_rao_table
from drake_launch.waves import sea_states

#: (scenario key, hull name, the scenario keys of its stated size (x, y, z)).
HULL_KEYS = (
    ("module.hull_mesh", "module", ("module.length", "module.breadth", "module.height")),
    ("pontoon.hull_mesh", "pontoon", ("pontoon.length", "pontoon.breadth", "pontoon.height")),
    ("ship.hull_mesh", "ship", ("ship.stern_length", "ship.beam",
                                "ship.hinge_height + ship.draught")),
)


def _stated_size(s: Scenario, name: str):
    if name == "module":
        return (s.module.length, s.module.breadth, s.module.height)
    if name == "pontoon":
        return (s.pontoon.length, s.pontoon.breadth, s.pontoon.height)
    return (s.ship.stern_length, s.ship.beam, s.ship.hinge_height + s.ship.draught)


def check_sea_steepness(s: Scenario, source: str = "") -> None:
    """Refuse a regular wave, or a component of a wave table or record, steeper than
    Miche's breaking limit (no such wave exists), and warn of a sea state steeper than
    observed seas (`sea_states.SEA_STEEPNESS_WARN`, `steep_sea`)."""
    import warnings

    if not s.effects.waves:
        return
    env = s.environment
    depth = math.inf if env.water_depth is None else float(env.water_depth)
    w = s.waves
    if w.sea == "regular" and w.regular.height > 0.0:
        r = w.regular
        h_max = sea_states.breaking_height(r.period, depth, env.gravity)
        if r.height > h_max:
            raise ScenarioError(source, "waves.regular.height",
                                f"{r.height:g} m at waves.regular.period = {r.period:g} s is "
                                f"steeper than a wave can be: Miche's breaking limit "
                                f"H/lambda = {sea_states.MICHE} tanh(k d) allows at most "
                                f"{h_max:.3g} m")
    components = _components(s) if w.sea in ("table", "record") else None
    if components is not None:
        key, a, om = components
        bad = np.flatnonzero(2.0 * a > sea_states.breaking_heights(om, depth, env.gravity))
        if bad.size:
            i = int(bad[np.argmax(a[bad])])
            h_max = sea_states.breaking_height(2 * math.pi / om[i], depth, env.gravity)
            what = ("its component" if key == "waves.table" else "its harmonic")
            raise ScenarioError(getattr(w, key.split(".")[1]), key,
                                f"{what} of amplitude {a[i]:.4g} m at period "
                                f"{2 * math.pi / om[i]:.4g} s (H = {2 * a[i]:.4g} m) is "
                                f"steeper than a wave can be: Miche's breaking limit "
                                f"H/lambda = {sea_states.MICHE} tanh(k d) allows at most "
                                f"{h_max:.3g} m ({bad.size} of {a.size} such)")
    sp = w.spectrum
    if w.sea == "spectrum" and sp.spreading_s > 0.0 and sp.components % sp.directions:
        n_f = sea_states.frequency_count(sp.components, sp.directions)
        warnings.warn(SeaStateWarning(
            f"waves.spectrum.components = {sp.components} over waves.spectrum.directions = "
            f"{sp.directions} bins: the sea has {n_f} frequencies x {sp.directions} "
            f"directions = {n_f * sp.directions} components (a multiple of the bins)"),
            stacklevel=2)
    steep = steep_sea(s, components)
    if steep is not None:
        key, hs, tp, ratio = steep
        # One message for every caller (the CLI, the build, the run check the same
        # scenario): shown once.
        warnings.warn(SeaStateWarning(
            f"{key}: Hs = {hs:.3g} m at Tp = {tp:.3g} s has Hs/lambda_p = "
            f"1/{1 / ratio:.3g}, steeper than observed seas "
            f"(1/{1 / sea_states.SEA_STEEPNESS_WARN:.3g}; severe seas lie near 1/16 to 1/20): "
            "such a sea breaks, and linear waves do not describe it"), stacklevel=2)


def _components(s: Scenario):
    """(key, amplitudes, angular frequencies) of the scenario's wave table or record, from
    the readers the simulation uses."""
    w = s.waves
    if w.sea == "table":
        a, om, _, _ = sea_states.table_components(w.table)
        return "waves.table", a, om
    a, om, _, _ = sea_states.record_components(w.record, w.record_direction_deg,
                                               w.record_components)
    return "waves.record", a, om


#: A table or record with more than this share of its variance at one frequency is a
#: regular wave (bounded by Miche's limit per component), not a sea with a significant
#: steepness.
REGULAR_SHARE = 0.9


def steep_sea(s: Scenario, components=None) -> tuple[str, float, float, float] | None:
    """(key, Hs, Tp, Hs/λp) of the scenario's irregular sea (a spectrum, or a wave table or
    record: `sea_states.component_sea`) when it is steeper than observed seas
    (`sea_states.SEA_STEEPNESS_WARN`), else None (also without waves, or with a regular
    wave: a table or record with more than `REGULAR_SHARE` of its variance at one
    frequency, which Miche's limit bounds). ``components``: the table's or record's
    (key, amplitudes, angular frequencies) when the caller has read them (`_components`).
    """
    w = s.waves
    if not s.effects.waves:
        return None
    if w.sea == "spectrum" and w.spectrum.hs > 0.0:
        key, hs, tp = "waves.spectrum", w.spectrum.hs, w.spectrum.tp
    elif w.sea in ("table", "record"):
        key, a, om = components if components is not None else _components(s)
        hs, tp, share = sea_states.component_sea(a, om)
        if share > REGULAR_SHARE:  # a regular wave, which Miche's limit bounds
            return None
    else:
        return None
    steep = sea_states.significant_steepness(hs, tp, s.environment.gravity)
    return (key, hs, tp, steep) if steep > sea_states.SEA_STEEPNESS_WARN else None


class SeaStateWarning(UserWarning):
    """A sea state outside the range where the linear wave model describes real seas."""


#: Scenario objects whose inputs passed `check_inputs`, with their repr then: a command
#: checks once (the CLI, then `run_launch` and `make_launch_diagram` on the same object
#: find it checked); a scenario changed since is checked again.
_CHECKED: dict = {}  # id → (weak reference, repr)


def check_inputs(s: Scenario, source: str = "") -> None:
    """Read every file the scenario uses, with the readers the simulation uses (so each is
    checked before anything runs): the wave table or record (when the waves use it), the
    RAO table (ship.motion = rao) and the user hull meshes (closed, consistent winding, size
    against the scenario's stated dimensions, face count). Readers cache what they read,
    so building the Diagram afterwards does not read the files again. Once per scenario
    object and content (`_CHECKED`)."""
    state = repr(s)
    seen = _CHECKED.get(id(s))
    if seen is not None and seen[0]() is s and seen[1] == state:
        return
    _check_inputs(s, source)
    for k in [k for k, (ref, _) in _CHECKED.items() if ref() is None]:
        del _CHECKED[k]  # scenarios gone since
    _CHECKED[id(s)] = (weakref.ref(s), state)


def _check_inputs(s: Scenario, source: str) -> None:

    def wrap(key, fn, *args):
        try:
            return fn(*args)
        except ScenarioError:
            raise
        except DrakeLaunchError as exc:  # a MeshError: the message names the mesh file
            raise ScenarioError(source, key, one_line(exc)) from None

    check_sea_steepness(s, source)
    # trimesh (1.2 s to import) only once the sea is known to be possible: a breaking wave
    # is refused as fast as a key out of its range.
    from drake_launch.geometry.hull import (
        MAX_FACES,
        box_face_count,
        check_hull_size,
        face_cost_text,
        load_hull_mesh,
    )

    # (The wave table or record was read and checked by check_sea_steepness.)
    if s.ship.motion == "rao":
        read_rao_table(s.ship.rao_table)
    for key, name, size_keys in HULL_KEYS:
        section = getattr(s, key.split(".")[0])
        if not section.hull_mesh or (name == "module" and not s.module.present):
            continue
        hull = wrap(key, load_hull_mesh, section.hull_mesh, name)
        wrap(key, check_hull_size, hull, _stated_size(s, name), size_keys)
        if name in ("module", "pontoon"):
            b = hull.bounds_B
            com_key, com = (("module.center_of_mass", s.module.center_of_mass)
                            if name == "module" else ("pontoon.hull_mesh", (0.0, 0.0, 0.0)))
            for i, axis in enumerate("xyz"):
                if not b[0, i] <= com[i] <= b[1, i]:
                    what = (f"{axis} = {com[i]:g} m" if name == "module" else
                            f"the origin of the pontoon's centred frame P (its centre of "
                            f"mass), {axis} = 0,")
                    raise ScenarioError(source,
                                        f"{com_key}[{i}]" if name == "module" else com_key,
                                        f"{what} lies outside the hull mesh, "
                                        f"[{b[0, i]:.4g}, {b[1, i]:.4g}] m "
                                        f"({section.hull_mesh})")
            mass.check_mass_properties(s, name, hull.vertices_B, hull.volume, source)
    boxes = [("ramp", (s.ramp.length, s.ramp.breadth, s.ramp.structure_depth))]
    if not s.pontoon.hull_mesh:
        boxes.append(("pontoon", _stated_size(s, "pontoon")))
    if s.module.present and not s.module.hull_mesh:
        boxes.append(("module", _stated_size(s, "module")))
    for sec, size in boxes:
        n = box_face_count(size, getattr(s, sec).panel_size)
        if n > MAX_FACES:
            raise ScenarioError(source, f"{sec}.panel_size",
                                f"{getattr(s, sec).panel_size:g} m makes {n} faces, more than "
                                f"the {MAX_FACES} allowed: {face_cost_text(n)}")
