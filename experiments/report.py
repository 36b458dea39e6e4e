"""Writing results: the Markdown report every report assembles, the table formatter it shares with
``collect``, the results files, and the figures of one retrieval run."""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from specdesc import SpecdescError, plotting
from specdesc.evaluation import METRIC_NAMES

#: the file every report writes its numbers to (single tasks write ``metrics.json``)
RESULTS = "results.json"


def capped_note(capped: dict[str, tuple[int, int]]) -> str:
    """A sentence naming the SVM evaluations some of whose fits stopped at libsvm's iteration cap
    (label -> (capped fits, fits)); empty when none did."""
    from specdesc.evaluation.classification import MAX_ITER

    hit = [f"{k} {c}/{n}" for k, (c, n) in capped.items() if c]
    if not hit:
        return ""
    return (f"Some SVM fits stopped at libsvm's iteration cap ({MAX_ITER:,} per class pair) before its tolerance: "
            + ", ".join(hit) + " (fits capped / fits).")


def markdown_table(cols: list[str], rows: list[list[str]]) -> str:
    """A Markdown table: the header, the rule, one line per row (the one formatter of every report
    and of ``experiments.collect``)."""
    s = "| " + " | ".join(cols) + " |\n|" + "|".join("---" for _ in cols) + "|\n"
    return s + "".join("| " + " | ".join(r) + " |\n" for r in rows)


class Report:
    """A Markdown report assembled section by section, figures saved beside it; :meth:`finish` writes
    ``report.md`` and ``results.json`` with the provenance of the numbers."""

    def __init__(self, outdir: Path):
        self.outdir = Path(outdir)
        self.parts: list[str] = []

    def h(self, text: str, level: int = 2):
        self.parts.append("#" * level + " " + text + "\n")

    def p(self, text: str):
        self.parts.append(text.strip() + "\n")

    def table(self, cols: list[str], rows: list[list[str]]):
        self.parts.append(markdown_table(cols, rows))

    def figure(self, fig, name: str, caption: str):
        plotting.save(fig, self.outdir / "figures" / name)
        self.parts.append(f"![{caption}](figures/{name})\n\n*{caption}*\n")

    def write(self) -> Path:
        path = self.outdir / "report.md"
        path.write_text("\n".join(self.parts))
        return path

    def finish(self, results: dict, what: str, t0: float) -> dict:
        """Close the report: its notes, the time it took, where its numbers came from (the footer and
        ``results["provenance"]``), ``report.md`` and ``results.json``."""
        from .provenance import footer, provenance

        if results.get("notes"):
            self.h("Notes")
            self.p("\n".join(f"- {n}" for n in results["notes"]))
        results["wall_time_s"] = round(time.perf_counter() - t0, 1)
        results["provenance"] = provenance()
        self.p(f"Report made in {results['wall_time_s']:.0f} s.")
        self.p(footer(results["provenance"]))
        path = self.write()
        write_json(results, self.outdir / RESULTS)
        print(f"{what} ({results['wall_time_s']:.0f} s) -> {path}")
        return results


def fmt(x, nd=4):
    return "" if x is None or (isinstance(x, float) and np.isnan(x)) else f"{x:.{nd}f}"


def diff(a, b, nd=4):
    return "" if a is None or b is None else f"{a - b:+.{nd}f}"


def scores(entry: dict) -> str:
    """One line of a run's scores: ``NN 0.9 FT 0.8 ...``."""
    return " ".join(f"{k} {entry[k]:.4f}" for k in (*METRIC_NAMES, "mAP", "self_match") if k in entry)


def title(descriptor: str, dataset: str, extra: str = "") -> str:
    return f"{descriptor} on {dataset}" + (f" ({extra})" if extra else "")


def slug(tag: str) -> str:
    """A file-name part for a setting's tag (``noise level=0.01`` -> ``noise_level0.01``)."""
    return tag.replace(" ", "_").replace("=", "").replace("%", "pct")


def draw_retrieval(fs, D: np.ndarray, classes, name: str, outdir: Path, suffix: str = "") -> None:
    """The 2-D PCA scatter and the class-ordered distance matrix of one feature set."""
    plotting.save(plotting.pca_scatter(fs.X, fs.labels, title=f"2-D PCA: {name}", classes=classes),
                  outdir / f"pca{suffix}.png")
    plotting.save(plotting.distance_matrix(D, fs.labels, title=f"Distances: {name}", classes=classes),
                  outdir / f"distances{suffix}.png")


def write_json(obj: dict, path: Path) -> None:
    path.write_text(json.dumps(obj, indent=2, default=_json_default) + "\n")


def _json_default(x):
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    return repr(x)


def write_features(fs, outdir: Path, stem: str = "features") -> None:
    """A feature set's matrix (``<stem>.npz``) and its failures (``failures.csv``, or
    ``failures_<stem>.csv``), when any."""
    fs.save(outdir / f"{stem}.npz")
    fs.write_failures(outdir / ("failures.csv" if stem == "features" else f"failures_{stem}.csv"))


def refuse_single_groups(cfg, report: str, representation: str) -> None:
    """A report that runs several descriptors and datasets refuses the single ``descriptor``,
    ``dataset`` and ``perturbation`` groups (they would be silently ignored) and a representation
    other than ``mesh`` (``representation`` says why), before any work."""
    given = [g for g in ("descriptor", "dataset", "perturbation") if cfg.get(g) is not None]
    if given:
        raise SpecdescError(f"the {report} runs several descriptors and datasets; it does not use the "
                            f"{' or '.join(given)} group: choose with task.descriptors=[...] and ~task.datasets.NAME")
    rep = cfg.get("representation")
    if rep is not None and rep.name != "mesh":
        raise SpecdescError(f"the {report} {representation}: leave representation=mesh")


def report_datasets(cfg, results: dict, report: str) -> dict:
    """The report's datasets (``task.datasets``); one that cannot be loaded is noted in ``results``."""
    from .config import load_task_datasets

    datasets = load_task_datasets(cfg, results["notes"])
    if not datasets:
        raise SpecdescError(f"no dataset available for the {report}: " + "; ".join(results["notes"]))
    return datasets


def picture_records(ds, per_class: bool = False) -> list:
    """The dataset's smallest file (or each class's), a cheap stand-in for its shape of fewest
    vertices, for the reports' pictures; generated shapes (no file) count as equal, the first wins."""
    import os

    def size(r):
        return os.path.getsize(r.path) if r.path and os.path.isfile(r.path) else 0

    best: dict = {}
    for r in ds.records():
        key = r.label if per_class else ""
        if key not in best or size(r) < size(best[key]):
            best[key] = r
    return list(best.values())


def transformation_pictures(base, transformations: dict, strengths: list[int], mesh_cache, rep: "Report") -> None:
    """One shape (the smallest) clean and under every transformation at ``strengths``, as the benchmark
    made them (same seeds, the mesh cache): a row per transformation; a transformation that refuses
    the shape says why in its panel. ``transformations``: name -> its config (``name``, ``seed``)."""
    from specdesc.datasets import PerturbedDataset

    rec = picture_records(base)[0]
    clean = base.load(rec)
    panels = {}
    for tc in transformations.values():
        panels[f"{tc.name}: clean ({clean.n_verts:,} v)"] = (clean, None)
        for s in strengths:
            ds = PerturbedDataset(base, tc.name, {"strength": s}, seed=int(tc.seed), cache=mesh_cache)
            try:
                out = ds.load(rec)
                panels[f"{tc.name} {s}: {out.n_verts:,} v"] = (out, None)
            except SpecdescError as exc:
                panels[f"{tc.name} {s}"] = (None, f"refused: {exc.fault}")
    fig = plotting.surfaces(panels, ncols=len(strengths) + 1, size=2.2, share_rows=True,
                            title=f"{rec.name}: every transformation at strengths {', '.join(map(str, strengths))}")
    rep.figure(fig, "transformations.png", f"What each transformation does to {rec.name} (the dataset's smallest "
                                           f"file), at strengths {', '.join(map(str, strengths))}, with the "
                                           f"benchmark's seeds; each row at one scale.")

