"""Do loudness and the clunk indices rank the 000 idle-inertia variants alike? (issue 15)

Reads the results.json of a ``seed000_idle_inertia_*`` sweep (metrics clunk and sound) and prints,
per gear-engagement and cross-shift window, Spearman's rank correlation over the variants between
the maximum loudness (ISO 532-1, time-varying) and the peak-to-peak / RMS housing acceleration
magnitude, and between N5 and the RMS, with each metric's ranking of the variants (0 = first
parameter value, loudest / largest first).

    tools/ros_env.sh transmission-sim sweep --study config/studies/seed000_idle_inertia_upshift.yaml --out /tmp/up
    tools/ros_env.sh python tools/seed000_sound_ranking.py /tmp/up/results.json
"""

from __future__ import annotations

import json
import sys

import numpy as np
from scipy.stats import spearmanr

KINDS = ("gear_engagement", "cross_shift")


def main(path: str) -> None:
    points = sorted(json.load(open(path))["points"], key=lambda r: r["index"])
    windows = [k[len("sound."): -len(".loudness_max_sone")] for k in points[0]["metrics"]
               if k.startswith("sound.") and k.endswith(".loudness_max_sone") and k.split(".")[1].split(":")[0] in KINDS]
    print(f"{'window':<24} {'rho(Nmax,p2p)':>13} {'rho(Nmax,RMS)':>13} {'rho(N5,RMS)':>11}   ranking by Nmax | p2p | RMS")
    for w in windows:
        def col(key: str) -> np.ndarray:
            return np.array([p["metrics"][key] for p in points], dtype=float)

        nmax, n5 = col(f"sound.{w}.loudness_max_sone"), col(f"sound.{w}.loudness_n5_sone")
        p2p, rms = col(f"clunk.{w}.p1_mag.peak_to_peak_m_s2"), col(f"clunk.{w}.p1_mag.rms_m_s2")
        rank = " | ".join("".join(str(i) for i in np.argsort(-v)) for v in (nmax, p2p, rms))
        print(f"{w:<24} {spearmanr(nmax, p2p).statistic:13.2f} {spearmanr(nmax, rms).statistic:13.2f} "
              f"{spearmanr(n5, rms).statistic:11.2f}   {rank}")


if __name__ == "__main__":
    main(sys.argv[1])
