"""Purpose: whirlbench.results.load reads a run's results.json into records (pandas optional); the
examples run and draw their figures."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import whirlbench as wb
from conftest import SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples"


@pytest.fixture(scope="module")
def convergence_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("conv")
    res = wb.run_experiment(["convergence"], engines=["reference"], quick=True, jobs=2, out=out,
                            sets=["convergence.timing_simulated_s=0.01"])
    return out, res


def test_load_matches_the_document(convergence_run):
    out, res = convergence_run
    doc = json.loads((out / "results.json").read_text())
    again = wb.results.load(out)  # the folder works as well as the file
    assert len(again) == len(doc["cases"]) == len(res.records) > 0
    for rec, case in zip(again.records, doc["cases"]):
        assert rec["id"] == case["id"] and rec["status"] == case["status"]
        assert rec["error"] == case["errors"]["primary"]
        assert rec["settings.time_step"] == case["case"]["settings"]["time_step"]
        for chk in case["checks"]:
            assert rec[f"check.{chk['name']}"] == chk["value"]
    assert again.provenance["whirlbench_version"] == doc["provenance"]["whirlbench_version"]
    assert again.select(engine="reference") == again.records


def test_dataframe_when_pandas(convergence_run):
    _, res = convergence_run
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="python3-pandas"):
            res.dataframe()
        return
    df = res.dataframe()
    assert len(df) == len(res.records) and "error" in df.columns


def test_load_refuses_other_documents(tmp_path):
    f = tmp_path / "x.json"
    f.write_text(json.dumps({"schema": "something-else"}))
    with pytest.raises(ValueError, match="not a whirlbench results document"):
        wb.results.load(f)
    with pytest.raises(FileNotFoundError):
        wb.results.load(tmp_path / "missing.json")


def run_example(name, tmp_path, *args):
    png = tmp_path / f"{name}.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run([sys.executable, str(EXAMPLES / f"{name}.py"), *map(str, args),
                           "--out", str(png)], capture_output=True, text=True, env=env,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr
    import matplotlib.image as mpimg
    img = mpimg.imread(png)
    # a drawn figure, not a blank canvas: many distinct colours and ink on much of it
    assert img.shape[0] > 300 and img.shape[1] > 600
    rgb = img[..., :3].reshape(-1, 3)
    assert len(np.unique((rgb * 255).astype(np.uint8), axis=0)) > 50
    assert (rgb.sum(axis=1) < 2.9).mean() > 0.02
    return png


@pytest.mark.parametrize("name", ["fig4_impact_law", "fig6_orbits", "fig7_precession_rate"])
def test_paper_figure_examples(tmp_path, name):
    run_example(name, tmp_path)


def test_work_precision_example(tmp_path, convergence_run):
    out, _ = convergence_run
    run_example("work_precision", tmp_path, out / "results.json")
