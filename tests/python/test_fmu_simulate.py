"""fmpy runs the FMU (ME with CVode and Euler, CS) and the results match closed forms."""

import numpy as np
from fmpy import simulate_fmu

from conftest import COM, G, J_COM, MARKER2

V0 = 1.0  # initial speed along global x, m/s


def free_fall(fmu_path, extra_start=None, **kw):
    return simulate_fmu(
        fmu_path,
        stop_time=1.0,
        output_interval=0.01,
        start_values={"R_dot0[1]": V0, **(extra_start or {})},
        output=["marker[1].position[1]", "marker[1].position[3]", "marker[2].position[3]", "marker[1].velocity[3]"],
        **kw,
    )


def test_me_cvode_free_fall(fmu_path):
    r = free_fall(fmu_path, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-8)
    t = r["time"]
    # CVode's BDF starts at order 1, so a quadratic is not integrated exactly: its error is
    # of the order of the tolerance times the nominal (1e-8 x 0.1 m), integrated over 100 steps.
    assert np.max(np.abs(r["marker[1].position[3]"] - 0.5 * G * t**2)) < 1e-6
    assert np.max(np.abs(r["marker[1].position[1]"] - V0 * t)) < 1e-9
    # The marker 0.3 m along the body axis falls with the frame (no rotation under gravity).
    assert np.max(np.abs(r["marker[2].position[3]"] - r["marker[1].position[3]"])) < 1e-9


def test_me_euler_free_fall_matches_discrete_closed_form(fmu_path):
    r = free_fall(fmu_path, fmi_type="ModelExchange", solver="Euler")
    t = r["time"]
    h = 0.01
    # Explicit Euler (one step per output interval) on z'' = g: v_n is exact, and
    # z_n = sum h v_k = g h^2 n (n-1) / 2 = g t (t - h) / 2. Only round-off remains.
    assert np.max(np.abs(r["marker[1].position[3]"] - 0.5 * G * t * (t - h))) < 1e-12
    assert np.max(np.abs(r["marker[1].velocity[3]"] - G * t)) < 1e-12


def test_cs_free_fall_is_exact(fmu_path):
    # SDIRK2 is exact for a quadratic solution (second order, consistent stage times).
    # Internal step 3 ms does not divide the 10 ms communication step: the last internal
    # step is shortened to 1 ms, and the result is still exact at every communication point.
    r = free_fall(fmu_path, fmi_type="CoSimulation", extra_start={"solver.step": 3e-3})
    t = r["time"]
    assert np.allclose(t, np.arange(101) * 0.01, rtol=0, atol=1e-12)
    assert np.max(np.abs(r["marker[1].position[3]"] - 0.5 * G * t**2)) < 1e-11
    assert np.max(np.abs(r["marker[1].position[1]"] - V0 * t)) < 1e-12


MOMENT = 0.05  # N m about global z
ALPHA = MOMENT / J_COM[2]  # 1 rad/s^2 about the centre of mass


def spin_up(fmu_path, **kw):
    inputs = np.array([(0.0, MOMENT), (2.0, MOMENT)], dtype=[("time", np.float64), ("marker[1].moment[3]", np.float64)])
    return simulate_fmu(
        fmu_path,
        stop_time=1.5,
        output_interval=0.01,
        start_values={"g[3]": 0.0},
        input=inputs,
        output=["marker[1].position[1]", "marker[1].position[2]", "marker[2].position[1]", "marker[2].position[2]",
                "marker[1].angular_velocity[3]", "marker[2].rotation[1,1]", "marker[2].rotation[3,2]"],
        **kw,
    )


def check_spin_up(r, tol):
    """A pure moment spins the body about its fixed centre of mass: phi = alpha t^2 / 2;
    the frame origin (marker 1) is at c - A(phi) c_bar, marker 2 at c + A(phi) (x2 - c_bar)."""
    t = r["time"]
    phi = 0.5 * ALPHA * t**2
    c = COM[0]
    arm = MARKER2[0] - COM[0]
    assert np.max(np.abs(r["marker[1].position[1]"] - (c - c * np.cos(phi)))) < tol
    assert np.max(np.abs(r["marker[1].position[2]"] - (-c * np.sin(phi)))) < tol
    assert np.max(np.abs(r["marker[2].position[1]"] - (c + arm * np.cos(phi)))) < tol
    assert np.max(np.abs(r["marker[2].position[2]"] - arm * np.sin(phi))) < tol
    assert np.max(np.abs(r["marker[1].angular_velocity[3]"] - ALPHA * t)) < 10 * tol
    # Marker 2 frame = A(phi) rot_x(90 deg): entry (1,1) = cos phi, entry (3,2) = 1.
    assert np.max(np.abs(r["marker[2].rotation[1,1]"] - np.cos(phi))) < 10 * tol
    assert np.max(np.abs(r["marker[2].rotation[3,2]"] - 1.0)) < 1e-12


def test_cs_constant_moment(fmu_path):
    # SDIRK2 with h = 1 ms: global error O(h^2) ~ 1e-7 on an angle of 1.1 rad; 1e-6 m bound.
    check_spin_up(spin_up(fmu_path, fmi_type="CoSimulation"), 1e-6)


def test_me_cvode_constant_moment(fmu_path):
    # CVode at rtol 1e-9: errors ~1e-8 of the 0.1 m / 100 rad/s nominal scales.
    check_spin_up(spin_up(fmu_path, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-9), 1e-6)


def test_cs_internal_step_converges_at_second_order(fmu_path):
    """Halving the internal step divides the spin-up error by about 4 (SDIRK2 is order 2)."""
    def err(step):
        inputs = np.array([(0.0, MOMENT), (2.0, MOMENT)], dtype=[("time", np.float64), ("marker[1].moment[3]", np.float64)])
        r = simulate_fmu(fmu_path, fmi_type="CoSimulation", stop_time=1.5, output_interval=0.05,
                         start_values={"g[3]": 0.0, "solver.step": step}, input=inputs,
                         output=["marker[2].position[2]"])
        phi = 0.5 * ALPHA * r["time"] ** 2
        return np.max(np.abs(r["marker[2].position[2]"] - (MARKER2[0] - COM[0]) * np.sin(phi)))
    e1, e2 = err(0.01), err(0.005)
    assert 3.0 < e1 / e2 < 5.0, (e1, e2)
