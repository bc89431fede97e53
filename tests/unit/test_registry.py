import pytest

from ecofab import TOOLS
from ecofab.job_kinds import build_registry
from ecofab.jobs.registry import JobKind, JobRegistry, UnknownJobKind


def _noop(params, progress):
    return {}


def test_the_demo_job_is_offered_in_developer_mode_only():
    debug, shipped = build_registry(debug=True), build_registry()
    for tool in TOOLS:
        assert "demo" in debug.names(tool) and "demo" not in shipped.names(tool)
    assert shipped.names("lca") == ["compare"] and set(shipped.names("hacks")) == {"solve", "search"}


def test_unknown_kind_names_the_known_ones():
    registry = JobRegistry()
    registry.register(JobKind("lca", "compare", _noop))
    with pytest.raises(UnknownJobKind, match="known kinds: compare"):
        registry.get("lca", "compar")


@pytest.mark.parametrize("kind", [
    JobKind("lca", "x", _noop, time_limit_s=0),
    JobKind("lca", "x", _noop, max_attempts=0),
])
def test_limits_must_make_sense(kind):
    with pytest.raises(ValueError):
        JobRegistry().register(kind)


def test_a_kind_cannot_be_registered_twice():
    registry = JobRegistry()
    registry.register(JobKind("knit", "mesh", _noop))
    with pytest.raises(ValueError, match="twice"):
        registry.register(JobKind("knit", "mesh", _noop))

