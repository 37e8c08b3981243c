"""``bench`` smoke test: the rows exist and are positive (timings themselves are not asserted:
the 2-core machine is shared, so a threshold would make the test flaky)."""
import math

from orchestrator.bench import master_benchmarks


def test_master_benchmark_rows():
    rows = master_benchmarks(n=300, repeats=1)
    labels = [r[0] for r in rows]
    assert any("gauss-seidel" in l for l in labels) and any("jacobi" in l for l in labels)
    assert any(l.startswith("bare FMI calls") for l in labels)
    assert all(math.isfinite(v) and u == "us/step" for _, v, u in rows)
    assert all(v > 0 for l, v, _ in rows if "overhead" not in l)
