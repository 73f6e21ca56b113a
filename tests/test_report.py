"""The report at a glance (issue 38 item 1): the verdict, the summary figures and report/index.html.

A stand-in solver writes series whose steady slip is known per method: the
GSL test drives as its target does, the reduced-weight test slips 0.15 more
and the equal-mass test 0.1 less, so the verdict's counts are known. The page
is opened in headless Chromium (Debian's `chromium`, which `make install`
installs; the `browser` tests are skipped without it).
"""

import html
import json
import math
import os
import re
import shutil
import subprocess
from html.parser import HTMLParser

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import FJS1, stand_in_for_the_install_check
from typer.testing import CliRunner

from gslrun.analysis import report_html, verdict
from gslrun.batch import sweep
from gslrun.cli import app
from gslrun.model.geometry import WheelGeometry

#: What each method's test adds to the target's steady slip (the GSL test: nothing).
SLIP_OFFSET = {"target": 0.0, "gsl": 0.0, "reduced_weight": 0.15, "equal_mass": -0.1}


def _kind(spec, target_omega=math.pi) -> str:
    if spec.gravity < 5:
        return "target"
    if spec.wheel.mass < 0.9 * WheelGeometry().mass:
        return "reduced_weight"
    return "equal_mass" if abs(spec.omega - target_omega) < 1e-9 else "gsl"


def fake_execute(study, state, profile, write_vtk=False):
    """A slip that decays to its steady value: 0.2 + the seed's bed offset (shared by a pair) + the method's."""
    spec = state.spec
    kind = _kind(spec)
    bed = np.random.default_rng([spec.seed, int(spec.theta_deg) + 100]).standard_normal()
    noise = np.random.default_rng(
        [spec.seed, int(spec.theta_deg) + 100, int(spec.gravity * 100), int(spec.omega * 100)]
    )
    t = np.arange(1, round(spec.drive_time / spec.output_interval) + 1) * spec.output_interval
    tau = t / t[-1]  # the drive in fractions of its length, so that the GSL's scaled time maps onto the target's
    steady = 0.2 + 0.01 * bed + SLIP_OFFSET[kind] + 0.002 * spec.theta_deg
    s = steady + (1 - steady) * np.exp(-tau / 0.08) + 0.003 * noise.standard_normal(len(t))
    state.folder.mkdir(parents=True, exist_ok=True)
    frame = pd.DataFrame({"t": t, "s": s, "h": 0.01 + 0.001 * bed, "P": 1.0 + 0.1 * tau, "V": 0.1 * (1 - s)})
    frame.to_csv(state.folder / "series.csv", index=False)
    return {"solver_wall_s": 0.0}


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """One study of three methods and two slopes, three seeds each, swept by the stand-in, then compared."""
    folder = tmp_path_factory.mktemp("report")
    (folder / "materials").mkdir()
    shutil.copy(FJS1, folder / "materials" / "fjs1.yaml")

    study = {
        "name": "three",
        "material": "materials/fjs1.yaml",
        "target": {"gravity": "moon"},
        "conditions": {"grid": {"omega": ["pi"], "theta_deg": [0, 10]}},
        "durations": {"sink": 0.2, "drive": 1.0},
        "fidelity": "tiny",
        "seeds": [1, 2, 3],
        "methods": {"gsl": {}, "reduced_weight": {}, "equal_mass": {}},
    }
    path = folder / "study.yaml"
    path.write_text(yaml.safe_dump(study))
    out = folder / "out"
    patch = pytest.MonkeyPatch()
    patch.setattr(sweep, "execute_run", fake_execute)
    stand_in_for_the_install_check(patch)
    try:
        done = CliRunner().invoke(app, ["sweep", str(path), "--output", str(out), "-j", "2"])
        assert done.exit_code == 0, done.output
        result = CliRunner().invoke(app, ["compare", str(out)])
    finally:
        patch.undo()
    assert result.exit_code == 0, result.output
    return out / "report", result.output


def test_the_verdict_counts_each_method_and_opens_errors_md_and_the_console(report):
    folder, output = report
    text = (folder / "errors.md").read_text()
    first = text.split("\n")[2]  # under the title
    assert first.startswith("Verdict: Steady slip within 2 SE of the target: GSL 2/2 conditions")
    assert "2/2 within the 95 % t interval), reduced weight 0/2 (+0.15)" in first
    assert "equal mass 0/2 (-0.1)" in first
    # the GSL's slip RMSE is the smallest; each baseline's is a multiple of it
    ratios = re.findall(r"(reduced weight|equal mass) [0-9.]+ \(([0-9.]+)x GSL's\)", first)
    assert [name for name, _ in ratios] == ["reduced weight", "equal mass"]
    assert all(float(r) > 3 for _, r in ratios)
    assert "two seeds of one target differ by" in first
    assert " ".join(first.split()) in " ".join(output.split())  # the console prints the same paragraph
    assert "page: " in output and "index.html" in output


def test_the_summary_figures_are_written_with_the_time_series(report):
    folder, output = report
    for name in (
        "steady_vs_slope.png",
        "errors_by_method.png",
        "timeseries_gsl_omega1pi.png",
        "timeseries_reduced_weight_omega1pi.png",
        "timeseries_equal_mass_omega1pi.png",
        "rmse_gsl.png",
    ):
        assert (folder / name).is_file(), name
        assert f"figure: {folder / name}" in output.replace("\n", ""), name
    leftovers = [p.name for p in folder.iterdir() if p.name.endswith(".tmp")]
    assert not leftovers  # every file written atomically, no temporary left


class _Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.images, self.links, self.external = [], [], []
        self.verdict, self._in_verdict = "", False

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "img":
            self.images.append(attrs["src"])
        if tag == "a":
            self.links.append(attrs["href"])
        for key in ("src", "href"):
            if re.match(r"^[a-z]+://|^//", attrs.get(key) or ""):
                self.external.append(attrs[key])
        if tag in ("link", "script") and (attrs.get("src") or attrs.get("href")):
            self.external.append(attrs.get("src") or attrs.get("href"))
        self._in_verdict = attrs.get("id") == "verdict"

    def handle_endtag(self, tag):
        self._in_verdict = False

    def handle_data(self, data):
        if self._in_verdict:
            self.verdict += data


def test_the_page_names_only_files_of_its_folder_and_holds_the_verdict(report):
    folder, _ = report
    page = _Page()
    page.feed((folder / "index.html").read_text())
    assert page.images and not page.external
    assert "steady_vs_slope.png" in page.images and "errors_by_method.png" in page.images
    for name in page.images + page.links:
        assert (folder / name).is_file(), name
    assert page.verdict == (folder / "errors.md").read_text().split("\n")[2]


def test_steady_levels_count_each_target_once_and_bar_2_se():
    from gslrun.analysis import plots

    rows = [
        {
            "method": m,
            "omega": math.pi,
            "theta_deg": 0.0,
            "seed": seed,
            "metric": "s",
            "steady_target": target,
            "steady_target_se": 0.001,
            "steady_predicted": target + offset,
            "steady_predicted_se": 0.001,
        }
        for m, offset in (("gsl", 0.0), ("reduced_weight", 0.1))
        for seed, target in ((1, 0.1), (2, 0.2), (3, 0.3))
    ]
    levels = plots.steady_levels(pd.DataFrame(rows))
    target = levels[levels["who"] == "target"].iloc[0]
    assert target["seeds"] == 3 and target["mean"] == pytest.approx(0.2)
    assert target["half_width"] == pytest.approx(2 * 0.1 / math.sqrt(3))  # 2 SE across seeds, above the batch-means SE
    assert levels[levels["who"] == "reduced_weight"].iloc[0]["mean"] == pytest.approx(0.3)


def test_a_figure_legend_takes_only_the_columns_its_width_holds():
    from gslrun.analysis.plots import legend_columns

    long = ["target (direct run, g = 1.64 m/s$^2$), mean $\\pm$ 1 SD over seeds"] * 3
    assert legend_columns(long, 5.5) == 1 and legend_columns(long, 12.0) == 2
    assert legend_columns(["GSL", "equal mass"], 12.0) == 2 and legend_columns([], 6.0) == 1


def test_the_verdict_names_unsteady_and_unsettled_conditions():
    steady = pd.DataFrame(
        [
            # one seed per condition: the runs' own verdicts count
            {
                "method": "gsl",
                "omega": math.pi,
                "theta_deg": 0.0,
                "metric": "s",
                "unit": "-",
                "seeds": 1,
                "rmse_pitch_avg": 0.02,
                "steady_diff": 0.001,
                "steady_diff_2se": 0.004,
                "steady_diff_ci95": math.nan,
                "targets_steady": 1,
                "predictions_steady": 1,
                "target_steady_over_seeds": "",
                "prediction_steady_over_seeds": "",
            },
            {
                "method": "gsl",
                "omega": math.pi,
                "theta_deg": 10.0,
                "metric": "s",
                "unit": "-",
                "seeds": 1,
                "rmse_pitch_avg": 0.04,
                "steady_diff": 0.01,
                "steady_diff_2se": 0.004,
                "steady_diff_ci95": math.nan,
                "targets_steady": 0,
                "predictions_steady": 1,
                "target_steady_over_seeds": "",
                "prediction_steady_over_seeds": "",
            },
            {
                "method": "gsl",
                "omega": math.pi,
                "theta_deg": 10.0,
                "metric": "h",
                "unit": "m",
                "seeds": 1,
                "rmse_pitch_avg": 0.001,
                "steady_diff": 0.002,
                "steady_diff_2se": 0.0005,
                "steady_diff_ci95": math.nan,
                "targets_steady": 1,
                "predictions_steady": 0,
                "target_steady_over_seeds": "",
                "prediction_steady_over_seeds": "",
            },
        ]
    )
    errors = pd.DataFrame(
        [
            {
                "method": "gsl",
                "omega": math.pi,
                "theta_deg": th,
                "seed": 1,
                "metric": m,
                "target_settled": settled,
                "predicted_settled": True,
            }
            for th, settled in ((0.0, True), (10.0, False))
            for m in ("s", "h")
        ]
    )
    text = verdict.paragraph(steady, errors)
    assert "GSL 1/2 conditions (mean difference +0.0055)." in text  # no t interval with one seed
    assert "95 % t" not in text.split("Steady sinkage")[0]
    assert "Steady sinkage within 2 SE of the target: GSL 0/1 condition (mean difference +2 mm)." in text
    assert "Not steady" in text and "w=1pi th=+10 (target s; GSL h)" in text and "th=+0 (" not in text
    assert "Sink-in ended at its cap" in text and "1 of 4 runs, in w=1pi th=+10 (1 of 2)." in text
    assert "no seed-to-seed reference" in text and "no baseline in this study" in text
    scores = verdict.scores(steady, errors)
    slip = scores[scores["metric"] == "s"].iloc[0]
    assert (slip["within_2se"], slip["conditions"], slip["judged_ci95"]) == (1, 2, 0)
    assert slip["mean_rmse_pitch_avg"] == pytest.approx(0.03) and slip["rmse_ratio"] == pytest.approx(1.0)


def test_the_reference_is_the_gsl_and_names_read_as_words():
    assert verdict.reference_method(["reduced_weight", "gsl_g0.5", "gsl"]) == "gsl"
    assert verdict.reference_method(["reduced_weight", "gsl_g0.5"]) == "gsl_g0.5"
    assert verdict.method_name("gsl_g0.5") == "GSL (wheel scaled by 0.5)"
    assert verdict.method_name("equal_mass") == "equal mass"


def test_the_page_refuses_figures_from_elsewhere(tmp_path):
    (tmp_path / "elsewhere").mkdir()
    with pytest.raises(ValueError, match="outside the report folder"):
        report_html.write(tmp_path, "x", "Verdict: ...", [tmp_path / "elsewhere" / "a.png"])
    page = report_html.write(tmp_path, "x <y>", "Verdict: a & b", [])
    assert "x &lt;y&gt;" in page.read_text() and "a &amp; b" in page.read_text()


#: Writes each image's natural size into the page once it has loaded: a broken image is 0 x 0.
IMAGE_PROBE = """<img src="no-such-figure.png" alt="a control that must not load">
<script>
window.addEventListener("load", function () {
  var out = document.createElement("pre");
  out.id = "image-sizes";
  out.textContent = Array.from(document.images)
    .map(function (i) { return i.getAttribute("src") + " " + i.naturalWidth + " " + i.naturalHeight; })
    .join("\\n");
  document.body.appendChild(out);
});
</script>
</body>"""


def _chromium(*args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    """Headless Chromium as on a machine without internet: no sandbox (root in a container), no GPU."""
    command = [
        shutil.which("chromium") or "chromium",
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--disable-dev-shm-usage",
        *args,
    ]
    env = {**os.environ, "HOME": os.environ.get("HOME", "/tmp")}
    return subprocess.run(command, capture_output=True, text=True, timeout=timeout, env=env)


@pytest.mark.browser
def test_the_page_renders_in_a_headless_browser_with_every_image(report, tmp_path):
    folder, _ = report
    probe = folder / ".probe.html"  # next to the page, so that its relative image names resolve alike
    probe.write_text((folder / "index.html").read_text().replace("</body>", IMAGE_PROBE))
    try:
        done = _chromium("--virtual-time-budget=10000", "--dump-dom", probe.as_uri())
    finally:
        probe.unlink()
    assert done.returncode == 0, done.stderr[-2000:]
    dom = done.stdout
    verdict_line = (folder / "errors.md").read_text().split("\n")[2]
    assert html.escape(verdict_line, quote=False) in dom
    sizes = re.search(r'<pre id="image-sizes">(.*?)</pre>', dom, re.S)
    assert sizes, dom[-2000:]
    found = {}
    for line in html.unescape(sizes.group(1)).splitlines():
        src, width, height = line.rsplit(" ", 2)
        found[src] = (int(width), int(height))
    assert found.pop("no-such-figure.png") == (0, 0)  # the probe can tell a broken image
    page = _Page()
    page.feed((folder / "index.html").read_text())
    assert set(found) == set(page.images)
    for src, (width, height) in found.items():
        assert width > 300 and height > 200, (src, width, height)
    shot = tmp_path / "page.png"
    done = _chromium("--window-size=1200,2400", f"--screenshot={shot}", (folder / "index.html").as_uri())
    assert done.returncode == 0 and shot.stat().st_size > 10_000, done.stderr[-2000:]


def test_the_page_says_who_made_it_and_which_runs_began_unsettled(report):
    folder, _ = report
    made = json.loads((folder / "provenance.json").read_text())
    text = (folder / "index.html").read_text()
    assert 'id="provenance"' in text and html.escape(made["command"]) in text and made["gslrun"] in text
    assert 'id="unsettled"' not in text  # the stand-in's runs record no sink-in, so none is named
    page = report_html.page("two", "", [], unsettled=["gsl w=pi th=+0 s1", "target w=pi th=+0 s1"])
    assert 'id="unsettled"' in page and "Runs that began driving before the wheel settled (2)" in page
    assert "<li>gsl w=pi th=+0 s1</li>" in page


def test_the_report_carries_the_studys_input_warnings_under_the_verdict(report):
    # the tiny preset's grain is none that FJS-1 was calibrated on: the study is warned at load,
    # and the report says so where its numbers are read, not only on the sweep's stderr
    folder, _ = report
    errors = (folder / "errors.md").read_text()
    verdict_at = errors.index("Verdict:")
    caution_at = errors.index("Read the numbers below with the study's inputs")
    assert verdict_at < caution_at < errors.index("Each test run is mapped")
    assert "was calibrated on grains of d = 10 mm, E = 1e7 Pa" in errors
    text = (folder / "index.html").read_text()
    assert 'id="inputs"' in text and text.index('id="verdict"') < text.index('id="inputs"')
    assert 'id="inputs"' not in report_html.page("none", "", [])
