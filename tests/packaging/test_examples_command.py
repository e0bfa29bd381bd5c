"""`cpm examples` lists and copies the packaged example projects; the packaged protocell files
are found through importlib.resources (cpm/resources.py); a missing one is one clear error."""
from __future__ import annotations

import importlib.metadata
import importlib.resources
import json
from pathlib import Path

import pytest
import yaml

from cpm.cli import main as cli
from cpm.resources import ResourceError
from tests.conftest import ROOT

MODELS = ROOT / "models"


def _folders():
    return sorted(d.name for d in MODELS.iterdir() if d.is_dir() and not d.name.startswith(("_", ".")))


def test_every_example_folder_is_described_with_an_existing_main_file():
    listed = yaml.safe_load((MODELS / "examples.yaml").read_text())
    assert sorted(listed) == _folders(), "models/examples.yaml must describe every folder of models/"
    for name, e in listed.items():
        assert (MODELS / name / e["main"]).is_file(), f"{name}: main file {e['main']} not found"
        assert e["description"].strip() and "\n" not in e["description"]
        for u in e.get("uses") or ():
            assert u in listed, f"{name} uses {u}, which is not an example"


def test_listing_names_each_example_its_main_file_and_description(capsys):
    assert cli(["examples"]) == 0
    out = capsys.readouterr().out
    listed = yaml.safe_load((MODELS / "examples.yaml").read_text())
    for name, e in listed.items():
        line = next(l for l in out.splitlines() if l.split()[:1] == [name])
        assert e["main"] in line and e["description"] in line


def test_copy_makes_a_runnable_project_and_refuses_to_overwrite(tmp_path, capsys):
    assert cli(["examples", "--copy", "protocell", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    dest = tmp_path / "protocell"
    for f in ("protocell.cc3d", "genomes.yaml", "evolve.yaml", "Simulation/protocellSteppables.py"):
        assert (dest / f).read_bytes() == (MODELS / "protocell" / f).read_bytes()
    assert not list(dest.rglob("__pycache__"))
    assert f"cpm run {dest / 'protocell.cc3d'}" in out
    assert cli(["examples", "--copy", "protocell", str(tmp_path)]) == 1
    err = capsys.readouterr().err.strip()
    assert "already exists" in err and len(err.splitlines()) == 1


def test_copy_brings_the_projects_an_example_uses(tmp_path, capsys):
    assert cli(["examples", "--copy", "batch", str(tmp_path)]) == 0
    assert (tmp_path / "batch" / "batch_cellsort.py").is_file()
    assert (tmp_path / "cellsort_python" / "cellsort_python.cc3d").is_file()     # batch's PROJECT path


def test_unknown_example_is_a_command_line_error_with_the_close_names(tmp_path, capsys):
    assert cli(["examples", "--copy", "cellsrot", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "cellsort" in err and "did you mean" in err
    assert not list(tmp_path.iterdir())


def test_print_config_writes_the_packaged_paper_setting(capsys):
    assert cli(["evolve", "--print-config"]) == 0
    assert capsys.readouterr().out == (MODELS / "protocell" / "evolve.yaml").read_text()


def test_editable_install_finds_the_examples_through_importlib_resources():
    try:
        dist = importlib.metadata.distribution("cpm-potts")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("cpm-potts is not installed (pip install -e '.[test]')")
    url = json.loads(dist.read_text("direct_url.json") or "{}")
    if not url.get("dir_info", {}).get("editable") or Path(url["url"].removeprefix("file://")).resolve() != ROOT:
        pytest.skip("cpm-potts is not installed editable from this checkout")
    assert Path(importlib.resources.files("cpm.examples")).resolve() == MODELS


def test_a_named_genome_without_the_packaged_genomes_is_a_clear_error(monkeypatch, tmp_path, capsys):
    from cpm.protocell import genome
    monkeypatch.setattr(genome, "GENOMES_YAML", str(tmp_path / "genomes.yaml"))
    with pytest.raises(ResourceError, match="genomes.yaml.*missing"):
        genome.resolve_genome("two-cell")
    assert genome.resolve_genome("4000050000000000000000000")[1] is None     # a plain genome needs no file
    assert cli(["measure", "two-cell", "--runs", "1", "--cycles", "1"]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "genomes.yaml" in err and "reinstall" in err
