"""Shared fixtures: an app on a temporary SQLite database, real worker processes, service URLs.

Service-backed tests (PostgreSQL + Redis) run when ECOFAB_TEST_DATABASE_URL and ECOFAB_TEST_REDIS_URL
are set (``.ci/run`` sets them); with ECOFAB_REQUIRE_SERVICES=1 a missing service fails instead of skipping.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
import uuid
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

from ecofab.app import create_app
from ecofab.config import Settings, load_settings
from ecofab.runtime import Runtime, build_runtime
from ecofab.store.migrate import upgrade

REPO = Path(__file__).resolve().parents[1]
FIXTURES = Path(__file__).with_name("fixtures")


def require_or_skip(reason: str, env_flag: str) -> None:
    """Skip, unless CI said this must run (then fail loudly: a skipped check is not a passed one)."""
    if os.environ.get(env_flag) == "1":
        pytest.fail(f"{reason} (and {env_flag}=1 forbids skipping)")
    pytest.skip(reason)


# --- distribution over xdist workers -----------------------------------------------------------------

@pytest.hookimpl(wrapper=True)
def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]):
    """Under ``--dist loadgroup`` (make test-backend): the tests of a module that share a module-scoped fixture
    stay on one worker, so the fixture (a knit layout, a 20-strip design) is built once; every other test goes to
    whichever worker is free. Whole modules on one worker each (loadscope) left the 14 gallery solves, ~400 s,
    on one worker while the others idled."""
    for item in items:
        info = getattr(item, "_fixtureinfo", None)
        if info is None:
            continue
        shared = any(d.scope in ("module", "package", "class")
                     for defs in info.name2fixturedefs.values() for d in defs)
        if shared and item.get_closest_marker("xdist_group") is None:
            item.add_marker(pytest.mark.xdist_group(item.module.__name__ if item.module else item.nodeid))
    result = yield  # xdist's own hook runs here and (3.8) tries to put the group into the node id
    if getattr(config.option, "loadgroup", False):  # on an xdist worker under --dist loadgroup
        _longest_first(items)
    _group_ids(config, items)
    return result


#: the slowest tests' recent durations, as ``pytest --durations`` prints them ("12.34s call tests/…::test_x")
DURATIONS = Path(__file__).with_name("durations.txt")
_DURATION_LINE = re.compile(r"^\s*([0-9.]+)s\s+(?:setup|call|teardown)\s+(\S+)")


def _known_durations() -> dict[str, float]:
    out: dict[str, float] = {}
    if not DURATIONS.is_file():
        return out
    for line in DURATIONS.read_text().splitlines():
        m = _DURATION_LINE.match(line)
        if m:
            nodeid = m.group(2)
            if nodeid.rfind("@") > nodeid.rfind("]"):  # xdist's "…::test@group" form
                nodeid = nodeid.rpartition("@")[0]
            out[nodeid] = out.get(nodeid, 0.0) + float(m.group(1))
    return out


def _longest_first(items: list[pytest.Item]) -> None:
    """Order the collection so the longest work starts first: each xdist group (its tests' durations summed) or
    ungrouped test by its duration in tests/durations.txt, longest first, the tests of a group together and in
    their own order; a test not listed counts as short (0.5 s) and keeps its place among the others. xdist hands
    the work out in this order (make test-backend passes --no-loadscope-reorder, else it would put the groups
    with the most tests first whatever they cost), so a 100-second test no longer starts last, on one worker,
    while the others have finished. The order changes no test's outcome: groups stay whole, and every module
    fixture is built once per group as before."""
    known = _known_durations()
    if not known or len(items) < 2:
        return
    units: dict[str, list[pytest.Item]] = {}
    for item in items:
        groups = sorted({str(m.args[0] if m.args else m.kwargs.get("name", "default"))
                         for m in item.iter_markers("xdist_group")})
        units.setdefault("@" + "_".join(groups) if groups else item.nodeid, []).append(item)
    cost = {key: sum(known.get(i.nodeid, 0.5) for i in members) for key, members in units.items()}
    first = {key: n for n, key in enumerate(units)}
    items[:] = [i for key in sorted(units, key=lambda k: (-cost[k], first[k])) for i in units[key]]


def _group_ids(config: pytest.Config, items: list[pytest.Item]) -> None:
    """xdist tells its scheduler a test's group by the node id ("…::test@group"). pytest 9.2 keeps node ids
    structured (``item._id``) while xdist 3.8 still writes the old ``item._nodeid``, which nothing reads any more
    (pytest-xdist issue #1386), so every grouped test was scheduled alone: a module fixture was built on each
    worker and again whenever a worker came back to its module (test_labelling's layouts four times, test_patterns'
    patterns four times, ~6 CPU-seconds each). Until xdist writes the structured id, it is written here."""
    if not getattr(config.option, "loadgroup", False):  # set on an xdist worker under --dist loadgroup
        return
    from _pytest.nodeid import NodeId

    for item in items:
        groups = sorted({str(m.args[0] if m.args else m.kwargs.get("name", "default"))
                         for m in item.iter_markers("xdist_group")})
        if groups and "@" not in item.nodeid.rpartition("]")[2] and hasattr(item, "_id"):
            item._id = NodeId.parse(f"{item.nodeid}@{'_'.join(groups)}")


@pytest.hookimpl(wrapper=True)
def pytest_runtest_protocol(item: pytest.Item, nextitem: pytest.Item | None):
    """With ECOFAB_TEST_CPU_LOG=<file>: one line per test, "CPU-s wall-s nodeid", appended (every xdist worker to
    the same file). CPU is this process's plus its waited-for children's (a worker or server process the test
    started and stopped), so a test that waits on a process and one that computes can be told apart — wall-clock
    durations on a loaded machine cannot. For finding what to speed up (issue 38); no test reads it."""
    path = os.environ.get("ECOFAB_TEST_CPU_LOG")
    if not path:
        return (yield)
    import resource

    def cpu() -> float:
        own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
        return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime

    c0, t0 = cpu(), time.monotonic()
    try:
        return (yield)
    finally:
        with open(path, "a") as fh:
            fh.write(f"{cpu() - c0:.2f} {time.monotonic() - t0:.2f} {item.nodeid}\n")


# --- backends ----------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Backend:
    name: str
    database_url: str
    queue_url: str


def _postgres_database(base_url: str) -> Iterator[str]:
    """A fresh, empty PostgreSQL database, dropped afterwards (its connections ended)."""
    import psycopg

    plain = base_url.replace("postgresql+psycopg://", "postgresql://")
    name = f"ecofab_test_{uuid.uuid4().hex[:10]}"
    with psycopg.connect(plain, autocommit=True) as conn:
        conn.execute(f'CREATE DATABASE "{name}"')
    head, _, _ = plain.rpartition("/")
    try:
        yield f"{head}/{name}"
    finally:
        with psycopg.connect(plain, autocommit=True) as conn:
            conn.execute(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')


@pytest.fixture(scope="session")
def services_backend() -> Backend:
    """The machine's PostgreSQL and Redis (skipped, or failed under ECOFAB_REQUIRE_SERVICES, when not set)."""
    db_url, redis_url = os.environ.get("ECOFAB_TEST_DATABASE_URL"), os.environ.get("ECOFAB_TEST_REDIS_URL")
    if not (db_url and redis_url):
        require_or_skip("ECOFAB_TEST_DATABASE_URL / ECOFAB_TEST_REDIS_URL not set", "ECOFAB_REQUIRE_SERVICES")
    return Backend("services", db_url, redis_url)  # type: ignore[arg-type]


@pytest.fixture(params=["sqlite", "services"])
def backend(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[Backend]:
    if request.param == "sqlite":
        yield Backend("sqlite", f"sqlite:///{tmp_path / 'ecofab.db'}", f"sqlite:///{tmp_path / 'queue.db'}")
        return
    base: Backend = request.getfixturevalue("services_backend")
    # one database and one Redis queue name per test, as the SQLite tests have: a test never sees another's
    # leftovers (a job an earlier test handed back as queued was once swept into a later test's queue and ran
    # ahead of its job)
    for url in _postgres_database(base.database_url):
        yield Backend("services", url, f"{base.queue_url}?name=ecofab-test-{uuid.uuid4().hex[:8]}")


# --- in-process app ------------------------------------------------------------------------------------

def make_settings(tmp_path: Path, **overrides) -> Settings:
    # developer mode: the platform's tests drive the queue with the demo job kind
    return load_settings({"data_dir": tmp_path / "var", "testing": True, "debug": True, **overrides}, environ={})


def _sqlite_file(settings: Settings) -> Path | None:
    url = settings.database_url
    return Path(url.removeprefix("sqlite:///")) if url.startswith("sqlite:///") else None


@pytest.fixture(scope="session")
def _migrated_sqlite(tmp_path_factory: pytest.TempPathFactory) -> Path | None:
    """An empty database migrated to head once per test process: ``rt`` copies it instead of running every
    migration again for each test (0.09 CPU-s a test; an up-to-date database's upgrade is 5 ms)."""
    settings = make_settings(tmp_path_factory.mktemp("migrated"), queue_url="memory://")
    runtime = build_runtime(settings)
    upgrade(runtime.db)
    runtime.close()  # the engine disposed: the file is whole, nothing left in a journal
    return _sqlite_file(settings)


@pytest.fixture
def rt(tmp_path: Path, _migrated_sqlite: Path | None) -> Iterator[Runtime]:
    """A runtime whose jobs run inline, at submission (huey immediate mode), on a fresh database at head."""
    settings = make_settings(tmp_path, queue_url="memory://", progress_throttle_s=0.0)
    target = _sqlite_file(settings)
    if _migrated_sqlite is not None and target is not None and not target.exists():
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(_migrated_sqlite, target)
    runtime = build_runtime(settings)
    upgrade(runtime.db)  # a no-op on the copy; kept so that a runtime here is never behind the migrations
    yield runtime
    runtime.close()


@pytest.fixture
def app(rt: Runtime):
    return create_app(runtime=rt)


@pytest.fixture
def client(app):
    return app.test_client()


# --- real worker processes ------------------------------------------------------------------------------

class WorkerProcess:
    """``ecofab worker`` as a real child process (its own process group, so it can be killed whole)."""

    def __init__(self, env: dict[str, str], processes: int, log: Path) -> None:
        self.log = log
        self._out = open(log, "ab")  # noqa: SIM115 - closed in stop()
        self.proc = subprocess.Popen([sys.executable, "-m", "ecofab.cli", "worker", "--processes", str(processes)],
                                     env=env, stdout=self._out, stderr=subprocess.STDOUT, start_new_session=True)

    def kill_group(self) -> None:
        """SIGKILL the consumer and all its worker processes at once (an OOM kill, a lost node)."""
        os.killpg(self.proc.pid, signal.SIGKILL)
        self.proc.wait(10)

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(15)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait(5)
        self._out.close()

    def output(self) -> str:
        return self.log.read_text(errors="replace")


def worker_env(tmp_path: Path, backend: Backend, **extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("ECOFAB_")}
    env.update(ECOFAB_DATA_DIR=str(tmp_path / "var"), ECOFAB_DATABASE_URL=backend.database_url,
               ECOFAB_QUEUE_URL=backend.queue_url, ECOFAB_HEARTBEAT_INTERVAL="0.3", ECOFAB_STALE_AFTER="2",
               ECOFAB_DEBUG="1", PYTHONUNBUFFERED="1", **extra)
    return env


@pytest.fixture
def worker_cluster(tmp_path: Path, backend: Backend):
    """Start worker processes on ``backend``; returns (runtime for submitting, start function)."""
    env = worker_env(tmp_path, backend)
    settings = load_settings({"data_dir": tmp_path / "var", "database_url": backend.database_url,
                              "queue_url": backend.queue_url, "heartbeat_interval_s": 0.3, "stale_after_s": 2.0,
                              "debug": True},
                             environ={})
    runtime = build_runtime(settings)
    upgrade(runtime.db)
    started: list[WorkerProcess] = []

    def start(processes: int = 1) -> WorkerProcess:
        w = WorkerProcess(env, processes, tmp_path / f"worker-{len(started)}.log")
        started.append(w)
        return w

    yield runtime, start
    for w in started:
        w.stop()
    runtime.queue.flush()
    runtime.close()


def wait_for(predicate, timeout: float = 30.0, interval: float = 0.05, what: str = "condition"):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(interval)
    raise AssertionError(f"timed out after {timeout:g} s waiting for {what}")


# --- a live server (``ecofab serve``) ------------------------------------------------------------------

def free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LiveServer:
    """``ecofab serve`` on a free port with its own data dir; stopped with SIGINT like Ctrl-C."""

    def __init__(self, data_dir: Path, workers: int = 1, **env: str) -> None:
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        data_dir.mkdir(parents=True, exist_ok=True)
        self.log = data_dir.parent / f"serve-{self.port}.log"
        full_env = {k: v for k, v in os.environ.items() if not k.startswith("ECOFAB_")}
        # developer mode unless a test says otherwise: the platform's checks run the demo job kind
        full_env.update(ECOFAB_DATA_DIR=str(data_dir), ECOFAB_FRONTEND_DIR=str(REPO / "frontend" / "dist"),
                        PYTHONUNBUFFERED="1", **{"ECOFAB_DEBUG": "1", **env})
        self._out = open(self.log, "ab")  # noqa: SIM115 - closed in stop()
        self.proc = subprocess.Popen([sys.executable, "-m", "ecofab.cli", "serve", "--port", str(self.port),
                                      "--workers", str(workers), "--web-workers", "1"],
                                     env=full_env, stdout=self._out, stderr=subprocess.STDOUT, start_new_session=True)
        wait_for(self._healthy, timeout=60, interval=0.2, what=f"ecofab serve on {self.url} (log: {self.log})")

    def _healthy(self) -> bool:
        import urllib.request

        if self.proc.poll() is not None:
            raise AssertionError(f"ecofab serve exited early:\n{self.log.read_text()[-3000:]}")
        try:
            with urllib.request.urlopen(self.url + "/api/health", timeout=2) as resp:
                return resp.status == 200
        except OSError:
            return False

    def stop(self, timeout: float = 30) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait(5)
        self._out.close()
        return self.proc.returncode
