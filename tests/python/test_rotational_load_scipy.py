"""RotationalLoad with gravity (the packaged archive in fmpy) against an
independent tight integration of the same pendulum equation by scipy:
J theta'' = tau - B theta' - K (theta - theta_0) - G sin(theta - theta_down)."""

import math

import numpy as np
from fmpy import simulate_fmu
from scipy.integrate import solve_ivp

from conftest import fmu_path


def test_rotational_load_with_gravity_matches_scipy():
    j, b, k, g, theta0, down, tau = 0.2, 0.05, 3.0, 12.0, 0.4, -math.pi / 2, 2.5
    r = simulate_fmu(str(fmu_path("RotationalLoad")), stop_time=3.0, output_interval=1e-3,
                     step_size=1e-4,
                     start_values={"inertia": j, "damping": b, "stiffness": k,
                                   "gravity_torque": g, "angle_start": theta0,
                                   "angle_down": down, "torque": tau},
                     output=["angle", "angular_velocity", "angular_acceleration"])
    t = r["time"]

    def rhs(_, y):
        acc = (tau - b * y[1] - k * (y[0] - theta0) - g * math.sin(y[0] - down)) / j
        return [y[1], acc]

    ref = solve_ivp(rhs, (0.0, t[-1]), [theta0, 0.0], method="DOP853", t_eval=t,
                    rtol=1e-13, atol=1e-14)
    assert ref.success
    acc = np.array([rhs(0, y)[1] for y in ref.y.T])
    errors = []
    for name, want in (("angle", ref.y[0]), ("angular_velocity", ref.y[1]),
                       ("angular_acceleration", acc)):
        span = np.ptp(want)
        err = np.max(np.abs(r[name] - want)) / span
        errors.append(err)
        print(f"RotationalLoad with gravity against scipy DOP853: {name} {err:.1e} of range")
    assert np.ptp(ref.y[0]) > 1.0, "the load swings through a large angle (the sine matters)"
    assert max(errors) < 1e-10
