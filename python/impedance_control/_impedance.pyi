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
    "robots",
    "SpatialSpring",
    "GeometricSpring",
    "ControlOutput",
    "SafetyLimits",
    "EnergyTank",
    "check_gains",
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
    "run_scenario",
    "read_log",
    "cli",
]

__version__: str
MAX_NV: int

def robots() -> List[str]: ...
def check_gains(m: _ArrayLike, d: _ArrayLike, k: _ArrayLike, *, dt: float) -> Dict[str, Any]: ...
def scenarios_list() -> List[str]: ...
def describe(name: str) -> Dict[str, Any]: ...
def run_scenario(
    name: str,
    params: Sequence[Tuple[str, str]],
    *,
    out: Optional[_StrPath] = None,
    out_dir: Optional[_StrPath] = None,
    variant: Optional[str] = None,
    duration: Optional[float] = None,
    seed: Optional[int] = None,
) -> str: ...
def read_log(path: _StrPath) -> Tuple[List[Tuple[str, float, str]], Optional[str]]: ...
def cli(argv: Sequence[str]) -> int: ...

@final
class Payload:
    def __new__(
        cls,
        *,
        mass: float,
        com: _ArrayLike,
        inertia: Optional[_ArrayLike] = None,
        frame: _Frame = None,
        firmware_compensates_gravity: bool = False,
    ) -> Payload: ...
    @property
    def mass(self) -> float: ...
    @property
    def firmware_compensates_gravity(self) -> bool: ...

@final
class Model:
    def set_payload(self, payload: Optional[Payload]) -> None: ...
    @staticmethod
    def from_urdf(path: _StrPath, *, ee_frame: Optional[str] = None) -> Model: ...
    @staticmethod
    def from_urdf_string(xml: str, *, ee_frame: Optional[str] = None) -> Model: ...
    @staticmethod
    def builtin(name: str, *, ee_frame: Optional[str] = None) -> Model: ...
    @staticmethod
    def from_dh(
        rows: _ArrayLike,
        *,
        masses: _ArrayLike,
        joints: Optional[str] = None,
        coms: Optional[_ArrayLike] = None,
        inertias: Optional[_ArrayLike] = None,
        name: str = "dh_arm",
    ) -> Model: ...
    def with_ee_frame(self, name: str) -> Model: ...
    def with_armature(self, armature: _ArrayLike) -> Model: ...
    def with_gravity(self, g: _ArrayLike) -> Model: ...
    @property
    def name(self) -> str: ...
    @property
    def nv(self) -> int: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def frame_names(self) -> List[str]: ...
    @property
    def ee_frame(self) -> str: ...
    @property
    def lower(self) -> _FloatArray: ...
    @property
    def upper(self) -> _FloatArray: ...
    @property
    def effort_limit(self) -> _FloatArray: ...
    @property
    def velocity_limit(self) -> _FloatArray: ...
    @property
    def armature(self) -> _FloatArray: ...
    @property
    def total_mass(self) -> float: ...
    @property
    def gravity_vector(self) -> _FloatArray: ...
    def forward_kinematics(self, q: _ArrayLike, frame: _Frame = None) -> _FloatArray: ...
    def jacobian(self, q: _ArrayLike, frame: _Frame = None, reference: str = "world_aligned") -> _FloatArray: ...
    def jacobian_dot_times_v(self, q: _ArrayLike, qd: _ArrayLike, frame: _Frame = None, reference: str = "world_aligned") -> _FloatArray: ...
    def gravity(self, q: _ArrayLike) -> _FloatArray: ...
    def rnea(self, q: _ArrayLike, qd: _ArrayLike, qdd: _ArrayLike) -> _FloatArray: ...
    def coriolis(self, q: _ArrayLike, qd: _ArrayLike) -> _FloatArray: ...
    def coriolis_matrix(self, q: _ArrayLike, qd: _ArrayLike) -> _FloatArray: ...
    def mass_matrix(self, q: _ArrayLike) -> _FloatArray: ...
    def forward_dynamics(self, q: _ArrayLike, qd: _ArrayLike, tau: _ArrayLike) -> _FloatArray: ...
    def operational_space_inertia(self, q: _ArrayLike, frame: _Frame = None, reference: str = "world_aligned") -> _FloatArray: ...

@final
class SpatialSpring:
    def __new__(cls, *, k_t: _ArrayLike, k_o: _ArrayLike, k_c: Optional[_ArrayLike] = None) -> SpatialSpring: ...
    def wrench(self, x_dt: _ArrayLike) -> _FloatArray: ...
    def energy(self, x_dt: _ArrayLike) -> float: ...
    @property
    def stiffness(self) -> _FloatArray: ...

@final
class GeometricSpring:
    def __new__(cls, *, k_p: _ArrayLike, k_o: _ArrayLike) -> GeometricSpring: ...
    def wrench(self, x_wr: _ArrayLike, x_wd: _ArrayLike) -> _FloatArray: ...
    def energy(self, x_wr: _ArrayLike, x_wd: _ArrayLike) -> float: ...

@final
class ControlOutput:
    @property
    def tau(self) -> _FloatArray: ...
    @property
    def stiffness(self) -> _FloatArray: ...
    @property
    def damping(self) -> _FloatArray: ...
    @property
    def gravity(self) -> _FloatArray: ...
    @property
    def feedforward(self) -> _FloatArray: ...
    @property
    def flags(self) -> Dict[str, bool]: ...
    @property
    def terms(self) -> Dict[str, Any]: ...

@final
class SafetyLimits:
    def __new__(
        cls,
        model: Model,
        *,
        effort: Optional[_ArrayLike] = None,
        max_rate: Optional[_ArrayLike] = None,
        max_position_error: Optional[float] = None,
        max_orientation_error: Optional[float] = None,
        non_finite: str = "safe_torque",
    ) -> SafetyLimits: ...
    def apply(self, tau: _ArrayLike, *, dt: float) -> Tuple[_FloatArray, Dict[str, bool]]: ...
    def reset(self) -> None: ...
    @property
    def effort(self) -> _FloatArray: ...
    @property
    def max_rate(self) -> _FloatArray: ...

@final
class EnergyTank:
    def __new__(cls, *, initial: float, floor: float, max: float, fade: float = 0.0) -> EnergyTank: ...
    @property
    def energy(self) -> float: ...
    def regulate(self, qd: _ArrayLike, tau_np: _ArrayLike, *, dissipated: float, dt: float) -> Tuple[_FloatArray, Dict[str, float]]: ...
    def reset(self) -> None: ...

@final
class CartesianImpedance:
    def __new__(
        cls,
        model: Model,
        *,
        k_t: _ArrayLike,
        k_o: _ArrayLike,
        k_c: Optional[_ArrayLike] = None,
        joint_damping: Optional[_ArrayLike] = None,
        cartesian_damping: Optional[_ArrayLike] = None,
        frame: _Frame = None,
        gravity_compensation: bool = True,
        limits: Optional[SafetyLimits] = None,
        tank: Optional[EnergyTank] = None,
        stiffness_frame: Union[str, _ArrayLike, None] = None,
        posture: Optional[_ArrayLike] = None,
        posture_stiffness: Optional[_ArrayLike] = None,
        posture_damping: Optional[_ArrayLike] = None,
    ) -> CartesianImpedance: ...
    def update(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        target: _ArrayLike,
        *,
        dt: float,
        target_velocity: Optional[_ArrayLike] = None,
        wrench: Optional[_ArrayLike] = None,
    ) -> ControlOutput: ...
    def set_stiffness(self, *, k_t: _ArrayLike, k_o: _ArrayLike, k_c: Optional[_ArrayLike] = None) -> None: ...
    def set_stiffness_frame(self, frame: Union[str, _ArrayLike], *, duration: float = 0.0) -> None: ...
    def set_posture(self, q: _ArrayLike) -> None: ...
    def set_payload(self, payload: Optional[Payload]) -> None: ...
    def check_joint_damping(self, q: _ArrayLike, *, dt: float) -> float: ...
    def reset(self) -> None: ...

@final
class HoganImpedance:
    def __new__(
        cls,
        model: Model,
        *,
        mass: _ArrayLike,
        stiffness: _ArrayLike,
        damping: Optional[_ArrayLike] = None,
        damping_ratio: Optional[float] = None,
        frame: _Frame = None,
        limits: Optional[SafetyLimits] = None,
        dt: Optional[float] = None,
    ) -> HoganImpedance: ...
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
    ) -> ControlOutput: ...
    def set_stiffness(self, stiffness: _ArrayLike) -> None: ...
    def set_payload(self, payload: Optional[Payload]) -> None: ...
    def reset(self) -> None: ...

@final
class JointPid:
    def __new__(
        cls,
        model: Model,
        *,
        kp: _ArrayLike,
        ki: _ArrayLike,
        kd: _ArrayLike,
        integral_limit: Optional[float] = None,
        limits: Optional[SafetyLimits] = None,
    ) -> JointPid: ...
    @staticmethod
    def pole_placement(
        model: Model,
        *,
        q: _ArrayLike,
        poles: Tuple[float, float, float],
        integral_limit: Optional[float] = None,
        limits: Optional[SafetyLimits] = None,
    ) -> JointPid: ...
    def update(self, q: _ArrayLike, qd: _ArrayLike, q_d: _ArrayLike, *, dt: float, qd_d: Optional[_ArrayLike] = None) -> ControlOutput: ...
    @property
    def gains(self) -> Tuple[_FloatArray, _FloatArray, _FloatArray]: ...
    def set_payload(self, payload: Optional[Payload]) -> None: ...
    def reset(self) -> None: ...

@final
class AdmittanceFilter:
    def __new__(cls, *, m: _ArrayLike, b: _ArrayLike, k: _ArrayLike, axes: Optional[int] = None) -> AdmittanceFilter: ...
    @staticmethod
    def from_natural_frequency(*, omega_n: float, zeta: float, m: float = 1.0, axes: int = 3) -> AdmittanceFilter: ...
    def update(self, f: _ArrayLike, *, dt: float) -> _FloatArray: ...
    @property
    def position(self) -> _FloatArray: ...
    @property
    def velocity(self) -> _FloatArray: ...
    @property
    def axes(self) -> int: ...
    def set_state(self, x: _ArrayLike, v: _ArrayLike) -> None: ...
    def reset(self) -> None: ...

@final
class NullspacePosture:
    def __new__(cls, model: Model, *, posture: _ArrayLike, stiffness: _ArrayLike, damping: _ArrayLike, frame: _Frame = None, limits: Optional[SafetyLimits] = None) -> NullspacePosture: ...
    def update(self, q: _ArrayLike, qd: _ArrayLike, *, dt: float) -> ControlOutput: ...
    def project(self, q: _ArrayLike, tau0: _ArrayLike) -> _FloatArray: ...
    def reset(self) -> None: ...

@final
class CooperativeImpedance:
    def __new__(
        cls,
        models: Tuple[Model, Model],
        *,
        bases: Tuple[_ArrayLike, _ArrayLike],
        grasps: Tuple[_ArrayLike, _ArrayLike],
        kp: _ArrayLike,
        ki: _ArrayLike,
        kd: _ArrayLike,
        object_mass: float,
        object_inertia: _ArrayLike,
        external_damping: _ArrayLike,
        external_stiffness: _ArrayLike,
        internal_mass: _ArrayLike,
        internal_damping: _ArrayLike,
        internal_stiffness: _ArrayLike,
        alpha: Tuple[float, float] = ...,
        integral_limit: Optional[float] = None,
        clik: Tuple[float, float, float, float] = ...,
        gravity: Optional[_ArrayLike] = None,
        external: bool = True,
        internal: bool = True,
        limits: Optional[Tuple[SafetyLimits, SafetyLimits]] = None,
    ) -> CooperativeImpedance: ...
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
    ) -> Tuple[ControlOutput, ControlOutput]: ...
    def set_impedances(self, *, external: bool, internal: bool) -> None: ...
    def reset(self) -> None: ...

@final
class AdaptiveForceTracking:
    def __new__(
        cls,
        model: Model,
        *,
        stiffness: _ArrayLike,
        mass: _ArrayLike,
        alpha: float,
        h0: float,
        omega_f: float,
        damping_ratio: float = 0.5,
        rotational_stiffness: Optional[_ArrayLike] = None,
        rotational_damping: Optional[_ArrayLike] = None,
        force_axes: Tuple[bool, bool, bool] = ...,
        min_force: float = 0.5,
        joint_damping: float = 0.0,
        frame: _Frame = None,
        limits: Optional[SafetyLimits] = None,
    ) -> AdaptiveForceTracking: ...
    def update(self, q: _ArrayLike, qd: _ArrayLike, f_d: _ArrayLike, *, dt: float, wrench: Optional[_ArrayLike] = None) -> ControlOutput: ...
    def update_held(self, q: _ArrayLike, qd: _ArrayLike, *, dt: float) -> ControlOutput: ...
    def set_hold_pose(self, hold: _ArrayLike) -> None: ...
    def set_payload(self, payload: Optional[Payload]) -> None: ...
    def reset(self) -> None: ...

@final
class Sim:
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
    ) -> Sim: ...
    @property
    def model(self) -> Model: ...
    @property
    def time(self) -> float: ...
    @property
    def dt(self) -> float: ...
    def add_surface(
        self,
        *,
        point: _ArrayLike,
        normal: _ArrayLike,
        stiffness: float,
        damping: float = 0.0,
        half_size: float = 0.5,
        name: str = "surface",
    ) -> int: ...
    def set_external_force(self, force: _ArrayLike) -> None: ...
    def state(self) -> Dict[str, Any]: ...
    def step(self, tau: _ArrayLike) -> None: ...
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
    ) -> Dict[str, _FloatArray]: ...

@final
class RealtimeLoop:
    def __new__(
        cls,
        *,
        controller: Optional[CartesianImpedance] = None,
        sim: Optional[Sim] = None,
        paced: bool = True,
        max_steps: Optional[int] = None,
    ) -> RealtimeLoop: ...
    @property
    def home(self) -> _FloatArray: ...
    @property
    def goal(self) -> Optional[_FloatArray]: ...
    @property
    def dt(self) -> float: ...
    def set_target(self, target: _ArrayLike) -> None: ...
    def set_stiffness(self, *, k_t: _ArrayLike, k_o: _ArrayLike, k_c: Optional[_ArrayLike] = None) -> None: ...
    def telemetry(self) -> Dict[str, Any]: ...
    def stop(self) -> Dict[str, Any]: ...
    def __enter__(self) -> RealtimeLoop: ...
    def __exit__(self, *args: Any) -> bool: ...
