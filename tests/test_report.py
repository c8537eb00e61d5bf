"""lgdyn report: the content against the analyses, the evidence table against the files
it names, and the HTML in a real headless browser (Debian's chromium): it renders, every
figure loads (naturalWidth > 0), nothing reaches the console as an error."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import lgdyn  # noqa: F401 -- registers every block type
from lgdyn.cli.main import main
from lgdyn.components.catalogue import block_types
from lgdyn.report.evidence import ROOT, credibility, model_references, recorded_types
from lgdyn.sweeps.engine import run_in_process
from lgdyn.sweeps.plan import open_result, plan_sweep

GEAR = ROOT / "src/lgdyn/data/nose_gear_demo.toml"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
#: Appended to a copy of the report (never to the report itself, which has no script):
#: after the page loads, the figures' natural widths and any error go into the DOM.
PROBE = """<script>
var errors = [];
window.addEventListener("error", function (e) { errors.push(String(e.message)); });
window.addEventListener("load", function () {
  var widths = Array.prototype.map.call(document.images, function (i) { return i.naturalWidth; });
  var out = document.createElement("pre");
  out.id = "probe";
  out.textContent = JSON.stringify({widths: widths, errors: errors,
                                    tables: document.querySelectorAll("table").length});
  document.body.appendChild(out);
});
</script>"""


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    """One report of the demo gear with a small Monte Carlo sweep (map: no compilation)."""
    folder = tmp_path_factory.mktemp("report")
    spec = folder / "mc.toml"
    spec.write_text('analysis = "map"\n[options]\nspeed = "60 m/s"\n[monte_carlo]\n'
                    'samples = 200\nseed = 5\n[monte_carlo.parameters."gear.torsional_damping"]'
                    '\ndistribution = "normal"\nrelative_std = 0.25\n')
    plan = plan_sweep(GEAR, (), spec, folder / "mc.zarr", resume=False)
    store, tasks = open_result(plan, "test")
    run_in_process(plan.job, plan.spec.design.values, store, tasks)
    out = folder / "report.html"
    assert main(["report", str(GEAR), "--sweep", str(folder / "mc.zarr"), "--out", str(out),
                 "--speeds", "10:120"]) in (0, None)
    return out, out.read_text(encoding="utf-8")


def test_the_report_holds_every_section_and_needs_no_other_file(report) -> None:
    _, text = report
    for heading in ("Figures", "Modes, critical speeds and critical damping", "Sweep",
                    "Input pedigree", "Verification evidence behind each model",
                    "Credibility (NASA-STD-7009A)"):
        assert f"<h2>{heading}</h2>" in text
    images = re.findall(r'<img src="([^"]+)"', text)
    assert len(images) == 4  # roots, locus, critical damping, the sweep's convergence
    assert all(src.startswith("data:image/png;base64,") for src in images)
    assert not re.search(r"(src|href)=\"(?!data:)", text)  # nothing fetched from elsewhere
    assert "<script" not in text
    # the pedigree: every parameter of the demo gear, with the model's source
    assert "gear.torsional_damping" in text and "Somieski (1997)" in text
    assert "Probability of shimmy" in text
    # papers by author and year, as everywhere a user reads (issue 8 section 5)
    assert not re.search(r"\b[Ss]eed 00\d\b", text) and "Feng et al. (2014)" in text


def test_modes_table_is_the_eigen_analysis(report) -> None:
    from lgdyn.analysis.eigen import eigen_analysis
    from lgdyn.io.config import load_config

    _, text = report
    result = eigen_analysis(load_config(GEAR).model, 80.0)
    for mode in result.modes:
        assert f"<td>{mode.frequency_hz:.5g}</td>" in text


def test_evidence_names_only_files_and_headings_that_exist() -> None:
    for name in recorded_types():
        assert name in block_types(), name
        tests, docs = model_references(name)
        assert tests, f"{name}: no test"
        for test in tests:
            assert (ROOT / "tests" / test).is_file(), test
        for reference in docs:
            file, _, heading = reference.partition("#")
            assert (ROOT / file).is_file(), file
            if heading:
                lines = (ROOT / file).read_text(encoding="utf-8").splitlines()
                assert any(line.lstrip("#").strip() == heading for line in lines
                           if line.startswith("#")), reference
    factors = [c.factor for c in credibility()]
    # NASA-STD-7009A's eight factors, each once, each at a level of its 0-4 scale
    assert factors == ["Verification", "Validation", "Input pedigree", "Results uncertainty",
                       "Results robustness", "Use history", "M&S management",
                       "People qualifications"]
    assert all(0 <= c.level <= 4 for c in credibility())


def test_bad_input_is_one_line_and_exit_2(report, tmp_path: Path, capsys) -> None:
    for args, key in ((["--out", str(tmp_path / "r.pdf")], "--out"),
                      (["--out", str(tmp_path / "missing/r.html")], "--out"),
                      (["--out", str(tmp_path / "r.html"), "--sweep", str(tmp_path)],
                       "--sweep"),
                      (["--out", str(tmp_path / "r.html"), "--set", "gear.caster=0.2",
                        "--sweep", str(report[0].with_name("mc.zarr"))], "--sweep")):
        assert main(["report", str(GEAR), *args]) == 2
        assert capsys.readouterr().err.strip().splitlines()[-1].startswith(
            f"lgdyn: error: {key}:")
    assert not list(tmp_path.iterdir())


@pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed (Debian: apt-get "
                    "install chromium); the report's browser test needs a real browser")
def test_the_report_renders_in_headless_chromium(report, tmp_path: Path) -> None:
    _, text = report
    probed = tmp_path / "probed.html"
    probed.write_text(text.replace("</body>", PROBE + "</body>"), encoding="utf-8")
    result = subprocess.run(
        [str(CHROMIUM), "--headless", "--no-sandbox", "--disable-gpu",
         "--disable-background-networking", "--enable-logging=stderr", "--v=0",
         f"--user-data-dir={tmp_path / 'profile'}", "--virtual-time-budget=5000",
         "--dump-dom", probed.as_uri()],
        capture_output=True, text=True, timeout=120, check=False)
    assert result.returncode == 0, result.stderr[-2000:]
    found = re.search(r'<pre id="probe">(.*?)</pre>', result.stdout, re.S)
    assert found, result.stdout[-2000:]
    probe = json.loads(found.group(1).replace("&quot;", '"'))
    assert len(probe["widths"]) == 4 and all(w > 0 for w in probe["widths"]), probe
    assert probe["errors"] == []
    assert probe["tables"] >= 10
    console = [line for line in result.stderr.splitlines() if "CONSOLE" in line]
    assert console == [], console
    assert np.all(np.array(probe["widths"]) >= 500)  # the figures at their size, not icons
