"""Type stubs of the Rust extension (``crates/impedance-py``). Shapes in the docstrings of
the implementation; every array argument also accepts other real dtypes and sequences."""

from __future__ import annotations

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

_ArrayLike = Union[npt.ArrayLike, float]
_FloatArray = npt.NDArray[np.float64]
_Frame = Union[str, int, None]
_StrPath = Union[str, PathLike[str]]

__all__ = [
    "__version__",
    "MAX_NV",
    "Model",
    "Payload",
    "RealtimeLoop",
    "Franka",
    "ready_pose",
    "robots",
    "sweep",
    "sweep_points",
    "sweep_table",
    "batch",
    "SpatialSpring",
    "GeometricSpring",
    "ControlOutput",
    "SafetyLimits",
    "EnergyTank",
    "check_gains",
    "law_parameters",
    "identify_friction",
    "CartesianImpedance",
    "HoganImpedance",
    "JointPid",
    "AdmittanceFilter",
    "NullspacePosture",
    "CooperativeImpedance",
    "AdaptiveForceTracking",
    "Sim",
    "scenarios_list",
    "describe",
    "gain_guidance",
    "run_scenario",
    "read_log",
    "cli",
]

__version__: str
MAX_NV: int

def sweep(
    name: str,
    axes: List[Tuple[str, List[str]]],
    *,
    params: List[Tuple[str, str]] = ...,
    jobs: int = 0,
    seed: Optional[int] = None,
    duration: Optional[float] = None,
    variant: Optional[str] = None,
    log_dir: Optional[str] = None,
    topics: Optional[List[str]] = None,
    progress: bool = False,
    physics: Optional[str] = None,
) -> Tuple[List[str], str]:
    """Run every combination of `axes` of scenario `name` on `jobs` threads (0: every core), each
    with `seed` and the fixed `params`; returns the table as `(columns, rows as JSON text)`.
    The GIL is released while it runs; Ctrl-C stops the runs in flight and raises
    `KeyboardInterrupt`. A failing run is a row (`status`, `error`), never an exception.
    `log_dir` logs each run (`topics`: only those topics and those below them); `physics`
    runs every run on that engine (`"core"`, `"rapier"`; `None`: the scenario's default).
    """
def sweep_points(axes: List[Tuple[str, List[str]]], *, params: List[Tuple[str, str]] = ...) -> List[List[Tuple[str, str]]]:
    """Every run's parameters of the grid `axes` (the first axis slowest), each after the fixed
    `params`: what `batch` takes, for splitting a sweep into chunks.
    """
def batch(
    name: str,
    runs: List[List[Tuple[str, str]]],
    *,
    jobs: int = 0,
    seed: Optional[int] = None,
    duration: Optional[float] = None,
    variant: Optional[str] = None,
    log_dir: Optional[str] = None,
    topics: Optional[List[str]] = None,
    first_index: int = 0,
    physics: Optional[str] = None,
) -> List[Tuple[Optional[str], Optional[str], Optional[str]]]:
    """Run `runs` (parameter lists) of scenario `name` on `jobs` threads, each with `seed`;
    returns per run `(metrics JSON, None, None)` or `(None, status, error)`. Logs, with
    `log_dir` (`topics`: only those and those below them), are named from `first_index` on.
    One chunk of a distributed sweep; `physics` as `sweep`'s.
    """
def sweep_table(
    axes: List[Tuple[str, List[str]]], outcomes: List[Tuple[Optional[str], Optional[str], Optional[str]]]
) -> Tuple[List[str], str]:
    """The table of the grid `axes` from its runs' `outcomes` (as `batch` returns them, in grid
    order): `(columns, rows as JSON text)`.
    """
def ready_pose(name: str) -> _FloatArray:
    """The ready pose `(nv,)` [rad] of built-in robot `name`: inside its joint limits, where
    `Sim(robot=name)` starts by default.
    """
def robots() -> List[str]:
    """The names of our built-in robots (`Model.builtin(name)`, `Sim(robot=name)`)."""
def law_parameters(cls: str) -> List[Tuple[str, bool, str, str, bool]]:
    """The keywords of law class `class` (`CartesianImpedance`, …) as `(name, required, doc,
    schema JSON, run_time)` (`run_time`: `set_params` changes it on a running law): what
    `scripts/stub_docs.py` writes the stub's signatures and docstrings from.
    """
def identify_friction(
    robot: Union[str, Franka],
    *,
    plant_friction: Optional[Dict[str, Any]] = None,
    joints: Optional[Sequence[int]] = None,
    speeds: Optional[Sequence[float]] = None,
) -> Dict[str, Any]:
    """Identify the joint friction of `robot`: one of our robots by name, simulated from its
    ready pose with `plant_friction` (a dict `{coulomb, stiction, stribeck_velocity, viscous}`
    of `(nv,)` lists: the plant's true friction; default the URDF's), or a connected `Franka`
    from where it stands, through its torque interface (what `impedance identify friction
    franka HOST` runs; the Franka's defaults: speeds 0.05, 0.1, 0.2, 0.4 rad/s, segments of at
    most 1 s; no `plant_friction`). Each joint of `joints` (default all) is driven out and back
    at each of `speeds` [rad/s] by a joint PID, and the Stribeck curve
    `sgn(q̇)·[F_c + (F_s − F_c)·exp(−(q̇/v_s)²)] + F_v·q̇` is fitted to the friction torques.
    Returns `{"friction": {coulomb, stiction, stribeck_velocity, viscous}}` (the `friction`
    keyword every law takes) and `"joints"`: per joint driven, its samples `qd`, `tau`, the fit's
    `rms` [N·m] and the segments `dropped` as stick-slip. Ctrl-C interrupts it (a Franka is then
    damped to rest). Robot faults raise `RobotError`; the Franka stays usable afterwards.
    """
def check_gains(m: _ArrayLike, d: _ArrayLike, k: _ArrayLike, *, dt: float) -> Dict[str, Any]:
    """Stability and passivity of the sampled diagonal impedance `m ẍ + d ẋ + k x = f` (one entry
    per axis: `m` [kg], `d` [N·s/m], `k` [N/m], each `(n,)` or a scalar) at step `dt` [s].

    Returns a dict: `stable`, `passive` (Colgate's `d > k·dt/2` on every axis),
    `spectral_radius`, `axes` (one dict per axis: `natural_frequency`, `damping_ratio`,
    `spectral_radius`, `passivity_bound`, `passive`, `samples_per_period`) and `findings`
    (sentences, most important first).
    """
def scenarios_list() -> List[str]:
    """Names of the papers' scenarios."""
def describe(name: str) -> Dict[str, Any]:
    """A scenario's description: `name`, `paper`, `summary`, `duration` and `params` (a list of
    `{key, default, help}`, generated from the scenario's parameter struct), `variants`
    (each `name`, `summary`, `params`: its overrides) and `backends` (the engines it runs on,
    its default first: `physics=`) — `impedance describe NAME --json`.
    """
def run_scenario(
    name: str,
    params: Sequence[Tuple[str, str]],
    *,
    out: Optional[_StrPath] = None,
    out_dir: Optional[_StrPath] = None,
    variant: Optional[str] = None,
    duration: Optional[float] = None,
    seed: Optional[int] = None,
    topics: Optional[Sequence[str]] = None,
    physics: Optional[str] = None,
) -> str:
    """Run scenario `name` with parameter overrides `params` (values as the CLI's `--set` takes
    them), from its named parameter set `variant` if given; logs the primary run to `out` or
    every run to the folder `out_dir` (with `manifest.json`), only the topics `topics` and those
    below them if given; `physics` the engine that integrates the arms (`"core"`, `"rapier"`;
    `None`: the scenario's default, the metrics' `backend`); returns the metrics as JSON text.
    The GIL is released while it runs.
    """
def gain_guidance(name: str, params: List[Tuple[str, str]]) -> Dict[str, Any]:
    """Gain guidance for a scenario's Cartesian impedance (`impedance check-gains`): per axis the
    law's mass, damping and stiffness at the start pose and the stiffness the loop rate allows
    at that damping, with the sampled check's verdict. `params`: `(key, value)` pairs as
    `--set` takes them.
    """
def read_log(path: _StrPath) -> Tuple[List[Tuple[str, List[float], str]], Optional[str]]:
    """The messages of an MCAP log written by the simulator, grouped by topic, and `None` or, for
    a truncated file (a killed run), a note on what was recovered. One JSON array per topic
    lets Python decode a topic in one call, and only the topics it looks up.
    """
def cli(argv: Sequence[str]) -> int:
    """The `impedance` command line (the same code as the Rust binary): `argv` without the program
    name; writes to the process's standard output and error; returns the exit code (0 success,
    1 run failure, 2 usage error). Ctrl-C stops a running scenario (the log is finalised).
    """

@final
class Payload:
    """A tool or payload: `mass` [kg], centre of mass `com` `(3,)` [m] and `inertia` `(3,)`
    diagonal or `(3, 3)` about it [kg·m²] (default zero), in the axes of `frame` (a frame name
    or index; default: the end effector). `firmware_compensates_gravity=True` for robots whose
    controller compensates a configured load (libfranka's `setLoad`, Kortex): the payload stays
    in the model's inertia but its weight leaves our gravity compensation. Give it to a law's
    or a model's `set_payload`.
    """
    def __new__(
        cls,
        *,
        mass: float,
        com: _ArrayLike,
        inertia: Optional[_ArrayLike] = None,
        frame: _Frame = None,
        firmware_compensates_gravity: bool = False,
    ) -> Payload:
        """A tool or payload: `mass` [kg], centre of mass `com` `(3,)` [m] and `inertia` `(3,)`
        diagonal or `(3, 3)` about it [kg·m²] (default zero), in the axes of `frame` (a frame name
        or index; default: the end effector). `firmware_compensates_gravity=True` for robots whose
        controller compensates a configured load (libfranka's `setLoad`, Kortex): the payload stays
        in the model's inertia but its weight leaves our gravity compensation. Give it to a law's
        or a model's `set_payload`.
        """
    @property
    def mass(self) -> float:
        """Mass [kg]."""
    @property
    def firmware_compensates_gravity(self) -> bool:
        """Whether the robot's firmware compensates the payload's weight."""

@final
class Model:
    """A robot model (URDF, modified DH or one of our built-in robots) and its workspace.

    Every method takes joint positions `q` of shape `(nv,)` [rad or m] and returns new numpy
    arrays (copies). Spatial 6-vectors are linear first: `[v; ω]`, `[f; τ]`.
    """
    def set_payload(self, payload: Optional[Payload]) -> None:
        """Attach a `Payload` (`None`: remove it); every algorithm sees it (its weight leaves
        `gravity` if the firmware compensates it).
        """
    @staticmethod
    def from_urdf(path: _StrPath, *, ee_frame: Optional[str] = None) -> Model:
        """Load a URDF file. `ee_frame` names the end-effector frame (default: `ee` if present,
        else the last frame of the deepest chain).
        """
    @staticmethod
    def from_urdf_string(xml: str, *, ee_frame: Optional[str] = None) -> Model:
        """Parse URDF text."""
    @staticmethod
    def builtin(name: str, *, ee_frame: Optional[str] = None) -> Model:
        """One of our robots (`impedance_control.robots()` lists them), loaded from the URDF embedded in
        the extension.
        """
    @staticmethod
    def from_dh(
        rows: _ArrayLike,
        *,
        masses: _ArrayLike,
        joints: Optional[str] = None,
        coms: Optional[_ArrayLike] = None,
        inertias: Optional[_ArrayLike] = None,
        name: str = "dh_arm",
    ) -> Model:
        """A serial chain from a modified-DH table (Craig; paper S2 eq. 1).

        `rows`: `(n, 4)` of `[α_{i−1}, a_{i−1}, d_i, θ_i]` [rad, m]; `joints`: one letter per row,
        `R` revolute, `P` prismatic, `F` fixed (default all `R`); `masses`: `(m,)` [kg] for the
        m moving rows; `coms`: `(m, 3)` [m] in each DH frame (default zeros); `inertias`:
        `(m, 3, 3)` [kg·m²] about the centre of mass (default zeros).
        """
    def with_ee_frame(self, name: str) -> Model:
        """The same robot with another end-effector frame."""
    def with_armature(self, armature: _ArrayLike) -> Model:
        """The same robot with armature (reflected rotor inertia) `(nv,)` [kg·m²]."""
    def with_gravity(self, g: _ArrayLike) -> Model:
        """The same robot under another gravity `(3,)` [m/s²] (root axes)."""
    @property
    def name(self) -> str:
        """Robot name."""
    @property
    def nv(self) -> int:
        """Number of joints (velocity dimension)."""
    @property
    def joint_names(self) -> List[str]:
        """Joint names, in tree order."""
    @property
    def frame_names(self) -> List[str]:
        """Frame names (links, fixed children, the end effector)."""
    @property
    def ee_frame(self) -> str:
        """Name of the end-effector frame."""
    @property
    def lower(self) -> _FloatArray:
        """Lower joint limits `(nv,)` (−inf where none)."""
    @property
    def upper(self) -> _FloatArray:
        """Upper joint limits `(nv,)` (+inf where none)."""
    @property
    def effort_limit(self) -> _FloatArray:
        """Effort limits `(nv,)` [N·m or N] (+inf where none)."""
    @property
    def velocity_limit(self) -> _FloatArray:
        """Velocity limits `(nv,)` [rad/s or m/s] (+inf where none)."""
    @property
    def armature(self) -> _FloatArray:
        """Armature per joint `(nv,)` [kg·m²]."""
    @property
    def total_mass(self) -> float:
        """Total mass of the moving links [kg]."""
    @property
    def gravity_vector(self) -> _FloatArray:
        """Gravity acceleration `(3,)` [m/s²] in root axes."""
    def forward_kinematics(self, q: _ArrayLike, frame: _Frame = None) -> _FloatArray:
        """Pose `X_WF` `(4, 4)` of `frame` (name or index; default the end effector)."""
    def jacobian(self, q: _ArrayLike, frame: _Frame = None, reference: str = "world_aligned") -> _FloatArray:
        """Frame Jacobian `(6, nv)`, linear rows first; `reference` is `"world_aligned"` (origin of
        the frame, world axes: Pinocchio's LOCAL_WORLD_ALIGNED) or `"local"` (frame axes).
        """
    def jacobian_dot_times_v(self, q: _ArrayLike, qd: _ArrayLike, frame: _Frame = None, reference: str = "world_aligned") -> _FloatArray:
        """`J̇ q̇` `(6,)`, linear first: for `"world_aligned"` the classical acceleration of the
        frame origin and the angular acceleration at `q̈ = 0` (world axes); for `"local"`
        `d/dt(J_local) q̇`, i.e. `R_WFᵀ (a − ω × v; α)`.
        """
    def gravity(self, q: _ArrayLike) -> _FloatArray:
        """Gravity torques `g(q)` `(nv,)` [N·m or N]."""
    def rnea(self, q: _ArrayLike, qd: _ArrayLike, qdd: _ArrayLike) -> _FloatArray:
        """Inverse dynamics `τ = M q̈ + C q̇ + g` `(nv,)` (RNEA)."""
    def coriolis(self, q: _ArrayLike, qd: _ArrayLike) -> _FloatArray:
        """Coriolis and centrifugal torques `C(q, q̇) q̇` `(nv,)`."""
    def coriolis_matrix(self, q: _ArrayLike, qd: _ArrayLike) -> _FloatArray:
        """Coriolis matrix `C(q, q̇)` `(nv, nv)` with `Ṁ − 2C` skew-symmetric (Pinocchio's)."""
    def mass_matrix(self, q: _ArrayLike) -> _FloatArray:
        """Joint-space mass matrix `M(q)` `(nv, nv)`, symmetric (CRBA; armature included)."""
    def forward_dynamics(self, q: _ArrayLike, qd: _ArrayLike, tau: _ArrayLike) -> _FloatArray:
        """Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)` `(nv,)`."""
    def operational_space_inertia(self, q: _ArrayLike, frame: _Frame = None, reference: str = "world_aligned") -> _FloatArray:
        """Operational-space inertia `Λ = (J M⁻¹ Jᵀ)⁻¹` `(6, 6)` of `frame`."""

@final
class SpatialSpring:
    """Paper S0's spatial spring with co-stiffness (Stramigioli / Fasse–Broenink).

    `k_t`, `k_o`, `k_c`: translational [N/m], rotational [N·m/rad] and coupling blocks, each a
    scalar, a `(3,)` diagonal or a `(3, 3)` matrix; `K = [[K_o, K_c], [K_cᵀ, K_t]]` must be
    symmetric positive semi-definite.
    """
    def __new__(cls, *, k_t: _ArrayLike, k_o: _ArrayLike, k_c: Optional[_ArrayLike] = None) -> SpatialSpring:
        """Paper S0's spatial spring with co-stiffness (Stramigioli / Fasse–Broenink).

        `k_t`, `k_o`, `k_c`: translational [N/m], rotational [N·m/rad] and coupling blocks, each a
        scalar, a `(3,)` diagonal or a `(3, 3)` matrix; `K = [[K_o, K_c], [K_cᵀ, K_t]]` must be
        symmetric positive semi-definite.
        """
    def wrench(self, x_dt: _ArrayLike) -> _FloatArray:
        """The wrench `[f; τ]` `(6,)` [N, N·m] on the tip T, in T coordinates (moment about T's
        origin), for the tip pose `x_dt` `(4, 4)` seen from the desired frame D.
        """
    def energy(self, x_dt: _ArrayLike) -> float:
        """Potential energy [J] for tip pose `x_dt` `(4, 4)`; zero when the frames coincide."""
    @property
    def stiffness(self) -> _FloatArray:
        """The stiffness `(6, 6)`, linear first: `[[K_t, K_cᵀ], [K_c, K_o]]`."""

@final
class GeometricSpring:
    """Paper S3's geometrically consistent spring (eqs. 14–19, with `K″_p` built on `R_r`; see
    NOTATION.md): translational `k_p` [N/m] and rotational `k_o` [N·m/rad], each a scalar, a
    `(3,)` diagonal or a `(3, 3)` matrix, symmetric positive semi-definite.
    """
    def __new__(cls, *, k_p: _ArrayLike, k_o: _ArrayLike) -> GeometricSpring:
        """Paper S3's geometrically consistent spring (eqs. 14–19, with `K″_p` built on `R_r`; see
        NOTATION.md): translational `k_p` [N/m] and rotational `k_o` [N·m/rad], each a scalar, a
        `(3,)` diagonal or a `(3, 3)` matrix, symmetric positive semi-definite.
        """
    def wrench(self, x_wr: _ArrayLike, x_wd: _ArrayLike) -> _FloatArray:
        """Elastic wrench `[f; μ]` `(6,)` on Σ_r (pose `x_wr`) pulled towards Σ_d (`x_wd`), both
        `(4, 4)` in the base frame; base coordinates, moment about Σ_r's origin.
        """
    def energy(self, x_wr: _ArrayLike, x_wd: _ArrayLike) -> float:
        """Potential energy `V_p + V_o` [J]."""

@final
class ControlOutput:
    """What a controller's `update` returns: the commanded torque, its parts and the law's own
    terms (all new numpy arrays).

    `tau` is after the safety layer; `stiffness + damping + gravity + feedforward` is what the
    law asked for before saturation and rate limiting.
    """
    @property
    def tau(self) -> _FloatArray:
        """Commanded torque `(nv,)` [N·m or N]."""
    @property
    def stiffness(self) -> _FloatArray:
        """Elastic part `(nv,)`."""
    @property
    def damping(self) -> _FloatArray:
        """Damping part `(nv,)`."""
    @property
    def gravity(self) -> _FloatArray:
        """Gravity compensation `(nv,)`."""
    @property
    def feedforward(self) -> _FloatArray:
        """Feed-forward part `(nv,)` (desired force, inertial terms, PID integral, …)."""
    @property
    def flags(self) -> Dict[str, bool]:
        """Safety flags: `saturated`, `rate_limited`, `error_clipped`, `non_finite_input`,
        `non_finite_output`, `safe_torque`, `tank_limited`, and the supervision's `reacted`,
        `reference_stale`, `stopping`, `stopped`.
        """
    @property
    def terms(self) -> Dict[str, Any]:
        """The law's own terms (pose error, spring energy, adaptive gains, …)."""

@final
class SafetyLimits:
    """Limits applied after every law: effort saturation, torque-rate limit, Cartesian error
    clipping and the NaN policy, for `model`'s joints. Its keywords are the core's description
    of the limits (a law's `limits` keyword takes this object or that dict).
    """
    @property
    def params(self) -> Dict[str, Any]:
        """Its keywords now, as a dict (what a law's `limits` keyword takes)."""
    def __new__(
        cls,
        model: Model,
        *,
        effort: Optional[_ArrayLike] = None,
        max_orientation_error: Optional[float] = None,
        max_position_error: Optional[float] = None,
        max_rate: Optional[_ArrayLike] = None,
        non_finite: str = 'safe_torque',
    ) -> SafetyLimits:
        """Limits applied after every law: effort saturation, torque-rate limit, Cartesian error
        clipping and the NaN policy, for `model`'s joints. Its keywords are the core's description
        of the limits (a law's `limits` keyword takes this object or that dict).

        Keywords (the core's description of this law; `params` gives them back):

        - ``effort``: Effort bound per joint [N·m or N] (one number or one per joint; `+∞`: none); default: the model's effort limits.
        - ``max_orientation_error``: Bound on the Cartesian orientation error [rad]; default: none.
        - ``max_position_error``: Bound on the Cartesian position error [m]; default: none.
        - ``max_rate``: Torque-rate bound per joint [N·m/s]; default: none.
        - ``non_finite``: What a NaN or infinite input does: `"safe_torque"` (the default) or `"error"`.
        """
    def apply(self, tau: _ArrayLike, *, dt: float) -> Tuple[_FloatArray, Dict[str, bool]]:
        """Rate-limit then saturate `tau` `(nv,)` (remembering it for the next call); returns the
        limited torque and the flags.
        """
    def reset(self) -> None:
        """Forget the previous torque (rate limit)."""
    @property
    def effort(self) -> _FloatArray:
        """Effort limits `(nv,)`."""
    @property
    def max_rate(self) -> _FloatArray:
        """Torque-rate limits `(nv,)` [N·m/s]."""

@final
class EnergyTank:
    """An energy tank guarding non-passive torque terms. Its keywords are the core's description
    of a tank (a law's `tank` keyword takes this object or that dict).
    """
    @property
    def params(self) -> Dict[str, Any]:
        """Its keywords, as a dict (what a law's `tank` keyword takes; `initial`, not the level now)."""
    def __new__(
        cls,
        *,
        floor: float,
        initial: float,
        max: float,
        fade: float = 0.0,
    ) -> EnergyTank:
        """An energy tank guarding non-passive torque terms. Its keywords are the core's description
        of a tank (a law's `tank` keyword takes this object or that dict).

        Keywords (the core's description of this law; `params` gives them back):

        - ``floor`` (required): The level the tank never goes below [J].
        - ``initial`` (required): Energy at the start [J].
        - ``max`` (required): The level the tank never goes above [J].
        - ``fade``: The guarded terms fade out over this much energy above the floor [J]; default 0.
        """
    @property
    def energy(self) -> float:
        """Current level [J]."""
    def regulate(self, qd: _ArrayLike, tau_np: _ArrayLike, *, dissipated: float, dt: float) -> Tuple[_FloatArray, Dict[str, float]]:
        """Scale the non-passive torque `tau_np` `(n,)` so that its power `q̇ᵀτ` never drains the
        tank below the floor, after adding `dissipated` [W]. Returns the scaled torque and a
        report (`energy`, `scale`, `power_out`, `power_in`).
        """
    def reset(self) -> None:
        """Back to the initial level."""

@final
class CartesianImpedance:
    """Paper S0's Cartesian impedance, `τ = Jᵀ W(X_DT) + g(q) − D_n q̇ (− Jᵀ D_c ΔV)`: the spatial
    spring between the desired frame and the tip, gravity compensation and joint damping. Its
    keywords (units, defaults) are the core's description of the law (`params`).
    """
    @property
    def params(self) -> Dict[str, Any]:
        """The law's parameters now (its keywords, with run-time changes): a dict the
        constructor takes back (`Law(model, **law.params)`).
        """
    def __new__(
        cls,
        model: Model,
        *,
        k_o: _ArrayLike,
        k_t: _ArrayLike,
        admittance: Optional[Dict[str, Any]] = None,
        cartesian_damping: Optional[_ArrayLike] = None,
        feedforward: bool = False,
        frame: Optional[Union[str, int]] = None,
        friction: Optional[Dict[str, Any]] = None,
        gravity_compensation: bool = True,
        joint_damping: _ArrayLike = 0.0,
        k_c: _ArrayLike = 0.0,
        keep_damping_ratio: bool = False,
        limit_avoidance: Optional[Dict[str, Any]] = None,
        limits: Optional[Union[SafetyLimits, Dict[str, Any]]] = None,
        manipulability_gain: float = 0.0,
        mode: Any = 'impedance',
        osc_mass: Optional[_ArrayLike] = None,
        posture: Optional[_ArrayLike] = None,
        posture_damping: Optional[_ArrayLike] = None,
        posture_stiffness: Optional[_ArrayLike] = None,
        selection: Optional[Dict[str, Any]] = None,
        setpoint_time_constant: float = 0.0,
        stiffness_frame: Optional[Union[str, _ArrayLike]] = None,
        stiffness_time_constant: float = 0.0,
        supervision: Optional[Dict[str, Any]] = None,
        tank: Optional[Union[EnergyTank, Dict[str, Any]]] = None,
        task_regularization: float = 0.001,
    ) -> CartesianImpedance:
        """Paper S0's Cartesian impedance, `τ = Jᵀ W(X_DT) + g(q) − D_n q̇ (− Jᵀ D_c ΔV)`: the spatial
        spring between the desired frame and the tip, gravity compensation and joint damping. Its
        keywords (units, defaults) are the core's description of the law (`params`).

        Keywords (the core's description of this law; `params` gives them back):

        - ``k_o`` (required): Rotational stiffness `K_o` [N·m/rad]: one number, a diagonal (3,) or a 3 × 3 matrix.
        - ``k_t`` (required): Translational stiffness `K_t` [N/m]: one number, a diagonal (3,) or a 3 × 3 matrix.
        - ``admittance``: An admittance from the measured wrench (through a wrist sensor's reading, its offset and tool weight removed): the reference displaced by a mass–damper–spring on SE(3), the spring above tracking it; default none.
        - ``cartesian_damping``: Cartesian damping `D_c` on the tip twist relative to the desired twist [N·s/m, N·m·s/rad], linear first: a number, a diagonal (6,) or a 6 × 6 matrix; default none.
        - ``feedforward``: Feed the reference's acceleration forward through the task inertia, `Jᵀ Λ_ε (a_D − J̇ q̇) + c(q, q̇)`, for a streamed reference; default off.
        - ``frame``: The controlled frame (index or name); default: the model's end effector.
        - ``friction``: Joint friction compensation (an object; `{}`: the URDF's friction); default none.
        - ``gravity_compensation``: Add `g(q)` (off when the robot's firmware compensates gravity); default on.
        - ``joint_damping``: Joint damping `D_n` [N·m·s/rad]: one number for every joint or one per joint; default 0.
        - ``k_c``: Coupling stiffness `K_c` [N/rad] (symmetric 3 × 3, diagonal or number); default 0.
        - ``keep_damping_ratio``: Keep each axis' damping ratio when the stiffness changes at run time (the Cartesian damping scaled by `√(K/K⁰)` per axis); default off (the damping stays).
        - ``limit_avoidance``: Joint-limit avoidance (an object; `{}`: the defaults); default none.
        - ``limits``: Safety limits; default: the model's effort limits.
        - ``manipulability_gain``: Gain `k_m` of the null-space manipulability task `k_m ∇_q √det(J Jᵀ)`, added to the posture torque before its projection [N·m per unit of manipulability] (needs `posture`, whose stiffness may be 0); default 0 (none).
        - ``mode``: `"impedance"` (paper S0, the default) or `"osc"`: operational-space control, the spring and dampers acting through the task inertia on the apparent mass `osc_mass`, every axis decoupled (it always feeds the reference's acceleration forward).
        - ``osc_mass``: The apparent mass `M_d` of the `"osc"` mode [kg, kg·m²], linear first: a number or six (needed by, and only with, `"osc"`).
        - ``posture``: Null-space posture target `q_n` [rad], one per joint; default: no posture.
        - ``posture_damping``: Null-space posture damping [N·m·s/rad] per joint (needs `posture`); default 0.
        - ``posture_stiffness``: Null-space posture stiffness [N·m/rad] per joint (needs `posture`); default 0.
        - ``selection``: Selected axes: each of six axes compliant, force-controlled (closed-loop force tracking of a setpoint in N) or free — hybrid force/motion; default none (every axis compliant).
        - ``setpoint_time_constant``: Time constant of the first-order set-point filter [s]; 0 (the default): no filter.
        - ``stiffness_frame``: The axes the stiffness is given in (`"tip"`, `"base"` or a user frame); default tip.
        - ``stiffness_time_constant``: Time constant [s] of the first-order approach to a stiffness set at run time (no torque step); 0 (the default): at the next step.
        - ``supervision``: Supervision: contact observer, reactions, watchdog, stop (an object); default none.
        - ``tank``: An energy tank that pays for stiffness increases; default none.
        - ``task_regularization``: `ε` added to `J M⁻¹ Jᵀ` before its inverse `Λ_ε` [1/kg, 1/(kg·m²)], ≥ 0: caps the task inertia near singularities (with `feedforward` or `"osc"`); default 10⁻³.
        """
    def set_params(
        self,
        *,
        k_o: Optional[_ArrayLike] = ...,
        k_t: Optional[_ArrayLike] = ...,
        admittance: Optional[Dict[str, Any]] = ...,
        cartesian_damping: Optional[_ArrayLike] = ...,
        friction: Optional[Dict[str, Any]] = ...,
        joint_damping: Optional[_ArrayLike] = ...,
        k_c: Optional[_ArrayLike] = ...,
        limit_avoidance: Optional[Dict[str, Any]] = ...,
        limits: Optional[Union[SafetyLimits, Dict[str, Any]]] = ...,
        posture: Optional[_ArrayLike] = ...,
        selection: Optional[Dict[str, Any]] = ...,
        stiffness_frame: Optional[Union[str, _ArrayLike]] = ...,
        supervision: Optional[Dict[str, Any]] = ...,
    ) -> None:
        """Change the running law by keyword (`law.set_params(k_t=800.0)`), keeping its
        state: each keyword replaces its value in `params` (`None`: the default), and
        each changed run-time field goes through the law's own run-time change (a
        stiffness paid by the tank, a posture moved, the limits replaced). A keyword
        only construction sets raises `ParameterError` naming it; nothing changes on
        an error. Not for a tight loop (it builds a law); a law's typed setters
        (`set_stiffness`, …) are.

        Run-time keywords: ``k_o``, ``k_t``, ``admittance``, ``cartesian_damping``, ``friction``, ``joint_damping``, ``k_c``, ``limit_avoidance``, ``limits``, ``posture``, ``selection``, ``stiffness_frame``, ``supervision``.
        """
    def update(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        target: _ArrayLike,
        *,
        dt: float,
        target_velocity: Optional[_ArrayLike] = None,
        target_acceleration: Optional[_ArrayLike] = None,
        wrench: Optional[_ArrayLike] = None,
    ) -> ControlOutput:
        """One step: joint state `q`, `qd` `(nv,)`, desired pose `target` `(4, 4)` (`X_WD`),
        optional `target_velocity` `(6,)` `[v; ω]` (used by the Cartesian damping and the
        feed-forward), optional `target_acceleration` `(6,)` `[a; α]` (used only with
        `feedforward=True` or `mode="osc"`) and the measured `wrench` `(6,)` `[f; m]` the tip
        exerts on the environment (world axes, moment about the tip; read by the force axes of a
        `selection`). Terms: `pose_error` (6,), `spring_energy`, `tip_pose` (4, 4), `wrench_tip`
        (6,), `wrench_world` (6,); with a `selection` `force_integral` (6,) (its frame's axes);
        with an `admittance` `compliant_pose` (4, 4) (the displaced reference the spring tracks)
        and `contact_wrench` (6,) (what the tool exerts, world axes, the sensor's reading
        compensated). With an admittance's `sensor` the `wrench` is that sensor's reading (its
        axes, moment about its origin).
        """
    def set_stiffness(self, *, k_t: _ArrayLike, k_o: _ArrayLike, k_c: Optional[_ArrayLike] = None) -> None:
        """Change the stiffness (applied at the next step; paid from the tank if there is one)."""
    def set_stiffness_frame(self, frame: Union[str, _ArrayLike], *, duration: float = 0.0) -> None:
        """Express the stiffness in `frame`'s axes: `"tip"` (S0's, the default), `"base"`, or a
        user frame's orientation in the base (`(3, 3)` rotation or `(4, 4)` pose), blended from
        the current axes over `duration` [s] (paid by the tank if any; 0: at the next step).
        """
    def set_posture(self, q: _ArrayLike) -> None:
        """Move the null-space posture target to `q` `(nv,)` [rad] (the law needs a `posture`)."""
    def set_force_setpoint(self, force: _ArrayLike) -> None:
        """Move the force setpoints `force` `(6,)` [N, N·m] of the `selection`'s force axes (in
        its frame's axes; the integral is kept).
        """
    def set_payload(self, payload: Optional[Payload]) -> None:
        """Attach a `Payload` to the law's model (`None`: remove it)."""
    def check_joint_damping(self, q: _ArrayLike, *, dt: float) -> float:
        """The largest stable joint damping margin check at `q` for step `dt`: raises
        `UnstableGainsError` if the explicit joint damping would diverge, else returns the
        largest damping [N·m·s/rad] that stays stable there.
        """
    def reset(self) -> None:
        """Forget the law's memory: filters, tank level, integrals, the adaptation,
        pending changes, the safety layer's rate-limit history, the supervision's
        observer, reactions, watchdog clock and stop.
        """
    def feed_reference(self) -> None:
        """A new reference has arrived: the watchdog of the law's `supervision` starts
        its clock again (nothing without a supervision). Call it whenever the policy
        delivers a reference; a reference older than the watchdog's `timeout` [s] is
        held or stopped on (flags `reference_stale`, `stopping`).
        """
    def stop(self) -> None:
        """Begin the damping-only stop of the law's `supervision` now: the torque ramps
        over its `ramp_time` [s] into `g(q) − D q̇` (flags `stopping`, then `stopped`
        at rest); `reset` ends it. Raises `ParameterError` without a supervision.
        """

@final
class HoganImpedance:
    """Paper S1's Hogan impedance over inverse dynamics, closing `M_d ë + B_d ė + K_d e = f_d −
    f_e` per axis. Its keywords (units, defaults) are the core's description of the law
    (`params`).
    """
    @property
    def params(self) -> Dict[str, Any]:
        """The law's parameters now (its keywords, with run-time changes): a dict the
        constructor takes back (`Law(model, **law.params)`).
        """
    def __new__(
        cls,
        model: Model,
        *,
        mass: _ArrayLike,
        stiffness: _ArrayLike,
        damping: Optional[_ArrayLike] = None,
        damping_ratio: Optional[float] = None,
        dt: Optional[float] = None,
        frame: Optional[Union[str, int]] = None,
        friction: Optional[Dict[str, Any]] = None,
        inverse_max_damping: float = 0.05,
        inverse_threshold: float = 0.02,
        keep_damping_ratio: bool = False,
        limit_avoidance: Optional[Dict[str, Any]] = None,
        limits: Optional[Union[SafetyLimits, Dict[str, Any]]] = None,
        nullspace_damping: float = 1.0,
        stiffness_time_constant: float = 0.0,
        supervision: Optional[Dict[str, Any]] = None,
        tank: Optional[Union[EnergyTank, Dict[str, Any]]] = None,
    ) -> HoganImpedance:
        """Paper S1's Hogan impedance over inverse dynamics, closing `M_d ë + B_d ė + K_d e = f_d −
        f_e` per axis. Its keywords (units, defaults) are the core's description of the law
        (`params`).

        Keywords (the core's description of this law; `params` gives them back):

        - ``mass`` (required): Desired inertia `M_d` [kg, kg·m²] (> 0): one number or (6,), linear first.
        - ``stiffness`` (required): Desired stiffness `K_d` [N/m, N·m/rad]: one number or (6,), linear first.
        - ``damping``: Desired damping `B_d` [N·s/m, N·m·s/rad]: one number or (6,); give it or `damping_ratio`, not both.
        - ``damping_ratio``: Damping ratio `ζ` on every axis, `B_d = 2 ζ √(M_d K_d)`; default 1 when `damping` is not given.
        - ``dt``: Refuse gains whose sampled impedance is unstable at this time step [s]; default: no check.
        - ``frame``: The controlled frame (index or name); default: the model's end effector.
        - ``friction``: Joint friction compensation (an object; `{}`: the URDF's friction); default none.
        - ``inverse_max_damping``: Damped pseudo-inverse: the largest damping `λ` [m or rad]; default 0.05.
        - ``inverse_threshold``: Damped pseudo-inverse: the smallest singular value of J below which damping starts [m or rad]; default 0.02.
        - ``keep_damping_ratio``: Keep each axis' damping ratio when the stiffness changes at run time (`B = 2ζ√(M K)`); default off (the damping stays).
        - ``limit_avoidance``: Joint-limit avoidance (an object; `{}`: the defaults); default none.
        - ``limits``: Safety limits; default: the model's effort limits.
        - ``nullspace_damping``: Joint damping of a redundant arm's null space [N·m·s/rad]; default 1.
        - ``stiffness_time_constant``: Time constant [s] of the first-order approach to a stiffness set at run time (no torque step); 0 (the default): at the next step.
        - ``supervision``: Supervision: contact observer, reactions, watchdog, stop (an object); default none.
        - ``tank``: An energy tank that pays for the desired-force feed-forward and stiffness increases; default none.
        """
    def set_params(
        self,
        *,
        stiffness: Optional[_ArrayLike] = ...,
        friction: Optional[Dict[str, Any]] = ...,
        limit_avoidance: Optional[Dict[str, Any]] = ...,
        limits: Optional[Union[SafetyLimits, Dict[str, Any]]] = ...,
        supervision: Optional[Dict[str, Any]] = ...,
    ) -> None:
        """Change the running law by keyword (`law.set_params(k_t=800.0)`), keeping its
        state: each keyword replaces its value in `params` (`None`: the default), and
        each changed run-time field goes through the law's own run-time change (a
        stiffness paid by the tank, a posture moved, the limits replaced). A keyword
        only construction sets raises `ParameterError` naming it; nothing changes on
        an error. Not for a tight loop (it builds a law); a law's typed setters
        (`set_stiffness`, …) are.

        Run-time keywords: ``stiffness``, ``friction``, ``limit_avoidance``, ``limits``, ``supervision``.
        """
    def update(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        target: _ArrayLike,
        *,
        dt: float,
        target_velocity: Optional[_ArrayLike] = None,
        target_acceleration: Optional[_ArrayLike] = None,
        desired_wrench: Optional[_ArrayLike] = None,
        wrench: Optional[_ArrayLike] = None,
    ) -> ControlOutput:
        """One step: `q`, `qd` `(nv,)`, desired pose `target` `(4, 4)`, optional
        `target_velocity` and `target_acceleration` `(6,)` (world axes), the desired wrench
        `desired_wrench` and the measured `wrench` `(6,)` the tip exerts on the environment.
        Terms: `task_acceleration`, `pose_error`, `velocity_error` (6,), `inverse_damping`,
        `min_singular_value`, `tip_pose` (4, 4).
        """
    def set_stiffness(self, stiffness: _ArrayLike) -> None:
        """Request a new stiffness `K_d` `(6,)` (≥ 0, linear first), from the next step on;
        with a tank, an increase is paid from it.
        """
    def set_payload(self, payload: Optional[Payload]) -> None:
        """Attach a `Payload` to the law's model (`None`: remove it)."""
    def reset(self) -> None:
        """Forget the law's memory: filters, tank level, integrals, the adaptation,
        pending changes, the safety layer's rate-limit history, the supervision's
        observer, reactions, watchdog clock and stop.
        """
    def feed_reference(self) -> None:
        """A new reference has arrived: the watchdog of the law's `supervision` starts
        its clock again (nothing without a supervision). Call it whenever the policy
        delivers a reference; a reference older than the watchdog's `timeout` [s] is
        held or stopped on (flags `reference_stale`, `stopping`).
        """
    def stop(self) -> None:
        """Begin the damping-only stop of the law's `supervision` now: the torque ramps
        over its `ramp_time` [s] into `g(q) − D q̇` (flags `stopping`, then `stopped`
        at rest); `reset` ends it. Raises `ParameterError` without a supervision.
        """

@final
class JointPid:
    """Joint PID with gravity compensation and anti-windup (paper S2's inner loop),
    `τ = K_P e + K_I ∫e + K_D ė + g(q)`. Its keywords (units, defaults) are the core's
    description of the law (`params`).
    """
    @property
    def params(self) -> Dict[str, Any]:
        """The law's parameters now (its keywords, with run-time changes): a dict the
        constructor takes back (`Law(model, **law.params)`).
        """
    def __new__(
        cls,
        model: Model,
        *,
        kd: _ArrayLike,
        ki: _ArrayLike,
        kp: _ArrayLike,
        derivative_on_measurement: bool = False,
        friction: Optional[Dict[str, Any]] = None,
        gravity_compensation: bool = True,
        integral_limit: Optional[_ArrayLike] = None,
        limit_avoidance: Optional[Dict[str, Any]] = None,
        limits: Optional[Union[SafetyLimits, Dict[str, Any]]] = None,
        supervision: Optional[Dict[str, Any]] = None,
    ) -> JointPid:
        """Joint PID with gravity compensation and anti-windup (paper S2's inner loop),
        `τ = K_P e + K_I ∫e + K_D ė + g(q)`. Its keywords (units, defaults) are the core's
        description of the law (`params`).

        Keywords (the core's description of this law; `params` gives them back):

        - ``kd`` (required): Derivative gain `K_D` [N·m·s/rad]: one number for every joint or one per joint.
        - ``ki`` (required): Integral gain `K_I` [N·m/(rad·s)]: one number for every joint or one per joint.
        - ``kp`` (required): Proportional gain `K_P` [N·m/rad]: one number for every joint or one per joint.
        - ``derivative_on_measurement``: Derivative on the measurement (`−K_D q̇`) instead of on the error; default off.
        - ``friction``: Joint friction compensation (an object; `{}`: the URDF's friction); default none.
        - ``gravity_compensation``: Add `g(q)`; default on.
        - ``integral_limit``: Anti-windup bound on `|K_I ∫e|` [N·m] per joint; default none.
        - ``limit_avoidance``: Joint-limit avoidance (an object; `{}`: the defaults); default none.
        - ``limits``: Safety limits; default: the model's effort limits.
        - ``supervision``: Supervision: contact observer, reactions, watchdog, stop (an object); default none.
        """
    @staticmethod
    def pole_placement(
        model: Model,
        *,
        q: _ArrayLike,
        poles: Tuple[float, float, float],
        **params: Any,
    ) -> JointPid:
        """Gains by pole placement: each joint as the inertia `M_ii(q)` (armature included) gets
        the closed-loop poles `poles` (three negative reals [1/s]); the other keywords are the
        constructor's (not `kp`, `ki`, `kd`).
        """
    def set_params(
        self,
        *,
        kd: Optional[_ArrayLike] = ...,
        ki: Optional[_ArrayLike] = ...,
        kp: Optional[_ArrayLike] = ...,
        derivative_on_measurement: Optional[bool] = ...,
        friction: Optional[Dict[str, Any]] = ...,
        gravity_compensation: Optional[bool] = ...,
        integral_limit: Optional[_ArrayLike] = ...,
        limit_avoidance: Optional[Dict[str, Any]] = ...,
        limits: Optional[Union[SafetyLimits, Dict[str, Any]]] = ...,
        supervision: Optional[Dict[str, Any]] = ...,
    ) -> None:
        """Change the running law by keyword (`law.set_params(k_t=800.0)`), keeping its
        state: each keyword replaces its value in `params` (`None`: the default), and
        each changed run-time field goes through the law's own run-time change (a
        stiffness paid by the tank, a posture moved, the limits replaced). A keyword
        only construction sets raises `ParameterError` naming it; nothing changes on
        an error. Not for a tight loop (it builds a law); a law's typed setters
        (`set_stiffness`, …) are.

        Run-time keywords: ``kd``, ``ki``, ``kp``, ``derivative_on_measurement``, ``friction``, ``gravity_compensation``, ``integral_limit``, ``limit_avoidance``, ``limits``, ``supervision``.
        """
    def update(self, q: _ArrayLike, qd: _ArrayLike, q_d: _ArrayLike, *, dt: float, qd_d: Optional[_ArrayLike] = None) -> ControlOutput:
        """One step towards `q_d` (and `qd_d`, default zero) `(nv,)`. Parts: `stiffness` = P,
        `damping` = D, `feedforward` = I, `gravity` = g(q). Terms: `error`, `integral` `(nv,)`.
        """
    @property
    def gains(self) -> Tuple[_FloatArray, _FloatArray, _FloatArray]:
        """`(kp, ki, kd)` arrays `(nv,)`."""
    def set_payload(self, payload: Optional[Payload]) -> None:
        """Attach a `Payload` to the law's model (`None`: remove it)."""
    def reset(self) -> None:
        """Forget the law's memory: filters, tank level, integrals, the adaptation,
        pending changes, the safety layer's rate-limit history, the supervision's
        observer, reactions, watchdog clock and stop.
        """
    def feed_reference(self) -> None:
        """A new reference has arrived: the watchdog of the law's `supervision` starts
        its clock again (nothing without a supervision). Call it whenever the policy
        delivers a reference; a reference older than the watchdog's `timeout` [s] is
        held or stopped on (flags `reference_stale`, `stopping`).
        """
    def stop(self) -> None:
        """Begin the damping-only stop of the law's `supervision` now: the torque ramps
        over its `ramp_time` [s] into `g(q) − D q̇` (flags `stopping`, then `stopped`
        at rest); `reset` ends it. Raises `ParameterError` without a supervision.
        """

@final
class AdmittanceFilter:
    """Paper S2's C-IC admittance filter `m ẍ + b ẋ + k x = f` per axis (exact zero-order-hold
    discretisation): `m` [kg], `b` [N·s/m], `k` [N/m] as `(n,)` arrays (n ≤ 6) or scalars with
    `axes`. `f` is the force acting *on the robot*; `x` the compliant displacement to add to
    the reference position.
    """
    def __new__(cls, *, m: _ArrayLike, b: _ArrayLike, k: _ArrayLike, axes: Optional[int] = None) -> AdmittanceFilter:
        """Paper S2's C-IC admittance filter `m ẍ + b ẋ + k x = f` per axis (exact zero-order-hold
        discretisation): `m` [kg], `b` [N·s/m], `k` [N/m] as `(n,)` arrays (n ≤ 6) or scalars with
        `axes`. `f` is the force acting *on the robot*; `x` the compliant displacement to add to
        the reference position.
        """
    @staticmethod
    def from_natural_frequency(*, omega_n: float, zeta: float, m: float = 1.0, axes: int = 3) -> AdmittanceFilter:
        """S2's parametrisation: `k = ω_n² m`, `b = 2 m ω_n ζ` on `axes` axes."""
    def update(self, f: _ArrayLike, *, dt: float) -> _FloatArray:
        """Advance by `dt` under the force `f` `(n,)`; returns the displacement `x` `(n,)`."""
    @property
    def position(self) -> _FloatArray:
        """Displacement `(n,)`."""
    @property
    def velocity(self) -> _FloatArray:
        """Velocity `(n,)`."""
    @property
    def axes(self) -> int:
        """Number of axes."""
    def set_state(self, x: _ArrayLike, v: _ArrayLike) -> None:
        """Set the state `x`, `v` `(n,)`."""
    def reset(self) -> None:
        """Back to rest at zero."""

@final
class NullspacePosture:
    """A joint posture spring–damper `τ₀ = K_n (q_n − q) − D_n q̇` projected into the null space
    of a task frame with the dynamically consistent projector `I − Jᵀ Λ J M⁻¹`, towards
    `posture` `(nv,)` [rad] (its reference). Its other keywords (units, defaults) are the
    core's description of the law (`params`).
    """
    @property
    def params(self) -> Dict[str, Any]:
        """The law's parameters now (its keywords but `posture`, its reference)."""
    def __new__(
        cls,
        model: Model,
        *,
        posture: _ArrayLike,
        damping: _ArrayLike,
        stiffness: _ArrayLike,
        frame: Optional[Union[str, int]] = None,
        friction: Optional[Dict[str, Any]] = None,
        limit_avoidance: Optional[Dict[str, Any]] = None,
        limits: Optional[Union[SafetyLimits, Dict[str, Any]]] = None,
        manipulability_gain: float = 0.0,
        regularization: float = 1e-08,
        supervision: Optional[Dict[str, Any]] = None,
    ) -> NullspacePosture:
        """A joint posture spring–damper `τ₀ = K_n (q_n − q) − D_n q̇` projected into the null space
        of a task frame with the dynamically consistent projector `I − Jᵀ Λ J M⁻¹`, towards
        `posture` `(nv,)` [rad] (its reference). Its other keywords (units, defaults) are the
        core's description of the law (`params`).

        Keywords (the core's description of this law; `params` gives them back):

        - ``damping`` (required): Posture damping `D_n` [N·m·s/rad]: one number for every joint or one per joint.
        - ``stiffness`` (required): Posture stiffness `K_n` [N·m/rad]: one number for every joint or one per joint.
        - ``frame``: The task frame whose null space the torque stays in (index or name); default: the model's end effector.
        - ``friction``: Joint friction compensation (an object; `{}`: the URDF's friction); default none.
        - ``limit_avoidance``: Joint-limit avoidance (an object; `{}`: the defaults); default none.
        - ``limits``: Safety limits; default: the model's effort limits.
        - ``manipulability_gain``: Gain `k_m` of the manipulability task `k_m ∇_q √det(J Jᵀ)`, added to the posture torque before the projection [N·m per unit of manipulability]; default 0 (none).
        - ``regularization``: Regularisation `λ²` added to `J M⁻¹ Jᵀ` near singularities [m²/kg]; default 1e-8.
        - ``supervision``: Supervision: contact observer, reactions, watchdog, stop (an object); default none.
        """
    def set_params(
        self,
        *,
        friction: Optional[Dict[str, Any]] = ...,
        limit_avoidance: Optional[Dict[str, Any]] = ...,
        limits: Optional[Union[SafetyLimits, Dict[str, Any]]] = ...,
        regularization: Optional[float] = ...,
        supervision: Optional[Dict[str, Any]] = ...,
    ) -> None:
        """Change the running law by keyword, keeping its state, as every law's `set_params`
        does: a keyword only construction sets raises `ParameterError` naming it.

        Run-time keywords: ``friction``, ``limit_avoidance``, ``limits``, ``regularization``, ``supervision``.
        """
    def update(self, q: _ArrayLike, qd: _ArrayLike, *, dt: float) -> ControlOutput:
        """One step at `q`, `qd` `(nv,)`: the projected posture torque (`tau`, after the safety
        layer; parts `stiffness` and `damping` are the projected spring and damper). Terms:
        `raw` `(nv,)`, the posture torque before projection.
        """
    def project(self, q: _ArrayLike, tau0: _ArrayLike) -> _FloatArray:
        """Project any joint torque `tau0` `(nv,)` into the null space at `q`."""
    def reset(self) -> None:
        """Forget the safety layer's memory."""

@final
class CooperativeImpedance:
    """Paper S3's controller for two arms holding one object: external (object) impedance
    eq. (22), internal impedance eq. (24) per arm, second-order CLIK and joint PID with gravity
    compensation, for `models` (a pair, each in its own base frame). Its keywords (units,
    defaults) are the core's description of the law (`params`).
    """
    @property
    def params(self) -> Dict[str, Any]:
        """The law's parameters now (its keywords but `models`): a dict that
        `CooperativeImpedance(models, **law.params)` takes back.
        """
    def __new__(
        cls,
        models: Tuple[Model, Model],
        *,
        bases: Sequence[Union[_ArrayLike, Dict[str, Any]]],
        external_damping: _ArrayLike,
        external_stiffness: _ArrayLike,
        grasps: Sequence[Union[_ArrayLike, Dict[str, Any]]],
        internal_damping: _ArrayLike,
        internal_mass: _ArrayLike,
        internal_stiffness: _ArrayLike,
        kd: _ArrayLike,
        ki: _ArrayLike,
        kp: _ArrayLike,
        object_inertia: _ArrayLike,
        object_mass: float,
        alpha: _ArrayLike = ...,
        clik: _ArrayLike = ...,
        external: bool = True,
        friction: Optional[_ArrayLike] = None,
        gravity: _ArrayLike = ...,
        integral_limit: Optional[_ArrayLike] = None,
        internal: bool = True,
        limit_avoidance: Optional[_ArrayLike] = None,
        limits: Optional[Sequence[Union[SafetyLimits, Dict[str, Any]]]] = None,
        supervision: Optional[_ArrayLike] = None,
    ) -> CooperativeImpedance:
        """Paper S3's controller for two arms holding one object: external (object) impedance
        eq. (22), internal impedance eq. (24) per arm, second-order CLIK and joint PID with gravity
        compensation, for `models` (a pair, each in its own base frame). Its keywords (units,
        defaults) are the core's description of the law (`params`).

        Keywords (the core's description of this law; `params` gives them back):

        - ``bases`` (required): Each arm's base in the world, `X_WB` (two poses: 4 × 4 transforms, or position and quaternion).
        - ``external_damping`` (required): External impedance damping `D_e` [N·s/m, N·m·s/rad]: one number or (6,).
        - ``external_stiffness`` (required): External impedance stiffness `K_e` [N/m, N·m/rad]: one number or (6,).
        - ``grasps`` (required): Each arm's grasp, its end effector in the object frame `X_OE` (two poses).
        - ``internal_damping`` (required): Internal impedance damping `D_I` [N·s/m, N·m·s/rad]: one number or (6,).
        - ``internal_mass`` (required): Internal impedance inertia `M_I` [kg, kg·m²]: one number or (6,).
        - ``internal_stiffness`` (required): Internal impedance stiffness `K_I` [N/m, N·m/rad]: one number or (6,).
        - ``kd`` (required): Joint PID `K_D` [N·m·s/rad] of both arms: one number or one per joint.
        - ``ki`` (required): Joint PID `K_I` [N·m/(rad·s)] of both arms: one number or one per joint.
        - ``kp`` (required): Joint PID `K_P` [N·m/rad] of both arms: one number or one per joint.
        - ``object_inertia`` (required): Object inertia in its own frame [kg·m²]: one number, (3,) or 3 × 3.
        - ``object_mass`` (required): Object mass [kg].
        - ``alpha``: Inertia scaling `α_p, α_o` (≥ 1) of the external impedance; default S3's 1.5, 1.5.
        - ``clik``: CLIK gains `k_Pp, k_Po, k_Vp, k_Vo`; default S3's 150, 50, 192, 13.8.
        - ``external``: External (object) impedance on; default on.
        - ``friction``: Joint friction compensation of arm 1 and arm 2 (each an object or `null`); default none.
        - ``gravity``: Gravity in world axes [m/s²]; default (0, 0, −9.81).
        - ``integral_limit``: Anti-windup bound of both PIDs [N·m] per joint; default none.
        - ``internal``: Internal impedance on; default on.
        - ``limit_avoidance``: Joint-limit avoidance of arm 1 and arm 2 (each an object or `null`); default none.
        - ``limits``: Safety limits of arm 1 and arm 2; default: each model's effort limits.
        - ``supervision``: Supervision of arm 1 and arm 2 (each an object or `null`: observer, reactions, watchdog, stop); the cell stops as one when either arm's stop starts; default none.
        """
    def set_params(
        self,
        *,
        external: Optional[bool] = ...,
        friction: Optional[_ArrayLike] = ...,
        internal: Optional[bool] = ...,
        limit_avoidance: Optional[_ArrayLike] = ...,
        limits: Optional[Sequence[Union[SafetyLimits, Dict[str, Any]]]] = ...,
        supervision: Optional[_ArrayLike] = ...,
    ) -> None:
        """Change the running law by keyword, keeping its state, as every law's `set_params`
        does: a keyword only construction sets raises `ParameterError` naming it.

        Run-time keywords: ``external``, ``friction``, ``internal``, ``limit_avoidance``, ``limits``, ``supervision``.
        """
    def update(
        self,
        q: Tuple[_ArrayLike, _ArrayLike],
        qd: Tuple[_ArrayLike, _ArrayLike],
        wrenches: Tuple[_ArrayLike, _ArrayLike],
        object_pose: _ArrayLike,
        *,
        dt: float,
        object_twist: Optional[_ArrayLike] = None,
        object_acceleration: Optional[_ArrayLike] = None,
    ) -> Tuple[ControlOutput, ControlOutput]:
        """One step. `q`, `qd`, `wrenches`: pairs (one per arm) of `(nv,)`, `(nv,)` and `(6,)` —
        the wrench each end effector exerts on the object, world axes, moment about the end
        effector. `object_pose` `(4, 4)` (and optional `object_twist`, `object_acceleration`
        `(6,)`) is the desired object trajectory. Returns one output per arm; both carry the
        shared terms `h_external`, `h_internal` (6,), `object_reference`, `object_pose` (4, 4),
        and their own `arm_reference` (4, 4).
        """
    def set_impedances(self, *, external: bool, internal: bool) -> None:
        """Switch the external and internal impedances on or off."""
    def reset(self) -> None:
        """Restart at the next update."""
    def feed_reference(self) -> None:
        """A new reference has arrived: the watchdogs of both arms' `supervision` start their
        clocks again (nothing without a supervision).
        """
    def stop(self) -> None:
        """Begin both arms' supervised damping-only stops now (the cell stops as one: a reaction
        of either arm stops both). Raises `ParameterError` when neither arm has a supervision.
        """

@final
class AdaptiveForceTracking:
    """Paper S4's adaptive interaction controller (eqs. 4–6) over a Cartesian impedance: the
    set-point of the force-tracking axes moves so that the measured force follows the
    reference; the other axes hold the first pose seen. Its keywords (units, defaults; SI,
    so S4's α = 0.1 is 1e-4 if read in millimetres, see EXPERIMENTS.md) are the core's
    description of the law (`params`).
    """
    @property
    def params(self) -> Dict[str, Any]:
        """The law's parameters now (its keywords, with run-time changes): a dict the
        constructor takes back (`Law(model, **law.params)`).
        """
    def __new__(
        cls,
        model: Model,
        *,
        alpha: float,
        h0: float,
        mass: _ArrayLike,
        omega_f: float,
        stiffness: _ArrayLike,
        damping_ratio: float = 0.5,
        force_axes: Sequence[bool] = ...,
        frame: Optional[Union[str, int]] = None,
        friction: Optional[Dict[str, Any]] = None,
        joint_damping: float = 0.0,
        limit_avoidance: Optional[Dict[str, Any]] = None,
        limits: Optional[Union[SafetyLimits, Dict[str, Any]]] = None,
        min_force: float = 0.5,
        rotational_damping: _ArrayLike = 10.0,
        rotational_stiffness: _ArrayLike = 100.0,
        supervision: Optional[Dict[str, Any]] = None,
    ) -> AdaptiveForceTracking:
        """Paper S4's adaptive interaction controller (eqs. 4–6) over a Cartesian impedance: the
        set-point of the force-tracking axes moves so that the measured force follows the
        reference; the other axes hold the first pose seen. Its keywords (units, defaults; SI,
        so S4's α = 0.1 is 1e-4 if read in millimetres, see EXPERIMENTS.md) are the core's
        description of the law (`params`).

        Keywords (the core's description of this law; `params` gives them back):

        - ``alpha`` (required): Deformation gain `α` [m/(N²·s)] (S4's 0.1 is in the paper's units, see EXPERIMENTS.md).
        - ``h0`` (required): Target additional damping `h₀` (S4: 0.25).
        - ``mass`` (required): Apparent mass `M_r` [kg] (> 0): one number or (3,).
        - ``omega_f`` (required): Reference-filter bandwidth `ω_f` [rad/s] (S4: 3.14, 6.28, 12.56).
        - ``stiffness`` (required): Translational impedance stiffness `K_r` [N/m] (> 0): one number or (3,).
        - ``damping_ratio``: Impedance damping ratio `h_r`, `D_r = 2 h_r √(K_r M_r)`; default 0.5 (S4's).
        - ``force_axes``: Which translational axes (world x, y, z) track force; the others hold the pose; default x only.
        - ``frame``: The controlled frame (index or name); default: the model's end effector.
        - ``friction``: Joint friction compensation (an object; `{}`: the URDF's friction); default none.
        - ``joint_damping``: Joint damping of the inner impedance [N·m·s/rad]; default 0.
        - ``limit_avoidance``: Joint-limit avoidance (an object; `{}`: the defaults); default none.
        - ``limits``: Safety limits; default: the model's effort limits.
        - ``min_force``: `|f^d|` below which eqs. 4–5 are guarded [N]; default 0.5.
        - ``rotational_damping``: Damping of the held orientation [N·m·s/rad]: one number or (3,); default 10.
        - ``rotational_stiffness``: Stiffness of the held orientation [N·m/rad]: one number or (3,); default 100.
        - ``supervision``: Supervision: contact observer, reactions, watchdog, stop (an object); default none.
        """
    def set_params(
        self,
        *,
        friction: Optional[Dict[str, Any]] = ...,
        limit_avoidance: Optional[Dict[str, Any]] = ...,
        limits: Optional[Union[SafetyLimits, Dict[str, Any]]] = ...,
        supervision: Optional[Dict[str, Any]] = ...,
    ) -> None:
        """Change the running law by keyword (`law.set_params(k_t=800.0)`), keeping its
        state: each keyword replaces its value in `params` (`None`: the default), and
        each changed run-time field goes through the law's own run-time change (a
        stiffness paid by the tank, a posture moved, the limits replaced). A keyword
        only construction sets raises `ParameterError` naming it; nothing changes on
        an error. Not for a tight loop (it builds a law); a law's typed setters
        (`set_stiffness`, …) are.

        Run-time keywords: ``friction``, ``limit_avoidance``, ``limits``, ``supervision``.
        """
    def update(self, q: _ArrayLike, qd: _ArrayLike, f_d: _ArrayLike, *, dt: float, wrench: Optional[_ArrayLike] = None) -> ControlOutput:
        """One step: `q`, `qd` `(nv,)`, reference force `f_d` `(3,)` [N] the tip should exert on
        the environment (model root axes), measured `wrench` `(6,)`. Terms (`(3,)` each):
        `f_desired`, `f_filtered`, `f_measured`, `e_f`, `g_pf`, `g_h`, `g_d`, `setpoint`.
        """
    def update_held(self, q: _ArrayLike, qd: _ArrayLike, *, dt: float) -> ControlOutput:
        """One step of the inner impedance towards the last `update`'s set-point, without adapting
        (`G_pf`, the force filter and the set-point stay): for an inner loop that runs faster
        than the outer law. `q`, `qd` `(nv,)`; the terms are those of the last `update`.
        """
    def set_hold_pose(self, hold: _ArrayLike) -> None:
        """Hold the pose `hold` `(4, 4)` on the axes that do not track force."""
    def set_payload(self, payload: Optional[Payload]) -> None:
        """Attach a `Payload` to the law's model (`None`: remove it)."""
    def reset(self) -> None:
        """Forget the law's memory: filters, tank level, integrals, the adaptation,
        pending changes, the safety layer's rate-limit history, the supervision's
        observer, reactions, watchdog clock and stop.
        """
    def feed_reference(self) -> None:
        """A new reference has arrived: the watchdog of the law's `supervision` starts
        its clock again (nothing without a supervision). Call it whenever the policy
        delivers a reference; a reference older than the watchdog's `timeout` [s] is
        held or stopped on (flags `reference_stale`, `stopping`).
        """
    def stop(self) -> None:
        """Begin the damping-only stop of the law's `supervision` now: the torque ramps
        over its `ramp_time` [s] into `g(q) − D q̇` (flags `stopping`, then `stopped`
        at rest); `reset` ends it. Raises `ParameterError` without a supervision.
        """

@final
class Sim:
    """A simulated robot for custom loops, built from our URDF (or `urdf` text), torque-driven,
    with penalty surfaces to touch. `dt` [s] is the control period. The actuators deliver at
    most the URDF effort limits (`actuator_saturation=False`: any finite torque). `physics`
    chooses the engine that integrates the arm: `"core"` (the default: the core's own dynamics,
    several times faster, and all a `Sim`'s penalty surfaces and pushes need) or `"rapier"`
    (Rapier's multibody; the same results within the scenarios' tolerances, EXPERIMENTS.md
    "Backends").
    """
    def __new__(
        cls,
        robot: Optional[str] = None,
        *,
        urdf: Optional[str] = None,
        q0: Optional[_ArrayLike] = None,
        base: Optional[_ArrayLike] = None,
        dt: float = 0.001,
        substeps: int = 1,
        solver_iterations: int = 4,
        contact_frequency: float = 300.0,
        gravity: Optional[_ArrayLike] = None,
        urdf_damping: bool = False,
        actuator_saturation: bool = True,
        physics: str = "core",
    ) -> Sim:
        """A simulated robot for custom loops, built from our URDF (or `urdf` text), torque-driven,
        with penalty surfaces to touch. `dt` [s] is the control period. The actuators deliver at
        most the URDF effort limits (`actuator_saturation=False`: any finite torque). `physics`
        chooses the engine that integrates the arm: `"core"` (the default: the core's own dynamics,
        several times faster, and all a `Sim`'s penalty surfaces and pushes need) or `"rapier"`
        (Rapier's multibody; the same results within the scenarios' tolerances, EXPERIMENTS.md
        "Backends").
        """
    @property
    def model(self) -> Model:
        """The robot's model (a new `Model`, in its base frame)."""
    @property
    def physics(self) -> str:
        """The engine that integrates the arm: `"core"` (the core's own dynamics; penalty
        surfaces only) or `"rapier"`.
        """
    @property
    def time(self) -> float:
        """Simulated time [s]."""
    @property
    def dt(self) -> float:
        """Control period [s]."""
    def add_surface(
        self,
        *,
        point: _ArrayLike,
        normal: _ArrayLike,
        stiffness: float,
        damping: float = 0.0,
        half_size: float = 0.2,
        thickness: float = 0.05,
        pushes: Optional[List[str]] = None,
        max_initial_penetration: float = 0.01,
        name: str = "surface",
    ) -> int:
        """Add a penalty surface (massless spring–damper) through `point` with outward `normal`
        (world) `(3,)`, `stiffness` [N/m], `damping` [N·s/m]: a square slab of half-size
        `half_size` [m] and depth `thickness` [m] behind its face. It pushes the colliders of
        the links in `pushes` (URDF link names; default every collider of the robot:
        `collider_links()` lists them). Returns its index. Raises `ParameterError` for an
        unknown link, and when a collider it pushes starts more than `max_initial_penetration`
        [m] inside it (a scene mistake that would fling the arm out: move the surface, make it
        smaller or thinner, or choose `pushes`).
        """
    def collider_links(self) -> List[str]:
        """The URDF links that have colliders (what a surface can push), in the robot's order."""
    def set_external_force(self, force: _ArrayLike) -> None:
        """Push the end effector with `force` `(3,)` [N] (world) from now on."""
    def state(self) -> Dict[str, Any]:
        """The current state: `t`, `q`, `qd` `(nv,)`, `wrist` `(6,)` (the ideal contact wrench
        the laws read: the wrench the end effector exerts, summed from the contact forces the
        simulator applied — not a measurement; world axes, about the end effector), `flange`
        `(6,)` (the measuring wrist F/T sensor: the wrench across the last joint from the
        end-effector body's Newton–Euler balance, with the last link's weight and inertia),
        `ee_pose` `(4, 4)`, `contacts` (per surface, last period: `name`, `force` `(3,)` [N] on
        the surface, `normal_force` [N], `point` `(3,)` [m] (force-weighted contact point),
        `penetration` [m] (deepest), `in_contact`, and `colliders`: each collider that touched
        it, with its `link`, `force`, `point` and `penetration`).
        """
    def step(self, tau: _ArrayLike) -> None:
        """Apply `tau` `(nv,)` [N·m or N] for one control period."""
    def run(
        self,
        controller: Union[CartesianImpedance, HoganImpedance, JointPid, AdaptiveForceTracking],
        steps: int,
        *,
        target: Optional[_ArrayLike] = None,
        desired_wrench: Optional[_ArrayLike] = None,
        q_d: Optional[_ArrayLike] = None,
        f_d: Optional[_ArrayLike] = None,
        out: Optional[_StrPath] = None,
    ) -> Dict[str, _FloatArray]:
        """Run `controller` — any law: a `CartesianImpedance` or `HoganImpedance` towards `target`
        `(4, 4)` (Hogan with optional `desired_wrench` `(6,)`), a `JointPid` towards `q_d`
        `(nv,)`, an `AdaptiveForceTracking` with reference force `f_d` `(3,)`, a
        `NullspacePosture` towards its posture — for `steps` periods, in Rust, through the
        simulator's one law adapter. The law keeps its state afterwards. Returns `t` (steps,),
        `q`, `qd`, `tau` (steps, nv), `wrist` (steps, 6: the ideal contact wrench, as in
        `state`), `ee_position` (steps, 3) and
        `contact_force` (steps, 3: the sum over surfaces), and the run's health as 0-d arrays:
        `saturated_fraction` (of the periods that commanded an effort limit) and
        `peak_effort_use` (largest `|τ|/τ_max`); `out` writes an MCAP log. `steps` is at most
        10⁷ (every step is recorded); Ctrl-C raises `KeyboardInterrupt` (the GIL is released
        while it runs). Raises `DivergedError` (with `log_path`) if the simulation blows up. A
        `CooperativeImpedance` needs two robots and raises `ParameterError` here (a `Sim` holds
        one).
        """

@final
class Franka:
    """A connected Franka at `address` (`"HOST"` or `"HOST:PORT"`; FCI's port is 1337). Its
    `model` is the robot's own (the URDF it serves, or `urdf`, a path, with the frame
    `impedance_ee` at the flange's `F_T_EE`), without gravity: the robot compensates it, so a
    law built on this model never adds it twice. `realtime`: `"auto"` (ignore real-time
    scheduling on loopback, enforce it elsewhere), `"enforce"` or `"ignore"`. Connection and
    robot errors raise `RobotError` (its `fault` says which). Give it to
    `RealtimeLoop(robot=..., controller=...)`, which then owns the connection.
    """
    def __new__(
        cls,
        address: str,
        *,
        realtime: str = "auto",
        urdf: Optional[Union[str, "PathLike[str]"]] = None,
    ) -> Franka:
        """A connected Franka at `address` (`"HOST"` or `"HOST:PORT"`; FCI's port is 1337). Its
        `model` is the robot's own (the URDF it serves, or `urdf`, a path, with the frame
        `impedance_ee` at the flange's `F_T_EE`), without gravity: the robot compensates it, so a
        law built on this model never adds it twice. `realtime`: `"auto"` (ignore real-time
        scheduling on loopback, enforce it elsewhere), `"enforce"` or `"ignore"`. Connection and
        robot errors raise `RobotError` (its `fault` says which). Give it to
        `RealtimeLoop(robot=..., controller=...)`, which then owns the connection.
        """
    @property
    def address(self) -> str:
        """The address connected to."""
    @property
    def model(self) -> Model:
        """The robot's model, without gravity (build the controller on it)."""
    @property
    def dt(self) -> float:
        """The control period [s]."""

@final
class RealtimeLoop:
    """A control law and a robot in a Rust thread, one law step per robot period, until
    `stop()` or `max_steps` periods. `controller` is any single-arm law: `CartesianImpedance`
    or `HoganImpedance` (steered with `set_target`, a pose, and `set_stiffness`), `JointPid` or
    `NullspacePosture` (`set_joint_target`), `AdaptiveForceTracking` (`set_force_target`). The robot is simulated — paced at the scene's period
    (`paced=True`) or as fast as possible — or a real one (`robot`, a `Franka`, whose own
    1 kHz clock paces the loop; the loop takes its connection). Without `sim` or `robot`, the
    scene is paper S0's kinova-wall (the Gen3 before a soft skin) and `controller` a law for
    the Gen3 (default: a `CartesianImpedance` with the scenario's gains, K_t = 125 N/m,
    K_o = 10 N·m/rad, D = 5). With `sim` (your own `Sim`; the loop takes its scene, so the
    `Sim` cannot be used afterwards) or `robot`, `controller` is required, for that robot (for
    a Franka, built on `robot.model`). The law is copied. The reference starts where the robot
    is (`home`, `(4, 4)`, the controlled frame's pose at the start, in the robot's base frame,
    like targets and telemetry; joint laws: the joint positions there, the posture law: its
    posture; S4: a held set-point); the setters take effect at the next period; `telemetry()`
    reads the last one. Every command is held to the robot's limits (a Franka's: effort and
    1000 N·m/s). `stop()`, the end of `max_steps` or an error end in a calm stop: the torque
    blends into damping only (plus gravity for a simulated robot) and the loop finishes when
    the arm is still. The loop holds no GIL: Python may compute, allocate and collect garbage
    at any rate meanwhile. Use it as a context manager, or call `stop()`, which returns the
    loop's statistics. `reference_horizon` [s]: how long a moving target (`set_target` with
    a `velocity` or an `acceleration`) is carried along its motion after it arrives, so a
    stream slower than the loop moves smoothly between its samples (then it holds still where
    it got to); 0 (the default): each target is held as it came.
    """
    def __new__(
        cls,
        *,
        controller: Optional[
            Union[CartesianImpedance, HoganImpedance, JointPid, NullspacePosture, AdaptiveForceTracking]
        ] = None,
        sim: Optional[Sim] = None,
        robot: Optional[Franka] = None,
        paced: bool = True,
        max_steps: Optional[int] = None,
        reference_horizon: float = 0.0,
    ) -> RealtimeLoop:
        """A control law and a robot in a Rust thread, one law step per robot period, until
        `stop()` or `max_steps` periods. `controller` is any single-arm law: `CartesianImpedance`
        or `HoganImpedance` (steered with `set_target`, a pose, and `set_stiffness`), `JointPid` or
        `NullspacePosture` (`set_joint_target`), `AdaptiveForceTracking` (`set_force_target`). The robot is simulated — paced at the scene's period
        (`paced=True`) or as fast as possible — or a real one (`robot`, a `Franka`, whose own
        1 kHz clock paces the loop; the loop takes its connection). Without `sim` or `robot`, the
        scene is paper S0's kinova-wall (the Gen3 before a soft skin) and `controller` a law for
        the Gen3 (default: a `CartesianImpedance` with the scenario's gains, K_t = 125 N/m,
        K_o = 10 N·m/rad, D = 5). With `sim` (your own `Sim`; the loop takes its scene, so the
        `Sim` cannot be used afterwards) or `robot`, `controller` is required, for that robot (for
        a Franka, built on `robot.model`). The law is copied. The reference starts where the robot
        is (`home`, `(4, 4)`, the controlled frame's pose at the start, in the robot's base frame,
        like targets and telemetry; joint laws: the joint positions there, the posture law: its
        posture; S4: a held set-point); the setters take effect at the next period; `telemetry()`
        reads the last one. Every command is held to the robot's limits (a Franka's: effort and
        1000 N·m/s). `stop()`, the end of `max_steps` or an error end in a calm stop: the torque
        blends into damping only (plus gravity for a simulated robot) and the loop finishes when
        the arm is still. The loop holds no GIL: Python may compute, allocate and collect garbage
        at any rate meanwhile. Use it as a context manager, or call `stop()`, which returns the
        loop's statistics. `reference_horizon` [s]: how long a moving target (`set_target` with
        a `velocity` or an `acceleration`) is carried along its motion after it arrives, so a
        stream slower than the loop moves smoothly between its samples (then it holds still where
        it got to); 0 (the default): each target is held as it came.
        """
    @property
    def home(self) -> _FloatArray:
        """The tip pose at home `(4, 4)` (the first target)."""
    @property
    def goal(self) -> Optional[_FloatArray]:
        """The kinova-wall scenario's goal, 5 cm inside the skin `(4, 4)` (`None` for your own
        `Sim`).
        """
    @property
    def dt(self) -> float:
        """The control period [s]."""
    def set_target(
        self,
        target: _ArrayLike,
        *,
        velocity: Optional[_ArrayLike] = None,
        acceleration: Optional[_ArrayLike] = None,
    ) -> None:
        """Track `target` (`(4, 4)` homogeneous transform, finite) from the next period on
        (`CartesianImpedance`, `HoganImpedance`), moving with `velocity` `(6,)` `[v; ω]`
        [m/s, rad/s] and `acceleration` `(6,)` `[a; α]` [m/s², rad/s²] (world axes, default
        zero: at rest there; no desired force). A stream slower than the loop: with the
        loop's `reference_horizon` the target is carried along its motion between samples.
        The motion reaches S0 through its damping and, with `feedforward=True` or
        `mode="osc"`, its feed-forward. Every setter raises `ParameterError` once the loop has
        stopped (nothing would apply it).
        """
    def set_reaction_target(self, target: _ArrayLike) -> None:
        """The pose (`(4, 4)`, finite) the loop switches to, from the next period, when a reaction
        of the law's `supervision` first fires (a `report` reaction: the law goes on tracking
        it; e.g. retreat on contact within one period, not at the policy's rate). From then on
        the loop keeps it and `set_target` raises (telemetry `switched`); a new loop starts
        afresh (`CartesianImpedance`, `HoganImpedance`).
        """
    def set_joint_target(self, q_d: _ArrayLike, *, qd_d: Optional[_ArrayLike] = None) -> None:
        """Track joint positions `q_d` `(nv,)` [rad] (and velocities `qd_d`, default zero) from the
        next period on (`JointPid`, `NullspacePosture`).
        """
    def set_force_target(self, f_d: _ArrayLike) -> None:
        """Track the contact force `f_d` `(3,)` [N] from the next period on
        (`AdaptiveForceTracking`).
        """
    def set_stiffness(self, *, k_t: _ArrayLike, k_o: _ArrayLike, k_c: Optional[_ArrayLike] = None) -> None:
        """Change the stiffness: `k_t` [N/m], `k_o` [N·m/rad], each `(3,)` diagonal or `(3, 3)`,
        and for `CartesianImpedance` an optional coupling `k_c` [N/rad]; paid by the
        controller's energy tank if it has one. `HoganImpedance` takes diagonals only (`(3,)`
        or a scalar each).
        """
    def telemetry(self) -> Dict[str, Any]:
        """The last published state: `t` [s], `steps`, `q`, `qd`, `tau` `(nv,)`,
        `tip_position` and `target_position` `(3,)`, `wrist` `(6,)` (the ideal contact
        wrench the law read, base axes), `missed_deadlines`, `safe_torque_steps` (periods
        in which the law commanded its safe fallback torque instead of its own),
        `max_jitter_us`, `running`, `switched` (a reaction switched to the
        `set_reaction_target` pose). Raises the loop's error (e.g. `DivergedError`) if one
        stopped it.
        """
    def stop(self) -> Dict[str, Any]:
        """Stop the loop and return its statistics: `steps`, `missed_deadlines`, and
        `period_jitter_us` (`|period − dt|`), `lateness_us` (start after the deadline) and
        `control_us` (the law's update), each a dict of `p50`, `p99`, `p999`, `max` [µs],
        and `safe_torque_steps`. Raises the error that stopped the loop, if any. Calling it
        again returns the same.
        """
    def __enter__(self) -> RealtimeLoop:
        """The running loop (`with RealtimeLoop() as loop:`)."""
    def __exit__(self, *args: Any) -> bool:
        """Stop the loop and join its thread when the `with` block ends (also on an exception)."""
