"""Settings, read in one place from environment variables with local defaults.

Every setting can be overridden by a mapping passed to :func:`load_settings` (tests do this), so
nothing connects or reads the environment at import time.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

__all__ = ["MODES", "Settings", "load_settings", "repo_root"]

MODES = ("local", "accounts")


def repo_root() -> Path:
    """The checkout this package was installed from (``backend/ecofab`` → repository root)."""
    return Path(__file__).resolve().parents[2]


@dataclass(frozen=True)
class Settings:
    """Runtime configuration of the web app, the workers and the CLI.

    Durations are seconds, sizes bytes.
    """

    data_dir: Path
    database_url: str
    queue_url: str
    frontend_dir: Path
    max_upload_bytes: int = 50 * 1024 * 1024
    #: how often a worker process writes its heartbeat (and that of its running job)
    heartbeat_interval_s: float = 2.0
    #: a running job whose heartbeat is older than this is taken as lost with its worker
    stale_after_s: float = 15.0
    #: a queued job unchanged for this long with no message in the queue (its submission's enqueue was lost in a
    #: kill, or Redis restarted without persistence) is enqueued again; a second message is harmless, the claim
    #: is a conditional update and only one run happens
    lost_queued_after_s: float = 30.0
    #: open progress streams and long-polls one web process serves at once; more are a 503 with Retry-After (the
    #: pages then poll). ``ecofab serve`` gives each web process this many threads on top of its API threads,
    #: so watchers never take a thread the API needs (16 streams used to take all 16 threads and health checks
    #: timed out); a watcher parks on a condition and costs no reads of its own (ecofab.jobs.watch)
    max_watchers: int = 320
    #: at most one progress write per job this often (the last write of a job always lands)
    progress_throttle_s: float = 0.25
    #: the longest idle wait of a worker between two polls of the queue (SQLite queue; Redis blocks instead).
    #: 0.1 s: an interactive job (strip options) is picked up at once, for one small read per poll
    queue_max_delay_s: float = 0.1
    testing: bool = False
    #: "local": one user, no sign-in, served only to the allowed names (the default, for one machine);
    #: "accounts": users sign in and see only their own things (required when served beyond loopback) — see
    #: ecofab.api.security and ecofab.api.accounts
    mode: str = "local"
    #: accounts mode behind TLS: session cookies are sent over HTTPS only
    secure_cookies: bool = False
    #: the names the server answers to (Host header, any port); "*" for any. A foreign name is refused so a web
    #: page cannot reach a local server through DNS rebinding
    allowed_hosts: tuple[str, ...] = ("localhost", "127.0.0.1", "::1")
    #: how many proxies in front of the server set X-Forwarded-For/-Proto/-Host (ECOFAB_TRUSTED_PROXIES; 0, the
    #: default: none, and those headers are ignored — a client could write anything in them). Behind the TLS proxy
    #: of a deployment, 1: the client's own address then reaches the sign-in limiter (werkzeug's ProxyFix), where
    #: without it every user shares the proxy's
    trusted_proxies: int = 0
    #: a temporary upload file no process holds any more, or a stored file without a metadata row, is deleted by
    #: the storage sweep once it is this old (ECOFAB_UPLOAD_SWEEP_AGE); the sweep at a worker's start takes every
    #: temporary file no process holds, whatever its age (store.blobs)
    upload_sweep_age_s: float = 3600.0
    #: the name this machine's workers go by (ECOFAB_WORKER_HOST; empty: the machine's host name). A reaper stops a
    #: stale job's old worker only on its own host; two names on one machine make workers that must not signal each
    #: other (the fault tests of the attempt fence, which is what protects jobs across machines)
    worker_host: str = ""
    #: developer mode (ECOFAB_DEBUG=1): the demo job kind, the generic job route and the pages' developer panel
    debug: bool = False
    extra: Mapping[str, Any] = field(default_factory=dict)

    @property
    def blob_dir(self) -> Path:
        return self.data_dir / "blobs"


_ENV = {
    "data_dir": "ECOFAB_DATA_DIR",
    "database_url": "ECOFAB_DATABASE_URL",
    "queue_url": "ECOFAB_QUEUE_URL",
    "frontend_dir": "ECOFAB_FRONTEND_DIR",
    "max_upload_bytes": "ECOFAB_MAX_UPLOAD_BYTES",
    "heartbeat_interval_s": "ECOFAB_HEARTBEAT_INTERVAL",
    "stale_after_s": "ECOFAB_STALE_AFTER",
    "lost_queued_after_s": "ECOFAB_LOST_QUEUED_AFTER",
    "max_watchers": "ECOFAB_MAX_WATCHERS",
    "trusted_proxies": "ECOFAB_TRUSTED_PROXIES",
    "upload_sweep_age_s": "ECOFAB_UPLOAD_SWEEP_AGE",
}


def load_settings(overrides: Mapping[str, Any] | None = None, environ: Mapping[str, str] | None = None) -> Settings:
    """Build :class:`Settings` from defaults, then the environment, then ``overrides``.

    Parameters
    ----------
    overrides
        Keys are :class:`Settings` field names (``database_url``, ``testing`` …). Unknown keys are
        kept in ``Settings.extra`` so a tool can read its own options.
    environ
        The environment to read (``os.environ`` by default).
    """
    env = os.environ if environ is None else environ
    overrides = dict(overrides or {})
    known = {f.name for f in fields(Settings)}
    extra = {k: v for k, v in overrides.items() if k not in known}
    overrides = {k: v for k, v in overrides.items() if k in known}

    data_dir = Path(overrides.get("data_dir") or env.get(_ENV["data_dir"]) or "var").expanduser().resolve()
    settings = Settings(
        data_dir=data_dir,
        database_url=env.get(_ENV["database_url"]) or f"sqlite:///{data_dir / 'ecofab.db'}",
        queue_url=env.get(_ENV["queue_url"]) or f"sqlite:///{data_dir / 'queue.db'}",
        frontend_dir=Path(env.get(_ENV["frontend_dir"]) or repo_root() / "frontend" / "dist"),
        extra=extra,
    )
    from_env: dict[str, Any] = {}
    for name in ("max_upload_bytes", "max_watchers", "trusted_proxies"):
        if env.get(_ENV[name]):
            from_env[name] = int(env[_ENV[name]])
    for name in ("heartbeat_interval_s", "stale_after_s", "lost_queued_after_s", "upload_sweep_age_s"):
        if env.get(_ENV[name]):
            from_env[name] = float(env[_ENV[name]])
    if env.get("ECOFAB_MODE"):
        from_env["mode"] = env["ECOFAB_MODE"].strip().lower()
    if env.get("ECOFAB_SECURE_COOKIES"):
        from_env["secure_cookies"] = env["ECOFAB_SECURE_COOKIES"].strip().lower() in ("1", "true", "yes", "on")
    if env.get("ECOFAB_ALLOWED_HOSTS"):
        from_env["allowed_hosts"] = tuple(h.strip() for h in env["ECOFAB_ALLOWED_HOSTS"].split(",") if h.strip())
    if env.get("ECOFAB_WORKER_HOST"):
        from_env["worker_host"] = env["ECOFAB_WORKER_HOST"].strip()
    if env.get("ECOFAB_DEBUG"):
        from_env["debug"] = env["ECOFAB_DEBUG"].strip().lower() in ("1", "true", "yes", "on")
    settings = replace(settings, **from_env)
    if "data_dir" in overrides:
        overrides["data_dir"] = data_dir
        # derived defaults follow an overridden data dir unless they are overridden themselves
        overrides.setdefault("database_url", env.get(_ENV["database_url"]) or f"sqlite:///{data_dir / 'ecofab.db'}")
        overrides.setdefault("queue_url", env.get(_ENV["queue_url"]) or f"sqlite:///{data_dir / 'queue.db'}")
    if "frontend_dir" in overrides:
        overrides["frontend_dir"] = Path(overrides["frontend_dir"])
    settings = replace(settings, **overrides)
    if not 0 <= settings.trusted_proxies <= 10:
        raise ValueError(f"ECOFAB_TRUSTED_PROXIES is how many proxies stand in front (0–10), not "
                         f"{settings.trusted_proxies!r}")
    if settings.mode not in MODES:
        raise ValueError(f"ECOFAB_MODE must be one of {', '.join(MODES)}, not {settings.mode!r}")
    return settings
