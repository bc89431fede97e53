"""DeltaLCA benchmarks: parse time per board, inventory time, the comparison program's solve time against
the number of parts (synthetic inventories up to 600 parts), and automatic coverage for every board pair.
Reads ../shared/data/pcb; run by `make bench`.

Figures to beat (seed 3.2.3 / shared/reference/deltalca.md): about 0.5 s for 40–50 parts (the published
tool: 0.7–1.6 s to build the model in Python, 30–75 s for the as-shipped CP-SAT on 2 cores); the paper's
automatic coverage 88 % of parts overall and 94 % of design B on the case study.
"""

from __future__ import annotations

import contextlib
import itertools
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
DATA = Path(os.environ.get("ECOFAB_PCB_DATA", REPO.parent / "shared" / "data" / "pcb"))


def timed(fn, repeat: int = 3):  # noqa: ANN001, ANN201
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def synthetic(n: int, seed: int, name: str):  # noqa: ANN201
    """A partial LCI of n parts: Board, NonICs, and n - 2 ICs / discretes with random attributes."""
    from ecofab.lca.inventory import LciPart, PartialLci

    rng = random.Random(seed)
    parts = [LciPart("Board", "board", "Board", "board", attrs={"area_mm2": rng.uniform(500, 5000),
                                                                "copper_layers": rng.choice([2, 4])},
                     cf=(0.001, 0.01, 0.05)),
             LciPart("NonICs", "nonics", "NonICs", "passives", passives={"resistor 0402": rng.randint(5, 80)},
                     unit_cf={"resistor 0402": (2e-5, 4e-5, 8e-5)}, cf=(0.001, 0.002, 0.004))]
    for k in range(n - 2):
        cls = rng.choice(["ic", "ic", "diode", "transistor", "connector", "led"])
        attrs = {}
        cf = None
        if cls == "ic":
            if rng.random() < 0.8:
                attrs["die_area_mm2"] = round(rng.uniform(0.5, 40), 2)
            if rng.random() < 0.5:
                attrs["node_nm"] = rng.choice([28, 40, 55, 90, 130, 180])
            if rng.random() < 0.2:
                v = rng.uniform(0.05, 1.0)
                cf = (0.5 * v, v, 2 * v)
        parts.append(LciPart(f"{name}{k}", "component", f"part{rng.randint(0, n)}", cls, attrs=attrs, cf=cf,
                             body_area_mm2=round(rng.uniform(0.5, 80), 2)))
    return PartialLci(name, parts)


def sweep(lcis: dict, db: dict, boards: list) -> None:  # noqa: C901
    """Every ordered pair of the fixture boards with no rule: the verdict and coverage before issue 37 (bench/data/
    lca_coverage_issue37_before.json, commit 4a0064a) and now, with a check that no decided pair contradicts the
    two boards' absolute intervals (a proof of A > B while A's estimate is wholly below B's), and the mean coverage
    at the tolerances 0.05 / 0.10 / 0.20."""
    from ecofab.console import native_stdout_silenced
    from ecofab.lca.compare import compare
    from ecofab.lca.designs import parse_design
    from ecofab.lca.inventory import enrich, footprint_estimate

    estimates = {p.stem: footprint_estimate(enrich(parse_design(p.read_bytes(), p.name), db), db)["total_kg"]
                 for p in boards}
    before_file = REPO / "bench" / "data" / "lca_coverage_issue37_before.json"
    before = {(r["a"], r["b"]): r for r in json.loads(before_file.read_text())["pairs"]}
    print("\nAutomatic verdict and coverage (no rules) of every ordered pair, before issue 37 (commit 4a0064a) and "
          "now. cov B: share of B covered when A > B is asked; overall: parts of A used or cancelled and of B "
          "covered, over all parts; est: the absolute central estimates, kg")
    print(f"{'A':<34} {'B':<34} {'before':>9} {'cov B':>6} {'now':>9} {'cov B':>6} {'overall':>8} {'est A':>6} "
          f"{'est B':>6}")
    study = ("arduino_UNOWiFiREV2V4.0", "sabogalc_Arduino_Leonardo", "arduino_MKRFox1200V2.0")
    covs, overall, verdicts, study_rows, contradictions, gained, lost = [], [], [], [], [], [], []
    for (na, la), (nb, lb) in itertools.permutations(lcis.items(), 2):
        with native_stdout_silenced():
            r = compare(la, lb)
        used_a = len(la.parts) - len(r.a_over_b.unmatched_x)
        share = (used_a + r.coverage_b * len(lb.parts)) / (len(la.parts) + len(lb.parts))
        covs.append(r.coverage_b)
        overall.append(share)
        verdicts.append(r.verdict)
        ea, eb = estimates[na], estimates[nb]
        # a proof holds over the factors' whole range: the larger's high end below the other's low end refutes it
        if (r.verdict == "A>B" and ea[2] < eb[0]) or (r.verdict == "B>A" and eb[2] < ea[0]):
            contradictions.append((na, nb, r.verdict))
        old = before.get((na, nb), {"verdict": "?", "coverage_b": float("nan")})
        if old["verdict"] == "undecided" and r.verdict != "undecided":
            gained.append((na, nb, r.verdict))
        if old["verdict"] != "undecided" and r.verdict != old["verdict"]:
            lost.append((na, nb, old["verdict"], r.verdict))
        row = (f"{na[:34]:<34} {nb[:34]:<34} {old['verdict']:>9} {old['coverage_b']:>6.0%} {r.verdict:>9} "
               f"{r.coverage_b:>6.0%} {share:>8.0%} {ea[1]:>6.2f} {eb[1]:>6.2f}")
        print(row)
        if na in study and nb in study:
            study_rows.append(row)
    count = {v: verdicts.count(v) for v in ("A>B", "B>A", "equal", "undecided")}
    old_count = {v: sum(1 for r in before.values() if r["verdict"] == v) for v in count}
    print("\nthe case study:")
    print("\n".join(study_rows))
    decided, old_decided = len(verdicts) - count["undecided"], len(before) - old_count["undecided"]
    print(f"all {len(covs)} ordered pairs: decided {decided} (before {old_decided}); verdicts now {count} (before "
          f"{old_count}); mean coverage of B {statistics.mean(covs):.1%} (before "
          f"{statistics.mean(r['coverage_b'] for r in before.values()):.1%}), overall {statistics.mean(overall):.0%} "
          "(paper: 94 % of B and 88 % overall on its three boards)")
    print(f"newly decided: {len(gained)}; decided before and not now: {len(lost)} {lost if lost else ''}")
    print(f"decided pairs contradicting the two boards' absolute intervals: {len(contradictions)} "
          f"{contradictions if contradictions else ''}")
    print("mean coverage of B by tolerance (no rule):", end="")
    for tol in (0.05, 0.10, 0.20):
        with native_stdout_silenced():
            results = [compare(la, lb, tolerance=tol) for (_, la), (_, lb) in itertools.permutations(lcis.items(), 2)]
        print(f"  {tol:.2f}: {statistics.mean(r.coverage_b for r in results):.1%} "
              f"({sum(1 for r in results if r.verdict != 'undecided')} decided)", end="")
    print()


def main() -> int:
    from ecofab.console import native_stdout_silenced as stdout_to_stderr
    from ecofab.lca.compare import compare
    from ecofab.lca.designs import parse_design
    from ecofab.lca.factors import load_factors
    from ecofab.lca.inventory import enrich, partial_lci

    boards = sorted(DATA.glob("eagle/*.brd")) + sorted(DATA.glob("kicad/*.kicad_pcb"))
    if not boards:
        print(f"bench_lca: no boards under {DATA} (set ECOFAB_PCB_DATA)")
        return 0
    db = load_factors()
    print("DeltaLCA: parse and inventory, per board (best of 3)")
    print(f"{'board':<48} {'parts':>5} {'excl':>5} {'area mm²':>9} {'L':>2} {'parse s':>8} {'LCI s':>7}")
    lcis = {}
    for path in boards:
        data = path.read_bytes()
        t_parse, d = timed(lambda data=data, path=path: parse_design(data, path.name))
        t_lci, lci = timed(lambda d=d: partial_lci(enrich(d, db), db))
        lcis[path.stem] = lci
        print(f"{path.name:<48} {len(d.parts):>5} {len(d.components) - len(d.parts):>5} {d.board.area_mm2:>9.0f} "
              f"{d.board.copper_layers:>2} {t_parse:>8.3f} {t_lci:>7.3f}")

    print("\nComparison program: solve time against parts (synthetic; A and B of n parts each, median of 5)")
    print(f"{'parts/side':>10} {'edges':>7} {'HiGHS s':>8} {'CBC s':>8}")
    for n in (10, 25, 50, 100, 200, 400, 600):
        row = {}
        for solver in ("highs", "cbc"):
            times, edges = [], 0
            for seed in range(5):
                a, b = synthetic(n, seed, "a"), synthetic(n, 100 + seed, "b")
                with stdout_to_stderr(), contextlib.redirect_stdout(sys.stderr):
                    t = time.perf_counter()
                    r = compare(a, b, claim="A>B", solver=solver)
                    times.append(time.perf_counter() - t)
                edges = len(r.edges)
            row[solver] = (statistics.median(times), edges)
        print(f"{n:>10} {row['highs'][1]:>7} {row['highs'][0]:>8.3f} {row['cbc'][0]:>8.3f}")

    print("\nThe whole `ecofab lca compare` of two KiCad boards, wall time from the shell (issue 22 goal < 0.5 s; "
          "KiCad parsing < 100 ms a board). Cold: a fresh data directory; cached: the designs read from the cache")
    kicad = sorted(DATA.glob("kicad/*.kicad_pcb"))
    if len(kicad) >= 2:
        import sexpdata

        from ecofab.lca.parse_kicad import _NOT_READ
        from ecofab.lca.sexp import read_board, read_sexp

        for path in kicad[:3]:
            text = path.read_text()
            items, _ = timed(lambda text=text: read_board(text, _NOT_READ))
            ours, _ = timed(lambda text=text: read_sexp(text))
            theirs, _ = timed(lambda text=text: sexpdata.loads(text), repeat=1)
            print(f"  {path.name:<44} read without tracks and zones {items:.3f} s, whole {ours:.3f} s "
                  f"(sexpdata {theirs:.3f} s)")
        a, b = kicad[0], kicad[1]
        with tempfile.TemporaryDirectory() as data_dir:
            env = {**os.environ, "ECOFAB_DATA_DIR": data_dir}
            for label in ("cold", "cached", "cached"):
                t = time.perf_counter()
                proc = subprocess.run([sys.executable, "-m", "ecofab.cli", "lca", "compare", str(a), str(b), "--json"],
                                      capture_output=True, text=True, env=env)
                wall = time.perf_counter() - t
                seconds = json.loads(proc.stdout)["seconds"] if proc.returncode == 0 else proc.stderr[-200:]
                print(f"  {a.name} vs {b.name}, {label}: {wall:.2f} s wall; in the command {seconds}")

    sweep(lcis, db, boards)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
