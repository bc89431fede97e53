"""Request bodies that are JSON but not what a person sends: nested thousands deep, numbers with thousands of
digits, lone surrogates, oversized — each a 4xx problem saying what is wrong, never a 500 (issue 17)."""

from __future__ import annotations

import pytest

from ecofab.api.json_limits import MAX_JSON_BYTES, MAX_JSON_DEPTH


def _post(client, raw: bytes, path="/api/scraps/sets"):
    return client.post(path, data=raw, content_type="application/json")


@pytest.mark.parametrize("raw,status,fragment", [
    (b'{"name": ' + b"[" * 20_000 + b"]" * 20_000 + b"}", 422, f"nested more than {MAX_JSON_DEPTH}"),
    (b'{"name": ' + b"[" * (MAX_JSON_DEPTH + 1) + b"]" * (MAX_JSON_DEPTH + 1) + b"}", 422, "nested more than"),
    (b'{"name": 1' + b"0" * 5000 + b"}", 422, "number"),
    (b'{"name": "\\ud800"}', 422, "surrogate"),
    (b'{"name": "x' + b"y" * (MAX_JSON_BYTES + 10) + b'"}', 413, "JSON body"),
    (b'{"name": ', 422, "not valid JSON"),
])
def test_malformed_json_is_a_problem_not_a_crash(client, raw, status, fragment):
    r = _post(client, raw)
    assert r.status_code == status, r.get_data(as_text=True)[:300]
    assert r.mimetype == "application/problem+json" and fragment in r.get_json()["detail"]


def test_ordinary_json_still_works(client):
    r = _post(client, b'{"name": "stash \\u00e9 \\ud83e\\uddf6"}')  # a surrogate pair is a real character
    assert r.status_code == 201 and r.get_json()["name"] == "stash é 🧶"


def test_nul_characters_are_refused_before_they_reach_the_database(client):
    # PostgreSQL refuses NUL in text: a name, a file name or an id with one was a 500 there
    r = _post(client, b'{"name": "a\\u0000b"}')
    assert r.status_code == 422 and "NUL" in r.get_json()["detail"]
    assert client.get("/api/scraps/sets/abc%00def").status_code == 404
    assert client.get("/api/scraps/sessions?set_id=a%00b").status_code == 422
    import io

    r = client.post("/api/lca/designs", data={"file": (io.BytesIO(b"reference,footprint\nR1,0603\n"), "a\x00b.csv")},
                    content_type="multipart/form-data")
    assert r.status_code == 422 and "NUL" in r.get_json()["detail"]


def test_a_malformed_multipart_field_name_is_a_problem_not_a_crash(client):
    # found by the contract fuzzer: a field name ending in an escaped quote (`name="x\"`) parses to no name
    # at all, and the NUL check crashed on it
    body = (b'--bf\r\nContent-Disposition: form-data; name="n"\r\n\r\n36028797018963969\r\n'
            b'--bf\r\nContent-Disposition: form-data; name="\xf0\xb2\xa5\xbb\\"\r\n\r\n{}\r\n--bf--\r\n')
    r = client.post("/api/files", data=body, content_type="multipart/form-data; boundary=bf")
    assert r.status_code == 422 and r.mimetype == "application/problem+json"
    assert "field 'file'" in r.get_json()["detail"]
