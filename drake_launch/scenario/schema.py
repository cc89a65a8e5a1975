"""The scenario schema: dataclasses loaded with `pydrake.common.yaml.yaml_load_typed`.

Every numeric key carries its allowed range and unit in the field metadata; `load.py`
checks them and reports a violation with the file, the dotted key and the range. Defaults
are the paper's tables (module length 12.3 m, docs/paper_data.md); where the paper is silent the
default is justified in the `doc` beside it. Frames: CONVENTIONS.md.
"""



import dataclasses
import math

INF = math.inf


def P(default, lo=-INF, hi=INF, doc: str = "", unit: str = "", choices=None, length=None,
      lo_open: bool = False, finite: bool = True):
    """A scenario field with its documentation, unit and allowed range (every number
    finite unless ``finite=False``)."""
    meta = dict(doc=doc, unit=unit, range=(lo, hi), lo_open=lo_open)
    if not finite:
        meta["finite"] = False
    if choices is not None:
        meta["choices"] = tuple(choices)
    if length is not None:
        meta["length"] = length
    if isinstance(default, list):
        return dataclasses.field(default_factory=lambda d=tuple(default): list(d), metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def S(cls, doc: str = ""):
    """A nested section."""
    return dataclasses.field(default_factory=cls, metadata=dict(doc=doc))


INTEGRATORS = (
    "bogacki_shampine3", "explicit_euler", "implicit_euler", "radau1", "radau3",
    "runge_kutta2", "runge_kutta3", "runge_kutta5", "semi_explicit_euler",
    "velocity_implicit_euler",
)


@dataclasses.dataclass
class Environment:
    water_density: float = P(1025.0, 900.0, 1100.0,
                             "sea water (the draught check of docs/paper_data.md)", "kg/m^3")
    gravity: float = P(9.81, 9.7, 9.9, "acceleration of gravity", "m/s^2")
    water_depth: float | None = P(None, 1.0, 1e5,
                                     "water depth for the wave dispersion; null = deep water",
                                     "m")


@dataclasses.dataclass
class ModuleConfig:
    present: bool = P(True, doc="false: the ramp and pontoon alone (no module body)")
    length: float = P(12.30, 1.0, 50.0,
                      "the table's 6.30 m contradicts Iyy and the draught: 12.30 m "
                      "(docs/paper_data.md)",
                      "m")
    breadth: float = P(5.65, 0.5, 20.0, "paper, table Module", "m")
    height: float = P(2.50, 0.3, 10.0, "paper, table Module", "m")
    design_draught: float = P(0.60, 0.0, 10.0,
                              "paper, table Module (T); reported beside the computed draught",
                              "m")
    mass: float = P(43626.0, 1.0, 1e6, "paper, table Module", "kg", lo_open=True)
    center_of_mass: list[float] = P(
        [6.30, 0.0, 1.09], doc="x_G0, 0, z_G0 in frame M (paper, table Module)", unit="m",
        length=3)
    inertia: list[float] = P(
        [125000.0, 334000.0, 334000.0], 0.0, INF,
        "Ixx0, Iyy0, Izz0 about the centre of mass, module axes (paper eqs. 34-35)",
        "kg m^2", length=3, lo_open=True)
    hull_mesh: str = P("", doc="STL/OBJ hull in frame M; empty = box length x breadth x height")
    hydrodynamic_model: str = P(
        "bem", choices=("bem", "paper"),
        doc="bem: BEM coefficients (Capytaine): A-infinity as added mass, radiation memory "
        "of B(omega), BEM diffraction in waves; paper: strip theory and eq. 18, no "
        "radiation damping (hydro/assembly.py)")
    panel_size: float = P(1.0, 0.05, 10.0,
                          "largest panel side of the generated box hull; the pressure "
                          "integral is exact at any size, 1 m resolves drag and wetting", "m")
    added_mass: list[float] = P(
        [], -1e12, 1e12,
        "override of the strip-theory added mass at the reference state: 6 values "
        "(A11 ... A66: surge, sway, heave, roll, pitch, yaw) or 36 (row-major 6x6 in that "
        "order), body axes, about the centre of mass, SI; [] = strip theory",
        "kg, kg m, kg m^2")
    friction_drag_coefficient: float = P(
        0.003, 0.0, 1.0, "C_F: ITTC-57 line at Re ~ 1e7 (12 m hull at ~1 m/s) gives 0.003")
    pressure_drag_coefficient: float = P(
        0.6, 0.0, 5.0, "C_P: eq. 4 applies to lee faces too, so a box in cross-flow gets "
        "~2 C_P = 1.2 on its frontal area (Hoerner's bluff-block value ~1.1-1.2)")


@dataclasses.dataclass
class PontoonConfig:
    length: float = P(6.70, 0.1, 50.0, "paper, table Pontoon", "m")
    breadth: float = P(6.50, 0.1, 50.0, "paper, table Pontoon", "m")
    height: float = P(1.20, 0.1, 10.0, "paper, table Pontoon", "m")
    mass: float = P(8000.0, 0.0, 1e6, "paper, table Pontoon", "kg", lo_open=True)
    inertia: list[float] = P([29000.0, 31000.0, 58000.0], 0.0, INF,
                             "paper, table Pontoon (eqs. 31-33)", "kg m^2", length=3,
                             lo_open=True)
    end_offset: float = P(0.0, 0.0, 50.0,
                          "distance of the pontoon's aft face from the ramp's free end; 0 = "
                          "flush, under the last segment as in the paper's Fig. 2", "m")
    hull_mesh: str = P("", doc="STL/OBJ hull in frame P (centred); empty = box")
    hydrodynamic_model: str = P("bem", choices=("bem", "paper"),
                                doc="as module.hydrodynamic_model")
    panel_size: float = P(1.0, 0.05, 10.0, "largest panel side of the generated box", "m")
    added_mass: list[float] = P(
        [], -1e12, 1e12,
        "override of the strip-theory added mass at the reference state: 6 values "
        "(A11 ... A66: surge, sway, heave, roll, pitch, yaw) or 36 (row-major 6x6 in that "
        "order), pontoon axes, about the centre of mass, SI; [] = strip theory",
        "kg, kg m, kg m^2")
    friction_drag_coefficient: float = P(0.003, 0.0, 1.0, "C_F as for the module")
    pressure_drag_coefficient: float = P(0.6, 0.0, 5.0, "C_P as for the module")


@dataclasses.dataclass
class RampConfig:
    length: float = P(18.30, 1.0, 100.0, "paper, table Ramp", "m")
    breadth: float = P(5.80, 0.5, 50.0, "paper, table Ramp", "m")
    mass: float = P(22000.0, 0.0, 1e7, "paper, table Ramp", "kg", lo_open=True)
    inertia: list[float] = P([62000.0, 614000.0, 676000.0], 0.0, INF,
                             "paper, table Ramp (a thin plate, docs/paper_data.md)", "kg m^2",
                             length=3, lo_open=True)
    min_angle_deg: float = P(0.0, -90.0, 90.0, "lower stop: horizontal", "deg")
    max_angle_deg: float = P(36.0, -90.0, 90.0, "paper, table Ramp: largest angle 36 deg",
                             "deg")
    structure_depth: float = P(0.60, 0.05, 5.0,
                               "girder depth under the deck, ~span/30 for an 18.3 m span; "
                               "the pontoon hangs below it", "m")
    steel_density: float = P(7850.0, 1000.0, 20000.0,
                             "the flooded structure displaces its steel volume M_R/rho_s",
                             "kg/m^3")
    panel_size: float = P(2.0, 0.05, 10.0, "largest panel side of the structure box: a "
                          "thin flooded slab, coarse panels suffice", "m")
    added_mass: list[float] = P(
        [], -1e12, 1e12,
        "override of the strip-theory added mass of the structure (its outline box: the "
        "water under the deck moves with it) at the reference state: 6 values "
        "(A11 ... A66: surge, sway, heave, roll, pitch, yaw) or 36 (row-major 6x6 in that "
        "order), ramp axes, about the ramp's centre of mass, SI; [] = strip theory",
        "kg, kg m, kg m^2")
    friction_drag_coefficient: float = P(0.003, 0.0, 1.0, "C_F of the structure")
    pressure_drag_coefficient: float = P(1.0, 0.0, 5.0,
                                         "C_P of the structure: an open girder grid is "
                                         "blunter than a closed box")
    stop_stiffness: float = P(2.0e9, 0.0, 1e13,
                              "k of the 36 deg stop: ~0.2 deg deflection under the weight "
                              "moment of ramp + module (~6e6 N m)", "N m/rad", lo_open=True)
    stop_damping: float = P(1.0e8, 0.0, 1e12,
                            "c of the stop: damping ratio ~0.35 against ~1e7 kg m^2 about the "
                            "hinge", "N m s/rad")
    hinge_damping: float = P(0.0, 0.0, 1e12,
                             "linear damping of the hinge rotation (friction, and the wave "
                             "radiation of the pontoon that the panel model lacks); the "
                             "paper has none", "N m s/rad")
    lock_angle_deg: float | None = P(None, -90.0, 90.0,
                                        "weld the ramp at this angle (null = free hinge)",
                                        "deg")


@dataclasses.dataclass
class ShipConfig:
    motion: str = P("fixed", choices=("fixed", "rao", "free"),
                    doc="fixed: held (moving at forward_speed if > 0); rao: prescribed by "
                    "rao_table in the scenario's waves; free: floating on its hull with "
                    "the panel forces and linear_damping")
    hinge_height: float = P(7.0, -5.0, 40.0, "paper, scenario 1: H_RF (ship at rest)", "m")
    forward_speed: float = P(0.0, 0.0, 15.0, "speed ahead (towards -x_W): the module "
                             "leaves astern (fixed and rao motion only)", "m/s")
    rao_table: str = P("", doc="CSV of displacement RAOs, OrcaFlex/AVEVA layout (see "
                       "drake_launch/ship/rao.py for columns, units, phase convention)")
    rao_origin: list[float] = P(
        [-75.0, 0.0, -3.0], doc="RAO origin in the ship frame S; the default is the centre "
        "of gravity of scenarios/rao/box_ship_150m.csv's ship (75 m forward of the "
        "transom, 10 m above a keel 13 m below the hinge)", unit="m", length=3)
    tracking_frequency: float = P(10.0, 0.1, 1000.0,
                                  "omega_n of the critically damped correction that keeps "
                                  "the integrated ship on its prescribed path", "rad/s",
                                  lo_open=True)
    stern_length: float = P(30.0, 1.0, 400.0,
                            "length of the modelled hull forward of the transom (deck "
                            "contact, drawing, and the hull when motion = free)", "m")
    beam: float = P(25.0, 1.0, 80.0, "ship's beam (drawing and deck extent)", "m")
    draught: float = P(6.0, 0.1, 30.0, "keel depth below still water at rest", "m")
    hull_mesh: str = P("", doc="STL/OBJ hull in S for motion = free; empty = box of "
                       "stern_length x beam x (hinge_height + draught)")
    mass: float | None = P(None, 1.0, 1e10,
                           "ship mass; null = the displacement of the hull at `draught` "
                           "(floats at hinge_height)", "kg", lo_open=True)
    radii_of_gyration: list[float] = P(
        [10.0, 40.0, 40.0], 0.0, 500.0,
        "k_xx, k_yy, k_zz about the centre of mass: ~0.4 B and ~0.25 L of a 160 m ferry", "m",
        length=3, lo_open=True)
    linear_damping: list[float] = P(
        [1e5, 1e5, 5e6, 1e8, 1e9, 1e9], 0.0, 1e13,
        "motion = free: linear damping (surge, sway, heave [N s/m], roll, pitch, yaw "
        "[N m s/rad]) for the wave radiation the panel model lacks", length=6)


@dataclasses.dataclass
class ContactConfig:
    stiffness: float = P(5.0e6, 0.0, 1e12,
                         "E_spr per node: 5 mm static deflection of the module resting on "
                         "14 nodes on a 26 deg ramp (43.6 t g cos26 / 14 / 5e6)", "N/m",
                         lo_open=True)
    max_force: float = P(3.0e5, 0.0, 1e12,
                         "R_MAX per node: ~11 x the static node load (27 kN); s_spr = "
                         "R_MAX/E_spr = 60 mm", "N", lo_open=True)
    damping: float = P(4.0e4, 0.0, 1e12,
                       "c_DAMP per node: damping ratio ~0.16 of one node's share of the "
                       "module's mass (2 zeta sqrt(E m/14))", "N s/m")
    friction: float = P(0.05, 0.0, 2.0, "rolling friction mu (the paper's example value)")
    regularisation_speed: float = P(0.01, 1e-6, 1.0,
                                    "v_reg of e_T = V_T/sqrt(|V_T|^2+v_reg^2)", "m/s",
                                    lo_open=True)
    nodes_along: int = P(7, 2, 100, "bearing-node stations along the module's bottom "
                         "(~2 m apart over 12.3 m, a roller spacing)")
    nodes_across: int = P(2, 1, 20, "bearing-node lines across: two skids")
    node_end_inset: float = P(0.3, 0.0, 10.0, "first/last station from the hull ends", "m")
    node_side_inset: float = P(0.5, 0.0, 10.0, "skid lines inboard of the bottom edges", "m")
    edge_nodes: int = P(5, 2, 100, "points on the ramp's end edge (and the deck edge at the "
                        "hinge) that bear on the module's bottom face")
    edge_half_width: float = P(2.5, 0.0, 50.0,
                               "edge points span +-this across; inside the module's "
                               "half-breadth 2.825 m so each can bear", "m")
    depth_limit: float = P(0.5, 0.01, 5.0,
                           "a node deeper than this under a surface is past it, not in it "
                           "(~8 x s_spr)", "m", lo_open=True)


@dataclasses.dataclass
class HydrodynamicsConfig:
    kirchhoff_munk: bool = P(
        False, doc="added mass with Kirchhoff's ideal-fluid velocity terms (the Munk moment "
        "-v x (A v) of a hull moving at an incidence, and the couplings of a full 6x6 A); "
        "false = the paper's eqs. 11 and 13: the added mass on the absolute acceleration "
        "plus eq. 13's gyroscopic term (hydro/added_mass.py)")
    radiation_tolerance: float = P(
        0.05, 1e-4, 0.5, "radiation memory: each kept entry of K(i omega) = B + i omega "
        "(A - A_inf) fitted within this L2 relative error over the BEM frequencies; its "
        "state-space order is the smallest that does (hydro/radiation.py); an entry that "
        "cannot up to radiation_max_order keeps the fit it ends with, stable and passive, with a "
        "warning", lo_open=True)
    radiation_max_order: int = P(16, 1, 40, "largest state-space order of one entry")
    radiation_wetting: str = P(
        "split", choices=("split", "output"),
        doc="partly wetted hull: split scales the memory's input and output by sqrt(S/S0) "
        "(no memory of a dry slide, passive for any wetting history); output scales only "
        "the force by S/S0 (hydro/radiation.py)")


@dataclasses.dataclass
class Effects:
    hydrostatics: bool = P(True, doc="panel hydrostatics (eq. 3)")
    drag: bool = P(True, doc="panel drag (eqs. 4-5)")
    contact: bool = P(True, doc="node contact module/ramp/deck (eqs. 6-9)")
    added_mass: bool = P(True, doc="added mass as inertia (eqs. 10-13, 18), strip theory")
    slamming: bool = P(True, doc="slamming from the growth of added mass (eqs. 14-17, 19)")
    radiation: bool = P(True, doc="radiation memory (Cummins) of the hulls on the bem "
                        "hydrodynamic model")
    waves: bool = P(False, doc="waves (eqs. 20-30, `waves`); false = still water")
    wind: bool = P(False, doc="wind on the module's dry faces (`wind`)")


@dataclasses.dataclass
class RegularWave:
    height: float = P(0.0, 0.0, 30.0, "H_W, crest to trough (paper, scenario table)", "m")
    period: float = P(8.0, 0.5, 40.0, "T_W (paper, scenario table)", "s", lo_open=True)
    phase_shift: float = P(0.0, -1e4, 1e4, "t_0W of eq. 22: zeta = a cos(k x - w (t - t0))",
                           "s")
    direction_deg: float = P(0.0, -360.0, 360.0,
                             "travel direction from +x_W (aft) towards +y_W; 180 = waves "
                             "running forward along the ship", "deg")


@dataclasses.dataclass
class SpectrumConfig:
    kind: str = P("jonswap", choices=("jonswap", "pierson_moskowitz"),
                  doc="spectral shape (wavespectra)")
    hs: float = P(3.0, 0.0, 20.0, "significant wave height Hs = 4 sqrt(m0)", "m")
    tp: float = P(8.0, 1.0, 30.0, "peak period", "s", lo_open=True)
    gamma: float = P(3.3, 1.0, 10.0, "JONSWAP peak enhancement (3.3: North Sea mean)")
    direction_deg: float = P(0.0, -360.0, 360.0,
                             "mean travel direction from +x_W (aft) towards +y_W", "deg")
    spreading_s: float = P(0.0, 0.0, 100.0,
                           "cos-2s spreading exponent s; 0 = long-crested")
    directions: int = P(1, 1, 100, "direction bins over mean +-90 deg (with spreading)")
    components: int = P(200, 1, 5000, "total number of regular components (with spreading: "
                        "frequencies x directions, rounded to a multiple of directions)")
    f_min_factor: float = P(0.5, 0.05, 1.0, "lowest frequency / peak frequency",
                            lo_open=True)
    f_max_factor: float = P(3.0, 1.0, 20.0,
                            "highest frequency / peak frequency (3 f_p keeps > 99 % of m0 "
                            "of a JONSWAP spectrum)", lo_open=True)


@dataclasses.dataclass
class WavesConfig:
    sea: str = P("regular", choices=("regular", "spectrum", "table", "record"),
                 doc="regular: `regular`; spectrum: `spectrum` (random phases from `seed`); "
                 "table: CSV of components; record: CSV of a measured elevation record")
    regular: RegularWave = S(RegularWave, "one regular component (paper eqs. 20-29)")
    spectrum: SpectrumConfig = S(SpectrumConfig, "JONSWAP / Pierson-Moskowitz sea")
    table: str = P("", doc="CSV with amplitude_m, period_s|frequency_hz, phase_deg, "
                   "direction_deg (for sea: table)")
    record: str = P("", doc="CSV with time_s, elevation_m at the world origin (sea: record)")
    record_direction_deg: float = P(0.0, -360.0, 360.0,
                                    "travel direction of the recorded sea", "deg")
    record_components: int = P(400, 1, 100000, "largest harmonics of the record kept")
    ramp_time: float = P(10.0, 0.0, 600.0, "amplitude start-up ramp (1 - cos), so a run "
                         "does not begin with a jolt", "s")


@dataclasses.dataclass
class WindConfig:
    speed: float = P(0.0, 0.0, 60.0, "mean wind speed", "m/s")
    direction_deg: float = P(0.0, -360.0, 360.0,
                             "direction the wind blows towards, from +x_W towards +y_W",
                             "deg")
    drag_coefficient: float = P(1.0, 0.0, 5.0,
                                "C_D of the module's dry faces (windward faces only: a "
                                "bluff box ~1.0 on its projected area)")
    air_density: float = P(1.225, 0.5, 2.0, "air density", "kg/m^3")


@dataclasses.dataclass
class ModuleInitial:
    placement: str = P("on_ramp", choices=("on_ramp", "on_deck", "pose"),
                       doc="on_ramp/on_deck: resting on the ramp/ship deck at `station`; "
                       "pose: at `position`/`rpy_deg`")
    station: float = P(0.0, -1000.0, 1000.0,
                       "x of the module's trailing end along the ramp (on_ramp, from the "
                       "hinge) or along the ship deck (on_deck, negative = forward of the "
                       "hinge); 0 = trailing end at the hinge: the whole module on the ramp",
                       "m")
    position: list[float] = P([0.0, 0.0, 0.0], doc="p_WMo for placement: pose", unit="m",
                              length=3)
    rpy_deg: list[float] = P([0.0, 0.0, 0.0], -360.0, 360.0, "roll, pitch, yaw of R_WM for "
                             "placement: pose", "deg", length=3)
    velocity: list[float] = P([0.0, 0.0, 0.0], -100.0, 100.0, "v_WMo in W", "m/s", length=3)
    angular_velocity: list[float] = P([0.0, 0.0, 0.0], -50.0, 50.0, "w_WM in W", "rad/s",
                                      length=3)
    release_time: float = P(0.0, 0.0, INF,
                            "the hook holds the module (on_ramp / on_deck) until this time; "
                            "0 = released at once, .inf = never (the stability study's "
                            "resting module). Rough seas: after waves.ramp_time", "s",
                            finite=False)


@dataclasses.dataclass
class InitialConfig:
    ramp_angle_deg: float = P(26.0, -90.0, 90.0, "paper, scenario 1: alpha_R at t = 0",
                              "deg")
    ramp_angular_velocity: float = P(0.0, -10.0, 10.0, "d(theta)/dt at t = 0", "rad/s")
    module: ModuleInitial = S(ModuleInitial)


@dataclasses.dataclass
class SimulationConfig:
    duration: float = P(10.0, 0.0, 36000.0, "simulated time", "s", lo_open=True)
    integrator: str = P("runge_kutta3", choices=INTEGRATORS,
                        doc="Drake integration scheme (SimulatorConfig)")
    accuracy: float = P(1e-3, 1e-12, 1.0, "integrator accuracy (error-controlled schemes)",
                        lo_open=True)
    max_step: float = P(0.1, 1e-7, 10.0, "largest step (error control picks smaller ones "
                        "where the motion needs them)", "s", lo_open=True)
    use_error_control: bool = P(True, doc="error control (false: fixed max_step)")
    sample_rate: float = P(100.0, 1.0, 1e5, "output sampling rate", "Hz", lo_open=True)
    max_speed: float = P(100.0, 1.0, 1e6, "a body faster than this is taken as diverged",
                         "m/s", lo_open=True)


@dataclasses.dataclass
class OutputConfig:
    figures: bool = P(True, doc="write fig6/fig7/fig8 PNG files")
    outline_interval: float = P(0.2, 0.01, 100.0, "time between outlines in fig. 6", "s",
                                lo_open=True)


@dataclasses.dataclass
class OccupantsConfig:
    """Occupant criteria at seat points (drake_launch/occupants). "Circ.616" is
    MSC/Circ.616 (1993), "Evaluation of free-fall lifeboat launch performance", annex;
    figures marked UNCONFIRMED were not found in any source read for this project and
    must be checked against Res. MSC.81(70), Part 1 (as amended) before certification use.
    Seat axes: x out of the occupant's chest, y to their left, z up the spine; a positive
    specific force pushes the occupant along the axis (+x eyeballs in, -x eyeballs out,
    +z eyeballs down, -z eyeballs up)."""

    seats: list[float] = P(
        [], -100.0, 100.0,
        "seat points in frame M, x y z per seat, flattened (3 per seat); [] = the default "
        "seats of the module's box (occupants/assess.py, default_seats): after Circ.616 "
        "5.1.3 (accelerometers at the most forward seat by the side wall, near midships on "
        "the opposite side, near the most aft seat on the forward group's side): forward = "
        "1.0 m from the trailing end (the module's bow, CONVENTIONS.md), midship x = L/2, "
        "aft 1.0 m from the leading end (LSA Code 4.7: >= 635 mm free clearance in front "
        "of the backrest, H point 137 mm in front of it, Circ.616 6.7.2), 0.5 m inboard of "
        "the sides; z = 1.0 m, the H point (8.65 cm above the seat pan, Circ.616 6.7.2) "
        "with the pan assumed ~0.9 m above the keel plane (0.45 m floor + 0.45 m seat: an "
        "assumption, the paper gives no interior); for the default 12.3 x 5.65 m module "
        "(1.0, 2.325, 1.0), (6.15, -2.325, 1.0), (11.3, 2.325, 1.0)", "m")
    facing: str = P("trailing_end", choices=("trailing_end", "leading_end"),
                    doc="which end of the module the occupants face; trailing_end: backs "
                    "to the direction of travel, so the water-entry deceleration is eyeballs "
                    "in (seat axes x_S = -x_M, y_S = -y_M, z_S = z_M)")
    sample_rate: float = P(1000.0, 1.0, 1e6,
                           "uniform rate of the criteria: the motion samples are "
                           "interpolated linearly onto it (50 samples per cut-off period)",
                           "Hz", lo_open=True)
    filter_cutoff: float = P(20.0, 0.1, 1e4,
                             "-3 dB frequency of the low-pass applied to the seat specific "
                             "force: Circ.616 5.4.1 (frequencies above 20 Hz do not have a "
                             "significant effect on the body)", "Hz", lo_open=True)
    filter_order: int = P(4, 1, 12, "Butterworth order; type and order UNCONFIRMED (Circ.616 "
                          "5.4 names the cut-off only)")
    filter_zero_phase: bool = P(True, doc="forward-backward (zero-phase) filtering with the "
                                "design frequency raised so the applied filter is -3 dB at "
                                "filter_cutoff; false = one causal pass. UNCONFIRMED choice")
    allowable_x: list[float] = P(
        [15.0, 15.0], 0.0, 1000.0, "allowable specific force for the combined acceleration "
        "ratio, +x (eyeballs in), -x (eyeballs out): UNCONFIRMED (MSC.81(70) Part 1 free-fall "
        "acceleration criteria as recalled, not read)", "g", length=2, lo_open=True)
    allowable_y: list[float] = P([7.0, 7.0], 0.0, 1000.0, "allowable +y, -y (lateral): "
                                 "UNCONFIRMED, as allowable_x", "g", length=2, lo_open=True)
    allowable_z: list[float] = P([7.0, 7.0], 0.0, 1000.0, "allowable +z (eyeballs down), -z "
                                 "(eyeballs up): UNCONFIRMED, as allowable_x", "g", length=2,
                                 lo_open=True)
    natural_frequency: list[float] = P(
        [62.8, 58.0, 52.9], 0.0, 1e4, "w_n of the spring-mass model, x y z. z: 52.9 rad/s, "
        "the dynamic response index model (MIL-S-9479, Stech & Payne 1969; e.g. Wikipedia, "
        "Dynamic response index); x, y: Brinkley et al. (1990) UNCONFIRMED", "rad/s",
        length=3, lo_open=True)
    damping_ratio: list[float] = P(
        [0.202, 0.09, 0.224], 0.0, 10.0, "zeta of the spring-mass model, x y z. z: 0.224 "
        "(as natural_frequency); x, y: Brinkley et al. (1990) UNCONFIRMED", length=3)
    dri_allowable_x: list[float] = P(
        [35.0, 28.0], 0.0, 1000.0, "allowable dynamic response +x (eyeballs in), -x "
        "(eyeballs out): Brinkley et al. (1990) low-risk values UNCONFIRMED", length=2,
        lo_open=True)
    dri_allowable_y: list[float] = P([14.0, 14.0], 0.0, 1000.0, "allowable dynamic response "
                                     "+y, -y: UNCONFIRMED, as dri_allowable_x", length=2,
                                     lo_open=True)
    dri_allowable_z: list[float] = P(
        [15.2, 9.0], 0.0, 1000.0, "allowable dynamic response +z (eyeballs down), -z "
        "(eyeballs up): UNCONFIRMED, as dri_allowable_x (the DRI literature quotes 18 for "
        "~5 % spinal injury risk in +z, e.g. Wikipedia, Dynamic response index)", length=2,
        lo_open=True)


@dataclasses.dataclass
class OutcomesConfig:
    headway_window: float = P(
        5.0, 0.1, 600.0, "time after water entry over which the module must move away from "
        "the ship's stern (MSC/Circ.616 2.4.1 asks for positive headway 'immediately'; the "
        "window is this project's reading of it)", "s", lo_open=True)
    separation_distance: float = P(
        1.0, 0.0, 100.0, "clearances to the ramp's end and the ship's hull count once the "
        "module has drawn this far clear after its last ramp contact (right after it, the "
        "gap to the edge is zero by definition)", "m")
    rest_heave_speed: float = P(0.01, 0.0, 10.0, "the module is at rest (it may still "
                                "drift) once its heave speed stays below this ...", "m/s",
                                lo_open=True)
    rest_angular_speed: float = P(0.01, 0.0, 10.0, "... and its angular speed below this",
                                  "rad/s", lo_open=True)
    start_slip_factor: float = P(
        10.0, 0.0, 1e3, "the launch's peaks are read from the release on, leaving out the "
        "start while the module slips on the ramp slower than this many "
        "contact.regularisation_speed: there the friction law is a numerical "
        "regularisation (zero at rest), not physics, and the first instant of a slide from "
        "rest would report g sin(theta) cos(theta) as a peak")


@dataclasses.dataclass
class Scenario:
    name: str = P("scenario", doc="label used in outputs")
    description: str = P("", doc="free text")
    seed: int = P(0, 0, 2**32 - 1, "random seed (the wave phases)")
    environment: Environment = S(Environment)
    module: ModuleConfig = S(ModuleConfig)
    pontoon: PontoonConfig = S(PontoonConfig)
    ramp: RampConfig = S(RampConfig)
    ship: ShipConfig = S(ShipConfig)
    contact: ContactConfig = S(ContactConfig)
    effects: Effects = S(Effects)
    hydrodynamics: HydrodynamicsConfig = S(HydrodynamicsConfig)
    waves: WavesConfig = S(WavesConfig)
    wind: WindConfig = S(WindConfig)
    initial: InitialConfig = S(InitialConfig)
    simulation: SimulationConfig = S(SimulationConfig)
    output: OutputConfig = S(OutputConfig)
    occupants: OccupantsConfig = S(OccupantsConfig, "occupant criteria at seat points")
    outcomes: OutcomesConfig = S(OutcomesConfig, "launch outcomes (summary.json)")
