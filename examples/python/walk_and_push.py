#!/usr/bin/env python3
"""A push on the walking LIPM robot, once with reactive stepping and once without: the CoM and
the footsteps seen from above and the CoM over time, in one PNG (matplotlib, Agg backend).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/walk_and_push.py --out push.png
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import rstep  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=8.0, help="simulated time [s]")
    parser.add_argument("--push-time", type=float, default=3.0, help="start of the push [s]")
    parser.add_argument("--force", type=float, nargs=2, default=(40.0, 0.0), metavar=("FX", "FY"),
                        help="force on the body, world frame [N]")
    parser.add_argument("--push-duration", type=float, default=0.1, help="[s]")
    parser.add_argument("--out", default="walk_and_push.png", help="the PNG to write")
    args = parser.parse_args()

    push = (args.push_time, *args.force, args.push_duration)
    runs = {name: rstep.walk(duration=args.duration, pushes=[push], reactive=reactive)
            for name, reactive in (("reactive stepping", True), ("no reactive stepping", False))}

    figure, (top, lateral) = plt.subplots(1, 2, figsize=(12, 4.5))
    for (name, run), colour in zip(runs.items(), ("tab:green", "tab:red")):
        s, log = run["summary"], run["log"]
        fall = f"fell at {s['fall_time']:.2f} s" if s["fell"] else "no fall"
        print(f"{name}: {fall}, {s['steps']} steps, {s['modified_steps']} modified")
        label = f"{name} ({fall})"
        top.plot(log["com_true_x"], log["com_true_y"], color=colour, label=label)
        top.plot([f["x"] for f in run["footsteps"]], [f["y"] for f in run["footsteps"]], "s",
                 color=colour, markersize=4, alpha=0.6)
        lateral.plot(log["time"], log["com_true_y"], color=colour, label=label)
    lateral.axvspan(args.push_time, args.push_time + args.push_duration, color="grey", alpha=0.3,
                    label="push")
    top.set(title="seen from above: CoM and footsteps", xlabel="x [m]", ylabel="y [m]")
    lateral.set(title="CoM y over time", xlabel="time [s]", ylabel="y [m]")
    top.legend(fontsize="small")
    lateral.legend(fontsize="small")
    figure.tight_layout()
    figure.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
