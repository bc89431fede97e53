"""Property-based contract test: schemathesis feeds generated input to every operation of the live
server's /api/openapi.json and checks each answer against the document (status codes, schemas,
content types, no 500s)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import LiveServer

# examples per operation: a few in `make test` (every operation, each check: 4 took 44 s idle, 6 up to 270 s on a
# loaded 2-core CI run); `make bench` (bench/bench_fuzz.py) runs 50
EXAMPLES = int(os.environ.get("ECOFAB_CONTRACT_EXAMPLES", "4"))
#: a guard against a hung run, not a speed goal: just under pytest.ini's 900 s per test, so a run that is out of
#: time says so here. The same 4 examples took 545 s in a CI run at stop 52 (two burners; the schemas grew nested
#: in issue 35) and ran out of a 600 s guard under heavier load
CONTRACT_TIMEOUT_S = 850


@pytest.fixture(scope="module")
def contract_server(tmp_path_factory):
    # no workers: submitted jobs stay queued, so generated inputs never start a solve
    server = LiveServer(tmp_path_factory.mktemp("contract") / "var", workers=0, ECOFAB_MAX_UPLOAD_BYTES="100000")
    yield server
    server.stop()


def test_api_matches_its_openapi_document(contract_server, tmp_path):
    exe = shutil.which("schemathesis", path=str(Path(sys.executable).parent))
    assert exe, "schemathesis is a dev dependency: make setup installs it"
    config = Path(__file__).with_name("schemathesis.toml")
    proc = subprocess.run([exe, "--config-file", str(config), "run", f"{contract_server.url}/api/openapi.json",
                           "--max-examples", str(EXAMPLES), "--request-timeout", "30", "--report-dir", str(tmp_path),
                           "--no-color"], capture_output=True, text=True, timeout=CONTRACT_TIMEOUT_S)
    assert proc.returncode == 0, proc.stdout[-6000:] + proc.stderr[-2000:]
