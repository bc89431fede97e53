"""Start-up (issue 18): how soon a new user's ``make run`` answers with a worker ready, ``ecofab db upgrade`` with
nothing to do, each tool command's own start-up (to the point where it reads its input), and the first request
to each tool after start against later ones. Medians of 5 on this machine.

Run: ``.venv/bin/python bench/bench_startup.py`` (``make bench`` runs it). Needs an installed checkout
(``make setup``); each run uses a fresh, migrated data directory.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
ECOFAB = str(REPO / ".venv" / "bin" / "ecofab")
RUNS = 5

#: one command per tool action that reads a file, given a path that does not exist: the time to its "no such
#: file" error (exit 2) is the command's start-up to the point where it reads its input
CLI_COMMANDS = [
    ["lca", "inventory", "/nonexistent.csv"],
    ["lca", "compare", "/nonexistent-a.csv", "/nonexistent-b.csv"],
    ["knit", "field", "/nonexistent.obj"],
    ["knit", "layout", "/nonexistent.obj"],
    ["knit", "label", "/nonexistent.json"],
    ["knit", "pattern", "/nonexistent.json", "--out", "/tmp/ecofab-bench-pattern"],
    ["hacks", "check", "/nonexistent.fabhal"],
    ["hacks", "solve", "/nonexistent.fabhal"],
    ["hacks", "search", "/nonexistent.fabhal", "--param", "N=1"],
    ["scraps", "auto", "--set", "/nonexistent.csv"],
    ["scraps", "extract", "/nonexistent.jpg"],
]

#: a first request to each tool that needs its core (parsing, meshing, the part library, a scrap set)
OBJ = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n"
BOM = b"reference,value,footprint\nR1,10k,0603\nC1,100n,0402\n"


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _get(url: str, timeout: float = 2.0) -> dict:
    with urllib.request.urlopen(url, timeout=timeout) as resp:
        return json.load(resp)


def _multipart(url: str, name: str, content: bytes) -> float:
    boundary = "ecofabbench"
    body = (f"--{boundary}\r\nContent-Disposition: form-data; name=\"file\"; filename=\"{name}\"\r\n"
            f"Content-Type: application/octet-stream\r\n\r\n").encode() + content + f"\r\n--{boundary}--\r\n".encode()
    req = urllib.request.Request(url, data=body, method="POST",
                                 headers={"Content-Type": f"multipart/form-data; boundary={boundary}"})
    t0 = time.perf_counter()
    with urllib.request.urlopen(req, timeout=60) as resp:
        resp.read()
    return time.perf_counter() - t0


def _timed_get(url: str) -> float:
    t0 = time.perf_counter()
    with urllib.request.urlopen(url, timeout=60) as resp:
        resp.read()
    return time.perf_counter() - t0


def _migrated_env() -> dict[str, str]:
    data = Path(tempfile.mkdtemp(prefix="ecofab-bench-start-"))
    env = dict(os.environ, ECOFAB_DATA_DIR=str(data))
    for key in ("ECOFAB_DATABASE_URL", "ECOFAB_QUEUE_URL"):
        env.pop(key, None)
    subprocess.run([ECOFAB, "db", "upgrade"], env=env, check=True, capture_output=True)
    return env


def _first_requests(url: str) -> dict[str, float]:
    return {
        "lca": _multipart(f"{url}/api/lca/designs", "board.csv", BOM),
        "knit": _multipart(f"{url}/api/knit/meshes", "tetra.obj", OBJ),
        "hacks": _timed_get(f"{url}/api/hacks/parts"),
        "scraps": _timed_get(f"{url}/api/scraps/sets"),
    }


def make_run_ready() -> dict:
    """``make run`` on an installed checkout → ``/api/health`` answering with ``workers ≥ 1``; then the first and
    later requests to each tool."""
    ready, first, later = [], [], []
    for _ in range(RUNS):
        env, port = _migrated_env(), _port()
        log = open(Path(env["ECOFAB_DATA_DIR"]) / "serve.log", "wb")  # noqa: SIM115 — kept open while it runs
        t0 = time.perf_counter()
        proc = subprocess.Popen(["make", "-s", "-C", str(REPO), "run", f"PORT={port}", "WORKERS=1"], env=env,
                                stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            while True:
                try:
                    health = _get(f"http://127.0.0.1:{port}/api/health", timeout=1.0)
                    if health.get("workers", 0) >= 1:
                        break
                except OSError:
                    pass
                if time.perf_counter() - t0 > 120:
                    raise RuntimeError("make run did not come up in 120 s")
                time.sleep(0.05)
            ready.append(time.perf_counter() - t0)
            first.append(_first_requests(f"http://127.0.0.1:{port}"))
            repeats = [_first_requests(f"http://127.0.0.1:{port}") for _ in range(3)]
            later.append({tool: statistics.median(r[tool] for r in repeats) for tool in first[-1]})
        except Exception:
            print((Path(env["ECOFAB_DATA_DIR"]) / "serve.log").read_text()[-4000:], file=sys.stderr)
            raise
        finally:
            os.killpg(proc.pid, signal.SIGINT)
            try:
                proc.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
    tools = list(first[0])
    return {"ready_s": statistics.median(ready),
            "first_s": {t: statistics.median(f[t] for f in first) for t in tools},
            "later_s": {t: statistics.median(lt[t] for lt in later) for t in tools}}


def db_upgrade_nothing_to_do() -> float:
    env = _migrated_env()
    times = []
    for _ in range(RUNS):
        t0 = time.perf_counter()
        subprocess.run([ECOFAB, "db", "upgrade"], env=env, check=True, capture_output=True)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def cli_startups() -> dict[str, float]:
    env, out = _migrated_env(), {}
    for argv in CLI_COMMANDS:
        times = []
        for _ in range(RUNS):
            t0 = time.perf_counter()
            proc = subprocess.run([ECOFAB, *argv], env=env, capture_output=True, text=True)
            times.append(time.perf_counter() - t0)
            if proc.returncode != 2 or "nonexistent" not in proc.stderr:
                raise RuntimeError(f"ecofab {' '.join(argv)} did not refuse the missing file: {proc.stderr[-300:]}")
        out[" ".join(argv[:2])] = statistics.median(times)
    return out


def main() -> int:
    print(f"start-up (medians of {RUNS})")
    up = db_upgrade_nothing_to_do()
    print(f"  ecofab db upgrade, nothing to do: {up:.2f} s (goal < 1 s)")
    cli = cli_startups()
    for name, t in cli.items():
        print(f"  ecofab {name:16} start-up to reading its input: {t:.2f} s (goal < 0.5 s)")
    run = make_run_ready()
    print(f"  make run → /api/health with a worker: {run['ready_s']:.1f} s (goal < 5 s)")
    for tool in run["first_s"]:
        print(f"  first {tool} request after start: {run['first_s'][tool] * 1000:.0f} ms, later "
              f"{run['later_s'][tool] * 1000:.0f} ms (goal: first ≤ later + 1000 ms)")
    out = REPO / "bench" / "results"
    out.mkdir(exist_ok=True)
    (out / "startup.json").write_text(json.dumps({"db_upgrade_s": up, "cli_s": cli, **run}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
