"""The package works outside the checkout: ``python -m build`` makes an sdist and, from it, a
wheel holding everything the commands read at run time and none of the tests' data; the wheel,
installed into a fresh virtual environment, runs the paper's workflow from a folder that is not
the checkout (examples --copy + run, measure of a named genome, evolve with the packaged
config, validate of a bad file) with the exit statuses of docs/cli.md, and a missing packaged
file is one line, not a traceback.

No network: the build uses this Python's setuptools (``--no-isolation``) and the venv sees the
already-installed dependencies (``--system-site-packages``; the wheel itself goes in with
``--no-deps``).  The source is a copy of the checkout's tracked and unignored files, so
nothing is built inside the shared working tree and no untracked build output gets packaged.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tarfile
import venv
import zipfile
from pathlib import Path

import pytest

from tests.conftest import ROOT

pytest.importorskip("build", reason="python -m build is in the test extra (pip install -e '.[test]')")

DIST = "cpm_potts"                      # the distribution's file-name form (pyproject: cpm-potts)
PACKAGES = ("cpm", "cc3dml", "steppables")
JUNK = ("__pycache__", ".pyc", ".nbi", ".nbc")


def _source_files() -> list:
    """The checkout's files as `git ls-files` sees them (tracked + untracked-not-ignored)."""
    try:
        out = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-co", "--exclude-standard", "-z"],
                             capture_output=True, check=True, timeout=60).stdout
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("the source list comes from git (run from a git checkout)")
    return [p for p in out.decode().split("\0") if p and (ROOT / p).is_file()]


def _run(cmd, cwd, env, timeout=300):
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """(source copy, sdist, wheel): python -m build (sdist, then the wheel from the sdist)."""
    base = tmp_path_factory.mktemp("packaging")
    src = base / "src"
    for rel in _source_files():
        if any(j in rel for j in JUNK):
            continue
        (src / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / rel, src / rel)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    r = _run([sys.executable, "-m", "build", "--no-isolation", "--outdir", str(base / "dist"), str(src)], base, env)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    sdists = sorted((base / "dist").glob(f"{DIST}-*.tar.gz")) or sorted((base / "dist").glob("cpm-potts-*.tar.gz"))
    wheels = sorted((base / "dist").glob(f"{DIST}-*-py3-none-any.whl"))
    assert len(sdists) == 1 and len(wheels) == 1, sorted(p.name for p in (base / "dist").iterdir())
    return src, sdists[0], wheels[0]


def test_wheel_holds_every_package_file_and_example_and_nothing_else(built):
    src, _, whl = built
    names = set(zipfile.ZipFile(whl).namelist())
    tops = {n.split("/")[0] for n in names}
    assert tops - set(PACKAGES) == {next(t for t in tops if t.endswith(".dist-info"))}, tops
    # every file of the three packages (code and data such as cpm/viewer/player.html)
    expected = {p.relative_to(src).as_posix() for pkg in PACKAGES for p in (src / pkg).rglob("*") if p.is_file()}
    # every file of every example project, under cpm/examples/
    expected |= {"cpm/examples/" + p.relative_to(src / "models").as_posix()
                 for p in (src / "models").rglob("*") if p.is_file()}
    missing = sorted(expected - names)
    assert not missing, (f"missing from the wheel: {missing[:10]} (a new package directory goes into "
                         f"pyproject.toml's [tool.setuptools] packages; a new data file type into package-data)")
    extra = sorted(n for n in names - expected if ".dist-info/" not in n)
    assert not extra, f"the wheel holds files the source does not: {extra[:10]}"
    assert not [n for n in names if any(j in n for j in JUNK)]
    meta = zipfile.ZipFile(whl).read(next(n for n in names if n.endswith(".dist-info/METADATA"))).decode()
    for line in ("Name: cpm-potts", "License: MIT", "Requires-Python: >=3.11",
                 "Classifier: License :: OSI Approved :: MIT License"):
        assert line in meta.splitlines(), line
    ep = zipfile.ZipFile(whl).read(next(n for n in names if n.endswith(".dist-info/entry_points.txt"))).decode()
    assert "cpm = cpm.cli:main" in ep


def test_sdist_has_the_sources_and_examples_but_no_tests_data(built):
    src, sdist, _ = built
    with tarfile.open(sdist) as t:
        names = {n.split("/", 1)[1] for n in t.getnames() if "/" in n}
    for need in ("pyproject.toml", "README.md", "LICENSE", "models/protocell/genomes.yaml",
                 "models/protocell/evolve.yaml", "models/protocell/Simulation/protocellSteppables.py",
                 "models/examples.yaml", "cpm/viewer/player.html", "cpm/cli/__init__.py"):
        assert need in names, need
    tops = {n.split("/")[0] for n in names}
    assert not tops & {"tests", "benchmarks", "docs", "out", ".ci"}, tops


def _one_line_error(r, *needles):
    err = r.stderr.strip()
    assert "Traceback" not in r.stderr and len(err.splitlines()) == 1, r.stderr
    for n in needles:
        assert n in err, (n, err)


def test_installed_wheel_runs_the_workflow_outside_the_checkout(built, tmp_path):
    _, _, whl = built
    env_dir = tmp_path / "venv"
    venv.EnvBuilder(system_site_packages=True, with_pip=False).create(env_dir)
    py = env_dir / "bin" / "python"
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env["PATH"] = f"{env_dir / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["VIRTUAL_ENV"] = str(env_dir)
    r = _run([sys.executable, "-m", "pip", "--python", str(py), "install", "--no-deps", "--no-index",
              "--disable-pip-version-check", "--quiet", str(whl)], tmp_path, env)
    assert r.returncode == 0, r.stderr[-3000:]
    user = tmp_path / "user"                        # a new user's folder: not the checkout
    user.mkdir()
    cpm = [str(env_dir / "bin" / "cpm")]

    r = _run([str(py), "-c", "import cpm, cpm.examples as e; print(cpm.__file__); print(e.__file__)"], user, env)
    assert r.returncode == 0, r.stderr
    for f in r.stdout.split():
        assert Path(f).resolve().is_relative_to(env_dir.resolve()), f"{f} is not the installed copy"

    r = _run(cpm + ["examples"], user, env)
    assert r.returncode == 0, r.stderr
    assert "protocell" in r.stdout and "cellsort.xml" in r.stdout

    r = _run(cpm + ["examples", "--copy", "cellsort", "mine"], user, env)
    assert r.returncode == 0, r.stderr
    model = user / "mine" / "cellsort" / "cellsort.xml"
    assert model.is_file()
    r = _run(cpm + ["run", str(model), "--steps", "5", "--out", "run1", "--quiet"], user, env)
    assert r.returncode == 0, r.stderr[-3000:]
    assert (user / "run1" / "summary.json").is_file()

    r = _run(cpm + ["measure", "two-cell", "--runs", "1", "--cycles", "1", "--zone", "60", "--jobs", "1",
                    "--quiet", "--json"], user, env)
    assert r.returncode == 0, r.stderr[-3000:]
    assert '"name": "two-cell"' in r.stdout

    r = _run(cpm + ["evolve", "--population", "4", "--generations", "1", "--runs", "1", "--cycles", "1",
                    "--workers", "1", "--out", "evo", "--quiet"], user, env)
    assert r.returncode == 0, r.stderr[-3000:]
    assert (user / "evo" / "checkpoint.json").is_file() and (user / "evo" / "generations.csv").is_file()

    r = _run(cpm + ["evolve", "--print-config"], user, env)
    assert r.returncode == 0 and "population:" in r.stdout, r.stderr

    bad = user / "bad.xml"
    bad.write_text("<CompuCell3D>\n  <Potts>\n    <Dimensions x=\"10\" y=\"10\" z=\"1\"/>\n  </Potts>\n  <Plugin>\n"
                   "</CompuCell3D>\n")
    r = _run(cpm + ["validate", str(bad)], user, env)
    assert r.returncode == 1, (r.returncode, r.stdout, r.stderr)
    assert "bad.xml:" in r.stdout + r.stderr and "Traceback" not in r.stdout + r.stderr

    # a broken install: the packaged genomes / model missing -> one line, exit 1
    r = _run([str(py), "-c", "import cpm.resources as R; print(R.protocell_file())"], user, env)
    installed = Path(r.stdout.strip())
    (installed / "genomes.yaml").unlink()
    r = _run(cpm + ["measure", "two-cell", "--runs", "1", "--cycles", "1"], user, env)
    assert r.returncode == 1, (r.returncode, r.stderr)
    _one_line_error(r, "genomes.yaml", "missing", "reinstall")
    (installed / "evolve.yaml").unlink()
    r = _run(cpm + ["evolve", "--out", "evo2"], user, env)
    assert r.returncode == 1, (r.returncode, r.stderr)
    _one_line_error(r, "evolve.yaml", "missing")
