"""Job kinds: what a tool can run in the background, with its limits."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

from marshmallow import Schema

if TYPE_CHECKING:
    from ..store.blobs import BlobStore
    from ..store.database import Database
    from ..store.unit_of_work import SqlUnitOfWork

__all__ = ["JobContext", "JobKind", "JobOutput", "JobRegistry", "Progress", "UnknownJobKind"]


class Progress(Protocol):
    def __call__(self, fraction: float, message: str = "", partial: dict | None = None) -> None:
        """Report ``fraction`` (0..1) done, optionally with results so far (``partial``, JSON);
        raises ``JobCancelled`` / ``JobTimeLimitExceeded``."""


@dataclass(frozen=True)
class JobOutput:
    """What a job function may return instead of a plain dict: JSON data plus named files.

    ``files`` maps a name (``"instructions.pdf"``) to ``(bytes, media type)``.
    """

    data: Mapping[str, Any] = field(default_factory=dict)
    files: Mapping[str, tuple[bytes, str]] = field(default_factory=dict)


@dataclass(frozen=True)
class JobContext:
    """Storage a job may need (kinds registered with ``with_context=True`` get it as a third argument)."""

    job_id: str
    db: Database
    blobs: BlobStore
    #: who submitted the job: what it reads and stores is theirs (``store.owner``)
    owner: str

    def uow(self) -> SqlUnitOfWork:
        """A unit of work over this job's database and blob store, as its owner (``ecofab.store.unit_of_work``)."""
        from ..store.unit_of_work import SqlUnitOfWork

        return SqlUnitOfWork(self.db, self.blobs, owner=self.owner)


#: ``run(params, progress)``, or ``run(params, progress, context)`` for a kind registered ``with_context``
JobFunction = Callable[..., "Mapping[str, Any] | JobOutput | None"]


@dataclass(frozen=True)
class JobKind:
    """A kind of job a tool runs.

    Attributes
    ----------
    tool, name
        The kind is addressed as ``POST /api/<tool>/jobs {"kind": name}``.
    run
        ``(params, progress) -> dict | JobOutput``: plain Python, no Flask or huey inside.
    params_schema
        marshmallow schema validating ``params`` at submission (422 with per-field errors).
    time_limit_s
        Wall-clock limit of one attempt, seconds.
    max_attempts
        Attempts in all, counting re-runs after a lost worker or a ``RetryableJobError``.
        Keep 1 for kinds whose effects must not happen twice.
    """

    tool: str
    name: str
    run: JobFunction
    params_schema: type[Schema] | None = None
    time_limit_s: float = 600.0
    max_attempts: int = 2
    description: str = ""
    #: call ``run(params, progress, JobContext)``: for jobs that read or write stored documents
    with_context: bool = False


class UnknownJobKind(LookupError):
    def __init__(self, tool: str, name: str, known: list[str]) -> None:
        super().__init__(f"tool {tool!r} has no job kind {name!r}; known kinds: {', '.join(known) or 'none'}")
        self.tool, self.name, self.known = tool, name, known


class JobRegistry:
    def __init__(self) -> None:
        self._kinds: dict[tuple[str, str], JobKind] = {}

    def register(self, kind: JobKind) -> JobKind:
        key = (kind.tool, kind.name)
        if key in self._kinds:
            raise ValueError(f"job kind {kind.tool}/{kind.name} is registered twice")
        if kind.time_limit_s <= 0 or kind.max_attempts < 1:
            raise ValueError("time_limit_s must be > 0 and max_attempts >= 1")
        self._kinds[key] = kind
        return kind

    def get(self, tool: str, name: str) -> JobKind:
        try:
            return self._kinds[(tool, name)]
        except KeyError:
            raise UnknownJobKind(tool, name, self.names(tool)) from None

    def names(self, tool: str) -> list[str]:
        return sorted(n for t, n in self._kinds if t == tool)

    def kinds(self, tool: str) -> list[JobKind]:
        return [self._kinds[(tool, n)] for n in self.names(tool)]

    def all_kinds(self) -> list[JobKind]:
        return [self._kinds[key] for key in sorted(self._kinds)]
