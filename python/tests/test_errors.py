"""Bad input raises the right exception, never a crash: wrong shapes, dtypes, NaN, wrong
types, bad names and files; non-contiguous and other-dtype arrays are handled correctly."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import impedance_control as imp

from conftest import Q_HOME_GEN3


def test_hierarchy() -> None:
    for cls, base in [
        (imp.ShapeError, ValueError),
        (imp.DtypeError, TypeError),
        (imp.NonFiniteError, ValueError),
        (imp.ParameterError, ValueError),
        (imp.UnstableGainsError, ValueError),
        (imp.SingularError, ValueError),
        (imp.UrdfError, ValueError),
        (imp.MissingFileError, FileNotFoundError),
        (imp.DivergedError, RuntimeError),
        (imp.LogError, OSError),
    ]:
        assert issubclass(cls, imp.ImpedanceError) and issubclass(cls, base), cls


@pytest.mark.parametrize(
    "bad, exc, words",
    [
        (np.zeros(6), imp.ShapeError, "(7,), got (6,)"),
        (np.zeros((7, 1)), imp.ShapeError, "(7,), got (7, 1)"),
        (np.zeros(7, dtype=complex), imp.DtypeError, "complex128"),
        (np.array(["a"] * 7), imp.DtypeError, "dtype"),
        ("0000000", imp.DtypeError, "string"),
        ({"q": 1}, imp.DtypeError, "dict"),
        (None, imp.DtypeError, "NoneType"),
        (np.full(7, np.nan), imp.NonFiniteError, "NaN"),
        (np.array([0, 0, 0, np.inf, 0, 0, 0]), imp.NonFiniteError, "NaN or infinity"),
    ],
)
def test_bad_q(gen3: imp.Model, bad: object, exc: type, words: str) -> None:
    for call in (gen3.gravity, gen3.forward_kinematics, gen3.mass_matrix, gen3.jacobian):
        with pytest.raises(exc) as info:
            call(bad)  # type: ignore[operator]
        assert words in str(info.value), str(info.value)


def test_other_layouts_give_the_same_numbers(gen3: imp.Model) -> None:
    q = Q_HOME_GEN3
    g = gen3.gravity(q)
    strided = np.repeat(q, 2)[::2]
    assert not strided.flags["C_CONTIGUOUS"]
    np.testing.assert_array_equal(gen3.gravity(strided), g)
    np.testing.assert_array_equal(gen3.gravity(list(q)), g)
    np.testing.assert_array_equal(gen3.gravity(tuple(q)), g)
    np.testing.assert_array_equal(gen3.gravity(q.astype(np.float32).astype(np.float64)), gen3.gravity(q.astype(np.float32)))
    np.testing.assert_array_equal(gen3.gravity(np.zeros(7, dtype=np.int64)), gen3.gravity(np.zeros(7)))
    # Fortran-ordered and transposed poses.
    x = gen3.forward_kinematics(q)
    spring = imp.SpatialSpring(k_t=100.0, k_o=10.0)
    np.testing.assert_array_equal(spring.wrench(np.asfortranarray(x)), spring.wrench(x))
    np.testing.assert_array_equal(spring.wrench(x.T.copy().T), spring.wrench(x))


def test_returned_arrays_are_copies(gen3: imp.Model) -> None:
    a = gen3.gravity(Q_HOME_GEN3)
    a[:] = 0.0
    assert np.any(gen3.gravity(Q_HOME_GEN3) != 0.0)
    lo = gen3.lower
    lo[:] = 99.0
    assert not np.any(gen3.lower == 99.0)


def test_bad_frames_references_files_and_urdfs(gen3: imp.Model, tmp_path: Path) -> None:
    with pytest.raises(imp.ParameterError, match="nope"):
        gen3.forward_kinematics(Q_HOME_GEN3, "nope")
    with pytest.raises(imp.ParameterError, match="out of range"):
        gen3.forward_kinematics(Q_HOME_GEN3, 999)
    with pytest.raises(imp.ParameterError, match="world_aligned"):
        gen3.jacobian(Q_HOME_GEN3, reference="global")
    with pytest.raises(FileNotFoundError):
        imp.Model.from_urdf(tmp_path / "missing.urdf")
    with pytest.raises(imp.UrdfError):
        imp.Model.from_urdf_string("<robot name='x'><link name='a'/><joint")
    loop = (
        "<robot name='l'><link name='a'/><link name='b'/>"
        "<joint name='j1' type='fixed'><parent link='a'/><child link='b'/></joint>"
        "<joint name='j2' type='fixed'><parent link='b'/><child link='a'/></joint></robot>"
    )
    with pytest.raises(imp.UrdfError):
        imp.Model.from_urdf_string(loop)
    with pytest.raises(imp.ParameterError, match="kinova_gen3"):
        imp.Model.builtin("kinova")


def test_bad_poses_and_gains(gen3: imp.Model) -> None:
    spring = imp.SpatialSpring(k_t=100.0, k_o=10.0)
    with pytest.raises(imp.ShapeError, match=r"\(4, 4\)"):
        spring.wrench(np.eye(3))
    skewed = np.eye(4)
    skewed[0, 1] = 0.3
    with pytest.raises(imp.ParameterError, match="homogeneous"):
        spring.wrench(skewed)
    nan_pose = np.eye(4)
    nan_pose[0, 3] = np.nan
    with pytest.raises(imp.NonFiniteError):
        spring.wrench(nan_pose)
    with pytest.raises(imp.ParameterError):
        imp.SpatialSpring(k_t=-1.0, k_o=10.0)
    with pytest.raises(imp.ParameterError):
        imp.SpatialSpring(k_t=np.array([[1.0, 2.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), k_o=1.0)
    with pytest.raises(imp.ShapeError):
        imp.CartesianImpedance(gen3, k_t=100.0, k_o=10.0, joint_damping=np.ones(5))
    with pytest.raises(imp.ParameterError):
        imp.HoganImpedance(gen3, mass=0.0, stiffness=100.0)
    with pytest.raises(imp.UnstableGainsError):
        imp.HoganImpedance(gen3, mass=0.01, stiffness=1e6, damping_ratio=0.0, dt=0.01)
    with pytest.raises(TypeError):
        imp.CartesianImpedance(gen3, k_t=100.0)  # type: ignore[call-arg]


def test_controllers_refuse_bad_state_and_guard_nan(gen3: imp.Model) -> None:
    c = imp.CartesianImpedance(gen3, k_t=100.0, k_o=10.0, joint_damping=1.0)
    x = gen3.forward_kinematics(Q_HOME_GEN3)
    with pytest.raises(imp.ShapeError):
        c.update(Q_HOME_GEN3[:6], np.zeros(7), x, dt=1e-3)
    with pytest.raises(imp.ParameterError):
        c.update(Q_HOME_GEN3, np.zeros(7), x, dt=0.0)
    # NaN velocity: a flagged safe torque (gravity), never NaN out.
    out = c.update(Q_HOME_GEN3, np.full(7, np.nan), x, dt=1e-3)
    assert out.flags["non_finite_input"] and out.flags["safe_torque"]
    assert np.all(np.isfinite(out.tau))
    strict = imp.CartesianImpedance(gen3, k_t=100.0, k_o=10.0, limits=imp.SafetyLimits(gen3, non_finite="error"))
    with pytest.raises(imp.NonFiniteError):
        strict.update(Q_HOME_GEN3, np.full(7, np.nan), x, dt=1e-3)


def test_bad_scenarios() -> None:
    with pytest.raises(imp.ParameterError, match="kinova-wall"):
        imp.run("kinova-roof")
    with pytest.raises(imp.ParameterError, match="wall_stiffness"):
        imp.run("kinova-wall", stiffness=1)
    with pytest.raises(imp.ParameterError):
        imp.run("kinova-wall", wall_stiffness=-5, duration=0.1)
    with pytest.raises(imp.ParameterError):
        imp.run("kinova-wall", duration=-1.0)
    with pytest.raises(FileNotFoundError):
        imp.read_log("/nonexistent/log.mcap")
