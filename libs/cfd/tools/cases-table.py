#!/usr/bin/python3
"""Markdown table of the finished CFD cases (data/aero/cfd/cases/*.json, docs/CFD.md "Campaign results"): site,
why it was run (campaign plan or a training's advice), status, the window's spread in CL, wall time and the six
coefficients. Run from the repository root:
  libs/cfd/tools/cases-table.py [ADVICE.json ...]      (advice files name the advised cases)"""
import glob
import json
import sys


def main():
    plan = {c["case_id"]: i for i, c in enumerate(json.load(open("data/aero/cfd/campaign_plan.json"))["cases"])}
    advised = {}
    for path in sys.argv[1:]:
        try:
            for c in json.load(open(path))["cases"]:
                advised.setdefault(c["case_id"], path)
        except (OSError, ValueError, KeyError) as e:
            sys.exit(f"cases-table: {path}: {e}")
    rows = []
    for path in sorted(glob.glob("data/aero/cfd/cases/*.json")):
        j = json.load(open(path))
        cid = j["case_id"]
        if cid in plan:
            origin = f"plan #{plan[cid] + 1}"
        elif cid in advised:
            origin = "advised"
        else:
            origin = "other"
        spread = j["convergence"]["stats"]["CL"]["max_minus_min"]
        c = j["coefficients"]
        rows.append((plan.get(cid, 100), j["alpha_deg"], j["beta_deg"], origin, j["status"], spread, j["wall_time_s"], c))
    rows.sort(key=lambda r: (r[0], r[1], r[2]))
    print("| alpha, beta (deg) | why | status | CL spread over the window | wall (s) | CL | CD | Cm | CY | Cl | Cn |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for _, a, b, origin, status, spread, wall, c in rows:
        print(f"| {a:.2f}, {b:.2f} | {origin} | {status} | {spread:.1e} | {wall:.0f} | {c['CL']:.4f} | {c['CD']:.4f} | "
              f"{c['Cm']:.4f} | {c['CY']:.4f} | {c['Cl']:.4f} | {c['Cn']:.4f} |")


if __name__ == "__main__":
    main()
