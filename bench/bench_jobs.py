"""Job-system benchmarks: submission latency, end-to-end latency, throughput with 1 and 2 workers.

Run with ``make bench``. Embedded (SQLite database + SQLite queue) always; PostgreSQL + Redis when
ECOFAB_BENCH_DATABASE_URL and ECOFAB_BENCH_REDIS_URL are set (``make bench`` sets the local ones).
Figures go to stdout as a table, and as JSON to bench/results/jobs.json.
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
import urllib.error
import urllib.request
import uuid
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
TRIVIAL = {"limit": 2, "steps": 1}
N_SUBMIT, N_E2E, N_THROUGHPUT = 200, 30, 200


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _env(data_dir: Path, db_url: str, queue_url: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("ECOFAB_")}
    env.update(ECOFAB_DATA_DIR=str(data_dir), ECOFAB_DATABASE_URL=db_url, ECOFAB_QUEUE_URL=queue_url,
               ECOFAB_DEBUG="1")  # the demo job kind, which these figures time, is a developer kind
    return env


def _http(method: str, url: str, body: dict | None = None) -> dict:
    data = json.dumps(body).encode() if body is not None else None
    req = urllib.request.Request(url, data=data, method=method, headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=60) as resp:
        return json.load(resp)


class Server:
    def __init__(self, env: dict[str, str], workers: int) -> None:
        self.port = _port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.proc = subprocess.Popen([sys.executable, "-m", "ecofab.cli", "serve", "--port", str(self.port),
                                      "--workers", str(workers), "--web-workers", "2"], env=env,
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            try:
                h = _http("GET", self.url + "/api/health")
                if h["status"] == "ok" and h["workers"] >= workers:
                    return
            except OSError:
                pass
            time.sleep(0.2)
        raise RuntimeError("server did not come up")

    def stop(self) -> None:
        self.proc.send_signal(signal.SIGINT)
        try:
            self.proc.wait(40)
        except subprocess.TimeoutExpired:
            os.killpg(self.proc.pid, signal.SIGKILL)


def _pct(values: list[float], q: float) -> float:
    return statistics.quantiles(values, n=100, method="inclusive")[int(q) - 1] if len(values) > 1 else values[0]


def submission_latency(server: Server) -> dict:
    """HTTP POST /api/<tool>/jobs round trips, ms (no workers: the queue only grows)."""
    times = []
    for _ in range(N_SUBMIT):
        t0 = time.perf_counter()
        _http("POST", server.url + "/api/lca/jobs", {"kind": "demo", "params": TRIVIAL})
        times.append(1000 * (time.perf_counter() - t0))
    return {"p50_ms": _pct(times, 50), "p95_ms": _pct(times, 95)}


def end_to_end_latency(server: Server) -> dict:
    """Submit a trivial job and long-poll until it has succeeded, ms."""
    times = []
    for _ in range(N_E2E):
        t0 = time.perf_counter()
        job = _http("POST", server.url + "/api/lca/jobs", {"kind": "demo", "params": TRIVIAL})
        while job["status"] not in ("succeeded", "failed", "cancelled"):
            job = _http("GET", f"{server.url}/api/jobs/{job['id']}?wait=10&after_version={job['version']}")
        assert job["status"] == "succeeded", job
        times.append(1000 * (time.perf_counter() - t0))
        time.sleep(0.05)
    return {"p50_ms": _pct(times, 50), "p95_ms": _pct(times, 95)}


def recovery_after_kill(server: Server) -> dict:
    """A worker process SIGKILLed mid-job: seconds until its job runs again elsewhere, and until it succeeds."""
    job = _http("POST", server.url + "/api/scraps/jobs",
                {"kind": "demo", "params": {"limit": 20_000, "steps": 60, "step_delay_s": 0.05}})
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        job = _http("GET", f"{server.url}/api/jobs/{job['id']}")
        if job["status"] == "running" and job["progress"] > 0.05 and job.get("worker_id"):
            break
        time.sleep(0.05)
    victim = job["worker_id"]
    os.kill(int(victim.split(":")[1]), signal.SIGKILL)
    t0 = time.perf_counter()
    again = None
    while True:
        job = _http("GET", f"{server.url}/api/jobs/{job['id']}")
        if again is None and job["status"] == "running" and job.get("worker_id") not in (None, victim):
            again = time.perf_counter() - t0
        if job["status"] in ("succeeded", "failed", "cancelled"):
            break
        if time.perf_counter() - t0 > 120:
            raise RuntimeError("the killed job was not recovered")
        time.sleep(0.05)
    return {"rerun_s": again, "succeeded_s": time.perf_counter() - t0, "status": job["status"]}


def api_with_open_streams(server: Server, streams: int = 500, requests: int = 300) -> dict:
    """API p95 (GET /api/health and a job read, about 50 req/s) with no streams open, then while ``streams`` clients
    try to hold a progress stream open each (past the watcher limit they are told to poll: 503)."""
    import threading

    job = _http("POST", server.url + "/api/lca/jobs", {"kind": "demo", "params": TRIVIAL})  # no worker: it waits

    def p95() -> float:
        times = []
        for k in range(requests):
            t0 = time.perf_counter()
            _http("GET", server.url + ("/api/health" if k % 2 else f"/api/jobs/{job['id']}"))
            times.append(1000 * (time.perf_counter() - t0))
            time.sleep(max(0.0, 0.02 - (time.perf_counter() - t0)))
        return _pct(times, 95)

    quiet = p95()
    stop, outcomes = threading.Event(), {"open": 0, "refused": 0}
    lock = threading.Lock()

    def watcher() -> None:
        try:
            with urllib.request.urlopen(f"{server.url}/api/jobs/{job['id']}/events", timeout=60) as resp:
                with lock:
                    outcomes["open"] += 1
                while not stop.is_set() and resp.readline():
                    pass
        except urllib.error.HTTPError as exc:
            with lock:
                key = "refused" if exc.code == 503 else "other"
                outcomes[key] = outcomes.get(key, 0) + 1
        except OSError:
            pass

    threads = [threading.Thread(target=watcher, daemon=True) for _ in range(streams)]
    for t in threads:
        t.start()
    time.sleep(2)
    busy = p95()
    stop.set()
    return {"p95_ms_quiet": quiet, "p95_ms_streams": busy, "streams_open": outcomes["open"],
            "streams_told_to_poll": outcomes["refused"]}


def throughput(env: dict[str, str], db_url: str, queue_url: str, processes: int) -> dict:
    """200 trivial jobs submitted at once; jobs per second from first submit to last finish."""
    sys.path.insert(0, str(REPO / "backend"))
    from ecofab.config import load_settings
    from ecofab.jobs import service
    from ecofab.runtime import build_runtime
    from ecofab.store.job_repository import WorkerRepository

    rt = build_runtime(load_settings({"data_dir": env["ECOFAB_DATA_DIR"], "database_url": db_url,
                                      "queue_url": queue_url}, environ={}))
    worker = subprocess.Popen([sys.executable, "-m", "ecofab.cli", "worker", "--processes", str(processes)],
                              env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + 30
        while True:
            with rt.db.session() as s:
                if WorkerRepository(s).live_count(rt.settings.stale_after_s) >= processes:
                    break
            if time.monotonic() > deadline:
                raise RuntimeError("workers did not come up")
            time.sleep(0.1)
        t0 = time.perf_counter()
        ids = [service.submit_job(rt, "knit", "demo", TRIVIAL, owner="local").id for _ in range(N_THROUGHPUT)]
        t_submitted = time.perf_counter() - t0
        pending = set(ids)
        while pending:
            with rt.db.session() as s:
                from sqlalchemy import select

                from ecofab.store.models import JobRecord
                done = set(s.scalars(select(JobRecord.id).where(JobRecord.id.in_(pending),
                                                                JobRecord.status == "succeeded")))
            pending -= done
            time.sleep(0.02)
        elapsed = time.perf_counter() - t0
        return {"jobs": N_THROUGHPUT, "seconds": elapsed, "jobs_per_s": N_THROUGHPUT / elapsed,
                "submit_s": t_submitted}
    finally:
        worker.send_signal(signal.SIGINT)
        worker.wait(30)
        rt.close()


def _reachable(pg: str, redis_url: str) -> bool:
    import psycopg
    import redis

    try:
        psycopg.connect(pg.replace("postgresql+psycopg://", "postgresql://"), connect_timeout=3).close()
        redis.Redis.from_url(redis_url, socket_timeout=3).ping()
    except Exception:  # either one down: the rows are left out, with the reason printed
        return False
    return True


def configurations() -> list[tuple[str, str, callable]]:
    """(name, database URL, queue factory): each measurement gets a queue of its own."""
    tmp = Path(tempfile.mkdtemp(prefix="ecofab-bench-"))
    configs = [("sqlite", f"sqlite:///{tmp / 'ecofab.db'}", lambda tag: f"sqlite:///{tmp / f'queue-{tag}.db'}")]
    pg, redis = os.environ.get("ECOFAB_BENCH_DATABASE_URL"), os.environ.get("ECOFAB_BENCH_REDIS_URL")
    if pg and redis and not _reachable(pg, redis):
        print(f"(PostgreSQL {pg} or Redis {redis} not reachable: scale-out rows left out)")
        pg = None
    if pg and redis:
        run = uuid.uuid4().hex[:6]
        configs.append(("postgres+redis", pg, lambda tag: f"{redis}?name=ecofab-bench-{run}-{tag}"))
    else:
        print("(set ECOFAB_BENCH_DATABASE_URL and ECOFAB_BENCH_REDIS_URL for the scale-out rows)")
    return configs


def _fresh_postgres(url: str) -> tuple[str, callable]:
    import psycopg

    plain = url.replace("postgresql+psycopg://", "postgresql://")
    name = f"ecofab_bench_{uuid.uuid4().hex[:8]}"
    with psycopg.connect(plain, autocommit=True) as conn:
        conn.execute(f'CREATE DATABASE "{name}"')

    def drop() -> None:
        with psycopg.connect(plain, autocommit=True) as conn:
            conn.execute(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')

    return plain.rpartition("/")[0] + "/" + name, drop


def main() -> int:
    results = {}
    for name, db_url, queue_for in configurations():
        cleanup = None
        if db_url.startswith("postgres"):
            db_url, cleanup = _fresh_postgres(db_url)
        data = Path(tempfile.mkdtemp(prefix=f"ecofab-bench-{name}-"))
        try:
            row = {}
            server = Server(_env(data, db_url, queue_for("submit")), workers=0)
            row["submit"] = submission_latency(server)
            server.stop()
            server = Server(_env(data, db_url, queue_for("e2e")), workers=1)
            row["end_to_end"] = end_to_end_latency(server)
            server.stop()
            server = Server(_env(data, db_url, queue_for("streams")), workers=0)
            row["streams"] = api_with_open_streams(server)
            server.stop()
            server = Server(_env(data, db_url, queue_for("kill")), workers=2)
            row["recovery"] = recovery_after_kill(server)
            server.stop()
            for n in (1, 2):
                queue = queue_for(f"throughput{n}")
                row[f"throughput_{n}w"] = throughput(_env(data, db_url, queue), db_url, queue, n)
            results[name] = row
        finally:
            if cleanup:
                cleanup()
    print()
    print(f"{'configuration':16} {'submit p50/p95 ms':>19} {'end-to-end p50/p95 ms':>23} "
          f"{'200 jobs, 1 worker':>20} {'200 jobs, 2 workers':>21}")
    for name, r in results.items():
        print(f"{name:16} {r['submit']['p50_ms']:8.1f} / {r['submit']['p95_ms']:7.1f} "
              f"{r['end_to_end']['p50_ms']:10.1f} / {r['end_to_end']['p95_ms']:9.1f} "
              f"{r['throughput_1w']['jobs_per_s']:12.1f} jobs/s {r['throughput_2w']['jobs_per_s']:13.1f} jobs/s")
    print(f"\n{'configuration':16} {'API p95 ms quiet':>17} {'with 500 stream clients':>24} {'open / told to poll':>20}"
          f" {'killed worker: rerun s':>23} {'done s':>7}")
    for name, r in results.items():
        st, rc = r["streams"], r["recovery"]
        print(f"{name:16} {st['p95_ms_quiet']:17.1f} {st['p95_ms_streams']:24.1f} "
              f"{st['streams_open']:>9} / {st['streams_told_to_poll']:<8} {rc['rerun_s'] or float('nan'):23.1f} "
              f"{rc['succeeded_s']:7.1f}")
    out = REPO / "bench" / "results"
    out.mkdir(exist_ok=True)
    (out / "jobs.json").write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
