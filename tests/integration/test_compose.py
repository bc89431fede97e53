"""docker-compose.yml must parse as a compose file (no engine needed) and describe the scale-out set-up."""

import os
import shutil
import subprocess

import pytest
import yaml

from tests.conftest import REPO, require_or_skip

COMPOSE = REPO / "docker-compose.yml"


def _compose_command() -> list[str] | None:
    docker = shutil.which("docker")
    if docker and subprocess.run([docker, "compose", "version"], capture_output=True).returncode == 0:
        return [docker, "compose"]
    # no compose plugin here: the v1 client that `make setup` installs parses the same files offline
    legacy = REPO / ".venv-compose" / "bin" / "docker-compose"
    return [str(legacy)] if legacy.exists() else None


def test_compose_file_is_valid_for_docker_compose():
    if not shutil.which("docker"):
        pytest.skip("no docker client on this machine")
    cmd = _compose_command()
    if cmd is None:
        require_or_skip("docker client present but neither `docker compose` nor .venv-compose (make setup)",
                        "ECOFAB_REQUIRE_COMPOSE")
    proc = subprocess.run([*cmd, "-f", str(COMPOSE), "config", "--services"], capture_output=True, text=True,
                          env={**os.environ, "COMPOSE_PROJECT_NAME": "ecofab-check"}, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert set(proc.stdout.split()) == {"web", "worker", "redis", "postgres"}


def test_services_point_at_the_shared_database_and_queue():
    spec = yaml.safe_load(COMPOSE.read_text())
    for name in ("web", "worker"):
        env = spec["services"][name]["environment"]
        assert env["ECOFAB_DATABASE_URL"].startswith("postgresql://")
        assert env["ECOFAB_QUEUE_URL"].startswith("redis://")
        # served to a network, so users sign in (issue 23)
        assert env["ECOFAB_MODE"] == "accounts"
    # workers must be stopped with SIGINT, which lets the job in hand finish (SIGTERM would interrupt it)
    assert spec["services"]["worker"]["stop_signal"] == "SIGINT"
