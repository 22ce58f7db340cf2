"""LoadMass and HydraulicPowerUnit in fmpy (simulate_fmu, the packaged
archives): the mass against the closed-form step response of a
mass-spring-damper, the power unit's steady start and its pressure rate,
both against formulas written out here."""

import math

import numpy as np
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import fmu_path

P_ATM = 101325.0
LPM = 1.0 / 60000.0


def test_fmpy_validation_reports_no_problem():
    for name in ("LoadMass", "HydraulicPowerUnit"):
        assert validate_fmu(str(fmu_path(name))) == [], name


def test_load_mass_step_response_is_the_closed_form():
    # M z'' + B z' + K z = F from rest: underdamped, K = 1e5 N/m.
    m, b, k, f, x0 = 50.0, 700.0, 1e5, 250.0, 0.04
    r = simulate_fmu(str(fmu_path("LoadMass")), stop_time=0.5, output_interval=1e-4,
                     start_values={"stiffness": k, "external_force": f},
                     output=["position", "velocity"])
    t = r["time"]
    wn = math.sqrt(k / m)
    zeta = b / (2 * math.sqrt(k * m))
    sigma, wd = zeta * wn, wn * math.sqrt(1 - zeta ** 2)
    e = np.exp(-sigma * t)
    z = f / k * (1 - e * (np.cos(wd * t) + sigma / wd * np.sin(wd * t)))
    v = f / k * e * wn ** 2 / wd * np.sin(wd * t)
    err_x = np.max(np.abs(r["position"] - x0 - z)) / np.max(np.abs(z))
    err_v = np.max(np.abs(r["velocity"] - v)) / np.max(np.abs(v))
    print(f"fmpy LoadMass against the closed form: position {err_x:.1e}, velocity {err_v:.1e}")
    assert err_x < 1e-10 and err_v < 1e-10


def test_power_unit_starts_steady_and_falls_at_the_capacitance_rate():
    path = str(fmu_path("HydraulicPowerUnit"))
    steady = 16e6 + 1.6667e-4 / 1e-9
    r = simulate_fmu(path, stop_time=0.3, output=["supply_pressure", "relief_flow"])
    assert np.allclose(r["supply_pressure"], steady, rtol=1e-9, atol=0)
    # 20 l/min against the pump's 10: once the relief valve has closed,
    # p' = (Q_pump - Q_d) / (V_line/beta + dV_oil/dp).
    q_d, h = 20 * LPM, 1e-4
    r = simulate_fmu(path, stop_time=0.5, output_interval=h, start_values={"supply_flow": q_d},
                     output=["supply_pressure", "accumulator_oil_volume"])
    p = r["supply_pressure"]
    p0 = 10e6 + P_ATM

    def v_oil(q):
        return 5e-4 * (1 - (p0 / (q + P_ATM)) ** (1 / 1.4)) if q + P_ATM > p0 else 0.0

    k = int(np.argmax(p < 13e6))
    rate = (p[k + 1] - p[k - 1]) / (2 * h)
    c = 1e-4 / 1.3e9 + (v_oil(p[k] + 10) - v_oil(p[k] - 10)) / 20
    expected = (1.6667e-4 - q_d) / c
    print(f"fmpy HydraulicPowerUnit at {p[k] * 1e-5:.2f} bar: p' = {rate:.6e}, formula {expected:.6e}")
    assert abs(rate - expected) < 0.01 * abs(expected)
    assert abs(r["accumulator_oil_volume"][k] - v_oil(p[k])) < 1e-15
