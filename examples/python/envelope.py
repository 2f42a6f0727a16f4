#!/usr/bin/env python3
"""A small push-recovery envelope on the LIPM robot: the largest impulse survived per push
direction, with and without reactive stepping (a coarse grid: a few seconds).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/envelope.py
"""

import argparse
import statistics

import rstep


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--directions", type=int, default=4)
    parser.add_argument("--phases", type=int, default=2, help="push times over one stride")
    parser.add_argument("--resolution", type=float, default=0.25, help="[N s]")
    parser.add_argument("--jobs", type=int, default=2, help="threads")
    args = parser.parse_args()

    result = rstep.envelope(directions=args.directions, phases=args.phases, impulse_max=4.0,
                            resolution=args.resolution, settle=2.0, jobs=args.jobs)
    print(f"{result['walks']} walks on the {result['plant']} plant; "
          "median threshold impulse [N s] by push direction (0 deg: pushed forwards):")
    names = [c["name"] for c in result["configurations"]]
    print("azimuth  " + "  ".join(f"{n:>12}" for n in names))
    for d in range(args.directions):
        medians = []
        for name in names:
            cells = [c for c in result["cells"] if c["configuration"] == name and c["direction"] == d]
            medians.append(statistics.median(c["threshold"] for c in cells))
        azimuth = result["configurations"][0]["directions"][d]["azimuth_deg"]
        print(f"{azimuth:7.1f}  " + "  ".join(f"{m:12.2f}" for m in medians))


if __name__ == "__main__":
    main()
