"""`ecofab users …` as an operator runs it, and `ecofab serve` refusing the network in local mode (issue 23)."""

import json

from tests.integration.test_cli import ecofab


def users(tmp_path, *args, stdin=None):
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if not k.startswith("ECOFAB_")}
    env.update(ECOFAB_DATA_DIR=str(tmp_path / "var"))
    return subprocess.run([sys.executable, "-m", "ecofab.cli", "users", *args], capture_output=True, text=True,
                          env=env, input=stdin, timeout=120)


def test_users_are_added_listed_given_tokens_reset_and_removed(tmp_path):
    added = users(tmp_path, "add", "ann", "--admin", "--password-stdin", "--json", stdin="correct horse battery\n")
    assert added.returncode == 0, added.stderr
    assert json.loads(added.stdout) == {"name": "ann", "admin": True}
    assert users(tmp_path, "add", "bob", "--password-stdin", stdin="another long one\n").returncode == 0
    listed = users(tmp_path, "list", "--json")
    assert json.loads(listed.stdout) == [{"name": "ann", "admin": True}, {"name": "bob", "admin": False}]
    token = users(tmp_path, "token", "bob", "--label", "ci")
    assert token.returncode == 0 and token.stdout.startswith("ecf_") and len(token.stdout.strip()) > 40
    assert users(tmp_path, "reset-password", "bob", "--password-stdin", stdin="a new long one\n").returncode == 0
    removed = users(tmp_path, "remove", "bob")
    assert removed.returncode == 0 and "removed bob (they had stored nothing)" in removed.stdout
    assert "bob" not in users(tmp_path, "list").stdout


def test_tokens_are_listed_and_revoked_and_a_password_reset_revokes_the_rest(tmp_path, monkeypatch, capsys):
    users = InProcess(tmp_path, monkeypatch, capsys)
    assert users(tmp_path, "add", "bob", "--password-stdin", stdin="another long one\n").returncode == 0
    made = [users(tmp_path, "token", "bob", "--label", label, "--json") for label in ("ci", "laptop")]
    ci, laptop = (json.loads(m.stdout)["token"] for m in made)
    listed = json.loads(users(tmp_path, "tokens", "bob", "--json").stdout)
    assert [t["label"] for t in listed] == ["ci", "laptop"] and all(t["last_used_at"] is None for t in listed)
    assert ci not in json.dumps(listed) and laptop not in json.dumps(listed)
    text = users(tmp_path, "tokens", "bob").stdout
    assert listed[0]["id"] in text and "last used never" in text
    revoked = users(tmp_path, "revoke", "bob", listed[0]["id"])
    assert revoked.returncode == 0 and "revoked 1 token(s) of bob" in revoked.stdout
    assert [t["label"] for t in json.loads(users(tmp_path, "tokens", "bob", "--json").stdout)] == ["laptop"]
    unknown = users(tmp_path, "revoke", "bob", listed[0]["id"])
    assert unknown.returncode == 2 and unknown.stderr.count("\n") == 1 and "no token" in unknown.stderr
    neither = users(tmp_path, "revoke", "bob")
    assert neither.returncode == 2 and "--all" in neither.stderr
    reset = users(tmp_path, "reset-password", "bob", "--password-stdin", "--json", stdin="a new long one\n")
    assert json.loads(reset.stdout) == {"reset": "bob", "sessions": 0, "tokens": 1}
    assert "bob has no tokens" in users(tmp_path, "tokens", "bob").stdout
    # --all: every token and every session, the user kept
    from ecofab import users as accounts
    from ecofab.runtime import build_runtime
    from ecofab.store.owner import SYSTEM
    from tests.conftest import make_settings

    rt = build_runtime(make_settings(tmp_path))
    sid = accounts.start_session(rt.uow(SYSTEM), "bob")
    token = accounts.create_token(rt.uow(SYSTEM), "bob", "script")
    cut = users(tmp_path, "revoke", "bob", "--all", "--json")
    assert json.loads(cut.stdout) == {"revoked": "bob", "sessions": 1, "tokens": 1}
    assert accounts.user_of_session(rt.uow(SYSTEM), sid) is None
    assert accounts.user_of_token(rt.uow(SYSTEM), token) is None
    assert accounts.get_user(rt.uow(SYSTEM), "bob") is not None
    rt.close()


def test_removing_a_user_who_stored_things_needs_delete_or_reassign(tmp_path, monkeypatch, capsys):
    import pytest

    from ecofab.runtime import build_runtime
    from ecofab.store.models import ScrapSetRecord
    from tests.conftest import make_settings

    users = InProcess(tmp_path, monkeypatch, capsys)

    for name in ("ann", "bob"):
        assert users(tmp_path, "add", name, "--password-stdin", stdin="correct horse battery\n").returncode == 0
    rt = build_runtime(make_settings(tmp_path))
    with rt.db.session() as s:
        s.add_all(ScrapSetRecord(id=f"set{i}", owner="bob", data={}, version=1, name=f"bob's {i}") for i in range(2))
    rt.close()
    refused = users(tmp_path, "remove", "bob")
    assert refused.returncode == 2 and refused.stderr.count("\n") == 1
    assert "2 scrap_sets" in refused.stderr and "--delete-data" in refused.stderr and "--reassign-to" in refused.stderr
    with pytest.raises(SystemExit) as both:  # argparse: one or the other
        users(tmp_path, "remove", "bob", "--delete-data", "--reassign-to", "ann")
    assert both.value.code == 2
    moved = users(tmp_path, "remove", "bob", "--reassign-to", "ann", "--json")
    assert moved.returncode == 0, moved.stderr
    assert json.loads(moved.stdout) == {"removed": "bob", "deleted": {}, "reassigned": {"scrap_sets": 2},
                                        "to": "ann"}
    assert users(tmp_path, "add", "bob", "--password-stdin", stdin="correct horse battery\n").returncode == 0
    rt = build_runtime(make_settings(tmp_path))
    with rt.db.session() as s:
        owners = sorted(r.owner for r in s.query(ScrapSetRecord))
    rt.close()
    assert owners == ["ann", "ann"]  # the new bob has none of them
    deleted = users(tmp_path, "remove", "ann", "--delete-data")
    assert deleted.returncode == 0 and "deleted what they stored (2 scrap_sets)" in deleted.stdout


class InProcess:
    """``ecofab users …`` run by ``cli.main`` in this process (a subprocess costs seconds of imports each time)."""

    def __init__(self, tmp_path, monkeypatch, capsys):
        self.monkeypatch, self.capsys = monkeypatch, capsys
        for key in [k for k in __import__("os").environ if k.startswith("ECOFAB_")]:
            monkeypatch.delenv(key)
        monkeypatch.setenv("ECOFAB_DATA_DIR", str(tmp_path / "var"))

    def __call__(self, _tmp_path, *args, stdin=""):
        import io
        import subprocess

        from ecofab.cli import main

        self.monkeypatch.setattr("sys.stdin", io.StringIO(stdin))
        code = main(["users", *args])
        out = self.capsys.readouterr()
        return subprocess.CompletedProcess(args, code, out.out, out.err)


def test_bad_names_passwords_and_duplicates_are_one_line_and_exit_2(tmp_path):
    short = users(tmp_path, "add", "ann", "--password-stdin", stdin="short\n")
    assert short.returncode == 2 and short.stderr.count("\n") == 1 and "10–256 characters" in short.stderr
    bad = users(tmp_path, "add", "Ann Smith", "--password-stdin", "--json", stdin="correct horse battery\n")
    assert bad.returncode == 2 and json.loads(bad.stdout)["errors"] == {"name": ["not a valid user name"]}
    assert users(tmp_path, "add", "ann", "--password-stdin", stdin="correct horse battery\n").returncode == 0
    again = users(tmp_path, "add", "ann", "--password-stdin", stdin="correct horse battery\n")
    assert again.returncode == 2 and "already a user 'ann'" in again.stderr
    missing = users(tmp_path, "remove", "nobody")
    assert missing.returncode == 2 and "no user 'nobody'" in missing.stderr


def test_serving_beyond_loopback_needs_accounts_mode(tmp_path):
    run = ecofab(tmp_path, "serve", "--host", "0.0.0.0", "--port", "8999")
    assert run.returncode == 2 and "needs accounts mode" in run.stderr and "ECOFAB_MODE=accounts" in run.stderr



def test_the_first_start_in_accounts_mode_makes_the_admin_from_its_secret(tmp_path, monkeypatch, capsys):
    from ecofab import users
    from ecofab.cli import _first_admin
    from ecofab.runtime import build_runtime
    from ecofab.store.migrate import upgrade
    from ecofab.store.owner import SYSTEM
    from tests.conftest import make_settings

    rt = build_runtime(make_settings(tmp_path, mode="accounts"))
    upgrade(rt.db)
    try:
        _first_admin(rt)  # no secret: nothing is made, and the operator is told how
        assert users.list_users(rt.uow(SYSTEM)) == [] and "ecofab users add" in capsys.readouterr().err
        monkeypatch.setenv("ECOFAB_ADMIN_PASSWORD", "correct horse battery")
        _first_admin(rt)
        _first_admin(rt)  # a second start finds the user and changes nothing
        assert users.list_users(rt.uow(SYSTEM)) == [{"name": "admin", "admin": True}]
    finally:
        rt.close()
