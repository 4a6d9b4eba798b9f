"""learn.png: the learning curves of `experiment learn` (area agreement, interval widths, victims, net)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

COLOURS = {"independent": "#1b9e77", "dependent": "#d95f02"}
STYLES = ("-", "--", ":", "-.")


def plot_learning(summary: dict[str, Any], path: Path) -> None:
    """Four panels over k learning trials: area agreement (every prior, the 95 % target), the mean 90 %
    interval width of alpha_R and beta (first prior), and victims rescued and net outcome of the learned
    robot (first prior, most_probable_area rule) against the robot given Figure 1 (dashed level)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    priors = summary["priors"]
    first = next(iter(priors))
    figure, axes = plt.subplots(2, 2, figsize=(10, 7), dpi=100)
    agree, width, victims, net = axes.ravel()
    for p, (name, by_condition) in enumerate(priors.items()):
        for condition, row in by_condition.items():
            ks = [point["k"] for point in row["curve"]]
            agree.plot(ks, [point["area_agreement"] for point in row["curve"]], STYLES[p % len(STYLES)],
                       color=COLOURS[condition], label=f"{condition}, {name} prior")
            if name == first:
                agree.plot(ks, [point["p_figure1_area"] for point in row["curve"]], STYLES[p % len(STYLES)],
                           color=COLOURS[condition], alpha=0.35, linewidth=3,
                           label=f"{condition}, {name}: mean P(Figure 1 area)")
    agree.axhline(0.95, color="grey", linewidth=0.8)
    agree.set(xlabel="learning trials k", ylabel="share of (V, H) in the Figure 1 area", ylim=(0, 1.02),
              title="most probable area = Figure 1's")
    agree.legend(fontsize=7, loc="lower right")
    for condition, row in priors[first].items():
        ks = [point["k"] for point in row["curve"]]
        for dimension, style in (("alpha_robot", "-"), ("beta", "--")):
            values = [point["ci_width"][dimension] for point in row["curve"]]
            width.plot(ks, [float("nan") if v is None else v for v in values], style,
                       color=COLOURS[condition], label=f"{condition}: {dimension}")
        for axis, key in ((victims, "victims_rescued"), (net, "net_outcome")):
            learned = [point["robots"]["learned_most_probable_area"][key] for point in row["curve"]]
            axis.plot(ks, learned, color=COLOURS[condition], label=f"{condition}: learned")
            axis.axhline(row["given"]["figure1_process"][key], color=COLOURS[condition], linestyle="--",
                         linewidth=1, label=f"{condition}: given Figure 1")
    width.set(xlabel="learning trials k", ylabel="mean width of the 90 % interval",
              title=f"credible intervals ({first} prior)")
    width.legend(fontsize=7)
    scenes = max(row["evaluation_scenes"] for row in priors[first].values())
    for axis, label in ((victims, "victims rescued"), (net, "net outcome (both robots)")):
        axis.set(xlabel="learning trials k", ylabel=f"{label} on {scenes} scenes", title=label)
        axis.legend(fontsize=7)
    for axis in axes.ravel():
        axis.xaxis.set_major_locator(MaxNLocator(integer=True))
    for axis in (victims, net):
        axis.set_ylim(bottom=0, top=max(1.0, axis.get_ylim()[1]))
    figure.suptitle(f"Outcome matrices learned from physical trials ({first} prior; robots by "
                    "most probable area)", fontsize=10)
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)
