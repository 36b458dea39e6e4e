"""A Markdown report assembled section by section, its figures saved beside it (the paper and
point-cloud reports)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from specdesc import plotting


class Report:
    """A Markdown report assembled section by section, figures saved beside it."""

    def __init__(self, outdir: Path):
        self.outdir = outdir
        self.parts: list[str] = []

    def h(self, text: str, level: int = 2):
        self.parts.append("#" * level + " " + text + "\n")

    def p(self, text: str):
        self.parts.append(text.strip() + "\n")

    def table(self, cols: list[str], rows: list[list[str]]):
        s = "| " + " | ".join(cols) + " |\n|" + "|".join("---" for _ in cols) + "|\n"
        s += "".join("| " + " | ".join(r) + " |\n" for r in rows)
        self.parts.append(s)

    def figure(self, fig, name: str, caption: str):
        plotting.save(fig, self.outdir / "figures" / name)
        self.parts.append(f"![{caption}](figures/{name})\n\n*{caption}*\n")

    def write(self) -> Path:
        path = self.outdir / "report.md"
        path.write_text("\n".join(self.parts))
        return path

    def finish(self, results: dict, what: str, t0: float) -> dict:
        """Close the report: its notes, the time it took, ``report.md`` and ``results.json``."""
        import time

        from .common import write_json

        if results.get("notes"):
            self.h("Notes")
            self.p("\n".join(f"- {n}" for n in results["notes"]))
        results["wall_time_s"] = round(time.perf_counter() - t0, 1)
        self.p(f"Report made in {results['wall_time_s']:.0f} s.")
        path = self.write()
        write_json(results, self.outdir / "results.json")
        print(f"{what} ({results['wall_time_s']:.0f} s) -> {path}")
        return results


def fmt(x, nd=4):
    return "" if x is None or (isinstance(x, float) and np.isnan(x)) else f"{x:.{nd}f}"


def diff(a, b, nd=4):
    return "" if a is None or b is None else f"{a - b:+.{nd}f}"


def refuse_single_groups(cfg, report: str, representation: str) -> None:
    """A report that runs several descriptors and datasets refuses the single ``descriptor``,
    ``dataset`` and ``perturbation`` groups (they would be silently ignored) and a representation
    other than ``mesh`` (``representation`` says why), before any work."""
    from specdesc import SpecdescError

    given = [g for g in ("descriptor", "dataset", "perturbation") if cfg.get(g) is not None]
    if given:
        raise SpecdescError(f"the {report} runs several descriptors and datasets; it does not use the "
                            f"{' or '.join(given)} group: choose with task.descriptors=[...] and ~task.datasets.NAME")
    rep = cfg.get("representation")
    if rep is not None and rep.name != "mesh":
        raise SpecdescError(f"the {report} {representation}: leave representation=mesh")


def report_datasets(cfg, results: dict, report: str) -> dict:
    """The report's datasets (``task.datasets``); one that cannot be loaded is noted in ``results``."""
    from specdesc import SpecdescError

    from .common import load_task_datasets

    datasets = load_task_datasets(cfg, results["notes"])
    if not datasets:
        raise SpecdescError(f"no dataset available for the {report}: " + "; ".join(results["notes"]))
    return datasets
