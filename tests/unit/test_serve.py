"""`ecofab serve`'s command line for gunicorn."""


def test_each_served_instance_has_its_own_gunicorn_control_socket(tmp_path):
    from ecofab.cli import control_socket_args

    a = control_socket_args(tmp_path / "a", 8000)
    b = control_socket_args(tmp_path / "b", 8000)
    c = control_socket_args(tmp_path / "a", 8001)
    paths = {args[1] for args in (a, b, c)}
    assert all(args[0] == "--control-socket" and args[3] == "384" for args in (a, b, c)) and len(paths) == 3
    assert all((tmp_path / d / "run").is_dir() for d in ("a", "b"))  # gunicorn creates no parent directory
    # a data directory too deep for a Unix socket path gets none, never gunicorn's shared default
    assert control_socket_args(tmp_path / ("x" * 120), 8000) == ["--no-control-socket"]
