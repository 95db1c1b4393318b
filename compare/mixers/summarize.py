"""One line per mixer run: grains, run time, the power balance over the second half of
the run (the walls' mean power, the contacts' mean dissipation and the bed's energy change:
the first is the sum of the other two), Lacey's index at the end and the mixing time, and for drums the
Froude number and the dynamic angle of repose. Reads the run folders given.

Where a run fitted the Markov mixing model (measures.markov), the columns of its report
(markov.json, a refit by `mixdem markov`, where present; else run.json's report.markov)
follow: the predicted mixing time with its bootstrap band, the DEM's on the model's cells,
the RMS difference of the two indices, whether the Chapman-Kolmogorov tests passed, and
the number of warnings.

Usage: python3 compare/mixers/summarize.py RUN_DIR... > compare/mixers/summary.csv
"""
import csv
import json
import sys
from pathlib import Path


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


dirs = list(map(Path, sys.argv[1:]))
markov = any("markov" in json.load(open(d / "run.json"))["report"] for d in dirs)
print("run,grains,wall_s,t_end_s,window_s,wall_power_W,dissipation_W,dissipation_vs_power_pct,"
      "energy_change_W,lacey_end,mixing_time_s,froude,angle_deg"
      + (",markov_frame,markov_tau_s,mixing_time_predicted_s,predicted_low_s,predicted_high_s,"
         "mixing_time_dem_same_cells_s,markov_rms_vs_dem,markov_ck,markov_warnings" if markov else ""))


def opt(v, f="%.2f"):
    return "" if v is None else f % v


def markov_columns(rep, d):
    m = json.load(open(d / "markov.json")) if (d / "markov.json").exists() else rep.get("markov")
    if m is None or "error" in m:
        return ",,,,,,,," + ("error" if m else "")
    ck = m["checks"]["chapman_kolmogorov"]
    verdict = ("pass" if all(c["pass"] for c in ck) else "fail") if ck else "n/a"
    lo, hi = m["mixing_time_band_s"]
    return (f",{m['frame']},{m['tau_s']:.3f},{opt(m['mixing_time_predicted_s'])},{opt(lo)},{opt(hi)},"
            f"{opt(m['mixing_time_dem_s'])},{opt(m['rms_vs_dem'], '%.3f')},{verdict},{len(m['warnings'])}")


for d in dirs:
    run = json.load(open(d / "run.json"))
    rep = run["report"]
    t_end = rep["time_s"]
    t0 = t_end / 2
    energy = [r for r in rows(d / "energy.csv") if float(r["t_s"]) > t0]
    p = sum(float(r["wall_power_W"]) for r in energy) / len(energy)
    dis = sum(float(r["dissipation_W"]) for r in energy) / len(energy)
    # the rest of the balance: the bed's (kinetic + potential) energy change over the window
    e = lambda r: float(r["ke_J"]) + float(r["pe_grav_J"])
    before = [r for r in rows(d / "energy.csv") if float(r["t_s"]) <= t0][-1]
    de = (e(energy[-1]) - e(before)) / (float(energy[-1]["t_s"]) - float(before["t_s"]))
    mixing = rows(d / "mixing.csv")
    lacey = mixing[-1]["lacey"] if mixing else ""
    fr = angle = ""
    if (d / "drum.csv").exists():
        drum = [r for r in rows(d / "drum.csv") if float(r["t_s"]) > t0]
        if drum:
            fr = drum[-1]["froude"]
            angle = "%.1f" % (sum(float(r["angle_deg"]) for r in drum) / len(drum))
    mt = rep.get("mixing_time_s")
    print(f"{d.name},{run['counts']['grains']},{rep['wall_s']:.0f},{t_end:.2f},{t_end - t0:.2f},"
          f"{p:.4g},{dis:.4g},{100 * (dis / p - 1):+.2f},{de:+.3g},{float(lacey):.3f},"
          f"{'' if mt is None else '%.2f' % mt},{fr and '%.3f' % float(fr)},{angle}"
          + (markov_columns(rep, d) if markov else ""))
