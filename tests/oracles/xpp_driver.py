"""Run XPPAUT's AUTO (the xpplab package, GPL-2.0-or-later) on an ``.ode`` file, in its
own process, and print one JSON object: the Hopf point of the straight-running branch in
the parameter ``v`` and the last cycle of the branch from it.

    python tests/oracles/xpp_driver.py MODEL.ode VARIABLE V_FROM V_TO V_CYCLES NTST

Run only by tests/oracles/test_xpp_oracle.py as a subprocess: lgdyn never imports
xpplab, and this script imports nothing of lgdyn.  The cycle's amplitude is the
largest ``|VARIABLE|`` over AUTO's own orbit (its NTST*NCOL + 1 collocation points),
refined by the parabola through the three samples about the peak (the sampled maximum
alone is low by up to ``A (1 - cos(pi / (NTST NCOL)))``).
"""

from __future__ import annotations

import json
import sys

import numpy as np
import xpplab


def refined_peak(values: np.ndarray) -> float:
    """The largest ``|values|`` of a periodic sample (first = last point), by the
    parabola through the largest sample and its two neighbours."""
    signal = np.abs(values[:-1])
    i = int(np.argmax(signal))
    left, mid, right = signal[i - 1], signal[i], signal[(i + 1) % len(signal)]
    curvature = left - 2.0 * mid + right
    return float(mid - 0.125 * (right - left) ** 2 / curvature) if curvature < 0 else float(mid)


def main(path: str, variable: str, start: float, stop: float, cycles_to: float,
         ntst: int) -> dict[str, object]:
    model = xpplab.load(path)
    steady = model.auto.equilibria("v", ds=0.1, dsmax=1.0, parmin=start, parmax=stop,
                                   nmax=2000, ntst=ntst)
    hopf = steady.first("HB")
    cycles = model.auto.continue_from(hopf, "periodic", ntst=ntst, ds=0.05, dsmax=0.5,
                                      parmax=cycles_to, nmax=4000, npr=100000)
    last = cycles.points[-1]
    orbit = model.auto.orbit(last)
    name = variable.upper()
    return {
        "hopf": float(hopf.value),
        "hopf_type": hopf.type,
        "special": [[p.type, float(p.value)] for p in cycles.special()],
        "cycle": {"param": float(last.value), "type": last.type, "period": float(last.period),
                  "stable": bool(last.stable), "sampled_peak": float(last.umax[name]),
                  "peak": refined_peak(np.asarray(orbit[name])),
                  "samples": len(orbit.t)},
    }


if __name__ == "__main__":
    arguments = sys.argv[1:]
    print(json.dumps(main(arguments[0], arguments[1], float(arguments[2]), float(arguments[3]),
                          float(arguments[4]), int(arguments[5]))))
