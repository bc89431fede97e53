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
    assert removed.returncode == 0 and "removed bob" in removed.stdout
    assert "bob" not in users(tmp_path, "list").stdout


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
    from tests.conftest import make_settings

    rt = build_runtime(make_settings(tmp_path, mode="accounts"))
    upgrade(rt.db)
    try:
        _first_admin(rt)  # no secret: nothing is made, and the operator is told how
        assert users.list_users(rt.db) == [] and "ecofab users add" in capsys.readouterr().err
        monkeypatch.setenv("ECOFAB_ADMIN_PASSWORD", "correct horse battery")
        _first_admin(rt)
        _first_admin(rt)  # a second start finds the user and changes nothing
        assert users.list_users(rt.db) == [{"name": "admin", "admin": True}]
    finally:
        rt.close()
