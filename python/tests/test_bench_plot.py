"""scripts/bench_results.py's plot (benches/scaling.svg) drawn by matplotlib from benchmark
medians: every series with data is drawn, log-log, and the same results give the same file."""

import importlib.util
import xml.etree.ElementTree as ElementTree

from paper import ROOT

spec = importlib.util.spec_from_file_location("bench_results", ROOT / "scripts" / "bench_results.py")
bench_results = importlib.util.module_from_spec(spec)
spec.loader.exec_module(bench_results)


class Medians:
    """Stands in for bench_results.Report: median ns by benchmark id; the peers' solve phase
    is left unmeasured, so its series must be missing."""

    def get(self, key):
        prefix, n = key.rsplit("/", 1)
        if "_solve_" in prefix:
            return None
        return 1000.0 * int(n) * (1 + len(prefix) % 5)


def test_the_scaling_plot_is_matplotlib_svg_of_the_measured_series(tmp_path):
    path = tmp_path / "scaling.svg"
    bench_results.plot(Medians(), path)
    root = ElementTree.parse(path).getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    text = path.read_text()
    assert "Matplotlib" in text
    for label, prefix, _, _ in bench_results.SERIES:
        assert (f"<!-- {label} -->" in text) == ("_solve_" not in prefix), label
    again = tmp_path / "again.svg"
    bench_results.plot(Medians(), again)
    assert again.read_text() == text


def test_no_results_no_plot(tmp_path):
    class Nothing:
        def get(self, key):
            return None

    bench_results.plot(Nothing(), tmp_path / "scaling.svg")
    assert not (tmp_path / "scaling.svg").exists()
