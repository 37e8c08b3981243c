"""``bench`` smoke test: the rows exist and are positive (timings themselves are not asserted:
the 2-core machine is shared, so a threshold would make the test flaky)."""
import math

from orchestrator.studies.bench import master_benchmarks


def test_master_benchmark_rows():
    rows = master_benchmarks(n=300, repeats=1)
    labels = [r[0] for r in rows]
    assert any("gauss-seidel" in l for l in labels) and any("jacobi" in l for l in labels)
    assert any(l.startswith("bare FMI calls") for l in labels)
    assert any("signal feed and a pending event" in l for l in labels)
    assert all(math.isfinite(v) and u == "us/step" for _, v, u in rows)
    assert all(v > 0 for l, v, _ in rows if "overhead" not in l)


def test_registered_and_discovered_groups(monkeypatch, capsys):
    from orchestrator.studies import bench
    monkeypatch.setattr(bench, "_REGISTRY", [])

    @bench.register
    def my_bench():
        return [("thing", 1.5, "ms")]

    def broken():
        raise RuntimeError("no data")
    bench.register(broken)
    names = [n for n, _ in bench.groups()]
    assert names[0] == "master" and any(n.endswith("my_bench") for n in names)
    out = dict(bench.run_all(only=["my_bench", "broken"]))
    assert len(out) == 2                                         # only the selected groups ran
    mine, bad = (out[n] for n in names if n.endswith(("my_bench", "broken")))
    assert mine == [("thing", 1.5, "ms")]
    assert bad[0][0] == "FAILED: RuntimeError: no data" and math.isnan(bad[0][1])   # reported, not raised


def test_startup_benchmark_rows_and_that_only_the_old_variant_has_scipy():
    from orchestrator.studies import startup_bench
    rows = {label: (v, u) for label, v, u in startup_bench.run_benchmarks(repeats=1)}
    times = [v for l, (v, u) in rows.items() if u == "s"]
    assert len(times) == 2 and all(math.isfinite(t) and t > 0 for t in times)
    assert rows["track: numpy-only run imported scipy (0 = no)"][0] == 0.0
    _, scipy_before = startup_bench.startup_seconds(startup_bench.OLD_IMPORTS)
    assert scipy_before                                       # the comparison variant really loads it
