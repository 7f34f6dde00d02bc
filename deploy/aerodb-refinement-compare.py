#!/usr/bin/python3
"""Markdown comparison of the refinement loop's two rounds (deploy/aerodb-refinement.sh): the error of each base
coefficient on the test cases (the held-out cases of round 2, which round 1 held out too), for EHK and CFD alone,
before and after the advised cases were added. Round 1 also held out the advised cases (it had not seen them);
they are left out of the comparison, matched by site.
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
    return report, {t["table"][:-2]: t for t in report["tables"] if t["table"].endswith("_0")}


def by_site(table):
    """site (alpha, beta deg, rounded to 0.01) -> held-out point"""
    return {tuple(round(math.degrees(v), 2) for v in p["x"]): p for p in table.get("holdout_points", [])}


def rmse(errors):
    return math.sqrt(sum(e * e for e in errors) / len(errors)) if errors else None


def fmt(x):
    return "-" if x is None else f"{x:.4f}"


def change(x, y):
    return "-" if x in (None, 0) or y is None else f"{100 * (y - x) / x:+.0f} %"


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    first_advice, r1_dir, r2_dir = sys.argv[1:]
    r1, t1 = base_tables(r1_dir)
    r2, t2 = base_tables(r2_dir)
    advice_then = load(first_advice)["cases"]
    advice_now = [c["case_id"] for c in load(Path(r1_dir) / "cfd_advice.json")["cases"]]
    advised = [(c["alpha_deg"], c["beta_deg"]) for c in advice_then]
    coefficients = [c for c in t1 if c in t2]
    test_sites = sorted(by_site(next(iter(t2.values()))))
    print("# The refinement loop, run once: held-out error before and after the advised CFD cases\n")
    print(f"Round 1 trained on {next(iter(t1.values()))['high_samples']} CFD cases, round 2 on "
          f"{next(iter(t2.values()))['high_samples']} (round 1's and the advised ones). Both are tested on the same "
          f"{len(test_sites)} cases of the Latin hypercube, which neither trained on.\n")
    print("Advised by round 1: " + ", ".join(f"`{c['case_id']}`" for c in advice_then) + ".")
    if advice_now != [c["case_id"] for c in advice_then]:
        print("\n**Round 1 retrained on the same cases advised differently now:** " + ", ".join(advice_now) + ".")

    def errors(tables, coefficient, sites, key):
        points = by_site(tables[coefficient])
        missing = [s for s in sites if s not in points]
        if missing:
            sys.exit(f"aerodb-refinement-compare: {coefficient}: no held-out point at {missing}")
        return [points[s][key] - points[s]["hf"] for s in sites if points[s][key] is not None]

    print("\nRMSE on the test cases:\n")
    print("| coefficient | EHK round 1 | EHK round 2 | change | CFD alone round 1 | CFD alone round 2 | change | LOO EHK round 1 | LOO EHK round 2 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for c in coefficients:
        e1, e2 = rmse(errors(t1, c, test_sites, "fused")), rmse(errors(t2, c, test_sites, "fused"))
        h1, h2 = rmse(errors(t1, c, test_sites, "hf_alone")), rmse(errors(t2, c, test_sites, "hf_alone"))
        print(f"| {c} | {fmt(e1)} | {fmt(e2)} | {change(e1, e2)} | {fmt(h1)} | {fmt(h2)} | {change(h1, h2)} | "
              f"{fmt(t1[c]['loo_rmse'])} | {fmt(t2[c]['loo_rmse'])} |")

    print("\nEach test case: distance to the nearest advised site, and the error of EHK (round 1 -> round 2):\n")
    print("| case (alpha, beta deg) | nearest advised (deg) | " + " | ".join(coefficients) + " |")
    print("|---|---|" + "---|" * len(coefficients))
    for s in test_sites:
        near = min(math.dist(s, a) for a in advised)
        cells = []
        for c in coefficients:
            p1, p2 = by_site(t1[c])[s], by_site(t2[c])[s]
            cells.append(f"{p1['fused'] - p1['hf']:+.4f} -> {p2['fused'] - p2['hf']:+.4f}")
        print(f"| {s[0]:.2f}, {s[1]:.2f} | {near:.1f} | " + " | ".join(cells) + " |")
    far = [s for s in test_sites if min(math.dist(s, a) for a in advised) > 2.0]
    if 0 < len(far) < len(test_sites):
        print(f"\nOn the {len(far)} test cases more than 2 deg from every advised site (RMSE, round 1 -> round 2): " +
              ", ".join(f"{c} {fmt(rmse(errors(t1, c, far, 'fused')))} -> {fmt(rmse(errors(t2, c, far, 'fused')))}"
                        for c in coefficients) + ".")

    sources = []
    for t in t2.values():
        for e in t["holdout_low_alone"]:
            if e["source"] not in sources:
                sources.append(e["source"])
    print("\nRound 2 on the test cases beside each source alone (RMSE):\n")
    print("| coefficient | EHK | CFD alone | " + " | ".join(f"{s} alone" for s in sources) + " |")
    print("|---|---|---|" + "---|" * len(sources))
    for c in coefficients:
        t = t2[c]
        alone = {e["source"]: e["rmse"] for e in t["holdout_low_alone"]}
        print(f"| {c} | {fmt(t['holdout_rmse'])} | {fmt(t['holdout_high_only_rmse'])} | "
              + " | ".join(fmt(alone.get(s)) for s in sources) + " |")
    print(f"\nCommands: `{r1['command']}`; `{r2['command']}`.")


if __name__ == "__main__":
    main()
