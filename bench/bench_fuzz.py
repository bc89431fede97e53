"""The readers' fuzzing (tests/fuzz) and the API's contract test (tests/api/test_openapi_contract.py) with many more
examples than `make test` runs: every reader of a user's file or text must answer or refuse with its own error, and
every operation answer as its OpenAPI document says. Prints the examples run and the time; exit 1 on a finding."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = 2000
CONTRACT_EXAMPLES = 50


def main() -> int:
    t0 = time.perf_counter()
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(REPO / "tests" / "fuzz")],
                         cwd=REPO, env={**os.environ, "ECOFAB_FUZZ_EXAMPLES": str(EXAMPLES)}, capture_output=True,
                         text=True)
    tail = (run.stdout.strip().splitlines() or ["?"])[-1]
    print(f"fuzzing the readers, {EXAMPLES} examples each (photos a quarter of that): {tail} in "
          f"{time.perf_counter() - t0:.0f} s")
    if run.returncode:
        print(run.stdout[-4000:])
    t0 = time.perf_counter()
    contract = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                               str(REPO / "tests" / "api" / "test_openapi_contract.py")], cwd=REPO,
                              env={**os.environ, "ECOFAB_CONTRACT_EXAMPLES": str(CONTRACT_EXAMPLES)},
                              capture_output=True, text=True)
    tail = (contract.stdout.strip().splitlines() or ["?"])[-1]
    print(f"the API against its OpenAPI document, {CONTRACT_EXAMPLES} examples per operation: {tail} in "
          f"{time.perf_counter() - t0:.0f} s")
    if contract.returncode:
        print(contract.stdout[-4000:])
    return run.returncode or contract.returncode


if __name__ == "__main__":
    sys.exit(main())
