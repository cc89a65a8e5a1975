"""Plots of a sweep's table (matplotlib, Agg), as PNG bytes.

- `operability_map`: one outcome over two swept keys. On a grid, each cell is coloured by
  a statistic (default the maximum: the worst case) of the outcome over the cell's ok
  launches (its seeds and any other swept keys); a cell with launches that diverged, were
  refused or failed is hatched (one hatch per status, with the count). A Monte Carlo set
  is drawn as points. An optional limit is drawn as a contour line.
- `exceedance`: per parameter group, the empirical probability that the outcome exceeds
  x, P(X > x) = (number of ok launches with X > x) / (ok launches of the group): a step
  curve over the group's seeds (and, when grouped coarser, its other keys).
- `parameter_panels`: the outcome against each swept key, with Spearman's rank
  correlation (`scipy.stats.spearmanr`) in each panel's title: a quick sensitivity view.

`sweep_pngs` makes all three with the CLI's defaults.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from drake_launch.errors import DrakeLaunchError

#: The default colour: the worst occupant criterion ratio of the launch, over its seats and
#: criteria (the combined acceleration ratio and the dynamic response ratios against the
#: scenario's `occupants` allowables: the summary's `occupants.governing.ratio`; above 1
#: a criterion is exceeded). See drake_launch/occupants/.
DEFAULT_OUTCOME = "occupants.governing.ratio"
#: The limit drawn by default for a criterion ratio column (1: the allowable).
RATIO_LIMIT = 1.0
STATS = ("max", "mean", "median", "min")
MAX_GROUPS = 8
_NOT_OK = (("diverged", "////", "tab:red"), ("bad input", "....", "dimgray"),
           ("failed", "xxxx", "black"))


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def default_limit(column: str) -> float | None:
    """The limit line drawn when none is asked: 1 for a criterion ratio column (the
    occupants' `...ratio` columns: 1 is the allowable), none for any other outcome."""
    return RATIO_LIMIT if column.startswith("occupants.") and column.endswith("ratio") else None


def parameter_columns(df: pd.DataFrame, manifest: dict) -> list[str]:
    """The table's swept-parameter columns, in the sweep file's order."""
    keys = manifest.get("parameters") or []
    out = []
    for k in keys:
        out += [c for c in df.columns if c == k or c.startswith(f"{k}[")]
    return out


def outcome_values(df: pd.DataFrame, column: str) -> np.ndarray:
    """The column as floats (bools as 0/1), NaN where the launch is not ok."""
    if column not in df.columns:
        num = [c for c in df.columns if pd.api.types.is_numeric_dtype(df[c])
               or pd.api.types.is_bool_dtype(df[c])]
        shown = ", ".join(num[:40]) + (" ..." if len(num) > 40 else "")
        raise DrakeLaunchError(f"no column '{column}' in the table; numeric columns: {shown}")
    col = df[column]
    col = col.astype(float) if pd.api.types.is_bool_dtype(col) else col
    v = pd.to_numeric(col, errors="coerce").to_numpy(dtype=float, na_value=np.nan)
    v[(df["status"] != "ok").to_numpy()] = np.nan
    return v


def _edges(c: np.ndarray) -> np.ndarray:
    """Cell edges around sorted centres ``c``: midpoints, the ends mirrored."""
    if c.size == 1:
        h = 0.5 * (abs(c[0]) if c[0] != 0 else 1.0) * 0.2
        return np.array([c[0] - h, c[0] + h])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.r_[c[0] - (mid[0] - c[0]), mid, c[-1] + (c[-1] - mid[-1])]


def _reduce(v: np.ndarray, stat: str) -> float:
    v = v[np.isfinite(v)]
    if v.size == 0:
        return np.nan
    return float({"max": np.max, "mean": np.mean, "median": np.median, "min": np.min}[stat](v))


def grid_cells(df: pd.DataFrame, x: str, y: str, color: str, stat: str = "max"):
    """The map's cells: sorted unique x and y values, Z[iy, ix] = ``stat`` of the colour
    over the cell's ok launches (NaN if none), and status -> count array of each cell."""
    xs = np.unique(df[x].to_numpy(dtype=float))
    ys = np.unique(df[y].to_numpy(dtype=float))
    v = outcome_values(df, color)
    ix = np.searchsorted(xs, df[x].to_numpy(dtype=float))
    iy = np.searchsorted(ys, df[y].to_numpy(dtype=float))
    Z = np.full((ys.size, xs.size), np.nan)
    counts = {s: np.zeros((ys.size, xs.size), int) for s, _, _ in _NOT_OK}
    counts["ok"] = np.zeros((ys.size, xs.size), int)
    status = df["status"].to_numpy()
    for j in range(ys.size):
        for i in range(xs.size):
            m = (ix == i) & (iy == j)
            Z[j, i] = _reduce(v[m], stat)
            for s in counts:
                counts[s][j, i] = int(np.sum(status[m] == s))
    return xs, ys, Z, counts


def _is_grid(df, x, y) -> bool:
    pairs = df[[x, y]].drop_duplicates()
    return df[x].nunique() * df[y].nunique() <= 4 * len(pairs)


def operability_map(df: pd.DataFrame, x: str, y: str, color: str = DEFAULT_OUTCOME,
                    stat: str = "max", limit: float | None = None, title: str = "") -> bytes:
    """The map of ``color`` over ``x`` × ``y`` (see the module docstring) as PNG bytes."""
    from matplotlib.patches import Patch, Rectangle

    from drake_launch.output.figures import png_bytes

    plt = _plt()
    for c in (x, y):
        if c not in df.columns:
            raise DrakeLaunchError(f"no column '{c}' in the table")
    fig, ax = plt.subplots(figsize=(8, 5.5))
    handles = []
    if _is_grid(df, x, y):
        xs, ys, Z, counts = grid_cells(df, x, y, color, stat)
        ex, ey = _edges(xs), _edges(ys)
        im = ax.pcolormesh(ex, ey, np.ma.masked_invalid(Z), cmap="viridis", shading="flat")
        fig.colorbar(im, ax=ax, label=f"{stat} of {color}")
        if limit is not None and xs.size > 1 and ys.size > 1 and np.isfinite(Z).any():
            zmin, zmax = np.nanmin(Z), np.nanmax(Z)
            if zmin < limit < zmax:
                ax.contour(xs, ys, Z, levels=[limit], colors="red", linewidths=2)
                handles.append(plt.Line2D([], [], color="red", lw=2, label=f"limit {limit:g}"))
        for status, hatch, col in _NOT_OK:
            n = counts[status]
            if not n.any():
                continue
            for j, i in zip(*np.nonzero(n), strict=True):
                ax.add_patch(Rectangle((ex[i], ey[j]), ex[i + 1] - ex[i], ey[j + 1] - ey[j],
                                       fill=False, hatch=hatch, edgecolor=col, lw=0.0))
                total = sum(counts[s][j, i] for s in counts)
                ax.text(0.5 * (ex[i] + ex[i + 1]), 0.5 * (ey[j] + ey[j + 1]),
                        f"{n[j, i]}/{total}", ha="center", va="center", fontsize=8,
                        color=col, bbox=dict(fc="white", ec="none", alpha=0.6, pad=0.5))
            handles.append(Patch(facecolor="none", edgecolor=col, hatch=hatch,
                                 label=f"{status} (count/launches)"))
        per = int(np.median([sum(counts[s][j, i] for s in counts)
                             for j in range(ys.size) for i in range(xs.size)]))
        sub = f"{stat} over {per} launches per cell"
    else:
        v = outcome_values(df, color)
        ok = np.isfinite(v)
        sc = ax.scatter(df[x][ok], df[y][ok], c=v[ok], cmap="viridis", s=30)
        fig.colorbar(sc, ax=ax, label=color)
        for status, _, col in _NOT_OK:
            m = (df["status"] == status).to_numpy()
            if m.any():
                ax.scatter(df[x][m], df[y][m], marker="x", color=col, s=50,
                           label=f"{status} ({int(m.sum())})")
        sub = f"{int(ok.sum())} ok launches"
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title(f"{title + ': ' if title else ''}{color}\n({sub})", fontsize=10)
    h, _ = ax.get_legend_handles_labels()
    if handles or h:
        ax.legend(handles=h + handles, loc="best", fontsize=8, framealpha=0.85)
    fig.tight_layout()
    return png_bytes(fig)


def default_groups(df: pd.DataFrame, params: list[str], x: str | None) -> list[str]:
    """All swept keys if they make at most MAX_GROUPS groups, else the x key alone."""
    if params and len(df[params].drop_duplicates()) <= MAX_GROUPS:
        return list(params)
    return [x] if x else params[:1]


def exceedance_curves(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Step curve (x, P(X > x)) of the finite ``values``: at the i-th smallest value
    (i = 1..n) the probability drops to (n - i)/n; it is 1 left of the smallest."""
    v = np.sort(values[np.isfinite(values)])
    n = v.size
    p = (n - np.arange(1, n + 1)) / n
    return np.r_[v[0], v], np.r_[1.0, p]


def exceedance(df: pd.DataFrame, color: str = DEFAULT_OUTCOME, group: list[str] | None = None,
               limit: float | None = None, title: str = "", pooled: str | None = None) -> bytes:
    """Exceedance curves of ``color``, one per group of ``group`` values (a key with more
    than MAX_GROUPS distinct values is binned into quantiles), as PNG bytes; ``pooled``
    names the swept keys a group mixes besides the seeds (for the title)."""
    from drake_launch.output.figures import png_bytes

    plt = _plt()
    v = outcome_values(df, color)
    labels = pd.Series(["all launches"] * len(df), index=df.index)
    if group:
        parts = []
        for g in group:
            if g not in df.columns:
                raise DrakeLaunchError(f"no column '{g}' in the table")
            col = df[g]
            if col.nunique() > MAX_GROUPS and pd.api.types.is_numeric_dtype(col):
                col = pd.qcut(col, 6, duplicates="drop").astype(str)
            else:
                col = col.map(lambda a: f"{a:g}" if isinstance(a, float) else str(a))
            parts.append(g + " " + col.astype(str))
        labels = parts[0]
        for p in parts[1:]:
            labels = labels + ", " + p
    fig, ax = plt.subplots(figsize=(8, 5.5))
    cmap = plt.get_cmap("viridis")
    names = list(dict.fromkeys(labels))
    for k, name in enumerate(names):
        m = (labels == name).to_numpy()
        vals = v[m]
        ok = np.isfinite(vals)
        if not ok.any():
            continue
        xs, ps = exceedance_curves(vals)
        bad = int(m.sum() - ok.sum())
        ax.step(xs, ps, where="post", color=cmap(k / max(len(names) - 1, 1)), lw=1.5,
                label=f"{name} (n = {int(ok.sum())}{f', {bad} not ok' if bad else ''})")
    if limit is not None:
        ax.axvline(limit, color="red", ls="--", lw=1.5, label=f"limit {limit:g}")
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel(color)
    ax.set_ylabel(f"P({color} > x)")
    over = "seeds" if pooled is None else f"seeds and {pooled}"
    ax.set_title(f"{title + ': ' if title else ''}exceedance per "
                 f"{', '.join(group) if group else 'sweep'} (over {over})", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best", framealpha=0.85)
    fig.tight_layout()
    return png_bytes(fig)


def parameter_panels(df: pd.DataFrame, params: list[str], color: str = DEFAULT_OUTCOME,
                     title: str = "") -> bytes:
    """The outcome against each swept key, Spearman's rho per panel, as PNG bytes."""
    from scipy.stats import spearmanr

    from drake_launch.output.figures import png_bytes

    plt = _plt()
    v = outcome_values(df, color)
    ok = np.isfinite(v)
    n = max(len(params), 1)
    ncol = min(n, 3)
    nrow = -(-n // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.4 * nrow), squeeze=False)
    for ax, p in zip(axes.flat, params, strict=False):
        xv = pd.to_numeric(df[p], errors="coerce").to_numpy(dtype=float)
        ax.scatter(xv[ok], v[ok], s=14, alpha=0.7)
        bad = ~ok & np.isfinite(xv)
        if bad.any():
            lo = np.nanmin(v) if ok.any() else 0.0
            ax.plot(xv[bad], np.full(bad.sum(), lo), "x", color="tab:red",
                    label=f"not ok ({int(bad.sum())})")
            ax.legend(fontsize=7)
        rho = None
        if ok.sum() >= 3 and np.unique(xv[ok]).size >= 3:
            rho = spearmanr(xv[ok], v[ok]).statistic
        ax.set_title(f"{p}" + (f"\nSpearman rho = {rho:+.2f}" if rho is not None else ""),
                     fontsize=9)
        ax.set_xlabel(p, fontsize=8)
        ax.set_ylabel(color, fontsize=8)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(params):]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return png_bytes(fig)


def _file_part(name: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "._-" else "_" for ch in name)


def _shown(names) -> str:
    names = list(names)
    return ", ".join(names[:40]) + (" ..." if len(names) > 40 else "") if names else "none"


def _need_column(df: pd.DataFrame, name: str, flag: str, params: list[str]) -> None:
    """``name`` (given with ``flag``) is a numeric column of the table."""
    if name not in df.columns:
        raise DrakeLaunchError(f"{flag} {name}: no column '{name}' in the table; swept keys: "
                               f"{_shown(params)}")
    col = df[name]
    if not (pd.api.types.is_numeric_dtype(col) or pd.api.types.is_bool_dtype(col)):
        raise DrakeLaunchError(f"{flag} {name}: not a numeric column; the map's axes are "
                               f"numeric keys, e.g. the swept keys: {_shown(params)}")


def sweep_pngs(df: pd.DataFrame, manifest: dict, x: str | None = None, y: str | None = None,
               color: str = DEFAULT_OUTCOME, stat: str = "max", group: list[str] | None = None,
               limit: float | None = None, source: str = "") -> dict[str, bytes]:
    """File name -> PNG bytes: ``operability_map_<color>.png`` (when two keys are
    available), ``exceedance_<color>.png``, ``parameters_<color>.png`` (when keys were
    swept). x, y default to the first two swept keys. A bad argument is a
    DrakeLaunchError naming its flag (``--x`` ...); ``source`` (the sweep folder) names
    a table without an ok launch."""
    if stat not in STATS:
        raise DrakeLaunchError(f"--stat: '{stat}' is not one of: {', '.join(STATS)}")
    if limit is not None and not (isinstance(limit, (int, float)) and np.isfinite(limit)):
        raise DrakeLaunchError(f"--limit {limit}: expected a finite number (the outcome "
                               "value drawn as the limit)")
    params = parameter_columns(df, manifest)
    status = df["status"].value_counts() if "status" in df.columns else pd.Series(dtype=int)
    if not status.get("ok", 0):
        counts = ", ".join(f"{n} {s}" for s, n in status.items()) or "no launches"
        raise DrakeLaunchError(f"{source + ': ' if source else ''}no launch finished ok "
                               f"({counts}): nothing to plot; the table's reason column "
                               "says why")
    for flag, key in (("--x", x), ("--y", y)):
        if key is not None:
            _need_column(df, key, flag, params)
    if x is not None and x == y:
        raise DrakeLaunchError(f"--y {y}: the same key as --x; the map needs two keys")
    for g in group or []:
        if g not in df.columns:
            raise DrakeLaunchError(f"--group {g}: no column '{g}' in the table; swept keys: "
                                   f"{_shown(params)}")
    if color not in df.columns:
        num = [c for c in df.columns if pd.api.types.is_numeric_dtype(df[c])
               or pd.api.types.is_bool_dtype(df[c])]
        raise DrakeLaunchError(f"--color {color}: no column '{color}' in the table; numeric "
                               f"columns: {_shown(num)}")
    if not np.isfinite(outcome_values(df, color)).any():
        raise DrakeLaunchError(f"--color {color}: no ok launch has a value of '{color}'")
    x = x or (params[0] if params else None)
    y = y or next((p for p in params if p != x), None)
    name = manifest.get("name", "")
    tag = _file_part(color)
    out = {}
    if x and y:
        out[f"operability_map_{tag}.png"] = operability_map(df, x, y, color, stat, limit, name)
    group = group if group is not None else default_groups(df, params, x)
    rest = [p for p in params if p not in group]
    out[f"exceedance_{tag}.png"] = exceedance(df, color, group, limit, name,
                                              ", ".join(rest) if rest else None)
    if params:
        out[f"parameters_{tag}.png"] = parameter_panels(df, params, color, name)
    return out
