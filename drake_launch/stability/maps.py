"""Stability maps: `ramp_stability` over hinge height × module station × pontoon volume,
run as a sweep on a Dask cluster (a `distributed.LocalCluster` of worker processes unless
a client is given), written as CSV and PNG.

Each point builds its own Diagram in its worker (Drake objects are not sent between
processes; the scenario dataclass is). On each map (one per module station) the colour is
the equilibrium angle; markers show where the ramp rests on its stop, where the pontoon is
dry or fully immersed, where the equilibrium is unstable, and where none was found.
"""

from __future__ import annotations

import csv
import io
import math

import numpy as np

FIELDS = ("hinge_height", "module_station", "pontoon_volume", "converged",
          "equilibrium_angle_deg", "on_stop", "pontoon", "restoring_moment_slope",
          "pitch_period", "pitch_damping_ratio", "stable", "max_real_eigenvalue")


def _point(s, station, hinge_height, volume, sea_level):
    from drake_launch.stability.study import ramp_stability

    asked = dict(hinge_height=hinge_height, module_station=station,
                 pontoon_volume=(volume if volume is not None
                                 else s.pontoon.length * s.pontoon.breadth * s.pontoon.height))
    try:
        r = ramp_stability(s, station, hinge_height, sea_level, volume)
    except Exception as exc:  # a point that cannot be built is reported, not fatal
        return dict(asked, converged=False, error=str(exc) or type(exc).__name__)
    # The map's axes are the values asked for (not values recomputed from them).
    return {**{k: r[k] for k in FIELDS}, **asked}


def stability_map(s, hinge_heights, stations, volumes, sea_level=0.0, client=None,
                  workers: int = 2, progress: bool = False) -> list[dict]:
    """Rows of `FIELDS` for every (hinge height, station, volume); station None = no
    module.

    Raises:
        ScenarioError: a value outside the range of the key it stands for
            (`study.check_stability_args`), more than MAX_MAP_POINTS points or a bad
            ``workers``, before the cluster starts.
    """
    from drake_launch.errors import ScenarioError
    from drake_launch.stability.study import check_stability_args

    tasks = [(st, h, v) for st in stations for v in volumes for h in hinge_heights]
    if not tasks or len(tasks) > MAX_MAP_POINTS:
        raise ScenarioError("stability_map", "points", f"{len(tasks)} points; 1 to "
                            f"{MAX_MAP_POINTS} allowed (~1-3 s each per worker)")
    for st in stations:
        check_stability_args(s, station=st, sea_level=sea_level, names={"station": "stations"})
    for h in hinge_heights:
        check_stability_args(s, hinge_height=h, sea_level=sea_level,
                             names={"hinge_height": "hinge heights"})
    for v in volumes:
        check_stability_args(s, pontoon_volume=v, sea_level=sea_level,
                             names={"pontoon_volume": "pontoon volumes"})
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= 64:
        raise ScenarioError("stability_map", "workers", f"{workers!r}: an integer in 1..64")
    own = None
    if client is None:
        from distributed import Client, LocalCluster

        own = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           dashboard_address=None, host="127.0.0.1")
        client = Client(own)
    try:
        futures = [client.submit(_point, s, st, h, v, sea_level, pure=False)
                   for st, h, v in tasks]
        if progress:
            from distributed import as_completed
            from tqdm import tqdm

            for _ in tqdm(as_completed(futures), total=len(futures), desc="stability map"):
                pass
        rows = client.gather(futures)
    finally:
        if own is not None:
            client.close()
            own.close()
    return rows


#: Most distinct (hinge height, pontoon volume) pairs `bem_solves_needed` looks at: each
#: costs a layout (~0.1 s), the solves it counts ~1 min each.
MAX_BEM_CHECKS = 100


def bem_solves_needed(s, hinge_heights, stations, volumes, sea_level=0.0) -> int | None:
    """How many BEM solves (Capytaine, `hydro.bem.solve`) the map's points need because their
    hull's reference state is in neither the shipped files nor the cache: 0 when no hull
    is on the `bem` model; None when there are more than MAX_BEM_CHECKS distinct (hinge
    height, pontoon volume) pairs to look at."""
    from drake_launch.hydro.assembly import BEM_HULLS, hydrodynamic_model
    from drake_launch.hydro.bem.request import scenario_bem_requests
    from drake_launch.hydro.bem.store import find_stored
    from drake_launch.model.layout import make_layout
    from drake_launch.stability.equilibrium import stability_scenario

    hulls = [h for h in BEM_HULLS if hydrodynamic_model(s, h) == "bem"]
    if not hulls:
        return 0
    pairs = [(h, v) for h in hinge_heights for v in volumes]
    if len(pairs) > MAX_BEM_CHECKS:
        return None
    # The module's state does not depend on the ramp's: it is looked at once, with the
    # first pair, from a station that has the module on the ramp (if any does).
    module_station = next((st for st in stations if st is not None), None)
    keys = set()
    for k, (h, v) in enumerate(pairs):
        st = module_station if k == 0 else None
        try:
            sc = stability_scenario(s, st, h, sea_level, v)
            reqs = scenario_bem_requests(sc, make_layout(sc))
        except Exception:  # noqa: S112 - that point fails in the map and says why there
            continue
        for name, req in reqs.items():
            if name in hulls and find_stored(req) is None:
                keys.add(req.key)
    return len(keys)


def rows_csv(rows: list[dict]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(FIELDS) + ["error"], lineterminator="\n",
                       extrasaction="ignore")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in list(FIELDS) + ["error"]})
    return buf.getvalue()


def _ok(row) -> bool:
    return bool(row.get("converged"))


def failed(row) -> bool:
    """A point whose study raised (its ``error`` says why), as opposed to one that has no
    equilibrium."""
    return "error" in row


def map_summary(rows: list[dict]) -> str:
    """'N points, k unstable[, f failed (...)]' of a map's rows."""
    n_bad = sum(1 for r in rows if r.get("converged") and not r.get("stable"))
    n_failed = sum(1 for r in rows if failed(r))
    also = f", {n_failed} failed (see the error column of stability_map.csv)" if n_failed else ""
    return f"{len(rows)} points, {n_bad} unstable{also}"


def map_pngs(rows: list[dict], scenario_name: str) -> dict[str, bytes]:
    """One PNG per module station: hinge height × pontoon volume."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from drake_launch.output.figures import png_bytes

    out = {}
    stations = sorted({r["module_station"] for r in rows}, key=lambda v: -1 if v is None else v)
    for st in stations:
        sub = [r for r in rows if r["module_station"] == st]
        H = np.array(sorted({round(r["hinge_height"], 9) for r in sub}))
        V = np.array(sorted({round(r["pontoon_volume"], 9) for r in sub}))
        Z = np.full((V.size, H.size), np.nan)
        for r in sub:
            if r.get("converged"):
                i = np.searchsorted(V, round(r["pontoon_volume"], 9))
                Z[i, np.searchsorted(H, round(r["hinge_height"], 9))] = \
                    r["equilibrium_angle_deg"]
        fig, ax = plt.subplots(figsize=(8, 5))
        dh = (H[1] - H[0]) if H.size > 1 else 1.0
        dv = (V[1] - V[0]) if V.size > 1 else 1.0
        im = ax.pcolormesh(np.r_[H - dh / 2, H[-1] + dh / 2], np.r_[V - dv / 2, V[-1] + dv / 2],
                           Z, cmap="viridis", shading="flat")
        fig.colorbar(im, ax=ax, label="equilibrium ramp angle [deg]")
        marks = (("on_stop", lambda r: _ok(r) and r.get("on_stop"), "s", "white",
                  "on its stop"),
                 ("dry", lambda r: _ok(r) and r.get("pontoon") == "dry", "v", "orange",
                  "pontoon dry"),
                 ("full", lambda r: _ok(r) and r.get("pontoon") == "fully immersed", "^",
                  "cyan", "pontoon fully immersed"),
                 ("unstable", lambda r: r.get("converged") and not r.get("stable"), "x", "red",
                  "unstable"),
                 ("none", lambda r: not r.get("converged") and not failed(r), "o", "black",
                  "no equilibrium"),
                 ("failed", failed, "D", "magenta", "failed (see the CSV's error column)"))
        for _, test, m, c, label in marks:
            pts = [(r["hinge_height"], r["pontoon_volume"]) for r in sub if test(r)]
            if pts:
                p = np.array(pts)
                if m in "so^vD":  # hollow markers: the colour is their edge
                    ax.scatter(p[:, 0], p[:, 1], marker=m, facecolors="none", edgecolors=c,
                               s=60, label=label, linewidths=1.5)
                else:  # a line marker ('x') has no face or edge of its own
                    ax.scatter(p[:, 0], p[:, 1], marker=m, color=c, s=60, label=label,
                               linewidths=1.5)
        where = "ramp alone" if st is None else f"module's trailing end {st:g} m down the ramp"
        ax.set_title(f"Ramp stability map ({scenario_name}): {where}")
        ax.set_xlabel("hinge height above still water [m]")
        ax.set_ylabel("pontoon volume [m³]")
        if ax.get_legend_handles_labels()[0]:  # no marks (every point plainly stable): none
            ax.legend(loc="upper left", fontsize=8, framealpha=0.8)
        fig.tight_layout()
        key = "ramp_alone" if st is None else f"station_{st:g}m"
        out[f"stability_map_{key}.png"] = png_bytes(fig)
    return out


#: Most values per map axis, and points per map. A point (equilibrium search and
#: linearisation of its own Diagram) takes ~1-3 s on one worker, so the largest map is
#: about an hour on 2 workers.
MAX_AXIS_VALUES = 200
MAX_MAP_POINTS = 5000


def _finite(x: str, text: str) -> float:
    try:
        v = float(x)
    except ValueError:
        raise ValueError(f"'{text}': {x.strip()!r} is not a number") from None
    if not math.isfinite(v):
        raise ValueError(f"'{text}': {x.strip()} is not a finite number")
    return v


def parse_range(text: str, max_count: int = MAX_AXIS_VALUES) -> list[float]:
    """'4:10:0.5' → [4, 4.5, ..., 10]; '1,2,5' → [1, 2, 5]. ValueError for anything else:
    a range needs start:stop:step, all finite, step > 0 and stop >= start; a list finite
    numbers; at most ``max_count`` values either way (counted before anything is
    allocated)."""
    if not isinstance(text, str) or len(text) > 10_000:
        raise ValueError("a range is start:stop:step or a list a,b,c")
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ValueError(f"'{text}': a range is start:stop:step")
        a, b, c = (_finite(x, text) for x in parts)
        if not (c > 0 and b >= a):
            raise ValueError(f"'{text}': a range needs step > 0 and stop >= start")
        steps = (b - a) / c
        if not math.isfinite(steps) or steps + 1 > max_count:
            raise ValueError(f"'{text}': {steps + 1:.3g} values, at most {max_count} per axis")
        n = int(math.floor(steps + 1e-9)) + 1
        return [round(a + i * c, 10) for i in range(n)]
    items = [x for x in text.split(",") if x.strip()]
    if not items:
        raise ValueError(f"'{text}': no values")
    if len(items) > max_count:
        raise ValueError(f"'{text}': {len(items)} values, at most {max_count} per axis")
    values = [_finite(x, text) for x in items]
    no_repeats(values, text)
    return values


def no_repeats(values, text: str) -> None:
    """ValueError when an axis names a value twice (the map would solve it twice)."""
    seen = set()
    for v in values:
        if v in seen:
            raise ValueError(f"'{text}': {v if v is not None else 'none'} is given twice; "
                             "each value once")
        seen.add(v)
