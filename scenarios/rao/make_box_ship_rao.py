"""Write the displacement RAO table of the generic box ship used by the rough-sea scenarios.

Not part of the package or its tests: run it once, offline, in an environment that has
Capytaine 3.0 (a BEM solver for linear potential flow, https://github.com/capytaine/capytaine):

    /work/venv-bem/bin/python scenarios/rao/make_box_ship_rao.py [output.csv]

(default output: ``box_ship_150m.csv`` next to this script). Run time: about 20 s wall clock
on 2 cores (Capytaine 3.0.0, 1340 hull panels + 700 lid panels, both reflection symmetries
used, 182 BEM problems), including a few seconds in which Capytaine tabulates its Green
function.

Ship and physics
----------------
* Box hull 150 m long (L), 25 m beam (B), 6 m draught (T): a ro-pax-sized hull, the stern
  of which carries the launch ramp.  Mass = displaced mass rho L B T (rho = 1025 kg/m^3,
  g = 9.81 m/s^2).
* Centre of gravity 10 m above the keel, on the centreline, at mid-length.  GM_T = KB + BM -
  KG = 3 + B^2/(12 T) - 10 = 1.681 m.
* Radii of gyration about the centre of gravity: 0.35 B (roll), 0.25 L (pitch and yaw).
* A linear roll damping of 5 % of critical, B44 = 2 * 0.05 * sqrt(C44 (I44 + A44(omega))),
  is added at each frequency (with that frequency's roll added mass A44) to stand for the
  viscous roll damping that potential flow lacks.
* Zero forward speed, deep water, free-floating (no moorings).
* Periods 4 ... 25 s, wave propagation directions 0 ... 180 deg (see PERIODS, DIRECTIONS).

Numerics
--------
* Mesh: the wetted box (bottom, sides and ends, no deck) with 50 x 14 x 5 panels along
  x, y, z (3.0 m x 1.79 m x 1.2 m panels, 1340 panels), built with both reflection
  symmetries (xOz and yOz), which Capytaine exploits in the solver.  The shortest
  wavelength (25 m at 4 s) spans 8 panel lengths and exceeds Capytaine's minimal
  computable wavelength for this mesh (8 x largest panel radius = 14 m).  Against a 5200-panel
  reference (120 x 20 x 10) the amplitudes differ by at most 0.3 % (surge), 0.4 % (sway),
  1.4 % (heave), 0.7 % (pitch), 0.1 % (yaw) and 5.3 % (roll, on the flank of the beam-sea
  roll resonance, whose period moves slightly with the mesh) of each column's maximum; the
  transverse panel count matters most for roll.
* Irregular frequencies: the first one of the box without a lid is near 4.5 s (Capytaine's
  estimate, omega = 1.39 rad/s), inside the period range, so a lid mesh on the interior
  waterplane (the deck panels at z = 0, 700 panels, same symmetries) is passed as
  ``lid_mesh`` for irregular-frequency removal (without it the heave added mass shows a
  spurious 7 % spike at 4.5 s).
* Hydrostatic stiffness: from Capytaine's ``compute_hydrostatic_stiffness`` evaluated on
  the same hull with "Gauss-Legendre 2" quadrature, which integrates the waterplane
  moments y^2, x^2 of a box exactly (the default one-point quadrature under-estimates the
  waterplane inertia by (panel width / B)^2 = 1 %, i.e. GM by 5 %).  The BEM solve keeps
  the default quadrature.
* Inertia matrix: diag(m, m, m, m kxx^2, m kyy^2, m kzz^2) about the centre of gravity,
  which is also the rotation centre of the rigid-body dofs, so the RAOs come out directly at
  the centre of gravity.

Output layout ("OrcaFlex/AVEVA style", read by drake_launch.ship.rao.read_rao_table)
------------------------------------------------------------------------------------
Two comment lines starting with '#', a header row, then one row per (direction, period),
directions outer, periods inner, with amplitude and phase of the six motions:
* vessel axes x forward (bow), y port, z up, RAO origin at the centre of gravity; roll,
  pitch, yaw right-handed about x, y, z (roll positive starboard down, pitch positive bow
  down, yaw positive bow to port);
* amplitudes in m per m of wave amplitude (surge, sway, heave) and deg per m (roll, pitch,
  yaw);
* phase in degrees in (-180, 180], the lag of the response maximum behind the wave crest
  passing the RAO origin: with the wave elevation at the origin zeta(t) = a cos(w t), the
  response is x(t) = amp * a * cos(w t - phase);
* direction = direction of wave *propagation*, measured from the vessel's +x (bow) towards
  +y (port): 180 = head seas, 0 = following seas, 90 = beam seas travelling from starboard
  to port.
Responses that vanish by symmetry (e.g. roll in head seas) come out of the solver at
round-off level (< 1e-9); they are written as amplitude 0, phase 0.

Capytaine conventions and how they map to the table
---------------------------------------------------
* Time: Capytaine's complex amplitudes follow x(t) = Re(X exp(-i w t)).  Established from
  the Capytaine documentation (docs/user_manual/conventions.rst, "Time dependency":
  x(t) = Re(X e^{-i omega t}), unlike WAMIT's e^{+i omega t}, "the phase angle of the loads
  returned by Capytaine is 'lags'"; docs/theory_manual/theory.rst, phi = Re(Phi e^{-i omega
  t}) and the equation of motion [-w^2 M - i w C + K] X = F) and from the installed source:
  post_pro/impedance.py assembles -w^2 (M + A) - i w (B + B_extra) + K, which is the
  equation of motion only if d/dt = -i w, and bem/airy_waves.py has the pressure
  p = +i w rho phi, which equals -rho dPhi/dt only for exp(-i w t).
* Incident wave: bem/airy_waves.py (and the docs above) give, in deep water,
  Phi_0 = -i g/w e^{kz} e^{i k (x cos beta + y sin beta)} and the free-surface elevation
  eta = i w/g Phi_0 = e^{i k (x cos beta + y sin beta)}, i.e. a unit wave whose elevation at
  the origin is real and positive: zeta(0, t) = Re(e^{-i w t}) = cos(w t), crest at the
  origin at t = 0.  The RAO origin (centre of gravity, (0, 0, 4 m)) lies on the vertical
  through that origin.
  Hence x(t) = Re(X e^{-i w t}) = |X| cos(w t - arg X): the table's phase (lag) is
  +arg(X), no sign flip (WAMIT/OrcaWave output would need the conjugate).
* Direction: eta ~ cos(k (x cos beta + y sin beta) - w t) propagates along
  (cos beta, sin beta); the docs state "beta = 0 corresponds to waves propagating in the
  x direction from x = -inf to x = +inf" and "beta = pi/2 ... in the y direction from
  y = -inf to y = +inf".  The mesh has x to the bow, y to port, z up, so Capytaine's
  wave_direction (radians) is exactly the table's propagation direction converted to
  radians: 180 deg = waves travelling towards -x = head seas.
* Dofs: cpt.rigid_body_dofs gives translations along +x, +y, +z and rotations about +x,
  +y, +z (motion = axis x (point - rotation centre), bodies/dofs.py), the same axes and
  signs as the table; rotations are converted from rad/m to deg/m.
* Cross-check on the output (25 s, i.e. wavelength 976 m): heave -> 0.96 ... 1.00 m/m with
  phase within 0.01 deg of 0 in every direction; surge in following seas (0 deg) lags the
  crest by +90 deg and in head seas (180 deg) by -90 deg, as the horizontal orbital motion
  of a wave travelling towards +x (resp. -x) does; pitch is 0.97 x the wave slope k (deg/m)
  with phase -90 deg in following seas (pitch = -slope there, positive pitch being bow
  down); in beam seas
  (90 deg) sway lags by +90 deg and roll by +97 deg (+90 for a ship following the slope of a
  wave travelling towards port, plus the tail of the roll resonance).  Had the
  time convention or the direction been the other way round, these signs would flip.

Resonances: the uncoupled roll natural period 2 pi sqrt((I44 + A44)/C44) is 17.0 s (13.5 s
without added inertia); the beam-sea roll peak (3.99 deg/m near 16.75 s in a finer sweep)
falls between the table's 16 s and 18 s rows, so the table under-samples it.

Frames: the table stays in OrcaFlex-style vessel axes (x forward, y port); drake-launch's
own frames (CONVENTIONS.md) have x aft and y starboard, so its reader has to convert.
"""

import sys
import time
from pathlib import Path

import capytaine as cpt
import numpy as np
import xarray as xr

RHO, G = 1025.0, 9.81
L, B, T, KG = 150.0, 25.0, 6.0, 10.0          # m; KG above the keel
K_ROLL, K_PITCH, K_YAW = 0.35 * B, 0.25 * L, 0.25 * L  # radii of gyration, m
ROLL_DAMPING_RATIO = 0.05                       # fraction of critical
RESOLUTION = (50, 14, 5)                        # panels along x, y, z on the wetted box
PERIODS = [4, 5, 6, 7, 8, 9, 10, 11, 12, 14, 16, 17, 18, 20, 25]    # s
DIRECTIONS = [0, 30, 60, 90, 120, 150, 180]                     # deg, propagation
DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
ROUND_OFF = 1e-9   # amplitudes below this (m/m or deg/m) are symmetry zeros


def make_body():
    """The free-floating box with its lid, inertia and hydrostatic stiffness (3.0 API)."""
    # Closed box from keel (z = -T) to waterline (z = 0); its top (z = 0) becomes the lid.
    box = cpt.mesh_parallelepiped(size=(L, B, T), center=(0.0, 0.0, -T / 2),
                                  resolution=RESOLUTION, reflection_symmetry=True,
                                  name="box_ship")
    hull, lid = box.extract_lid(z=0.0)   # the deck panels' normals point up: FloatingBody
    # flips them down for the lid, logging a warning ("Inverting the direction...").
    cog = (0.0, 0.0, KG - T)                    # waterline origin: KG - T above z = 0
    mass = RHO * L * B * T
    body = cpt.FloatingBody(mesh=hull, lid_mesh=lid,
                            dofs=cpt.rigid_body_dofs(rotation_center=cog),
                            center_of_mass=cog, mass=mass, name="box_ship")
    assert np.isclose(body.disp_mass(rho=RHO), mass, rtol=1e-9)
    body.inertia_matrix = body.add_dofs_labels_to_matrix(np.diag(
        [mass, mass, mass, mass * K_ROLL**2, mass * K_PITCH**2, mass * K_YAW**2]))
    hs_body = cpt.FloatingBody(mesh=hull.with_quadrature("Gauss-Legendre 2"),
                               dofs=cpt.rigid_body_dofs(rotation_center=cog),
                               center_of_mass=cog, mass=mass, name="box_ship_hydrostatics")
    body.hydrostatic_stiffness = hs_body.compute_hydrostatic_stiffness(rho=RHO, g=G)
    return body


def solve(body):
    omegas = 2 * np.pi / np.array(PERIODS, dtype=float)
    problems = [cpt.RadiationProblem(body=body, radiating_dof=dof, omega=w, rho=RHO, g=G)
                for dof in body.dofs for w in omegas]
    problems += [cpt.DiffractionProblem(body=body, wave_direction=np.radians(beta), omega=w,
                                        rho=RHO, g=G)
                 for beta in DIRECTIONS for w in omegas]
    results = cpt.BEMSolver().solve_all(problems, progress_bar=False)
    return cpt.assemble_dataset(results)


def roll_damping(ds):
    """5 % of critical roll damping at each frequency, as a dissipation matrix."""
    K44 = float(ds["hydrostatic_stiffness"].sel(influenced_dof="Roll", radiating_dof="Roll"))
    I44 = float(ds["inertia_matrix"].sel(influenced_dof="Roll", radiating_dof="Roll"))
    A44 = ds["added_mass"].sel(influenced_dof="Roll", radiating_dof="Roll", drop=True)
    b44 = 2 * ROLL_DAMPING_RATIO * np.sqrt(K44 * (I44 + A44))          # along omega
    is_roll = xr.DataArray(np.outer(np.array(DOFS) == "Roll", np.array(DOFS) == "Roll")
                           .astype(float), dims=("influenced_dof", "radiating_dof"),
                           coords={"influenced_dof": list(DOFS), "radiating_dof": list(DOFS)})
    return (b44 * is_roll).transpose("omega", "influenced_dof", "radiating_dof")


def rows_of(rao):
    for beta in DIRECTIONS:
        for period in PERIODS:
            H = rao.sel(omega=2 * np.pi / period, wave_direction=np.radians(beta),
                        method="nearest")
            assert np.isclose(float(H.omega), 2 * np.pi / period)
            assert np.isclose(float(H.wave_direction), np.radians(beta))
            row = [f"{beta:d}", f"{period:g}"]
            for dof in DOFS:
                X = complex(H.sel(radiating_dof=dof))
                scale = 180 / np.pi if dof in ("Roll", "Pitch", "Yaw") else 1.0
                amp = abs(X) * scale
                # x(t) = Re(X e^{-iwt}) = |X| cos(wt - arg X): the lag is +arg X.
                phase = float(np.degrees(np.angle(X)))
                if amp < ROUND_OFF:
                    amp, phase = 0.0, 0.0
                if phase <= -180.0:
                    phase += 360.0
                row += [f"{amp:.6g}", f"{phase:.6g}"]
            yield row


def main(out: Path):
    t0 = time.perf_counter()
    body = make_body()
    ds = solve(body)
    rao = cpt.post_pro.rao(ds, dissipation=roll_damping(ds))
    header = ["direction_deg", "period_s"] + [f"{d.lower()}_{q}" for d in DOFS
                                              for q in ("amp", "phase_deg")]
    with open(out, "w", newline="") as f:
        f.write("# Displacement RAOs of a 150 x 25 m box ship, 6 m draught, KG 10 m, 5% critical "
                f"roll damping, zero speed, deep water; Capytaine {cpt.__version__}, see "
                "make_box_ship_rao.py\n")
        f.write("# axes: x forward, y port, z up, origin at the centre of gravity; amp in m/m "
                "(surge, sway, heave) and deg/m (roll, pitch, yaw); phase_deg = lag of the "
                "response behind the wave crest at the origin, x = amp*a*cos(wt - phase); "
                "direction_deg = wave propagation direction from bow (+x) towards port (+y), "
                "180 = head seas\n")
        f.write(",".join(header) + "\n")
        for row in rows_of(rao):
            f.write(",".join(row) + "\n")
    print(f"wrote {out} ({len(DIRECTIONS) * len(PERIODS)} rows, {body.mesh.nb_faces} hull "
          f"panels, {body.lid_mesh.nb_faces} lid panels) in {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).with_name("box_ship_150m.csv"))
