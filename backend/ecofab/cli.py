"""The ``ecofab`` command: serve the app, run workers, migrate the database, drive jobs.

Every command that prints results takes ``--json`` (one JSON object on stdout) for scripting.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from typing import Any

from . import TOOLS, __version__
from .config import load_settings
from .errors import ApiError

__all__ = ["main"]


def _runtime():  # noqa: ANN202
    from .runtime import build_runtime

    return build_runtime(load_settings())


def _emit(args: argparse.Namespace, data: dict[str, Any], text: str) -> None:
    print(json.dumps(data, indent=None if args.json else 2) if args.json else text)


# --- serve / worker / db ---------------------------------------------------------------------------

def cmd_db(args: argparse.Namespace) -> int:
    from .store.migrate import current_revision, head_revision, upgrade

    rt = _runtime()
    if args.db_command == "upgrade":
        rev = upgrade(rt.db)
        _emit(args, {"database": rt.db.engine.url.render_as_string(hide_password=True), "revision": rev},
              f"database at revision {rev} ({rt.db.engine.url.render_as_string(hide_password=True)})")
    else:
        cur, head = current_revision(rt.db), head_revision()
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


def cmd_serve(args: argparse.Namespace) -> int:
    """Migrate, then run gunicorn and a worker pool as child processes until Ctrl-C."""
    from .store.migrate import upgrade

    rt = _runtime()
    upgrade(rt.db)
    rt.close()
    env = dict(os.environ, ECOFAB_DATA_DIR=str(rt.settings.data_dir))
    web = [sys.executable, "-m", "gunicorn", "--bind", f"{args.host}:{args.port}", "--workers",
           str(args.web_workers), "--worker-class", "gthread", "--threads", "8", "--timeout", "120",
           "--graceful-timeout", "10", "--limit-request-line", "8190", "--access-logfile", "-",
           "ecofab.app:create_app()"]
    children: list[subprocess.Popen] = [subprocess.Popen(web, env=env)]
    if args.workers > 0:
        children.append(subprocess.Popen([sys.executable, "-m", "ecofab.cli", "worker", "--processes",
                                          str(args.workers)], env=env))
    print(f"ecofab {__version__} serving http://{args.host}:{args.port}/ with {args.workers} worker "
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
            if child.poll() is not None:
                print(f"ecofab serve: {child.args[2]} exited with {child.returncode}; stopping", file=sys.stderr)  # type: ignore[index, str-bytes-safe]
                code, stopping = child.returncode or 1, True
        time.sleep(0.2)
    # workers get SIGINT (finish the job in hand), the web server SIGTERM (graceful)
    for child in children:
        if child.poll() is None:
            child.send_signal(signal.SIGINT if child is not children[0] else signal.SIGTERM)
    deadline = time.monotonic() + 30
    for child in children:
        try:
            child.wait(timeout=max(0.1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            child.kill()
    return code


# --- health / jobs ---------------------------------------------------------------------------------

def cmd_health(args: argparse.Namespace) -> int:
    from .config import load_settings
    from .jobs.service import health
    from .runtime import build_runtime

    rt = build_runtime(load_settings())
    try:
        data = health(rt)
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

    rt = _runtime()
    if args.jobs_command == "submit":
        try:
            params = json.loads(args.params)
        except json.JSONDecodeError as exc:
            raise ApiError(f"--params is not JSON: {exc.msg} at column {exc.colno}") from None
        job = service.submit_job(rt, args.tool, args.kind, params, time_limit_s=args.time_limit)
        while args.wait and job.status not in ("succeeded", "failed", "cancelled"):
            time.sleep(0.2)
            job = service.get_job(rt, job.id)
        view = service.job_view(job)
        if args.wait and job.status == "succeeded":
            view["result"] = job.result
        _emit(args, view, _job_line(view) + (f"\n  result: {json.dumps(job.result)}" if view.get("result") else ""))
        return 0 if job.status != "failed" else 1
    if args.jobs_command == "list":
        jobs = [service.job_view(j) for j in service.list_jobs(rt, tool=args.tool, limit=args.limit)]
        _emit(args, {"jobs": jobs}, "\n".join(_job_line(j) for j in jobs) or "no jobs")
        return 0
    if args.jobs_command == "cancel":
        view = service.job_view(service.cancel_job(rt, args.id))
        _emit(args, view, _job_line(view))
        return 0
    job = service.get_job(rt, args.id)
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


def build_parser() -> argparse.ArgumentParser:
    tool_clis = _tool_cli_modules()
    pending = [t for t in TOOLS if t not in tool_clis]
    parser = argparse.ArgumentParser(
        prog="ecofab", description="ecofab: design tools that help people make things with less waste.",
        epilog=("tool commands: " + (", ".join(tool_clis) or "none yet")
                + (f"; not landed yet: {', '.join(pending)}" if pending else "")
                + ". Environment: ECOFAB_DATA_DIR, ECOFAB_DATABASE_URL, ECOFAB_QUEUE_URL (see README)."))
    parser.add_argument("--version", action="version", version=f"ecofab {__version__}")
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

    for module in tool_clis.values():
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except ApiError as exc:
        if getattr(args, "json", False):
            print(json.dumps(exc.to_problem()))
        else:
            # one line that says what and where; the per-field list is in the --json problem
            print(f"ecofab: {exc.detail}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
