"""Command line of the hull package: ``python -m fmus.hull gz --out DIR`` (GZ curve, paper Fig. 5)
and ``python -m fmus.hull bench`` (performance numbers of bench.py)."""
from __future__ import annotations

import argparse
import math
import sys


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m fmus.hull")
    sub = ap.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("gz", help="write gz_curve.png and print GM, GZ_max, range of stability")
    g.add_argument("--out", default="results/hull")
    g.add_argument("--kg", type=float, default=None, help="KG above keel [m] (default: the hull's)")
    sub.add_parser("bench", help="print the hull benchmarks")
    args = ap.parse_args(argv)
    if args.cmd == "gz":
        from fmus.hull.gz import gz_exact, metacentric_height, range_of_stability, write_gz_plot
        from fmus.hull.params import KG_DEFAULT
        kg = KG_DEFAULT if args.kg is None else args.kg
        path = write_gz_plot(args.out, kg)
        rng = math.degrees(range_of_stability(lambda a: gz_exact(a, kg)))
        print(f"KG = {kg:.4f} m, GM_T = {metacentric_height(kg):.3f} m, range = {rng:.2f} deg -> {path}")
    else:
        from fmus.hull.bench import run_benchmarks
        for label, value, unit in run_benchmarks():
            print(f"{label:50s} {value:12.3f} {unit}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
