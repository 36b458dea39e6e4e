"""Issue 33: one knob for each of the data and the cache (paths.data, paths.cache)."""

import io
import json
import os
import subprocess
import sys
import tarfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _fake_tosca(folder: Path) -> Path:
    """A tosca_hires.tar.xz of four small meshes in two classes, in TOSCA's layout."""
    import specdesc
    from specdesc.mesh.shapes import blob

    folder.mkdir(parents=True, exist_ok=True)
    rows = ["file,class"]
    with tarfile.open(folder / "tosca_hires.tar.xz", "w:xz") as tf:
        for i, cls in enumerate(["cat", "cat", "wolf", "wolf"]):
            name = f"{cls}{i}.off"
            path = folder / name
            specdesc.write_mesh(blob(2, seed=i if cls == "cat" else 10 + i), path)
            tf.add(path, arcname=f"tosca_hires/{name}")
            path.unlink()
            rows.append(f"{name},{cls}")
        for name, text in (("labels.csv", "\n".join(rows) + "\n"), ("LICENSE.txt", "test data\n")):
            b = text.encode()
            info = tarfile.TarInfo(f"tosca_hires/{name}")
            info.size = len(b)
            tf.addfile(info, io.BytesIO(b))
    return folder


@pytest.mark.slow
def test_paths_alone_find_the_data_and_hold_everything_the_run_stores(tmp_path):
    """SPECDESC_DATA unset and SPECDESC_CACHE unusable (below a file): paths.data finds the archive and
    paths.cache takes everything, the unpacked archive included."""
    data = _fake_tosca(tmp_path / "data")
    blocker = tmp_path / "not_a_folder"
    blocker.write_text("")
    cache, out = tmp_path / "cache", tmp_path / "out"
    env = {k: v for k, v in os.environ.items() if k not in ("SPECDESC_DATA", "SPECDESC_CACHE")}
    env.update(SPECDESC_CACHE=str(blocker / "cache"), PYTHONPATH=str(ROOT))
    r = subprocess.run([sys.executable, str(ROOT / "run.py"), "dataset=tosca", f"paths.data={data}",
                        f"paths.cache={cache}", f"paths.output={out}", "task.figures=false", "compute.prefetch=[]"],
                       capture_output=True, text=True, timeout=600, env=env, cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    (m,) = out.rglob("metrics.json")
    assert json.loads(m.read_text())["n_shapes"] == 4
    assert (cache / "data" / "tosca_hires" / "labels.csv").is_file()  # the archive unpacked under paths.cache
    assert (cache / "spectra").is_dir() and (cache / "features").is_dir()
    # and the cache tools follow it
    r = subprocess.run([sys.executable, "-m", "specdesc", "cache", "--root", str(cache)], capture_output=True,
                       text=True, timeout=300, env=env)
    assert r.returncode == 0 and "spectra" in r.stdout, r.stderr[-2000:]
