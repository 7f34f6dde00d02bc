#!/usr/bin/python3
"""Markdown comparison of the refinement loop's two rounds (deploy/aerodb-refinement.sh): the held-out RMSE of
each base coefficient on the test cases, for EHK and CFD alone, before and after the advised cases were added.
Usage: aerodb-refinement-compare.py FIRST_ADVICE ROUND1_DIR ROUND2_DIR"""
import json
import math
import sys
from pathlib import Path


def load(path):
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError) as e:
        sys.exit(f"aerodb-refinement-compare: {path}: {e}")


def base_tables(report_dir):
    report = load(Path(report_dir) / "report.json")
    return report, {t["table"]: t for t in report["tables"] if t["table"].endswith("_0")}


def fmt(x):
    return "-" if x is None else f"{x:.4f}"


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    first_advice, r1_dir, r2_dir = sys.argv[1:]
    r1, t1 = base_tables(r1_dir)
    r2, t2 = base_tables(r2_dir)
    advice_then = [c["case_id"] for c in load(first_advice)["cases"]]
    advice_now = [c["case_id"] for c in load(Path(r1_dir) / "cfd_advice.json")["cases"]]
    print("# The refinement loop, run once: held-out error before and after the advised CFD cases\n")
    print(f"Round 1 trained on {next(iter(t1.values()))['high_samples']} CFD cases, round 2 on "
          f"{next(iter(t2.values()))['high_samples']} (round 1's and the advised ones). Both are tested on the same "
          f"{next(iter(t2.values()))['holdout_samples']} held-out cases of the Latin hypercube, which neither trained on.\n")
    print("Advised by round 1: " + ", ".join(f"`{c}`" for c in advice_then) + ".")
    if advice_now != advice_then:
        print("\n**Round 1 retrained on the same cases advised differently now:** " + ", ".join(advice_now) + ".")
    print("\n| coefficient | held-out RMSE EHK round 1 | round 2 | change | CFD alone round 1 | round 2 | change | LOO EHK round 1 | round 2 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name in t1:
        a, b = t1[name], t2.get(name)
        if b is None:
            continue

        def change(x, y):
            return "-" if x in (None, 0) or y is None else f"{100 * (y - x) / x:+.0f} %"

        print(f"| {name[:-2]} | {fmt(a['holdout_rmse'])} | {fmt(b['holdout_rmse'])} | "
              f"{change(a['holdout_rmse'], b['holdout_rmse'])} | {fmt(a['holdout_high_only_rmse'])} | "
              f"{fmt(b['holdout_high_only_rmse'])} | {change(a['holdout_high_only_rmse'], b['holdout_high_only_rmse'])} | "
              f"{fmt(a['loo_rmse'])} | {fmt(b['loo_rmse'])} |")
    # Per test case: where it is, how close the advice came to it, and each coefficient's error in both rounds.
    advised = [(c["alpha_deg"], c["beta_deg"]) for c in load(first_advice)["cases"]]
    points = {}
    for name in t1:
        if name not in t2:
            continue
        for p1, p2 in zip(t1[name].get("holdout_points", []), t2[name].get("holdout_points", [])):
            site = tuple(round(math.degrees(v), 2) for v in p1["x"])
            points.setdefault(site, {})[name[:-2]] = (p1["hf"], p1["fused"] - p1["hf"], p2["fused"] - p2["hf"])
    if points:
        coefficients = list(next(iter(points.values())).keys())
        print("\nEach held-out case: distance to the nearest advised site, and the error of EHK (round 1 -> round 2):\n")
        print("| case (alpha, beta deg) | nearest advised (deg) | " + " | ".join(coefficients) + " |")
        print("|---|---|" + "---|" * len(coefficients))
        for site, errs in sorted(points.items()):
            near = min(math.dist(site, a) for a in advised)
            cells = [f"{errs[c][1]:+.4f} -> {errs[c][2]:+.4f}" if c in errs else "-" for c in coefficients]
            print(f"| {site[0]:.2f}, {site[1]:.2f} | {near:.1f} | " + " | ".join(cells) + " |")
        far = [s for s in points if min(math.dist(s, a) for a in advised) > 2.0]
        if len(far) < len(points):
            print(f"\nOver the {len(far)} held-out cases more than 2 deg from every advised site (RMSE, round 1 -> round 2):\n")
            print("| coefficient | EHK round 1 | EHK round 2 |")
            print("|---|---|---|")
            for c in coefficients:
                e1 = [points[s][c][1] for s in far if c in points[s]]
                e2 = [points[s][c][2] for s in far if c in points[s]]
                if e1:
                    r = lambda e: math.sqrt(sum(x * x for x in e) / len(e))
                    print(f"| {c} | {r(e1):.4f} | {r(e2):.4f} |")

    sources = []
    for t in t2.values():
        for e in t["holdout_low_alone"]:
            if e["source"] not in sources:
                sources.append(e["source"])
    print("\nRound 2 on the held-out cases beside each source alone (RMSE):\n")
    print("| coefficient | EHK | CFD alone | " + " | ".join(f"{s} alone" for s in sources) + " |")
    print("|---|---|---|" + "---|" * len(sources))
    for name, t in t2.items():
        alone = {e["source"]: e["rmse"] for e in t["holdout_low_alone"]}
        print(f"| {name[:-2]} | {fmt(t['holdout_rmse'])} | {fmt(t['holdout_high_only_rmse'])} | "
              + " | ".join(fmt(alone.get(s)) for s in sources) + " |")
    print(f"\nCommands: `{r1['command']}`; `{r2['command']}`.")


if __name__ == "__main__":
    main()
