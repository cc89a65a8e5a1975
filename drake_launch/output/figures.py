"""The paper's figures 6–8 from a `LaunchResult`, rendered with matplotlib (Agg).

- fig. 6: outlines of the module and the ramp (with pontoon) in the x–z plane of W every
  `output.outline_interval` seconds, with the water line (the wave surface along the ramp's
  centre plane in waves).
- fig. 7 (with a module): module accelerations a_x, a_z [m/s²] and ε_y [rad/s²] against time.
- fig. 8 (with a module): module velocities v_x, v_z [m/s] and ω_y [rad/s] against time.
"""

from __future__ import annotations

import io

import numpy as np
from scipy.spatial import ConvexHull


def _outline_xz(vertices_B: np.ndarray, X_WB: np.ndarray) -> np.ndarray:
    """Closed polygon of the hull's side projection on the x–z plane of W."""
    V = vertices_B @ X_WB[:3, :3].T + X_WB[:3, 3]
    pts = V[:, [0, 2]]
    hull = ConvexHull(pts)
    poly = pts[hull.vertices]
    return np.vstack([poly, poly[:1]])


def outline_times(t: np.ndarray, interval: float, start: float = 0.0) -> np.ndarray:
    """Indices of the samples nearest to start, start + interval, ..."""
    targets = np.arange(min(start, t[-1]), t[-1] + 1e-9, interval)
    idx = np.searchsorted(t, targets)
    idx = np.clip(idx, 0, t.size - 1)
    return np.unique(idx)


def png_bytes(fig) -> bytes:
    """The figure as PNG bytes (120 dpi), the figure closed."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=120)
    import matplotlib.pyplot as plt

    plt.close(fig)
    return buf.getvalue()


def _two_panels(t, top, top_label, bottom, bottom_label, title) -> bytes:
    """Figs. 7 and 8: two linear components above, one angular component below."""
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for label, y in top:
        axs[0].plot(t, y, label=label)
    axs[0].set_ylabel(top_label)
    axs[1].plot(t, bottom[1], color="tab:green", label=bottom[0])
    axs[1].set_ylabel(bottom_label)
    axs[1].set_xlabel("time [s]")
    for ax in axs:
        ax.legend()
        ax.grid(alpha=0.3)
    axs[0].set_title(title)
    fig.tight_layout()
    return png_bytes(fig)


def render_figures(result) -> dict[str, bytes]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = result.scenario
    lay = result.layout
    t = result.time
    c = result.columns
    out = {}

    # Fig. 6
    fig, ax = plt.subplots(figsize=(11, 5.5))
    # From the module's release on (the sea grows before it), in a frame that follows the
    # ship's steady advance U t, so that a sailing ship does not smear the picture.
    t0 = s.initial.module.release_time if s.module.present else 0.0
    idx = outline_times(t, s.output.outline_interval, t0)
    U = s.ship.forward_speed
    cmap = plt.get_cmap("viridis")
    X_RP = lay.X_RP.GetAsMatrix4()
    xs_all = []

    def shifted(X, i):
        Y = X.copy()
        Y[0, 3] += U * t[i]
        return Y

    for j, i in enumerate(idx):
        col = cmap(j / max(len(idx) - 1, 1))
        Xr = shifted(result.poses["ramp"][i], i)
        pr = _outline_xz(lay.ramp_structure.vertices_B, Xr)
        pp = _outline_xz(lay.pontoon_hull.vertices_B, Xr @ X_RP)
        ax.plot(pr[:, 0], pr[:, 1], color=col, lw=0.6, ls="--")
        ax.plot(pp[:, 0], pp[:, 1], color=col, lw=0.6, ls=":")
        if "module" in result.poses:
            pm = _outline_xz(lay.module_hull.vertices_B, shifted(result.poses["module"][i], i))
            ax.plot(pm[:, 0], pm[:, 1], color=col, lw=1.0)
            xs_all.append(pm[:, 0])
    xs = np.concatenate(xs_all + [np.array([-3.0, s.ramp.length + 3.0])])
    x_lo, x_hi = xs.min() - 2.0, xs.max() + 2.0
    wf = result.wave_field
    xw = np.linspace(x_lo, x_hi, 400)
    if wf is None or wf.is_still:
        ax.plot([x_lo, x_hi], [0.0, 0.0], color="tab:blue", lw=1.5, label="still water")
    else:
        for j, i in enumerate(idx):
            col = cmap(j / max(len(idx) - 1, 1))
            pts = np.stack([xw - U * t[i], np.zeros_like(xw), np.zeros_like(xw)], axis=1)
            ax.plot(xw, wf.elevation(pts, t[i]), color=col, lw=0.5, alpha=0.7)
        ax.plot([], [], color="tab:blue", lw=0.5, label="wave surface (y = 0)")
    for j, i in enumerate(idx):
        ps = _outline_xz(lay.ship_hull.vertices_B, shifted(result.poses["ship"][i], i))
        if j == 0:
            ax.fill(ps[:, 0], ps[:, 1], color="0.85", zorder=0, label="ship stern", lw=0)
        else:
            ax.plot(ps[:, 0], ps[:, 1], color="0.6", lw=0.3, zorder=0)
    ax.plot([], [], color="k", lw=1.0, label="module")
    ax.plot([], [], color="k", lw=0.6, ls="--", label="ramp structure")
    ax.plot([], [], color="k", lw=0.6, ls=":", label="pontoon")
    ax.set_xlim(x_lo, x_hi)
    ax.set_aspect("equal")
    ax.set_xlabel("x (aft) [m]" if U == 0 else f"x + {U:g} t (aft, following the ship) [m]")
    ax.set_ylabel("z (up) [m]")
    ax.set_title(f"Fig. 6 - module and ramp outlines every {s.output.outline_interval:g} s "
                 f"({s.name}, t = {t[idx[0]]:.1f} ... {t[-1]:.1f} s, dark to light)")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    out["fig6_outlines.png"] = png_bytes(fig)
    if "module_ax" not in c:  # no module (`module.present` false): no module figures
        return out

    out["fig7_accelerations.png"] = _two_panels(
        t, [("a_x", c["module_ax"]), ("a_z", c["module_az"])], "acceleration [m/s²]",
        ("ε_y", c["module_alpha_y"]), "angular acceleration [rad/s²]",
        f"Fig. 7 - module accelerations at the centre of mass ({s.name})")
    out["fig8_velocities.png"] = _two_panels(
        t, [("v_x", c["module_vx"]), ("v_z", c["module_vz"])], "velocity [m/s]",
        ("ω_y", c["module_wy"]), "angular velocity [rad/s]",
        f"Fig. 8 - module velocities of the centre of mass ({s.name})")
    return out
