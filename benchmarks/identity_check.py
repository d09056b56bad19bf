"""Behaviour identity of two checkouts: the same runs must give the same results, bit for bit.

    python benchmarks/identity_check.py --baseline DIR [--steps 300] [--quick]
    python benchmarks/identity_check.py --kernels [--steps 300] [--quick]

Speed work must not change what a run does. This script runs a fixed set of runs with
``PYTHONPATH=DIR`` (the baseline, e.g. a copy of main) and with this checkout, each checkout in
one worker process (``--worker``: every run in turn, in-process, so imports are paid once),
and compares per run ``Result.to_dict()`` without ``timing`` and ``provenance`` plus a
sha256 of the per-step series (poses, coverage, sensed cells, interrupted flags, union) and
of the coverage-owner grid -- so a single robot step that differs anywhere shows.

The set: grid backend, strategies sos, ars, prs, frontier x worlds world1-3 and open x N = 2, 8
x seeds 0, 1, each for ``--steps`` steps (default 300); the design card on the grid backend
(``--world world2 --strategy sos``, 3 robots, full tau); and the full default bullet runs of
sos and ars on world2 (``--quick`` leaves out the bullet runs). Exit status 1 on any
difference (the differing keys are printed).

``--kernels`` compares this checkout with itself: the pure-Python reference
(``BULLET_SEARCH_KERNELS=0``, "before") against the compiled kernels ("after"); exit status 1
also when the kernels are not built (the comparison would be Python against Python).

A changed default kept as a named variant is checked with ``--after-params
STRATEGY=JSON`` (repeatable): this checkout's runs of that strategy get those parameters (the
old defaults, e.g. ``ars='{"selection": "gain", "replan": "periodic", "replan_steps": 4}'``),
``config.strategy_params`` is left out of the comparison, and ``--new-keys-ok`` does not count
keys only this checkout writes (new counters) as differences.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parents[1]
STRATEGIES = ("sos", "ars", "prs", "frontier")
WORLDS = ("world1", "world2", "world3", "open")


def run_set(steps: int, quick: bool) -> list[dict[str, Any]]:
    """The runs to compare, as RunConfig keyword arguments."""
    runs: list[dict[str, Any]] = []
    for strategy in STRATEGIES:
        for world in WORLDS:
            for robots in (2, 8):
                for seed in (0, 1):
                    runs.append(
                        dict(
                            world=world,
                            strategy=strategy,
                            robots=robots,
                            seed=seed,
                            backend="grid",
                            steps=steps,
                        )
                    )
    runs.append(dict(world="world2", strategy="sos", backend="grid"))
    if not quick:
        runs.append(dict(world="world2", strategy="sos", backend="bullet"))
        runs.append(dict(world="world2", strategy="ars", backend="bullet"))
    return runs


def digest(*arrays: Any) -> str:
    """sha256 over the arrays' dtypes, shapes and bytes (None counts as a marker)."""
    import numpy as np

    h = hashlib.sha256()
    for a in arrays:
        if a is None:
            h.update(b"none")
            continue
        a = np.ascontiguousarray(a)
        h.update(str(a.dtype).encode() + str(a.shape).encode())
        h.update(a.tobytes())
    return h.hexdigest()


def comparable(result: Any) -> dict[str, Any]:
    """A run's result without timing and provenance, plus digests of its per-step series and
    coverage-owner grid: what two checkouts must agree on bit for bit."""
    d: dict[str, Any] = result.to_dict()
    d.pop("timing", None)
    d.pop("provenance", None)
    s = result.series
    d["series_sha256"] = digest(
        s.coverage_cells, s.sensed_cells, s.poses, s.interrupted, s.union_cells
    )
    d["owner_sha256"] = digest(result.coverage_owner)
    return d


def worker(out: Path, steps: int, quick: bool, params: dict[str, Any] | None = None) -> None:
    """Run the set in this process (whatever ``bullet_search`` PYTHONPATH imports)."""
    import bullet_search
    from bullet_search.config import RunConfig
    from bullet_search.simulation.run import run

    if (Path(bullet_search.__file__).parent / "kernels.py").is_file():
        from bullet_search.kernels import describe

        path = describe()
    else:  # a checkout from before the kernels
        path = "pure Python: no kernels in this checkout"
    records: list[dict[str, Any]] = [{"kernels": path}]
    for kwargs in run_set(steps, quick):
        extra = (params or {}).get(str(kwargs["strategy"]))
        config = RunConfig(**kwargs)
        if extra:
            config = config.replace(strategy_params=extra)
        result = run(config)
        d = comparable(result)
        records.append({"run": kwargs, "result": d, "phases_s": result.timing.get("phases_s")})
        print(json.dumps(kwargs), flush=True)
    out.write_text(json.dumps(records, sort_keys=True, default=str))


def diff_records(a: Any, b: Any, path: str = "", new_ok: bool = False) -> list[str]:
    """The paths where two JSON-like records differ, with both values (empty: identical).
    ``new_ok``: keys only in ``b`` (after) are not differences."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            if k not in a and new_ok:
                continue
            if k not in a or k not in b:
                out.append(f"{path}/{k}: only in {'after' if k not in a else 'before'}")
            else:
                out.extend(diff_records(a[k], b[k], f"{path}/{k}", new_ok))
        return out
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [
            d
            for i, (x, y) in enumerate(zip(a, b, strict=True))
            for d in diff_records(x, y, f"{path}[{i}]", new_ok)
        ]
    return [] if a == b else [f"{path}: {a!r} != {b!r}"[:300]]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path, help="checkout to compare against (PYTHONPATH)")
    ap.add_argument("--steps", type=int, default=300, help="steps of the matrix runs")
    ap.add_argument("--quick", action="store_true", help="leave out the bullet runs")
    ap.add_argument(
        "--kernels",
        action="store_true",
        help="this checkout in pure Python (before) against its compiled kernels (after)",
    )
    ap.add_argument("--worker", type=Path, help=argparse.SUPPRESS)
    ap.add_argument(
        "--after-params",
        action="append",
        default=[],
        metavar="STRATEGY=JSON",
        help="this checkout's runs of STRATEGY get these parameters (a default kept as a variant)",
    )
    ap.add_argument("--new-keys-ok", action="store_true", help="keys only after are no difference")
    ap.add_argument("--params-json", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker is not None:
        worker(args.worker, args.steps, args.quick, json.loads(args.params_json or "{}"))
        return 0
    after_params: dict[str, Any] = {}
    for item in args.after_params:
        name, sep, text = item.partition("=")
        if not sep:
            ap.error(f"--after-params {item!r}: expected STRATEGY=JSON")
        after_params[name] = json.loads(text)
    if args.kernels == (args.baseline is not None):
        ap.error("give either --baseline DIR or --kernels")
    sides = (
        [("before", HERE, "0"), ("after", HERE, "1")]
        if args.kernels
        else [("before", args.baseline.resolve(), None), ("after", HERE, None)]
    )
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, code, switch in sides:
            out = Path(tmp) / f"{name}.json"
            cmd = [sys.executable, str(Path(__file__).resolve()), "--worker", str(out)]
            cmd += ["--steps", str(args.steps)] + (["--quick"] if args.quick else [])
            if name == "after" and after_params:
                cmd += ["--params-json", json.dumps(after_params)]
            env = {**os.environ, "PYTHONPATH": str(code)}
            if switch is not None:
                env["BULLET_SEARCH_KERNELS"] = switch
            subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL, cwd=tmp)
            records = json.loads(out.read_text())
            path = records.pop(0)["kernels"]
            print(f"{name}: PYTHONPATH={code} ({path})", flush=True)
            results[name] = records
            if args.kernels and switch == "1" and not path.startswith("compiled"):
                print(f"the compiled kernels are not in use ({path}): nothing to compare")
                return 1
    before, after = results["before"], results["after"]
    bad = 0
    decide = {"before": 0.0, "after": 0.0}
    for b, a in zip(before, after, strict=True):
        if after_params:
            for rec in (a, b):
                rec["result"].get("config", {}).pop("strategy_params", None)
        diffs = diff_records(b["result"], a["result"], new_ok=args.new_keys_ok)
        label = " ".join(f"{k}={v}" for k, v in b["run"].items())
        for name, rec in (("before", b), ("after", a)):
            decide[name] += float((rec["phases_s"] or {}).get("decide", 0.0))
        if diffs:
            bad += 1
            print(f"DIFFERENT {label}")
            for d in diffs[:10]:
                print(f"    {d}")
    print(
        f"{len(before) - bad} of {len(before)} runs identical; decide phase summed over the "
        f"set: before {decide['before']:.2f} s, after {decide['after']:.2f} s"
    )
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
