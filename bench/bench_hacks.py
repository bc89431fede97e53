"""FabHacks benchmark: every gallery program written so far (examples/hacks/*.fabhal), solved 5 times:
parts, loops, parameters, median full solve time, success, loop residual and target error, beside the paper's
Table A.5 times (mean full solve on an M1). Goal: every gallery example under 1 s."""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PAPER_S = {"demo": 10.0, "toothbrush_holder": 15.6, "charger_holder": 2.0, "soap_bottle_holder": 26.9,
           "mug_hanger": 5.2}


def main() -> int:
    from ecofab.console import stdout_to_stderr
    from ecofab.hacks.fabhal import parse_program
    from ecofab.hacks.kinematics import Kinematics
    from ecofab.hacks.solve import solve

    print("FabHacks: full solve (step 1 + gravity relaxation), median of 5")
    print(f"{'program':<22} {'parts':>5} {'loops':>5} {'DoFs':>5} {'s':>7} {'paper s':>8} {'ok':>3} {'loop mm':>9} "
          f"{'target mm':>10} {'deg':>7}")
    for path in sorted((REPO / "examples" / "hacks").glob("*.fabhal")):
        program = parse_program(path.read_text())
        times, result = [], None
        for seed in range(5):
            k = Kinematics(program)
            with stdout_to_stderr():
                t = time.perf_counter()
                result = solve(k, seed=seed)
                times.append(time.perf_counter() - t)
        assert result is not None
        loops = sum(1 for e in k.edges if e.loop)
        print(f"{path.stem:<22} {len(program.parts):>5} {loops:>5} {len(k.dofs):>5} {statistics.median(times):>7.2f} "
              f"{PAPER_S.get(path.stem, float('nan')):>8.1f} {'yes' if result.success else 'no':>3} "
              f"{result.max_residual_mm:>9.1e} {result.target_error_mm:>10.2f} {result.target_error_deg:>7.2f}")
    from ecofab.hacks.quick_reject import quick_reject

    bridge = """a = Assembly()
env = Environment({"feeder": BirdFeederEnv()})
a.start_with(env, Frame([0, 0, 0], [0, 0, 0]))
d1 = DoubleHook()
a.connect(d1.hook1, env.hook1)
a.connect(d1.hook2, env.hook2)
"""
    k = Kinematics(parse_program(bridge))
    times = []
    for _ in range(5):
        t = time.perf_counter()
        rejected = quick_reject(k)
        times.append(time.perf_counter() - t)
    print(f"quick reject of a loop that cannot close (a double hook across 605 mm): "
          f"{'rejected' if rejected else 'NOT rejected'} in {1000 * statistics.median(times):.1f} ms (goal < 50 ms)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
