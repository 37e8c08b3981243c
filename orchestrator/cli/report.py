"""``python -m orchestrator report [--out DIR] [--reuse]``: rerun the paper's scenarios, write the report."""
from __future__ import annotations

from pathlib import Path

from orchestrator.core.errors import SimulationFailed
from orchestrator.studies.report import existing_metrics, run_scenarios, table, write_report


def add_arguments(parser) -> None:
    parser.add_argument("--out", default="results/report", help="output folder (default results/report)")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")
    parser.add_argument("--reuse", action="store_true",
                        help="do not rerun: rebuild the report from full-length runs of the shipped wiring files "
                             "already in --out/<scenario>/ or results/<scenario>/ (where `run` writes)")


def main(args) -> int:
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    metrics = existing_metrics(out) if args.reuse else run_scenarios(out, quiet=args.quiet)
    path = write_report(out, metrics)
    print(path)
    print(table(metrics))
    failed = [n for n, m in metrics.items() if m.get("status") != "ok"]
    if failed:
        raise SimulationFailed(f"report: scenario(s) {', '.join(failed)} failed; see {path}")
    return 0
