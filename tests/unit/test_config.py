from pathlib import Path

from ecofab.config import load_settings


def test_defaults_put_everything_under_the_data_dir(tmp_path: Path):
    s = load_settings(environ={"ECOFAB_DATA_DIR": str(tmp_path)})
    assert s.data_dir == tmp_path.resolve()
    assert s.database_url == f"sqlite:///{tmp_path.resolve() / 'ecofab.db'}"
    assert s.queue_url == f"sqlite:///{tmp_path.resolve() / 'queue.db'}"
    assert s.blob_dir == tmp_path.resolve() / "blobs"


def test_environment_selects_the_scale_out_services(tmp_path: Path):
    s = load_settings(environ={"ECOFAB_DATA_DIR": str(tmp_path),
                               "ECOFAB_DATABASE_URL": "postgresql://u@db/ecofab",
                               "ECOFAB_QUEUE_URL": "redis://cache:6379/0",
                               "ECOFAB_MAX_UPLOAD_BYTES": "1000", "ECOFAB_STALE_AFTER": "7.5"})
    assert s.database_url == "postgresql://u@db/ecofab"
    assert s.queue_url == "redis://cache:6379/0"
    assert s.max_upload_bytes == 1000
    assert s.stale_after_s == 7.5


def test_overrides_win_and_a_moved_data_dir_moves_its_databases(tmp_path: Path):
    s = load_settings({"data_dir": tmp_path / "elsewhere", "testing": True, "scraps_dpi": 300}, environ={})
    assert s.testing is True
    assert s.database_url.endswith("elsewhere/ecofab.db")
    assert s.extra == {"scraps_dpi": 300}
