import pytest

from ecofab.jobs.demo import DemoParams, count_primes
from ecofab.jobs.errors import JobInputError


def test_counts_primes_correctly_and_reports_each_chunk():
    reports = []
    params = DemoParams().load({"limit": 100_000, "steps": 7})
    out = count_primes(params, lambda f, m="": reports.append(f))
    assert out["primes"] == 9592  # pi(10^5)
    assert reports[0] == 0.0 and reports[-1] == 1.0
    assert len(reports) == 8 and reports == sorted(reports)


@pytest.mark.parametrize("limit,expected", [(2, 0), (3, 1), (11, 4), (1000, 168)])
def test_small_bounds(limit, expected):
    assert count_primes(DemoParams().load({"limit": limit, "steps": 3}), lambda *a: None)["primes"] == expected


def test_requested_failure_is_an_input_error():
    with pytest.raises(JobInputError, match="50%"):
        count_primes(DemoParams().load({"limit": 1000, "steps": 4, "fail_at": 0.5}), lambda *a: None)


def test_a_large_chunk_reports_within_itself_so_a_cancel_is_seen_soon():
    # 2 chunks of 50 000 numbers: reports at 20 000 and 40 000 numbers into each, in order, and the count is right
    reports = []
    out = count_primes(DemoParams().load({"limit": 100_002, "steps": 2}), lambda f, m="": reports.append(f))
    assert out["primes"] == 9592
    assert len(reports) == 1 + 2 * 3 and reports == sorted(reports) and reports[-1] == 1.0
