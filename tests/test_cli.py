"""Issue 33, the third trial's command-line findings."""

import subprocess
import sys
from pathlib import Path

import pytest

from specdesc.__main__ import main

ROOT = Path(__file__).resolve().parents[1]


def test_list_shows_every_family_and_what_strengths_mean(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for heading in ("descriptors (", "operators (", "datasets (", "transformations ("):
        assert heading in out
    assert "strengths 1-5: 1, 2, 4, 6, 8 holes of 1% of the area each" in out
    assert "tosca" in out and "remesh" in out
    assert "exp(-t A l_i)" in out  # the heat trace as it is computed (finding 14: it said exp(-t l_i))
    assert main(["list", "transformations"]) == 0
    only = capsys.readouterr().out
    assert only.startswith("transformations (") and "descriptors (" not in only
    assert main(["list", "nope"]) == 2
    assert "unknown family 'nope'" in capsys.readouterr().err


def test_list_into_a_closed_pipe_ends_quietly():
    """Finding 4: `specdesc list | head -3` printed a BrokenPipeError traceback."""
    r = subprocess.run(f"{sys.executable} -m specdesc list | head -3", shell=True, capture_output=True, text=True,
                       timeout=120, cwd=ROOT)
    assert len(r.stdout.splitlines()) == 3 and "Traceback" not in r.stderr and "BrokenPipe" not in r.stderr


def test_describe_checks_its_output_before_any_work(tmp_path, capsys):
    """Finding 2: an --out that cannot be written failed with a traceback after every file was described."""
    from specdesc import write_mesh
    from specdesc.mesh.shapes import icosphere

    mesh = tmp_path / "sphere.off"
    write_mesh(icosphere(2), mesh)
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    assert main(["describe", str(mesh), "--out", str(blocker / "x.csv")]) == 2
    err = capsys.readouterr().err
    assert ("cannot write" in err or "does not exist" in err) and "described" not in err
    folder = tmp_path / "folder"
    folder.mkdir()
    (folder / "x.csv").mkdir()  # a folder where the file should go: cannot be opened for writing
    assert main(["describe", str(mesh), "--out", str(folder / "x.csv")]) == 2
    assert "cannot write" in capsys.readouterr().err
    good = tmp_path / "out.csv"
    assert main(["describe", str(mesh), "--out", str(good), "--no-cache"]) == 0 and good.is_file()


def test_the_installed_apps_help_names_run(capsys):
    """Finding 8: the app's --help did not mention run, its main command."""
    from experiments.cli import main as app

    with pytest.raises(SystemExit):
        app(["--help"])
    assert "specdesc run OVERRIDES" in capsys.readouterr().out


def test_a_clone_named_specdesc_in_the_current_folder_is_named_not_a_bare_import_error(tmp_path):
    """Trial finding 5: ``python -m specdesc`` from the folder above a clone named ``specdesc`` (git's default)
    imported the clone as a namespace package: "cannot import name 'DESCRIPTORS' from 'specdesc' (unknown
    location)". Whatever the install, the command either works or says what shadows the package."""
    root = Path(__file__).resolve().parents[1]
    (tmp_path / "specdesc").symlink_to(root, target_is_directory=True)
    r = subprocess.run([sys.executable, "-m", "specdesc", "list", "operators"], cwd=tmp_path,
                       capture_output=True, text=True, timeout=300)
    if r.returncode == 0:
        assert "cotangent" in r.stdout
    else:
        assert "Traceback" not in r.stderr and "unknown location" not in r.stderr, r.stderr
        assert "shadows" in r.stderr and str(tmp_path / "specdesc") in r.stderr, r.stderr
