#!/usr/bin/env python3
"""A push on the walking LIPM robot, once with reactive stepping and once without: the CoM and
the footsteps seen from above and the CoM over time, in one PNG (matplotlib, Agg backend).
The default push (40 N forward for 0.1 s at 3 s) fells the robot without reactive stepping.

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

    figure, (top, over_time) = plt.subplots(1, 2, figsize=(12, 4.5))
    for (name, run), colour in zip(runs.items(), ("tab:green", "tab:red")):
        s, log = run["summary"], run["log"]
        fall = f"fell at {s['fall_time']:.2f} s" if s["fell"] else "no fall"
        print(f"{name}: {fall}, {s['steps']} steps, {s['modified_steps']} modified")
        label = f"{name} ({fall})"
        # Up to the fall: the run goes on for a second after it, the LIPM diverging.
        until = log["time"] <= (s["fall_time"] if s["fell"] else log["time"][-1])
        top.plot(log["com_true_x"][until], log["com_true_y"][until], color=colour, label=label)
        top.plot([f["x"] for f in run["footsteps"]], [f["y"] for f in run["footsteps"]], "s",
                 color=colour, markersize=4, alpha=0.6)
        over_time.plot(log["time"][until], log["com_true_x"][until], color=colour, label=label)
        over_time.plot(log["time"][until], log["zmp_ref_x"][until], color=colour, linewidth=0.8,
                       linestyle="--")
    over_time.axvspan(args.push_time, args.push_time + args.push_duration, color="grey",
                      alpha=0.3, label="push")
    top.set(title="seen from above: CoM and footsteps", xlabel="x [m]", ylabel="y [m]")
    over_time.set(title="CoM x (solid) and reference ZMP x (dashed)", xlabel="time [s]",
                  ylabel="x [m]")
    top.legend(fontsize="small")
    over_time.legend(fontsize="small")
    figure.tight_layout()
    figure.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
