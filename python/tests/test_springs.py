"""The two springs from Python against their potential energies (finite differences) and
the linear stiffness for small displacements."""

from __future__ import annotations

import numpy as np

import impedance_control as imp


def exp_se3(xi: np.ndarray) -> np.ndarray:
    """`exp([v; ω])` as a (4, 4) transform (rotation by Rodrigues, translation `v` directly:
    enough for the small steps used here)."""
    w = xi[3:]
    th = np.linalg.norm(w)
    k = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    r = np.eye(3) if th == 0 else np.eye(3) + np.sin(th) / th * k + (1 - np.cos(th)) / th**2 * k @ k
    x = np.eye(4)
    x[:3, :3] = r
    x[:3, 3] = xi[:3]
    return x


K_T = np.array([[300.0, 20.0, 0.0], [20.0, 200.0, 10.0], [0.0, 10.0, 150.0]])
K_O = np.diag([12.0, 8.0, 5.0])
K_C = np.array([[1.0, 0.5, 0.0], [0.5, 2.0, 0.3], [0.0, 0.3, 1.5]])  # symmetric, as the core requires


def test_spatial_spring_small_displacement_is_minus_k_delta() -> None:
    s = imp.SpatialSpring(k_t=K_T, k_o=K_O, k_c=K_C)
    k = s.stiffness
    np.testing.assert_allclose(k, k.T)
    delta = 1e-6 * np.array([1.0, -2.0, 0.5, 0.3, 1.0, -0.7])
    w = s.wrench(exp_se3(delta))
    # Second-order terms are ~ |K| |δ|² ≈ 1e-9.
    np.testing.assert_allclose(w, -k @ delta, rtol=1e-5, atol=1e-9)
    assert np.linalg.norm(w + k @ delta) < 1e-4 * np.linalg.norm(w)


def test_spatial_spring_wrench_is_minus_energy_gradient() -> None:
    s = imp.SpatialSpring(k_t=K_T, k_o=K_O, k_c=K_C)
    x = exp_se3(np.array([0.05, -0.03, 0.02, 0.4, -0.3, 0.2]))
    h = 1e-6
    grad = np.zeros(6)
    for i in range(6):
        e = np.zeros(6)
        e[i] = h
        # Body-twist displacement of the tip: X_DT · exp(δ).
        grad[i] = (s.energy(x @ exp_se3(e)) - s.energy(x @ exp_se3(-e))) / (2 * h)
    np.testing.assert_allclose(s.wrench(x), -grad, rtol=1e-6, atol=1e-8)
    assert s.energy(np.eye(4)) == 0.0


def test_geometric_spring_wrench_is_minus_energy_gradient() -> None:
    s = imp.GeometricSpring(k_p=[300.0, 200.0, 100.0], k_o=[10.0, 6.0, 3.0])
    x_wr = exp_se3(np.array([0.1, 0.2, 0.3, 0.2, -0.1, 0.4]))
    x_wd = exp_se3(np.array([0.15, 0.1, 0.35, -0.3, 0.2, 0.1]))
    h = 1e-6
    grad = np.zeros(6)
    for i in range(6):
        e = np.zeros(6)
        e[i] = h
        # Rigid displacement of Σ_r about its own origin, world axes.
        def moved(d: np.ndarray) -> np.ndarray:
            y = x_wr.copy()
            y[:3, :3] = exp_se3(np.r_[0, 0, 0, d[3:]])[:3, :3] @ x_wr[:3, :3]
            y[:3, 3] = x_wr[:3, 3] + d[:3]
            return y
        grad[i] = (s.energy(moved(e), x_wd) - s.energy(moved(-e), x_wd)) / (2 * h)
    np.testing.assert_allclose(s.wrench(x_wr, x_wd), -grad, rtol=1e-6, atol=1e-8)
