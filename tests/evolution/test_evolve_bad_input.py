"""cpm evolve with bad input (issue 17 items 8 and 11): damaged checkpoints and journals, resume
misuse, unreadable configs, --plot of other folders, a genome side the zone cannot hold.  Each
gives one line on stderr naming the file and what to do, exit 1 (bad input) or 2 (bad command-line
use), and no traceback.  Stub fitness: no simulation."""
import json
import os

import pytest

from cpm.cli import main as cli_main
from cpm.protocell import evolve as E
from cpm.protocell.genome import GenomeError, Genome, build_layout

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CONFIG = os.path.join(ROOT, "models", "protocell", "evolve.yaml")


@pytest.fixture(autouse=True)
def stub(monkeypatch):
    monkeypatch.setenv(E.FITNESS_ENV, "stub")


def small_cfg(**kw):
    return E.load_config(CONFIG, {"population": 8, "generations": 3, **kw})


@pytest.fixture(scope="module")
def done3(tmp_path_factory):
    """An evolution of 3 generations (population 8), to copy and damage."""
    d = str(tmp_path_factory.mktemp("evo") / "done3")
    os.environ[E.FITNESS_ENV] = "stub"
    try:
        E.run(E.load_config(CONFIG, {"population": 8, "generations": 3}), d, workers=1, progress=False, plots=False)
    finally:
        del os.environ[E.FITNESS_ENV]
    return d


def main(argv):
    """cpm's exit status (argparse's own refusals exit 2 through SystemExit)."""
    try:
        return cli_main(argv)
    except SystemExit as e:
        return e.code


def copy_of(src, dst):
    import shutil
    shutil.copytree(src, dst)
    return str(dst)


def one_clear_line(capsys, *needles):
    cap = capsys.readouterr()
    err = cap.err.strip()
    assert "Traceback" not in cap.err and "Traceback" not in cap.out
    assert len(err.splitlines()) == 1, err
    for n in needles:
        assert n in err, (n, err)
    return err


def _ck(d):
    return os.path.join(d, E.CHECKPOINT)


def _edit(path, fn):
    with open(path) as f:
        d = json.load(f)
    fn(d)
    with open(path, "w") as f:
        json.dump(d, f)


def _bad_genome(d):
    d["next_population"][3] = "44x4"


def _future(d):
    d["schema_version"] = 99


@pytest.mark.parametrize("damage,needle", [
    ("truncate", "not valid JSON"),
    ("empty", "is empty"),
    ("binary", "is not a text (UTF-8) file"),
    ("braces", "is missing the field(s) config, history"),
    ("genome", "next_population[3]: genome '44x4': invalid symbol(s) 'x'"),
    ("future", "was written by a newer cpm (checkpoint schema 99"),
    ("folder", "is a folder"),
])
def test_damaged_checkpoint_is_one_clear_message(done3, tmp_path, capsys, damage, needle):
    d = copy_of(done3, tmp_path / "d")
    ck = _ck(d)
    raw = open(ck, "rb").read()
    if damage == "truncate":
        open(ck, "wb").write(raw[: len(raw) // 2])
    elif damage == "empty":
        open(ck, "wb").close()
    elif damage == "binary":
        open(ck, "wb").write(bytes(range(256)) * 4)
    elif damage == "braces":
        open(ck, "w").write("{}")
    elif damage == "genome":
        _edit(ck, _bad_genome)
    elif damage == "future":
        _edit(ck, _future)
    elif damage == "folder":
        os.remove(ck)
        os.mkdir(ck)
    before = sorted(os.listdir(d))
    assert main(["evolve", "--resume", d, "--generations", "4", "-q"]) == 1
    err = one_clear_line(capsys, ck, needle)
    assert ("newer cpm" in err) == (damage == "future")
    assert "start a new evolution with another --out" in err
    assert sorted(os.listdir(d)) == before                      # nothing written beside the damage


def test_checkpoint_is_a_typed_versioned_record(done3):
    from cpm.protocell.checkpoint import SCHEMA_VERSION, Checkpoint, GenerationRecord
    ck = E.load_checkpoint(done3)
    assert isinstance(ck, Checkpoint) and ck.schema_version == SCHEMA_VERSION == 1
    assert [h.generation for h in ck.history] == [0, 1, 2] and isinstance(ck.history[0], GenerationRecord)
    assert ck.finished and ck.next_generation == 3
    with open(_ck(done3)) as f:
        assert json.load(f)["schema_version"] == 1


def test_checkpoint_without_schema_version_still_resumes(done3, tmp_path):
    """Checkpoints written before the field existed have the same layout (schema 1)."""
    d = copy_of(done3, tmp_path / "d")
    _edit(_ck(d), lambda x: x.pop("schema_version"))
    E.run({"generations": 4}, d, workers=1, resume=True, progress=False, plots=False)
    full = str(tmp_path / "full")
    E.run(small_cfg(generations=4), full, workers=1, progress=False, plots=False)
    assert open(os.path.join(d, "generations.csv")).read() == open(os.path.join(full, "generations.csv")).read()


def _stop_mid_generation(tmp_path, n_partial):
    """An evolution stopped after generation 0 with the journal of n_partial evaluations of
    generation 1 (what a kill leaves), and the uninterrupted run to compare with."""
    full, cut = str(tmp_path / "full"), str(tmp_path / "cut")
    E.run(small_cfg(), full, workers=1, progress=False, plots=False)
    E.run(small_cfg(), cut, workers=1, progress=False, plots=False, stop_after=1)
    ck = E.load_checkpoint(cut)
    lines = []
    for i in range(n_partial):
        seed = E.individual_seed(ck.config["seed"], 1, i)
        r = E.evaluate_one("stub", ck.next_population[i], seed, ck.config)
        lines.append({"key": E.eval_key(1, i, seed, ck.next_population[i]), "result": r})
    return full, cut, lines


def test_partial_line_without_result_is_reported_with_file_and_line(tmp_path, capsys):
    full, cut, lines = _stop_mid_generation(tmp_path, 2)
    del lines[1]["result"]
    part = os.path.join(cut, E.PARTIAL)
    with open(part, "w") as f:
        f.write("".join(json.dumps(x) + "\n" for x in lines))
    assert main(["evolve", "--resume", cut, "-q"]) == 1
    one_clear_line(capsys, f"{part}:2: a record without a result", "delete this line")


def test_partial_result_that_is_not_an_evaluation_is_reported(tmp_path, capsys):
    full, cut, lines = _stop_mid_generation(tmp_path, 1)
    lines[0]["result"] = {"F": "high"}
    part = os.path.join(cut, E.PARTIAL)
    with open(part, "w") as f:
        f.write(json.dumps(lines[0]) + "\n")
    assert main(["evolve", "--resume", cut, "-q"]) == 1
    one_clear_line(capsys, f"{part}:1:", "the result.F is 'high', not a number")


@pytest.mark.parametrize("legacy", [False, True])
def test_partial_journal_and_a_cut_last_line_resume_exactly(tmp_path, capsys, legacy):
    """Journalled evaluations are used (also in the line format before the task runner) and a last
    line cut by a kill is recomputed: the result equals the uninterrupted run."""
    full, cut, lines = _stop_mid_generation(tmp_path, 3)
    if legacy:
        for x, i in zip(lines, range(3)):
            g, idx, s, genome = x.pop("key").split(":")
            x.update(generation=1, index=i, seed=int(s[1:]), genome=genome)
    text = "".join(json.dumps(x) + "\n" for x in lines)
    with open(os.path.join(cut, E.PARTIAL), "w") as f:
        f.write(text[:-40])                                   # the third line cut short
    assert main(["evolve", "--resume", cut, "-q", "--workers", "1"]) == 0
    assert open(os.path.join(cut, "generations.csv")).read() == open(os.path.join(full, "generations.csv")).read()


def test_resume_of_a_missing_folder_is_refused_and_not_created(tmp_path, capsys):
    d = tmp_path / "nowhere"
    assert main(["evolve", "--resume", str(d)]) == 1
    one_clear_line(capsys, f"--resume {d}: does not exist (nothing to resume)")
    assert not d.exists()


def test_resume_of_a_folder_without_checkpoint(tmp_path, capsys):
    assert main(["evolve", "--resume", str(tmp_path)]) == 1
    one_clear_line(capsys, f"no {E.CHECKPOINT} there")


def test_resume_with_fewer_generations_than_done_says_so(done3, tmp_path, capsys):
    d = copy_of(done3, tmp_path / "d")
    assert main(["evolve", "--resume", d, "--generations", "2"]) == 2
    one_clear_line(capsys, "--generations 2:", "has already run 3 generation(s)", "--generations 3 or more")


def test_resume_refuses_options_that_would_change_the_run(done3, capsys):
    assert main(["evolve", "--resume", done3, "--runs", "2"]) == 2
    one_clear_line(capsys, "--runs cannot change it")


def test_bad_command_line_values_exit_2(tmp_path, capsys):
    assert main(["evolve", CONFIG, "--runs", "0", "--out", str(tmp_path / "o")]) == 2
    one_clear_line(capsys, "--runs")
    assert main(["evolve", CONFIG, "--workers", "0", "--out", str(tmp_path / "o")]) == 2
    one_clear_line(capsys, "--workers")
    assert main(["evolve", CONFIG, "--population", "4", "--generations", "0", "--out", str(tmp_path / "o")]) == 2
    one_clear_line(capsys, "--generations 0: 0 must be an integer >= 1")
    assert not (tmp_path / "o").exists()


def test_non_utf8_config(tmp_path, capsys):
    bad = tmp_path / "latin1.yaml"
    bad.write_bytes("population: 8\n# r\xe9sum\xe9\n".encode("latin-1"))
    assert main(["evolve", str(bad), "--out", str(tmp_path / "o")]) == 1
    one_clear_line(capsys, f"{bad}:2: not UTF-8 text (byte 0xe9)")
    assert not (tmp_path / "o").exists()


def test_directory_as_config(tmp_path, capsys):
    assert main(["evolve", str(tmp_path), "--out", str(tmp_path / "o")]) == 1
    one_clear_line(capsys, f"{tmp_path}: is a folder, not an evolution config")


def test_invalid_yaml_config_names_the_line(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("population: 8\nseed: [1, 2\n")
    assert main(["evolve", str(bad), "--out", str(tmp_path / "o")]) == 1
    one_clear_line(capsys, f"{bad}:", "not valid YAML")


def test_side_the_zone_cannot_hold_is_refused_before_running(tmp_path, capsys):
    cfg = tmp_path / "big.yaml"
    cfg.write_text("population: 4\nsurvivors: 2\nchildren: 1\nrandom: 1\ngenerations: 1\nside: 1000\n")
    out = tmp_path / "o"
    assert main(["evolve", str(cfg), "--out", str(out), "-q"]) == 1
    one_clear_line(capsys, f"{cfg}:6: side: 1000; allowed range: 1 to 39 for zone 400 px, scale 1",
                   "needs a zone of at least 10005 px")
    assert not out.exists()


@pytest.mark.parametrize("zone,scale,layout", [(400, 1, "cartesian"), (400, 3, "hex"), (157, 2, "cartesian"),
                                                (64, 1, "hex")])
def test_allowed_side_range_is_what_the_layout_accepts(zone, scale, layout):
    n = E.max_side(zone, scale, layout)
    assert n >= 1
    build_layout(Genome((4,) * (n * n), n), zone, scale, layout)          # the largest allowed side fits
    with pytest.raises(GenomeError, match="too small"):
        build_layout(Genome((4,) * ((n + 1) ** 2), n + 1), zone, scale, layout)
    E.validate({"side": n, "zone": zone, "scale": scale, "layout": layout})
    with pytest.raises(E.ConfigError, match=f"allowed range: 1 to {n}"):
        E.validate({"side": n + 1, "zone": zone, "scale": scale, "layout": layout})


@pytest.mark.parametrize("setup,needle", [
    ("missing", "does not exist; --plot takes the --out folder of a cpm evolve run"),
    ("empty", "not an evolution folder (no generations.csv)"),
    ("header", "generations.csv:1: the header lacks the column(s) generation, genome"),
    ("row", "generations.csv:3: not a row of a cpm evolve table"),
])
def test_plot_of_a_folder_that_is_not_an_evolution(tmp_path, capsys, setup, needle):
    d = tmp_path / "x"
    if setup != "missing":
        d.mkdir()
    if setup == "header":
        (d / "generations.csv").write_text("a,b\n1,2\n")
    if setup == "row":
        (d / "generations.csv").write_text("generation,index,role,genome,F,D,sigma,seed\n"
                                           "0,0,random,4000050000000000000000000,1.0,1.0,0.0,1\n"
                                           "0,1,random,4000050000000000000000000,lots,1.0,0.0,2\n")
    assert main(["evolve", "--plot", str(d)]) == 1
    one_clear_line(capsys, needle)


def test_out_that_is_a_file_is_refused_before_running(tmp_path, capsys):
    f = tmp_path / "afile"
    f.write_text("mine\n")
    assert main(["evolve", CONFIG, "--population", "4", "--generations", "1", "--out", str(f), "-q"]) == 2
    one_clear_line(capsys, f"--out {f}: is a file, not a folder")
    assert f.read_text() == "mine\n"
