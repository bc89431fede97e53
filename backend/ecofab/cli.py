"""The ``ecofab`` command: serve the app, run workers, migrate the database, drive jobs.

Every command that prints results takes ``--json`` (one JSON object on stdout) for scripting.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import ecofab

from . import TOOLS
from .config import load_settings
from .errors import ApiError, ValidationFailed

__all__ = ["main"]


def _runtime():  # noqa: ANN202
    from .runtime import build_runtime

    return build_runtime(load_settings())


def _emit(args: argparse.Namespace, data: dict[str, Any], text: str) -> None:
    print(json.dumps(data, indent=None if args.json else 2) if args.json else text)


# --- serve / worker / db ---------------------------------------------------------------------------

def cmd_db(args: argparse.Namespace) -> int:
    from .store.database import Database
    from .store.migrate import current_revision, head_revision, upgrade

    db = Database(load_settings().database_url)  # the database alone: no queue, no job registry
    where = db.engine.url.render_as_string(hide_password=True)
    if args.db_command == "upgrade":
        rev = upgrade(db)
        _emit(args, {"database": where, "revision": rev}, f"database at revision {rev} ({where})")
    else:
        cur, head = current_revision(db), head_revision()
        _emit(args, {"revision": cur, "head": head, "up_to_date": cur == head},
              f"revision {cur} (head {head}){'' if cur == head else ' — run: ecofab db upgrade'}")
    return 0


def cmd_worker(args: argparse.Namespace) -> int:
    import logging

    from .jobs.worker import run_consumer

    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(processName)s %(name)s: %(message)s")
    rt = _runtime()
    print(f"ecofab worker: {args.processes} process(es) on {rt.queue.url.split('?')[0]}", file=sys.stderr, flush=True)
    run_consumer(rt, processes=args.processes)
    return 0


def _die_with_parent() -> None:
    """In a child before exec: get SIGTERM when the parent dies, so a killed supervisor leaves nothing running."""
    import ctypes

    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:  # not Linux: the supervisor's own stop still ends its children
        pass


def _lock_data_dir(data_dir: Path) -> Any:
    """One ``ecofab serve`` per data directory: a second one on the same data would run every job twice."""
    import fcntl

    data_dir.mkdir(parents=True, exist_ok=True)
    lock = open(data_dir / "serve.lock", "a+")  # noqa: SIM115 — held for the life of the process
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        lock.seek(0)
        other = lock.read().strip() or "?"
        print(f"ecofab serve: another ecofab serve (pid {other}) is using {data_dir}; stop it first, or give this "
              "one another ECOFAB_DATA_DIR", file=sys.stderr)
        raise SystemExit(2) from None
    lock.seek(0)
    lock.truncate()
    lock.write(str(os.getpid()))
    lock.flush()
    return lock


class _Child:
    """A supervised child process in its own process group (so all of it can be stopped), restarted with
    back-off when it dies."""

    def __init__(self, name: str, argv: list[str], env: dict[str, str],
                 ready: Callable[[], bool] | None = None) -> None:
        self.name, self.argv, self.env = name, argv, env
        #: whether it has come up (the web server: its port answers); None: every death is a crash to restart
        self.ready = ready
        self.backoff = 1.0
        self.restart_at: float | None = None
        #: it has come up at least once: a death after that is a crash to restart, one before it is a start-up
        #: failure (a port in use, a bad setting) that restarting cannot mend
        self.ever_up = ready is None
        self.proc = self._start()

    def _start(self) -> subprocess.Popen:
        self.started = time.monotonic()
        return subprocess.Popen(self.argv, env=self.env, start_new_session=True, preexec_fn=_die_with_parent)

    def check(self) -> int | None:
        """Restart a child that died (after 1, 2, 4 … 30 s; the back-off resets after a minute of running);
        returns its exit code when it failed to start at all (the service stops then)."""
        now = time.monotonic()
        if self.restart_at is not None:
            if now >= self.restart_at:
                self.restart_at = None
                self.proc = self._start()
            return None
        if self.proc.poll() is None:
            if not self.ever_up and self.ready is not None and self.ready():
                self.ever_up = True
            if now - self.started > 60:
                self.backoff = 1.0
            return None
        if not self.ever_up:
            print(f"ecofab serve: the {self.name} could not start (exit {self.proc.returncode}; its message is "
                  "above); stopping", file=sys.stderr, flush=True)
            return self.proc.returncode or 1
        print(f"ecofab serve: the {self.name} exited with {self.proc.returncode}; restarting it in "
              f"{self.backoff:g} s", file=sys.stderr, flush=True)
        self._kill_group()  # whatever it left behind
        self.restart_at = now + self.backoff
        self.backoff = min(30.0, self.backoff * 2)
        return None

    def signal(self, sig: int, group: bool = False) -> None:
        """``sig`` to the child, or with ``group`` to all of it (a pool's worker processes too)."""
        if self.proc.poll() is None:
            with contextlib.suppress(ProcessLookupError, PermissionError):
                if group or sig == signal.SIGKILL:
                    os.killpg(self.proc.pid, sig)
                else:
                    self.proc.send_signal(sig)

    def _kill_group(self) -> None:
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(self.proc.pid, signal.SIGKILL)

    def wait(self, until: float) -> bool:
        try:
            self.proc.wait(timeout=max(0.05, until - time.monotonic()))
            return True
        except subprocess.TimeoutExpired:
            return False


#: threads per web process for the API; each process has Settings.max_watchers more for open progress streams and
#: long-polls, so however many are open these stay free
API_THREADS = 16

#: on stop: how long workers may finish the job in hand (SIGINT), then how long an interrupted job has to be
#: handed back (SIGTERM), before everything left is killed
STOP_FINISH_S, STOP_HANDBACK_S = 10.0, 10.0


def _first_admin(rt: Any) -> None:
    """Accounts mode with no user yet: ECOFAB_ADMIN_PASSWORD (a deployment's secret) makes the first admin,
    ECOFAB_ADMIN_NAME (default "admin"); without it, say how to add one."""
    if rt.settings.mode != "accounts":
        return
    from . import users
    from .store.owner import SYSTEM

    if users.list_users(rt.uow(SYSTEM)):
        return
    password = os.environ.get("ECOFAB_ADMIN_PASSWORD", "")
    name = os.environ.get("ECOFAB_ADMIN_NAME", "admin")
    if password:
        users.add_user(rt.uow(SYSTEM), name, password, admin=True)
        print(f"accounts mode: made the first admin, {name!r} (ECOFAB_ADMIN_PASSWORD)", file=sys.stderr, flush=True)
    else:
        print("accounts mode and no user yet: add one with `ecofab users add NAME --admin` (or set "
              "ECOFAB_ADMIN_PASSWORD before the first start)", file=sys.stderr, flush=True)


def cmd_serve(args: argparse.Namespace) -> int:
    """Migrate, then run gunicorn and a worker pool as supervised child processes until Ctrl-C / SIGTERM: a child
    that dies is restarted, and when this process stops (or is killed) every child stops with it."""
    from .store.migrate import upgrade

    rt = _runtime()
    if args.host not in _LOOPBACK and rt.settings.mode == "local":
        # local mode has no sign-in: served beyond loopback, anyone on the network could change everything
        rt.close()
        raise ValidationFailed(f"serving on {args.host} needs accounts mode: local mode has no sign-in. Set "
                               "ECOFAB_MODE=accounts (and add a user: ecofab users add NAME --admin), or bind to "
                               "127.0.0.1")
    lock = _lock_data_dir(rt.settings.data_dir)
    upgrade(rt.db)
    _first_admin(rt)
    rt.close()
    env = dict(os.environ, ECOFAB_DATA_DIR=str(rt.settings.data_dir))
    threads = API_THREADS + rt.settings.max_watchers
    web = [sys.executable, "-m", "gunicorn", "--bind", f"{args.host}:{args.port}", "--workers",
           str(args.web_workers), "--worker-class", "gthread", "--threads", str(threads), "--timeout", "120",
           "--graceful-timeout", "10", "--limit-request-line", "8190", "--access-logfile", "-",
           *control_socket_args(rt.settings.data_dir, args.port), "-c", "python:ecofab.gunicorn_hooks",
           "ecofab.app:create_app()"]
    def answering() -> bool:
        """Our web app answers its health route (a port merely accepting could be another program's)."""
        import urllib.request

        host = "127.0.0.1" if args.host in ("0.0.0.0", "") else args.host
        try:
            with urllib.request.urlopen(f"http://{host}:{args.port}/api/health", timeout=0.5) as resp:
                return resp.status == 200 and b'"version"' in resp.read(4096)
        except (OSError, ValueError):
            return False

    children = [_Child("web server", web, env, ready=answering)]
    if args.workers > 0:
        children.append(_Child("worker pool", [sys.executable, "-m", "ecofab.cli", "worker", "--processes",
                                               str(args.workers)], env))
    print(f"ecofab {ecofab.__version__} serving http://{args.host}:{args.port}/ with {args.workers} worker "
          f"process(es); data in {rt.settings.data_dir}. Ctrl-C stops.", file=sys.stderr, flush=True)
    stopping = False

    def _stop(signum: int, frame: Any) -> None:
        nonlocal stopping
        stopping = True

    signal.signal(signal.SIGINT, _stop)
    signal.signal(signal.SIGTERM, _stop)
    code = 0
    while not stopping:
        for child in children:
            failed = child.check()
            if failed is not None:
                code, stopping = failed, True
        time.sleep(0.2)
    # workers first get SIGINT (finish the job in hand), then SIGTERM (hand it back to the queue), then SIGKILL;
    # the web server SIGTERM (graceful), then SIGKILL
    workers = [c for c in children if c.name == "worker pool"]
    for child in children:
        child.signal(signal.SIGINT if child in workers else signal.SIGTERM)
    # ECOFAB_STOP_GRACE: the seconds a job in hand may take to finish (tests shorten it; a deployment may lengthen it)
    grace = float(os.environ.get("ECOFAB_STOP_GRACE") or STOP_FINISH_S)
    deadline = time.monotonic() + grace
    for child in workers:
        if not child.wait(deadline):
            # to every worker process: SIGTERM interrupts the job in hand, which is handed back to the queue
            child.signal(signal.SIGTERM, group=True)
    deadline = time.monotonic() + STOP_HANDBACK_S
    for child in children:
        if not child.wait(deadline):
            child.signal(signal.SIGKILL)
            child.wait(time.monotonic() + 5)
        child._kill_group()  # grandchildren (gunicorn's and the pool's workers) never outlive the service
    lock.close()
    return code


# --- health / jobs ---------------------------------------------------------------------------------

def cmd_health(args: argparse.Namespace) -> int:
    from .config import load_settings
    from .jobs.service import health
    from .runtime import build_runtime
    from .store.owner import SYSTEM

    rt = build_runtime(load_settings())
    try:
        data = health(rt, SYSTEM)  # the operator on the machine: every user's counts
    finally:
        rt.close()
    text = (f"ecofab {data['version']}: {data['status']}; database {'ok' if data['database']['ok'] else 'DOWN'}, "
            f"queue {'ok' if data['queue']['ok'] else 'DOWN'}, {data['workers']} live worker(s)")
    _emit(args, data, text)
    return 0 if data["status"] == "ok" else 1


def _job_line(job: dict[str, Any]) -> str:
    line = f"{job['id']}  {job['tool']}/{job['kind']}  {job['status']:9}  {job['progress']:5.0%}  {job['message']}"
    if job.get("error"):
        line += f"\n  error {job['error']['code']}: {job['error']['message']}"
    return line


def cmd_openapi(args: argparse.Namespace) -> int:
    """Print the OpenAPI document the web app serves at /api/openapi.json (keys sorted, no version): the
    frontend's TypeScript types are generated from it (make api-types)."""
    import json
    import tempfile

    from .app import create_app

    with tempfile.TemporaryDirectory() as tmp:
        app = create_app({"data_dir": tmp, "queue_url": "memory://", "debug": False})
        spec = app.test_client().get("/api/openapi.json").get_json()
        app.extensions["ecofab"].close()
    spec.get("info", {}).pop("version", None)  # the installed version would make the types drift between clones
    json.dump(spec, sys.stdout, indent=1, sort_keys=True)
    print()
    return 0


def cmd_jobs(args: argparse.Namespace) -> int:
    from .jobs import service
    from .store.models import DEFAULT_OWNER
    from .store.owner import SYSTEM

    # the command line is the operator on the machine: it sees every user's jobs (SYSTEM, by name), and what it
    # submits belongs to the machine's one user
    rt = _runtime()
    if args.jobs_command == "submit":
        try:
            params = json.loads(args.params)
        except json.JSONDecodeError as exc:
            raise ApiError(f"--params is not JSON: {exc.msg} at column {exc.colno}") from None
        job = service.submit_job(rt, args.tool, args.kind, params, owner=DEFAULT_OWNER, time_limit_s=args.time_limit)
        while args.wait and job.status not in ("succeeded", "failed", "cancelled"):
            time.sleep(0.2)
            job = service.get_job(rt, job.id, owner=SYSTEM)
        view = service.job_view(job)
        if args.wait and job.status == "succeeded":
            view["result"] = job.result
        _emit(args, view, _job_line(view) + (f"\n  result: {json.dumps(job.result)}" if view.get("result") else ""))
        return 0 if job.status != "failed" else 1
    if args.jobs_command == "list":
        jobs = [service.job_view(j) for j in service.list_jobs(rt, owner=SYSTEM, tool=args.tool, limit=args.limit)]
        _emit(args, {"jobs": jobs}, "\n".join(_job_line(j) for j in jobs) or "no jobs")
        return 0
    if args.jobs_command == "cancel":
        view = service.job_view(service.cancel_job(rt, args.id, owner=SYSTEM))
        _emit(args, view, _job_line(view))
        return 0
    job = service.get_job(rt, args.id, owner=SYSTEM)
    view = service.job_view(job)
    view["result"] = job.result
    _emit(args, view, _job_line(view) + (f"\n  result: {json.dumps(job.result)}" if job.result else ""))
    return 0


# --- parser ----------------------------------------------------------------------------------------

def _tool_cli_modules() -> dict[str, Any]:
    """Tool packages that ship a ``cli.py`` with ``register(subparsers)`` (they land with their issues)."""
    found = {}
    for tool in TOOLS:
        try:
            found[tool] = importlib.import_module(f"ecofab.{tool}.cli")
        except ModuleNotFoundError as exc:
            if exc.name != f"ecofab.{tool}.cli":
                raise
    return found


_LOOPBACK = frozenset({"127.0.0.1", "localhost", "::1", "[::1]"})
#: the longest path a Unix socket may have on Linux (sun_path is 108 bytes with its terminating NUL)
_UNIX_SOCKET_PATH_MAX = 107


def control_socket_args(data_dir: Path, port: int) -> list[str]:
    """gunicorn's control socket for this instance: in its data directory, named by its port, owner-only.

    gunicorn's default is one path per user (``~/.gunicorn/gunicorn.ctl``), shared by every instance on the host:
    a second ``ecofab serve`` (another data directory, another port) took over the first one's. A data directory
    too deep for a socket path gets none rather than a shared one.
    """
    path = Path(data_dir) / "run" / f"gunicorn-{port}.ctl"
    if len(str(path).encode()) > _UNIX_SOCKET_PATH_MAX:
        return ["--no-control-socket"]
    path.parent.mkdir(parents=True, exist_ok=True)
    return ["--control-socket", str(path), "--control-socket-mode", "384"]  # 0o600


class _VersionAction(argparse.Action):
    """``--version``: the version is read only when asked (reading it costs every command ~50 ms)."""

    def __init__(self, option_strings: list[str], dest: str, **kwargs: Any) -> None:
        super().__init__(option_strings, dest, nargs=0, help="print the version and exit", **kwargs)

    def __call__(self, parser: argparse.ArgumentParser, *args: Any, **kwargs: Any) -> None:
        parser.exit(message=f"ecofab {ecofab.__version__}\n")


def build_parser() -> argparse.ArgumentParser:
    tool_clis = _tool_cli_modules()
    pending = [t for t in TOOLS if t not in tool_clis]
    parser = argparse.ArgumentParser(
        prog="ecofab", description="ecofab: design tools that help people make things with less waste.",
        epilog=("tool commands: " + (", ".join(tool_clis) or "none yet")
                + (f"; not landed yet: {', '.join(pending)}" if pending else "")
                + ". Environment: ECOFAB_DATA_DIR, ECOFAB_DATABASE_URL, ECOFAB_QUEUE_URL (see README)."))
    parser.add_argument("--version", action=_VersionAction)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def with_json(p: argparse.ArgumentParser) -> argparse.ArgumentParser:
        p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
        return p

    p = sub.add_parser("serve", help="run the web app and its workers (Ctrl-C stops)")
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--port", type=int, default=8000)
    p.add_argument("--workers", type=int, default=2, help="job worker processes (default 2; 0 for none)")
    p.add_argument("--web-workers", type=int, default=2, help="gunicorn web processes (default 2)")
    p.set_defaults(func=cmd_serve)

    p = sub.add_parser("worker", help="run job workers only (scale-out: one per machine)")
    p.add_argument("--processes", type=int, default=2, help="worker processes (default 2)")
    p.set_defaults(func=cmd_worker)

    p = sub.add_parser("db", help="database schema")
    dsub = p.add_subparsers(dest="db_command", required=True, metavar="ACTION")
    with_json(dsub.add_parser("upgrade", help="create or migrate the database to the newest schema"))
    with_json(dsub.add_parser("current", help="show the schema revision"))
    p.set_defaults(func=cmd_db)

    with_json(sub.add_parser("health", help="database, queue and worker status")).set_defaults(func=cmd_health)

    sub.add_parser("openapi", help="print the OpenAPI document (the source of the frontend's API types)"
                   ).set_defaults(func=cmd_openapi)

    p = sub.add_parser("jobs", help="submit, list, show and cancel background jobs")
    jsub = p.add_subparsers(dest="jobs_command", required=True, metavar="ACTION")
    s = with_json(jsub.add_parser("submit", help="submit a job"))
    s.add_argument("tool", choices=TOOLS)
    s.add_argument("kind", help="job kind, e.g. demo")
    s.add_argument("--params", default="{}", help="the kind's parameters as a JSON object")
    s.add_argument("--time-limit", type=float, default=None, help="seconds (may only shorten the kind's limit)")
    s.add_argument("--wait", action="store_true", help="wait until it ends and print its result")
    s = with_json(jsub.add_parser("list", help="recent jobs"))
    s.add_argument("--tool", choices=TOOLS)
    s.add_argument("--limit", type=int, default=20)
    with_json(jsub.add_parser("show", help="one job, with its result")).add_argument("id")
    with_json(jsub.add_parser("cancel", help="cancel a job")).add_argument("id")
    p.set_defaults(func=cmd_jobs)

    p = sub.add_parser("users", help="accounts mode's users: add, list, remove, reset-password, token, tokens, "
                                     "revoke")
    usub = p.add_subparsers(dest="users_command", required=True, metavar="ACTION")
    add = with_json(usub.add_parser("add", help="add a user (asks the password, or reads it with --password-stdin)"))
    add.add_argument("name")
    add.add_argument("--admin", action="store_true", help="may change shared data (the LCA factor database)")
    add.add_argument("--password-stdin", action="store_true", help="read the password from one line of stdin")
    with_json(usub.add_parser("list", help="every user"))
    remove = with_json(usub.add_parser("remove", help="remove a user, their tokens and sessions, and what they "
                                                      "stored (deleted or given to another user)"))
    remove.add_argument("name")
    what = remove.add_mutually_exclusive_group()
    what.add_argument("--delete-data", action="store_true", help="delete everything the user stored")
    what.add_argument("--reassign-to", metavar="USER", help="give everything the user stored to USER")
    reset = with_json(usub.add_parser("reset-password", help="set a user's password; their sessions end"))
    reset.add_argument("name")
    reset.add_argument("--password-stdin", action="store_true", help="read the password from one line of stdin")
    token = with_json(usub.add_parser("token", help="make a personal API token for scripts (shown once)"))
    token.add_argument("name")
    token.add_argument("--label", default="", help="what the token is for")
    with_json(usub.add_parser("tokens", help="a user's API tokens: id, label, made, last used")).add_argument("name")
    revoke = with_json(usub.add_parser("revoke", help="revoke a user's API tokens by id; --all: every token and "
                                                      "every session (the user stays)"))
    revoke.add_argument("name")
    revoke.add_argument("ids", nargs="*", metavar="ID", help="token ids as `ecofab users tokens` lists them")
    revoke.add_argument("--all", action="store_true", help="every token, and sign out every session")
    p.set_defaults(func=cmd_users)

    for module in tool_clis.values():
        module.register(sub)
    return parser


def _password(args: argparse.Namespace) -> str:
    """The new password: one line of stdin with --password-stdin (scripts), else asked twice without echo."""
    if args.password_stdin:
        return sys.stdin.readline().rstrip("\n")
    import getpass

    first = getpass.getpass(f"password for {args.name}: ")
    if getpass.getpass("again: ") != first:
        raise ValidationFailed("the two passwords differ; nothing was changed")
    return first


def _removed_text(out: dict[str, Any]) -> str:
    rows = out["deleted"] or out["reassigned"]
    what = ", ".join(f"{n} {table}" for table, n in sorted(rows.items()))
    if out["deleted"]:
        return f"removed {out['removed']} and deleted what they stored ({what})"
    if out["reassigned"]:
        return f"removed {out['removed']}; what they stored is now {out['to']}'s ({what})"
    return f"removed {out['removed']} (they had stored nothing)"


def cmd_users(args: argparse.Namespace) -> int:
    """Accounts mode's users: add, list, remove, reset a password, make, list and revoke personal API tokens."""
    from . import users
    from .store.owner import SYSTEM

    rt = _runtime()
    accounts = rt.uow(SYSTEM)  # users, tokens and sessions are nobody's rows
    try:
        from .store.migrate import upgrade

        upgrade(rt.db)
        if args.users_command == "add":
            user = users.add_user(accounts, args.name, _password(args), admin=args.admin)
            out: Any = user
            text = f"added {user['name']}{' (admin)' if user['admin'] else ''}"
        elif args.users_command == "list":
            out = users.list_users(accounts)
            text = "\n".join(f"{u['name']}{'  admin' if u['admin'] else ''}" for u in out) or "no users yet"
        elif args.users_command == "remove":
            out = users.remove_user(accounts, args.name, delete_data=args.delete_data, reassign_to=args.reassign_to)
            text = _removed_text(out)
        elif args.users_command == "reset-password":
            ended = users.reset_password(accounts, args.name, _password(args))
            out = {"reset": args.name, **ended}
            text = (f"set a new password for {args.name}; {ended['sessions']} session(s) signed out, "
                    f"{ended['tokens']} token(s) revoked")
        elif args.users_command == "tokens":
            out = users.list_tokens(accounts, args.name)
            text = "\n".join(f"{t['id']}  {t['label'] or '-'}  made {t['created_at']}  last used "
                             f"{t['last_used_at'] or 'never'}" for t in out) or f"{args.name} has no tokens"
        elif args.users_command == "revoke":
            if args.all == bool(args.ids):
                raise ValidationFailed("name the token ids to revoke (ecofab users tokens NAME lists them), or "
                                       "--all for every token and session")
            if args.all:
                out = {"revoked": args.name, **users.revoke_access(accounts, args.name)}
                text = f"revoked {out['tokens']} token(s) and ended {out['sessions']} session(s) of {args.name}"
            else:
                out = {"revoked": args.name, "tokens": users.revoke_tokens(accounts, args.name, args.ids)}
                text = f"revoked {out['tokens']} token(s) of {args.name}"
        else:
            token = users.create_token(accounts, args.name, args.label)
            out, text = {"token": token}, token
    finally:
        rt.close()
    print(json.dumps(out) if args.json else text)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        try:
            return int(args.func(args) or 0)
        except SystemExit as stop:
            if not isinstance(stop.code, str):  # argparse's usage errors (2) and plain exit codes
                raise
            # a tool command's one-line refusal ("no such file", "not a .csv"): exit 2 like every other input error
            from .errors import ValidationFailed

            raise ValidationFailed(stop.code.split(": ", 1)[1] if stop.code.startswith("ecofab") else stop.code) \
                from None
    except ApiError as exc:
        if getattr(args, "json", False):
            print(json.dumps(exc.to_problem()))
        else:
            # one line that says what and where; the per-field list is in the --json problem
            print(f"ecofab: {exc.detail}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
