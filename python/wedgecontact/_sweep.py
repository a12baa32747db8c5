"""Many scenes at once, on any ``concurrent.futures.Executor`` (threads,
processes, or a Dask cluster via ``dask.distributed.Client(...).get_executor()``)."""

from __future__ import annotations

import csv
import json
import time
from concurrent.futures import Executor, as_completed
from typing import Any, Dict, Iterable, List, Optional, Union

from ._io import clean
from ._scene import SceneLike

__all__ = ["sweep", "SweepResults"]

_RESULT_KEYS = (
    "index",
    "kind",
    "scene",
    "force",
    "center",
    "delta",
    "gamma",
    "contact_size",
    "h",
    "rectangle",
    "method",
    "iterations",
    "error_estimate",
    "no_contact",
    "seconds",
    "si",
    "error",
)


class SweepResults(list):
    """A list of plain dicts (one per scene, in input order) with writers.

    Keys: ``index, kind ("dimensionless" or "physical"), scene`` (the scene's
    fields), ``force, center, delta, gamma, contact_size`` ([along x, along y]),
    ``h, rectangle`` ([x_lo, x_hi, y_lo, y_hi]), ``method, iterations, error_estimate,
    no_contact, seconds``, ``si``
    (physical scenes: force N, center m, delta m, contact_size m; else None) and
    ``error`` (None, or the message of a failed solve, whose results are None).
    """

    def to_json(self, path: Optional[str] = None) -> str:
        """Strict JSON (NaN as null); written to ``path`` if given."""
        text = json.dumps(clean(list(self)), indent=1, allow_nan=False)
        if path is not None:
            with open(path, "w", encoding="utf-8") as f:
                f.write(text + "\n")
        return text

    def flat(self) -> List[Dict[str, Any]]:
        """One flat dict per row: ``scene.<key>``, ``si.<key>``, ``contact_x``, ``contact_y``,
        ``rect_x_lo, rect_x_hi, rect_y_lo, rect_y_hi``."""
        out = []
        for row in self:
            d: Dict[str, Any] = {}
            for k, v in row.items():
                if k in ("scene", "si"):
                    for kk, vv in (v or {}).items():
                        if kk == "contact_size":
                            d[f"{k}.contact_x"], d[f"{k}.contact_y"] = vv if vv else (None, None)
                        else:
                            d[f"{k}.{kk}"] = vv
                elif k == "contact_size":
                    d["contact_x"], d["contact_y"] = v if v else (None, None)
                elif k == "rectangle":
                    names = ("rect_x_lo", "rect_x_hi", "rect_y_lo", "rect_y_hi")
                    d.update(zip(names, v if v else (None,) * 4))
                else:
                    d[k] = v
            out.append(clean(d))
        return out

    def to_csv(self, path: str) -> None:
        """Write :meth:`flat` rows as CSV (empty cells for None)."""
        rows = self.flat()
        keys: List[str] = []
        for r in rows:
            keys += [k for k in r if k not in keys]
        with open(path, "w", newline="", encoding="utf-8") as f:
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            w.writerows(rows)


def _scene_payload(scene: Any) -> tuple:
    if not isinstance(scene, SceneLike):
        raise TypeError(
            f"scenes must hold Scene or PhysicalScene objects, got {type(scene).__name__}"
        )
    return (scene.kind, scene.to_json())


def _run(index: int, kind: str, scene_json: str, solve_kwargs: Dict[str, Any]) -> Dict[str, Any]:
    """Solve one scene (in a worker: only plain data goes in and out)."""
    from ._physical import PhysicalScene
    from ._solver import Scene

    kinds: Dict[str, Any] = {Scene.kind: Scene, PhysicalScene.kind: PhysicalScene}
    scene: Any = kinds[kind].from_json(scene_json)
    row: Dict[str, Any] = dict.fromkeys(_RESULT_KEYS)
    row.update(index=index, kind=kind, scene=scene.to_dict())
    t0 = time.perf_counter()
    try:
        sol = scene.solve(**solve_kwargs)
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # a failed scene is a row, not a failed sweep
        row.update(error=f"{type(exc).__name__}: {exc}", seconds=time.perf_counter() - t0)
        return clean(row)
    d = sol.to_dict(arrays=False)
    row.update((k, d[k]) for k in _RESULT_KEYS if k in d and k not in ("scene", "si"))
    row.update(seconds=time.perf_counter() - t0, si=d.get("si"))
    return clean(row)


def sweep(
    scenes: Iterable[Any],
    executor: Optional[Executor] = None,
    progress: bool = True,
    **solve_kwargs: Any,
) -> SweepResults:
    """Solve every scene (:class:`Scene` or :class:`PhysicalScene`) and return
    a :class:`SweepResults` (list of plain dicts, input order).

    ``executor``: None (here, one after the other; each solve is already
    multi-threaded) or any ``concurrent.futures.Executor``, e.g.
    ``ProcessPoolExecutor()`` or ``dask.distributed.Client(...).get_executor()``.
    Only JSON strings and dicts cross to the workers, which need wedgecontact
    installed. ``progress``: a tqdm bar on stderr when tqdm is installed.
    ``solve_kwargs`` go to :func:`wedgecontact.solve` (the fields of :class:`SolveOptions`);
    a scene whose contact reaches the "fixed" rectangle is a row with ``error`` set (DomainError).
    A failing scene gives a row with ``error`` set; the sweep goes on.
    """
    payloads = [_scene_payload(s) for s in scenes]
    bar: Any = None
    if progress:
        try:
            from tqdm import tqdm
        except ImportError:
            tqdm = None
        if tqdm is not None:
            bar = tqdm(total=len(payloads), desc="wedgecontact sweep", unit="scene")
    rows: List[Union[Dict[str, Any], None]] = [None] * len(payloads)
    try:
        if executor is None:
            for i, (kind, js) in enumerate(payloads):
                rows[i] = _run(i, kind, js, solve_kwargs)
                if bar is not None:
                    bar.update(1)
        else:
            futures = {
                executor.submit(_run, i, kind, js, solve_kwargs): i
                for i, (kind, js) in enumerate(payloads)
            }
            try:
                for fut in as_completed(futures):
                    rows[futures[fut]] = fut.result()
                    if bar is not None:
                        bar.update(1)
            except BaseException:
                for fut in futures:
                    fut.cancel()
                raise
    finally:
        if bar is not None:
            bar.close()
    return SweepResults(rows)
