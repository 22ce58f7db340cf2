"""E1 (seed 000 Fig. 9): hydraulic stiffness over the stroke, read from the
HydraulicActuator FMU's hydraulic_stiffness output at each start position."""

import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from fmpy import simulate_fmu

from report_figure import save as save_figure


def stiffness_map(fmu: str, n: int = 41):
    xs = np.linspace(0.0, 0.08, n)
    k = []
    for x in xs:
        r = simulate_fmu(fmu, stop_time=1e-4, step_size=1e-4, start_values={"position_start": x},
                         output=["hydraulic_stiffness"])
        k.append(r["hydraulic_stiffness"][0])
    return xs, np.array(k)


def main(fmu: str, out: str) -> None:
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    xs, k = stiffness_map(fmu)
    with open(out_dir / "e1_stiffness.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["position_m", "hydraulic_stiffness_N_per_m"])
        w.writerows(zip(xs, k))
    fig, ax = plt.subplots(figsize=(5, 3.2))
    ax.plot(xs * 1e3, k, "b-")
    ax.set_xlabel("piston position [mm]")
    ax.set_ylabel("hydraulic stiffness [N/m]")
    ax.set_title("E1: hydraulic stiffness over the stroke (seed 000 Fig. 9)")
    ax.grid(True)
    i = int(np.argmin(k))
    ax.annotate(f"min {k[i]:.3g} N/m", (xs[i] * 1e3, k[i]), textcoords="offset points", xytext=(0, 15), ha="center")
    fig.tight_layout()
    save_figure(fig, out_dir / "e1_stiffness.png", dpi=120)
    ok = 0.85e7 <= k.min() <= 0.95e7 and k[0] > k[i] and k[-1] > k[i]
    print(f"E1: minimum stiffness {k.min():.4g} N/m at x = {xs[i] * 1e3:.1f} mm: "
          f"{'criterion holds' if ok else 'CRITERION FAILS'}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
