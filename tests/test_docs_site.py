"""The documentation site: ``make docs`` builds it offline with no warning, every public name and
notebook and figure has its page, and a reader in headless Chromium can follow the links, read
eq. (1) on ``VoxelMap.update``'s page and search for "temperature"."""

from __future__ import annotations

import html as htmllib
import json
import re
import shutil
import subprocess
import sys
import time
import types
from pathlib import Path

import pytest

import litterlab as ll

pytestmark = pytest.mark.slow
ROOT = Path(__file__).resolve().parent.parent
HTML = ROOT / "docs" / "_build" / "html"


@pytest.fixture(scope="module")
def site() -> Path:
    t = time.perf_counter()
    out = subprocess.run(
        [sys.executable, "scripts/build_docs.py"], cwd=ROOT, capture_output=True, text=True, timeout=600
    )
    assert out.returncode == 0, (out.stdout + out.stderr)[-3000:]
    assert time.perf_counter() - t < 180, "make docs took more than 3 minutes"
    return HTML


def test_the_site_builds_with_no_warning_and_a_page_for_every_public_name(site):
    for name in ll.__all__:
        if name.startswith("_"):
            continue
        page = site / "generated" / f"litterlab.{name}.html"
        assert page.is_file(), name
        html = page.read_text()
        anchor = "module-litterlab" if isinstance(getattr(ll, name), types.ModuleType) else "litterlab"
        assert f'id="{anchor}.{name}"' in html, f"{name}: no signature"
        first = (getattr(ll, name).__doc__ or "").strip().splitlines()[0].split("``")[0][:25]
        text = htmllib.unescape(re.sub(r"<[^>]+>", "", html)).replace("\u2019", "'")
        assert first.split(":")[0] in text, f"{name}: no docstring"


def test_every_notebook_has_a_page_with_its_stored_figures(site):
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        stored = sum(
            1
            for c in json.loads(nb.read_text())["cells"]
            for o in c.get("outputs", [])
            if any(k.startswith("image/") for k in o.get("data", {}))
        )
        page = site / "notebooks" / f"{nb.stem}.html"
        assert page.is_file(), nb.name
        assert page.read_text().count("<img") >= stored, f"{nb.name}: {stored} figures stored"


def test_every_registered_figure_is_on_the_figures_page(site):
    html = (site / "figures.html").read_text()
    for name, spec in ll.figures.REGISTRY.items():
        assert f"{name}.png" in html, name
        assert spec.caption.split(",")[0] in html, name
    assert "ours, paper world" in html  # the paper's numbers beside both worlds'
    assert "ours, seabed world" in html


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.browser
@pytest.mark.skipif(CHROMIUM is None, reason="Debian's chromium is not installed (apt-get install chromium)")
def test_a_reader_follows_links_reads_eq1_and_searches(site):
    sync_api = pytest.importorskip("playwright.sync_api")
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=CHROMIUM,
            args=["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--allow-file-access-from-files"],
        )
        page = browser.new_page()
        page.goto((site / "index.html").as_uri())
        page.get_by_role("link", name="Notebooks").first.click()
        page.get_by_role("link", name=re.compile(r"^06 ")).first.click()
        assert page.url.endswith("notebooks/06_sensor_fusion.html")
        page.wait_for_load_state("load")
        widths = page.eval_on_selector_all("article img", "els => els.map(e => e.naturalWidth)")
        assert widths, "notebook 06's page shows no figure"
        assert min(widths) > 0, "notebook 06's figures did not load"
        page.goto((site / "generated" / "litterlab.VoxelMap.html").as_uri() + "#litterlab.VoxelMap.update")
        text = page.inner_text("article")
        assert "l' = l + log(tp / fp)" in text  # eq. (1), in log-odds
        assert "update(idx, z, tp, fp)" in text
        page.goto((site / "search.html").as_uri() + "?q=temperature")
        page.wait_for_selector("#search-results li", timeout=20_000)
        hits = page.eval_on_selector_all("#search-results li", "els => els.length")
        assert hits > 0
        browser.close()
