"""Point clouds against meshes: the paper's descriptors on both, queried across, and LESI's kNN graph.

    python run.py experiment=pointclouds          # TOSCA and SHREC'07
    python run.py experiment=pointclouds_quick    # synthetic, a smoke test

The paper's claim under test: LESI "is not limited to triangulated mesh structures because the
Laplacian Eigenmap is capable of dealing with high-dimensional data". For every dataset of
``task.datasets``, the report gives

* retrieval (NN, FT, ST, E, DCG) of every descriptor on the meshes and on point clouds of each
  size in ``task.n_points`` sampled from them (LESI on the kNN graph; the cotangent descriptors on
  robust-laplacian's point-cloud Laplacian, ``task.surface_operator``);
* cross-representation retrieval: each point cloud queried against the database of meshes, with
  the rate at which its own mesh comes first;
* a figure of FT against the number of points, the mesh FT dashed;
* LESI on one dataset's clouds over the kNN graph's ``n_neighbors`` and the rule for ``t``;
* the claim stated as holding or not, with the numbers.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np
from omegaconf import DictConfig

from specdesc import DESCRIPTORS, build_descriptor, plotting, sample_points
from specdesc.evaluation import METRIC_NAMES, check_distance, point_cloud_claim, retrieve, retrieve_across

from ..config import MESH, cloud_representation, compute, descriptor_for, represent
from ..report import Report, fmt, picture_records, refuse_single_groups, report_datasets

log = logging.getLogger(__name__)


def cloud_rep(task, n_points: int) -> DictConfig:
    return cloud_representation(n_points, task.method, int(task.seed), task.surface_operator)


def _clouds_picture(task, datasets, rep: Report) -> None:
    """The first dataset's smallest shape as a mesh and as clouds of 2,000 and 10,000 points."""
    dname, ds = next(iter(datasets.items()))
    rec = picture_records(ds)[0]
    mesh = ds.load(rec)
    panels = {f"mesh, {mesh.n_verts:,} vertices": (mesh, None)}
    for n in (2000, 10000):
        panels[f"{n:,} points ({task.method})"] = (sample_points(mesh, n, seed=int(task.seed), method=task.method), None)
    rep.figure(plotting.surfaces(panels, ncols=3, size=2.8, title=f"{dname}: {rec.name}"), "clouds.png",
               f"{rec.name} of {dname} as its mesh and as point clouds of 2,000 and 10,000 points, sampled as the "
               f"report samples them.")


def _timed(cfg, descs, ds):
    t0 = time.perf_counter()
    feats = compute(cfg, descs, dataset=ds)
    return feats, (time.perf_counter() - t0) / max(len(ds), 1)


def run(cfg: DictConfig, outdir: Path) -> dict:
    refuse_single_groups(cfg, "point-cloud report", "makes its own point clouds (task.n_points, task.method)")
    t0 = time.perf_counter()
    task = cfg.task
    names = list(task.descriptors)
    sizes = [int(n) for n in task.n_points]
    reps = {n: cloud_rep(task, n) for n in sizes}
    for rp in (MESH, *reps.values()):
        for n in names:
            d = descriptor_for(n, rp)
            d.request()  # bad parameters fail before any work
            check_distance(task.distance, eigenvalues=d.values_are_eigenvalues(), what=n)
    results: dict = {"task": "pointclouds", "method": task.method, "seed": int(task.seed), "datasets": {},
                     "knn_sweep": {}, "notes": []}
    datasets = report_datasets(cfg, results, "point-cloud report")
    rep = Report(outdir)
    rep.h("Point clouds as first-class shapes", 1)
    rep.p(f"`{task.command}`. Every shape is also sampled as a point cloud of "
          f"{', '.join(map(str, sizes))} points ({task.method} sampling, seed {task.seed}; "
          f"`specdesc.sample_points`). On point clouds LESI reads the kNN graph (`graph` operator, "
          f"{_graph_defaults()}) and the cotangent descriptors read `{task.surface_operator}`, robust-laplacian's "
          f"point-cloud Laplacian (Sharp and Crane 2020). Distances: {task.distance}.")
    if task.get("figures", True):
        _clouds_picture(task, datasets, rep)
    mesh_feats: dict = {}
    by_key = {"mesh": MESH, **{f"{n} points": rp for n, rp in reps.items()}}
    for dname, base in datasets.items():
        res = results["datasets"][dname] = {"retrieval": {}, "cross": {}, "seconds_per_shape": {}}
        feats = {}
        feats["mesh"], res["seconds_per_shape"]["mesh"] = _timed(cfg, {n: descriptor_for(n, MESH) for n in names},
                                                                 base)
        for n_pts, rp in reps.items():
            key = f"{n_pts} points"
            feats[key], res["seconds_per_shape"][key] = _timed(
                cfg, {n: descriptor_for(n, rp) for n in names}, represent(cfg, base, rp))
        mesh_feats[dname] = feats["mesh"]
        rows = []
        for n in names:
            for key, fsets in feats.items():
                fs = fsets[n]
                entry, _ = retrieve(fs, task.distance)
                res["retrieval"].setdefault(n, {})[key] = {**entry, "operator": descriptor_for(n, by_key[key]).operator}
                rows.append([DESCRIPTORS.label(n), key, res["retrieval"][n][key]["operator"],
                             *[fmt(entry.get(k)) for k in METRIC_NAMES], f"{fs.n_shapes} ({fs.n_failed} failed)"])
        rep.h(f"{dname}: retrieval on meshes and on point clouds")
        rep.p(f"{base.description or dname}. Seconds per shape (all "
              f"{len(names)} descriptors, 1 solve per operator, {cfg.compute.n_jobs} processes, cold or warm "
              f"cache as it was): " + ", ".join(f"{k} {v:.2f}" for k, v in res["seconds_per_shape"].items()) + ".")
        rep.table(["descriptor", "shapes as", "operator", *METRIC_NAMES, "shapes"], rows)
        if task.cross:
            crows = []
            for n in names:
                for n_pts in sizes:
                    key = f"{n_pts} points"
                    entry, _ = retrieve_across(feats[key][n], feats["mesh"][n], task.distance)
                    res["cross"].setdefault(n, {})[key] = entry
                    crows.append([DESCRIPTORS.label(n), key, *[fmt(entry[k]) for k in METRIC_NAMES],
                                  fmt(entry["self_match"]), f"{entry['n_queries']} / {entry['n_database']}"])
            labels = feats["mesh"][names[0]].labels
            chance = float(np.mean([np.mean(labels == c) for c in labels]))
            res["cross_chance_FT"] = chance
            rep.h(f"{dname}: point-cloud queries against the mesh database", 3)
            rep.p("Each point cloud is a query; the database is every mesh, its own among them (class-level "
                  "relevance, r = the class size). *Own first*: how often the nearest mesh is the one the cloud "
                  "was sampled from. A descriptor that means the same thing on both representations scores here "
                  f"as it does within one; a random ranking scores FT {chance:.3f} (and own first "
                  f"{1 / len(labels):.3f}): a descriptor near that does not compare across representations.")
            rep.table(["descriptor", "queries", *METRIC_NAMES, "own first", "queries / database"], crows)
        if task.figures:
            panels = {DESCRIPTORS.label(n): (sizes, [res["retrieval"][n][f"{s} points"].get("FT") for s in sizes])
                      for n in names}
            refs = {dname: {DESCRIPTORS.label(n): res["retrieval"][n]["mesh"].get("FT") for n in names}}
            rep.figure(plotting.curves({dname: panels}, xlabel="points per shape", ylabel="FT", logx=True,
                                       references=refs, title=f"First tier against the number of points: {dname}"),
                       f"ft_points_{dname}.png",
                       f"FT of each descriptor on {dname} point clouds against their size; dashed: the same "
                       f"descriptor on the meshes.")
            mid = f"{sizes[len(sizes) // 2]} points"
            grid = {DESCRIPTORS.label(n): (feats[mid][n].X, feats[mid][n].labels) for n in names
                    if feats[mid][n].n_shapes >= 2}
            rep.figure(plotting.pca_grid(grid, title=f"2-D PCA on {dname}, {mid}", classes=base.classes),
                       f"pca_{dname}_{mid.replace(' ', '_')}.png",
                       f"2-D PCA of each descriptor on {dname}'s point clouds of {mid} (colour: class).")
    _knn_sweep(cfg, task, datasets, mesh_feats, rep, results)
    _verdict(task, names, sizes, rep, results)
    return rep.finish(results, "point-cloud report", t0)


def _graph_defaults() -> str:
    from specdesc.operators import get_operator

    p = get_operator("graph").parameters("pointcloud")
    return f"n_neighbors={p['n_neighbors']}, t_rule={p['t_rule']}"


def _knn_sweep(cfg, task, datasets, mesh_feats, rep: Report, results) -> None:
    sw = task.get("knn_sweep")
    if not sw or sw.dataset not in datasets:
        if sw:
            results["notes"].append(f"kNN sweep skipped: dataset {sw.dataset} is not in the report")
        return
    base = datasets[sw.dataset]
    rp = cloud_rep(task, int(sw.n_points))
    who = sw.descriptor
    descs = {f"n_neighbors={k}, t_rule={r}": build_descriptor(who, operator_params={"n_neighbors": int(k),
                                                                                     "t_rule": r})
             for k in sw.n_neighbors for r in sw.t_rules}
    feats = compute(cfg, descs, dataset=represent(cfg, base, rp))
    ref = mesh_feats[sw.dataset].get(who)
    rows = []
    for label, fs in feats.items():
        entry, _ = retrieve(fs, task.distance)
        cross = retrieve_across(fs, ref, task.distance)[0] if ref is not None else {}
        results["knn_sweep"][label] = {**entry, "cross": cross}
        rows.append([label, *[fmt(entry.get(k)) for k in METRIC_NAMES], fmt(cross.get("FT")),
                     fmt(cross.get("self_match")), f"{fs.n_shapes} ({fs.n_failed} failed)"])
    label = DESCRIPTORS.label(who)
    rep.h(f"{label}'s kNN graph on {sw.dataset}: neighbours and the rule for t")
    rep.p(f"{label} on {sw.dataset}'s point clouds of {sw.n_points} points for each `n_neighbors` (k) and rule for "
          f"the heat-kernel width: `dmax` is the paper's t = 2 dmax^2 with dmax the longest kNN edge, `median` "
          f"takes t = 2 dmed^2 with the median kNN edge. *Cross FT* and *own first*: these clouds queried "
          f"against {label} on the meshes (1-ring graph, the paper's rule).")
    rep.table(["graph", *METRIC_NAMES, "cross FT", "own first", "shapes"], rows)
    best = max(results["knn_sweep"], key=lambda k: results["knn_sweep"][k].get("FT") or -1)
    results["knn_sweep_best"] = best
    rep.p(f"Highest FT: {best}.")


def _verdict(task, names, sizes, rep: Report, results) -> None:
    """The paper's claim (``task.claim.descriptor`` is not limited to meshes), dataset by dataset, in numbers."""
    who = task.claim.descriptor
    if who not in names:
        return
    label = DESCRIPTORS.label(who)
    rep.h(f"The paper's claim: {label} is not limited to meshes")
    lines = []
    verdict = {}
    for dname, res in results["datasets"].items():
        r = res["retrieval"]
        mesh_ft = r[who]["mesh"].get("FT")
        pc_ft = {s: r[who][f"{s} points"].get("FT") for s in sizes}
        claim = point_cloud_claim(mesh_ft, pc_ft, {n: {s: r[n][f"{s} points"].get("FT") for s in sizes}
                                                   for n in names if n != who})
        keeps, beats, best_other = claim["keeps"], claim["beats"], claim["best_other"]
        cross = res["cross"].get(who, {})
        verdict[dname] = {f"{who}_mesh_FT": mesh_ft, f"{who}_cloud_FT": pc_ft, "keeps_mesh_FT_within_0.05": keeps,
                          "best_other_cloud": {s: best_other[s] for s in sizes}, "beats_every_other_on_clouds": beats,
                          "cross_FT": {k: v.get("FT") for k, v in cross.items()},
                          "cross_own_first": {k: v.get("self_match") for k, v in cross.items()}}
        lines.append(
            f"- **{dname}**: {label}'s FT is {fmt(mesh_ft)} on the meshes and "
            + ", ".join(f"{fmt(pc_ft[s])} at {s} points" for s in sizes)
            + f": it {'keeps' if keeps else 'does not keep'} its mesh performance (FT at most 0.05 below the mesh's at every size). "
            + "The best other descriptor on the same clouds: "
            + ", ".join(f"{DESCRIPTORS.label(best_other[s][0])} {fmt(best_other[s][1])} at {s}"
                        for s in sizes)
            + f"; {label} {'is' if beats else 'is not'} the best on point clouds at every size."
            + (f" Point-cloud {label} queried against mesh {label}: FT "
               + ", ".join(f"{fmt(v.get('FT'))} at {k}" for k, v in cross.items())
               + ", its own mesh first in " + ", ".join(f"{fmt(v.get('self_match'), 2)} at {k}"
                                                        for k, v in cross.items()) + "." if cross else ""))
    results["claim"] = verdict
    rep.p("\n".join(lines))
    rep.p(f"{label} runs on point clouds with no mesh, as the paper says; but so do the Laplace-Beltrami "
          "descriptors once their operator is one made for point clouds, so the claim's advantage is read from the "
          "numbers above, not from whether the descriptor runs.")
