"""The SHREC'10 robustness benchmark (Bronstein et al. 2010): every descriptor against transformed shapes.

    python run.py experiment=robustness_benchmark                    # TOSCA, the paper's five descriptors
    python run.py experiment=robustness_benchmark dataset=shrec07    # any dataset
    python run.py experiment=robustness_benchmark task.descriptors=null   # every registered descriptor
    python run.py experiment=robustness_benchmark_quick              # synthetic, a smoke test

Each transformation of ``task.transformations`` (a ``conf/perturbation`` yaml whose settings are
strengths 1-5: remesh, flips, sampling, noise, shot noise, holes, micro-holes, local scale, partial,
topology, scale) is applied to every shape at each strength of ``task.strengths``, with per-shape
seeds. The transformed shapes are queried against the database of clean shapes (class-level
relevance; the query's own clean shape is in the database and relevant), as SHREC'10 does, for NN,
FT and mAP; the normalized displacement divides ``d(x', x)`` by the median distance between two
clean shapes of one class. Shapes a descriptor fails on are counted per cell with their reasons.

The report gives the SHREC'10 table (descriptor rows, transformation columns, mAP over strengths
1-5 and at 5), a figure of mAP against strength per transformation, and three sections on the
paper's claims: the triangulation claim (``remesh`` and ``flips`` displacements of LESI against the
cotangent descriptors), LESI's output size under ``sampling``, and GPS's sampling measure.
"""

from __future__ import annotations

import csv
import logging
import re
import time
from pathlib import Path

import numpy as np
from omegaconf import DictConfig

from specdesc import DESCRIPTORS, SpecdescError, build_descriptor, plotting
from specdesc.datasets import PerturbedDataset
from specdesc.evaluation import against_clean, check_distance, retrieve, within_class_scale
from specdesc.evaluation.robustness import (COMPLETE, FAILED, PARTIAL, SIZE_GAIN, benchmark_summary, cell_state,
                                           mean_over, output_size_verdict, triangulation_verdict)
from specdesc.perturbations import PERTURBATIONS

from ..config import (Vocabulary, check_disk, compute, dataset_from_cfg, fit_on, mesh_cache_from_cfg, needs_fit, plain,
                      row_label, transformation_cfg, vocabulary_of)
from ..report import Report, fmt, transformation_pictures

log = logging.getLogger(__name__)



def rows_of(task) -> dict[str, dict]:
    """label -> {"name", "params", "only"}: the task's descriptors (null: every registered one) and the variants
    of those among them."""
    names = list(task.descriptors) if task.get("descriptors") is not None else DESCRIPTORS.names()
    settings = plain(task.get("settings")) or {}  # a descriptor's named setting here (the paper's)
    rows = {row_label(build_descriptor(n, setting=settings.get(n))): {"name": n, "params": {}, "only": None,
                                                                     "setting": settings.get(n)} for n in names}
    for label, v in (plain(task.get("variants")) or {}).items():
        if task.get("descriptors") is not None and v["name"] not in names:
            continue  # a variant of a descriptor the task left out
        rows[label] = {"name": v["name"], "params": dict(v.get("params") or {}), "only": v.get("only"),
                       "setting": v.get("setting", settings.get(v["name"]))}
    return rows


def run(cfg: DictConfig, outdir: Path) -> dict:
    t0 = time.perf_counter()
    task = cfg.task
    if cfg.get("descriptor") is not None:
        raise SpecdescError("the robustness benchmark runs several descriptors: choose them with "
                            "task.descriptors=[...], not the descriptor group")
    if cfg.get("representation") is not None and cfg.representation.name != "mesh":
        raise SpecdescError("the robustness benchmark transforms meshes: leave representation=mesh")
    check_distance(task.distance)
    rows = rows_of(task)
    descs = {label: build_descriptor(r["name"], setting=r["setting"], **r["params"])  # bad ones fail here
             for label, r in rows.items()}
    for label, d in descs.items():
        d.request()
        check_distance(task.distance, eigenvalues=d.values_are_eigenvalues(), what=label)
    try:
        tcfgs = {name: transformation_cfg(name) for name in task.transformations}
    except SpecdescError as exc:
        raise SpecdescError(f"{exc.fault} (in task.transformations)") from None
    strengths = [int(s) for s in task.strengths]
    for name, tc in tcfgs.items():
        have = {int(s.get("strength", -1)) for s in plain(tc.settings)}
        if not set(strengths) <= have:
            raise SpecdescError(f"transformation {name}'s settings are not strengths {strengths}: {plain(tc.settings)}")
    base = dataset_from_cfg(cfg)
    results: dict = {"task": "robustness_benchmark", "dataset": cfg.dataset.name, "distance": task.distance,
                     "strengths": strengths, "descriptors": {k: {"name": v["name"], "params": v["params"]}
                                                             for k, v in rows.items()},
                     "clean": {}, "cells": {}, "seconds": {}, "notes": []}
    cells_of = [(tc.name, s, {k: d for k, d in descs.items() if rows[k]["only"] is None or tc.name in rows[k]["only"]},
                 int(tc.seed)) for tc in tcfgs.values() for s in strengths]
    check_disk(cfg, [(base, descs)] + [(PerturbedDataset(base, p, {"strength": s}, seed=seed, cache=mesh_cache_from_cfg(cfg)),
                                        here) for p, s, here, seed in cells_of],
               f"the robustness benchmark on {cfg.dataset.name} ({len(cells_of)} cells)")
    fitted = [label for label, d in descs.items() if needs_fit(d)]
    if fitted:  # fitted on clean shapes only, never on a transformed one
        vocab = _vocabulary(cfg, task, base)
        tf = time.perf_counter()
        descs.update(fit_on(cfg, {label: descs[label] for label in fitted}, vocab))
        for label in fitted:  # each vocabulary saved beside the report
            descs[label].save_state(outdir / "vocabularies" / (re.sub(r"[^A-Za-z0-9]+", "_", label).strip("_") + ".npz"))
        results["vocabulary"] = {"fitted": fitted, "on": vocab.label, "seconds": round(time.perf_counter() - tf, 1)}
    tc0 = time.perf_counter()
    clean = compute(cfg, descs, dataset=base)
    results["seconds"]["clean"] = round(time.perf_counter() - tc0, 1)
    scales = {}
    for label, fs in clean.items():
        entry, _ = retrieve(fs, task.distance)
        results["clean"][label] = {k: entry.get(k) for k in ("n_shapes", "n_failed", "NN", "FT", "mAP")}
        # strength 0 under the benchmark's protocol (the clean shapes as queries): where every curve starts
        results["clean"][label]["mAP_strength0"] = against_clean(fs, fs, task.distance).get("mAP")
        results["clean"][label]["failures"] = [f.as_row() for f in fs.failures]
        scales[label] = within_class_scale(fs, task.distance) if fs.n_shapes >= 2 else float("nan")
    cells = results["cells"]
    features = {"clean": clean}
    for tname, tc in tcfgs.items():
        pname = tc.name
        col = cells.setdefault(pname, {})
        here = {k: d for k, d in descs.items() if rows[k]["only"] is None or pname in rows[k]["only"]}
        for s in strengths:
            ts = time.perf_counter()
            ds = PerturbedDataset(base, pname, {"strength": s}, seed=int(tc.seed), cache=mesh_cache_from_cfg(cfg))
            feats = compute(cfg, here, dataset=ds, allow_empty=True)
            features[f"{pname} {s}"] = feats
            for label, fs in feats.items():
                e = against_clean(clean[label], fs, task.distance, scales[label])
                try:  # the paper's protocol: retrieval inside the transformed set
                    within, _ = retrieve(fs, task.distance)
                except SpecdescError as exc:  # too few shapes left in every class (the others failed): no value
                    log.info("%s %s %s: no retrieval inside the transformed set (%s)", pname, s, label, exc.fault)
                    within = {}
                e["within_FT"], e["within_mAP"] = within.get("FT"), within.get("mAP")
                e["failures"] = [f.as_row() for f in fs.failures]
                col.setdefault(label, {})[s] = e
            results["seconds"][f"{pname} {s}"] = round(time.perf_counter() - ts, 1)
            log.info("%s %d: %.1f s", pname, s, results["seconds"][f"{pname} {s}"])
    _write_cells(results, outdir / "cells.csv")
    rep = Report(outdir)
    _report(cfg, task, base, rows, strengths, results, rep)
    shown = [s for s in plain(task.get("picture_strengths") or []) if int(s) in strengths]
    if task.figures and shown:
        rep.h("What the transformations do")
        transformation_pictures(base, tcfgs, [int(s) for s in shown], mesh_cache_from_cfg(cfg), rep)
    return rep.finish(results, "robustness benchmark", t0)


def _vocabulary(cfg, task, base) -> Vocabulary:
    """Where the benchmark's fitted descriptors learn: ``task.vocabulary.source`` ``clean`` (the default: the
    clean database's shapes, as every query's clean original is in the database anyway) or another dataset's
    name; never a transformed shape, and never a split (the database is the whole clean dataset)."""
    spec = plain(task.get("vocabulary")) or {}
    source = spec.get("source", "clean")
    if source == "clean":
        return Vocabulary(base, None, None, f"the {len(base.records())} clean {cfg.dataset.name} shapes")
    if source == "split":
        raise SpecdescError("the robustness benchmark's database is every clean shape: its fitted descriptors learn "
                            "from them (task.vocabulary.source=clean) or from another dataset, not from a split")
    return vocabulary_of(cfg, base, cfg.dataset.name, {"source": source, "params": spec.get("params") or {}})


def _bags(results, rows, strengths, rep: Report) -> None:
    """Whether each bag (BoF, SS-BoF) beats the global quantiles of its own signature (HKS, WKS, SI-HKS) under
    each transformation: mean mAP over the strengths against the clean database."""
    cells = results["cells"]
    tnames = list(cells)
    pairs = []
    for label, r in rows.items():
        d = build_descriptor(r["name"], setting=r.get("setting"), **r["params"])
        if not needs_fit(d):
            continue
        sig = DESCRIPTORS.label(d.signature)
        if sig in rows and not rows[sig]["params"]:
            pairs.append((label, sig))
    if not pairs:
        return
    rep.h("Do the bags beat their signature's quantiles?")
    voc = results.get("vocabulary", {})
    rep.p("ShapeGoogle's bags (BoF, SS-BoF) quantize the same pointwise signature that HKS, WKS and SI-HKS summarize "
          f"by mass-weighted quantiles; their vocabulary was learnt from {voc.get('on', 'clean shapes')}, never from "
          "a transformed shape. Mean mAP over the strengths against the clean database, the bag's minus the "
          "signature's (positive: the bag is better); *clean*: the clean leave-one-out mAP; * : some shapes failed "
          "in a cell of that column, which is left out of the count of wins.")
    trows, out = [], {}
    for bag, sig in pairs:
        row = [f"{bag} - {sig}"]
        c_bag, c_sig = results["clean"][bag].get("mAP"), results["clean"][sig].get("mAP")
        row.append(f"{c_bag - c_sig:+.3f}" if c_bag is not None and c_sig is not None else "")
        wins, n = 0, 0
        out[bag] = {"against": sig, "by_transformation": {}}
        for t in tnames:
            a, sa = mean_over([cells[t].get(bag, {}).get(s) for s in strengths])
            b, sb = mean_over([cells[t].get(sig, {}).get(s) for s in strengths])
            if a is None or b is None:
                row.append("failed" if bag in cells[t] and sig in cells[t] else "")
                continue
            out[bag]["by_transformation"][t] = round(a - b, 4)
            complete = sa == COMPLETE and sb == COMPLETE
            row.append(f"{a - b:+.3f}" + ("" if complete else "*"))
            if complete:  # a win is counted on complete cells only
                n += 1
                wins += a > b
        out[bag]["wins"], out[bag]["of"] = wins, n
        row.append(f"{wins} of {n}")
        trows.append(row)
    rep.table(["bag - signature", "clean", *tnames, "bag better"], trows)
    results["bags_against_signatures"] = out


def _write_cells(results: dict, path: Path) -> None:
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["transformation", "strength", "descriptor", "NN", "FT", "mAP", "own_first", "displacement",
                    "displacement_median", "n_queries", "n_failed"])
        for t, col in results["cells"].items():
            for label, by_s in col.items():
                for s, e in by_s.items():
                    w.writerow([t, s, label, *(e.get(k) for k in ("NN", "FT", "mAP", "self_match", "displacement",
                                                                  "displacement_median", "n_queries", "n_failed"))])


#: how a cell of a table reads: every shape described, some failed (flagged), none described
OK = COMPLETE
#: the legend every table with flagged cells gets
FLAG_NOTE = ("`*`: some shapes failed in this cell, or in a cell this mean is over (the value is over the shapes "
             "described; see Failures); *failed*: no shape was described; *incomplete*: a mean over cells one of "
             "which failed, not printed as a mean.")


state, summary = cell_state, mean_over  # the report's names for the library's rules


def flagged(value: float | None, st: str, *, mean: bool = False, nd: int = 4) -> str:
    """A table entry: the value, ``*`` when partial, *failed* / *incomplete* when there is none."""
    if st == FAILED:
        return "incomplete" if mean else "failed"
    return fmt(value, nd) + ("*" if st == PARTIAL else "")


def _report(cfg, task, base, rows, strengths, results, rep: Report) -> None:
    cells = results["cells"]
    tnames = list(cells)
    labels = list(rows)
    top = max(strengths)
    rep.h(f"SHREC'10 robustness benchmark on {cfg.dataset.name}", 1)
    rep.p(f"`{task.command}`. {base.description or cfg.dataset.name} Every shape transformed by each of "
          f"{len(tnames)} transformations at strengths {', '.join(map(str, strengths))} (per-shape seeds from "
          f"seed {', '.join(sorted({str(transformation_cfg(t).seed) for t in task.transformations}))}; what each "
          f"strength means: `conf/perturbation/<name>.yaml` and the function's docstring). Protocol (SHREC'10): each "
          f"transformed shape is a query against the database of the {len(base)} clean shapes, its own among them "
          f"(class-level relevance). *Displacement*: `d(x', x)` over the median distance between two clean shapes "
          f"of one class ({task.distance} distance), averaged over the shapes: 0 means the descriptor did not "
          f"move, 1 that it moved as far as a classmate is.")
    by_mean, at_top = [], []
    results["summary"] = {}
    for label in labels:
        row = benchmark_summary({t: cells[t][label] for t in tnames if label in cells[t]}, strengths, top)
        by_t = row.pop("by_transformation")
        mean_row = [label, *[flagged(*by_t[t]["mean"], mean=True) if t in by_t else "" for t in tnames],
                    flagged(row["mean_mAP"], row["mean_state"], mean=True)]
        top_row = [label, *[flagged(*by_t[t]["top"]) if t in by_t else "" for t in tnames],
                   flagged(row["top_mAP"], row["top_state"], mean=True)]
        results["summary"][label] = row
        for r in (mean_row, top_row):
            r[1:1] = [fmt(results["clean"][label].get("mAP")), fmt(results["clean"][label].get("mAP_strength0"))]
        by_mean.append(mean_row)
        at_top.append(top_row)
    cols = ["descriptor", "clean", "strength 0", *tnames, "all"]
    rep.h("mAP, mean over the strengths")
    rep.p(f"mAP of the transformed shapes against the clean database, averaged over strengths "
          f"{', '.join(map(str, strengths))} (SHREC'10's 'strength <= 5' row); *clean*: the clean shapes' own "
          f"leave-one-out mAP; *strength 0*: the clean shapes as queries under the same protocol (their own at "
          f"distance 0: the value every curve starts from); *all*: the mean over the transformations. A row restricted to some transformations "
          f"is blank elsewhere. " + FLAG_NOTE)
    rep.table(cols, by_mean)
    rep.h(f"mAP at strength {top}")
    rep.table(cols, at_top)
    if task.figures:
        panels = {t: {label: (strengths, [cells[t][label][s].get("mAP") if state(cells[t][label].get(s)) != FAILED
                                          else None for s in strengths])
                      for label in labels if label in cells[t]} for t in tnames}
        failed = {t: {label: [s for s in strengths if state(cells[t][label].get(s)) == FAILED]
                      for label in labels if label in cells[t]} for t in tnames}
        refs = {t: {label: results["clean"][label].get("mAP_strength0") for label in labels} for t in tnames}
        for t in tnames:
            rep.figure(plotting.curves({t: panels[t]}, xlabel="strength", ylabel="mAP against the clean shapes",
                                       references={t: refs[t]}, failed={t: failed[t]},
                                       title=f"{t} on {cfg.dataset.name}"),
                       f"map_{t}.png", f"mAP against strength under {t}; dashed: strength 0 (the clean shapes as "
                                       f"queries); a cross on the axis: every shape failed at that strength.")
    rep.h("Every cell: mAP / displacement, and failures")
    for t in tnames:
        rrows = []
        for label in labels:
            by_s = cells[t].get(label)
            if not by_s:
                continue
            rrows.append([label, *[_cell(by_s.get(s)) for s in strengths]])
        secs = sum(results["seconds"].get(f"{t} {s}", 0) for s in strengths)
        rep.p(f"**{t}** ({secs:.0f} s for its {len(strengths)} strengths, transformations and spectra together)")
        rep.table(["descriptor", *[f"strength {s}" for s in strengths]], rrows)
    claims = plain(task.get("claims")) or {}
    _failures(results, labels, tnames, strengths, rep)
    if "triangulation" in claims:
        _triangulation(results, labels, strengths, rep, **claims["triangulation"])
    if "output_size" in claims:
        _output_size(results, rows, strengths, rep, **claims["output_size"])
    if "measure" in claims:
        _measure(results, rows, strengths, rep, **claims["measure"])
    _bags(results, rows, strengths, rep)


def _cell(e: dict | None) -> str:
    """``mAP / displacement (n failed)`` of one cell, *failed* when nothing was described."""
    e = e or {}
    txt = "failed" if state(e) == FAILED else f"{fmt(e.get('mAP'), 3)} / {fmt(e.get('displacement'), 3)}"
    return txt + (f" ({e['n_failed']} failed)" if e.get("n_failed") else "")


def _failures(results, labels, tnames, strengths, rep: Report) -> None:
    """One row per cell and kind of failure: how many shapes, for which descriptors, one example."""

    frows = []
    for t in tnames:
        for s in strengths:
            by_shape: dict[str, dict] = {}
            present = [label for label in labels if s in results["cells"][t].get(label, {})]
            for label in labels:
                e = results["cells"][t].get(label, {}).get(s)
                for f in (e or {}).get("failures", []):
                    d = by_shape.setdefault(f["name"], {"who": set(), "why": f"{f['stage']}: {f['error']}"})
                    d["who"].add(label)
            groups: dict[tuple, list[str]] = {}
            for name, d in by_shape.items():
                kind = re.sub(r"\d+(\.\d+)?", "N", d["why"].replace(name, ""))
                groups.setdefault((tuple(sorted(d["who"])), kind), []).append(name)
            for (who, _), names in groups.items():
                example = by_shape[names[0]]["why"]
                frows.append([f"{t} {s}", str(len(names)), ", ".join(who) if len(who) < len(present) else "all",
                              ", ".join(names[:4]) + (", ..." if len(names) > 4 else ""), example[:220]])
    results["failure_rows"] = frows
    rep.h("Failures")
    if not frows:
        rep.p("No shape failed in any cell.")
        return
    rep.p("Each row: shapes of one cell that failed for the same reason and the same descriptors (a "
          "transformation that cannot keep its promise on a shape fails at the load stage, for every "
          "descriptor; a failed shape is left out of that cell's queries), with one of the messages. The paper "
          "reports GPS failing on 6 of TOSCA's downsampled shapes; these are ours.")
    rep.table(["cell", "shapes", "descriptors", "which", "reason (one of them)"], frows)


def _triangulation(results, labels, strengths, rep: Report, *, descriptor: str, against: list[str],
                   transformations: list[str]) -> None:
    """The paper's claim: ``descriptor`` (LESI) is robust to the triangulation, the ``against`` ones
    (the cotangent descriptors) are not, under ``transformations`` (those that change the triangulation
    and leave the surface)."""
    cells = results["cells"]
    have = [t for t in transformations if t in cells]
    lesi = DESCRIPTORS.label(descriptor)
    cot = [DESCRIPTORS.label(n) for n in against if DESCRIPTORS.label(n) in labels]
    if not have or lesi not in labels or not cot:
        return
    rep.h("The triangulation claim")
    rep.p("The paper: cotangent descriptors \"do not perform well when dealing with degenerate and non-uniform "
          "sampled meshes\", while LESI \"relies on the adjacency of the nodes, disregarding the fine details of "
          "the mesh structure\". " + " ".join(f"`{t}`: {PERTURBATIONS.meta(t)['summary']}" for t in have)
          + " A descriptor that disregards the triangulation moves "
          "little under both. Displacement (lower is more robust) and mAP against the clean shapes. Each "
          "descriptor's displacement is divided by its own median within-class distance, so one whose classes are "
          "tight (LESI on a dataset whose classes share a triangulation, as TOSCA's do) shows a larger displacement "
          "for the same move: read the mAP, which needs no scale, beside it.")
    for t in have:
        trows = [[label, *[_cell(cells[t][label].get(s)) for s in strengths]] for label in [lesi, *cot]]
        rep.p(f"**{t}**: mAP / displacement")
        rep.table(["descriptor", *[f"strength {s}" for s in strengths]], trows)
    v = triangulation_verdict({t: cells[t] for t in have}, lesi, cot, strengths)
    verdict = {t: {"lesi_less_displaced_than": x["less_displaced_than"], "lesi_higher_mAP_than": x["higher_mAP_than"],
                   "holds": x["holds"]} for t, x in v["by_transformation"].items()}
    results["triangulation_claim"] = verdict
    gaps = v["incomplete"]
    if gaps:  # no verdict from incomplete data
        rep.p(f"**No verdict**: the claim is judged on complete cells only, and {len(gaps)} have failures "
              f"({', '.join(gaps[:6])}{', ...' if len(gaps) > 6 else ''}; see Failures).")
        results["triangulation_claim_holds"] = None
        return
    holds = v["holds"]
    lines = []
    for t, v in verdict.items():
        lines.append(f"- `{t}`: LESI moves less than " + ", ".join(
            f"{c} at {n} of {len(strengths)} strengths" for c, n in v["lesi_less_displaced_than"].items())
            + "; its mAP is higher than " + ", ".join(
            f"{c}'s at {n}" for c, n in v["lesi_higher_mAP_than"].items()) + ".")
    rep.p("\n".join(lines))
    rep.p(f"**The claim {'holds' if holds else 'does not hold'} here**: it holds when LESI moves less than every "
          f"cotangent descriptor at every strength of {' and '.join(have)}"
          + ("." if holds else "; the lines above say where it does not."))
    results["triangulation_claim_holds"] = holds


def _output_size(results, rows, strengths, rep: Report, *, descriptor: str, transformation: str) -> None:
    """The paper: LESI's loss under downsampling "could also be improved by increasing the size of the
    output vector": ``descriptor``'s rows that differ in ``n_eigs`` only, under ``transformation``."""
    cells = results["cells"].get(transformation)
    sized = {label: int(build_descriptor(r["name"], setting=r.get("setting"), **r["params"]).n_eigs)
             for label, r in rows.items() if r["name"] == descriptor and set(r["params"]) <= {"n_eigs"}}
    if not cells or len(sized) < 2:
        return
    name = DESCRIPTORS.label(descriptor)
    strength_words = PERTURBATIONS.meta(transformation).get("strengths")
    rep.h(f"{name}'s output size under {transformation}")
    rep.p(f"The paper remarks that {name}'s loss under downsampling \"could also be improved by increasing the size "
          f"of the output vector\". {name} with d eigenvalues, mAP (FT) against the clean shapes at each strength"
          + (f" ({strength_words})" if strength_words else "") + ":")
    v = output_size_verdict({d: cells.get(label, {}) for label, d in sized.items()}, strengths)
    trows, out = [], {}
    for label, d in sorted(sized.items(), key=lambda kv: kv[1]):
        by_s = cells.get(label, {})
        mean, st = v["by_d"][d]["mean_mAP"], v["by_d"][d]["mean_state"]
        trows.append([f"d = {d}", fmt(results["clean"][label].get("mAP")),
                      *[flagged(by_s[s].get("mAP"), state(by_s[s]), nd=3) + f" ({fmt(by_s[s].get('FT'), 3)})"
                        if state(by_s.get(s)) != FAILED else "failed" for s in strengths], flagged(mean, st, mean=True)])
        out[d] = {"clean_mAP": results["clean"][label].get("mAP"),
                  "mAP": {s: by_s[s].get("mAP") for s in by_s}, "mean_mAP": mean, "mean_state": st}
    rep.table([name, "clean", *[f"strength {s}" for s in strengths], "mean"], trows)
    gaps = v["incomplete"]
    if gaps:  # no verdict from incomplete data
        results["lesi_sizes"] = {"by_d": out, "larger_d_better": None, "incomplete": gaps}
        rep.p(f"{FLAG_NOTE} **No verdict**: the remark is judged on complete cells only, and {len(gaps)} have "
              f"failures ({', '.join(gaps[:6])}{', ...' if len(gaps) > 6 else ''}; see Failures).")
        return
    ds, steps, better = sorted(out), v["steps"], v["larger_d_better"]
    results["lesi_sizes"] = {"by_d": out, "larger_d_better": better, "steps": steps}
    rep.p(f"**The remark {'holds' if better else 'does not hold'} here**: the mean mAP under {transformation} "
          + " -> ".join(f"{fmt(out[d]['mean_mAP'])} (d = {d})" for d in ds)
          + (f" grows by at least {SIZE_GAIN} at every step." if better else
             f"; it holds when every step adds at least {SIZE_GAIN} (steps: "
             + ", ".join(f"{x:+.4f}" for x in steps) + ")."))


def _measure(results, rows, strengths, rep: Report, *, descriptor: str, transformation: str) -> None:
    """GPS's area measure against vertex sampling, where it matters: ``transformation`` (noise)."""
    variants = [label for label, r in rows.items() if r["name"] == descriptor]
    if len(variants) < 2:
        return
    name = DESCRIPTORS.label(descriptor)
    rep.h(f"{name}: the area measure")
    rep.p(f"{name} draws the points of its distance histograms in proportion to area (`sampling=area`, Rustamov's "
          f"D2) or one per vertex equally (`sampling=vertex`). Noise along normals crumples finely meshed parts and "
          "multiplies their area (0.5% of the diagonal doubles TOSCA's total area), so area sampling then looks "
          "at other parts of the shape: in the paper report GPS's FT rose from 0.80 clean to 0.92 under that "
          "noise. Clean leave-one-out mAP, and mAP against the clean shapes under each transformation (mean over "
          "the strengths):")
    tnames = list(results["cells"])
    trows = []
    for label in variants:
        trows.append([label, fmt(results["clean"][label].get("mAP")),
                      *[flagged(*summary([results["cells"][t][label].get(s) for s in strengths]), mean=True)
                        if label in results["cells"][t] else "" for t in tnames]])
    rep.table([name, "clean", *tnames], trows)
    rep.p(FLAG_NOTE)
    if transformation in results["cells"]:
        cells = results["cells"][transformation]
        nrows = [[label, fmt(results["clean"][label].get("FT")),
                  *[flagged(cells[label][s].get("within_FT"), state(cells[label].get(s))) for s in strengths]]
                 for label in variants]
        rep.p(f"The paper's protocol under {transformation} (retrieval within the transformed set, FT), where the rise "
              f"showed:")
        rep.table([name, "clean FT", *[f"{transformation} {s}" for s in strengths]], nrows)
        results[f"{descriptor}_{transformation}_within_FT"] = {r[0]: r[1:] for r in nrows}
