"""Hostile input from Python (issue: robustness for a real robot loop): any numpy layout,
byte order or dtype gives the right numbers or a typed error; URDF content problems are
`UrdfError`; the DH builder and extreme models raise instead of panicking or returning NaN."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import impedance as imp

JOINT = (
    '<link name="l{i}"><inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="{m}"/>'
    '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>'
    '<joint name="j{i}" type="revolute"><parent link="l{p}"/><child link="l{i}"/>'
    '<origin xyz="0 0 {z}" rpy="0 0 0"/><axis xyz="0 1 0"/>'
    '<limit lower="-1" upper="1" effort="{effort}" velocity="1"/></joint>'
)


def chain(n: int, *, m: str = "1", z: str = "0.1", effort: str = "10") -> str:
    body = "".join(JOINT.format(i=i, p=i - 1, m=m, z=z, effort=effort) for i in range(1, n + 1))
    return f'<robot name="t"><link name="l0"/>{body}</robot>'


@pytest.mark.parametrize(
    "make",
    [
        lambda q: q.astype(">f8"),
        lambda q: q.astype("<f8").view(np.dtype("<f8")),
        lambda q: q.astype(">f4"),
        lambda q: q.astype(np.float16),
        lambda q: q.astype(">i8"),
        lambda q: np.repeat(q, 3)[::3],
        lambda q: q[::-1].copy()[::-1],
        lambda q: np.require(q, requirements="F"),
    ],
)
def test_any_byte_order_dtype_and_strides_give_the_same_numbers(make: object) -> None:
    ur5 = imp.Model.builtin("ur5")
    q = np.array([0.0, -1.0, 1.0, 0.0, 1.0, 0.0])
    arr = make(q)  # type: ignore[operator]
    ref = ur5.gravity(np.asarray(arr, dtype=np.float64))
    np.testing.assert_array_equal(ur5.gravity(arr), ref)
    ro = np.array(arr)
    ro.setflags(write=False)
    np.testing.assert_array_equal(ur5.gravity(ro), ref)


def test_big_endian_matrices_and_bad_arrays() -> None:
    gen3 = imp.Model.builtin("kinova_gen3")
    x = gen3.forward_kinematics(np.zeros(7))
    ctl = imp.CartesianImpedance(gen3, k_t=100.0, k_o=10.0)
    out_native = ctl.update(np.zeros(7), np.zeros(7), target=x, dt=1e-3)
    ctl.reset()
    out_be = ctl.update(np.zeros(7), np.zeros(7), target=x.astype(">f8"), dt=1e-3)
    np.testing.assert_array_equal(out_native.tau, out_be.tau)
    ur5 = imp.Model.builtin("ur5")
    with pytest.raises(imp.ShapeError):
        ur5.gravity(np.array(1.0))
    with pytest.raises(imp.DtypeError):
        ur5.gravity(np.zeros(6, dtype=bool))
    with pytest.raises(imp.DtypeError):
        ur5.gravity(np.zeros(6, dtype=">c16"))
    with pytest.raises(imp.ShapeError, match=r"\(6,\), got \(10000,\)"):
        ur5.gravity(np.zeros(10_000))


def test_from_dh_beyond_capacity_is_a_typed_error() -> None:
    n = imp.MAX_NV + 1
    with pytest.raises(imp.ParameterError, match="at most"):
        imp.Model.from_dh(np.zeros((n, 4)) + [0, 0.1, 0, 0], masses=np.ones(n))
    big = imp.Model.from_dh(np.zeros((20, 4)) + [0, 0.1, 0, 0], masses=np.ones(20))
    assert big.nv == 20
    with pytest.raises(imp.ParameterError, match="link_2"):
        imp.Model.from_dh(np.zeros((3, 4)) + [0, 0.1, 0, 0], masses=[1.0, -1.0, 1.0])


@pytest.mark.parametrize(
    "xml, words",
    [
        (chain(2, effort="-10"), "invalid limits"),
        (chain(2, effort="nan"), "invalid limits"),
        (chain(2, effort="-inf"), "invalid limits"),
        (chain(2, z="1e308"), "outside"),
        (chain(2, m="1e308"), "outside"),
        (chain(2, m="-1"), "negative mass"),
        (chain(2).replace('name="l2"', 'name="l1"'), "used twice"),
        (chain(2).replace('<link name="l2">', '<link name="zz">'), "no link named"),
        (chain(imp.MAX_NV + 1), "at most"),
        (chain(2).replace('name="j1"', 'name="' + "j" * 80 + '"'), "longer than"),
        ("<robot name='t'>" + "<x>" * 12_000 + "</x>" * 12_000 + "</robot>", "deeper"),
    ],
)
def test_every_problem_with_a_urdf_is_a_urdf_error(xml: str, words: str) -> None:
    with pytest.raises(imp.UrdfError, match=words):
        imp.Model.from_urdf_string(xml)


def test_urdf_files_are_bounded(tmp_path: Path) -> None:
    with pytest.raises(imp.UrdfError, match="directory"):
        imp.Model.from_urdf(tmp_path)
    with pytest.raises(imp.UrdfError, match="device"):
        imp.Model.from_urdf("/dev/zero")
    with pytest.raises(imp.MissingFileError):
        imp.Model.from_urdf(tmp_path / "missing.urdf")
    assert imp.Model.from_urdf_string(chain(20)).nv == 20


def test_overflowing_inputs_raise_instead_of_returning_nan() -> None:
    ur5 = imp.Model.builtin("ur5")
    q = np.zeros(6)
    with pytest.raises(imp.NonFiniteError, match="overflowed"):
        ur5.coriolis(q, np.full(6, 1e300))
    with pytest.raises(imp.NonFiniteError, match="overflowed"):
        ur5.forward_dynamics(q, q, np.full(6, 1e308))
    assert np.isfinite(ur5.gravity(q)).all()
