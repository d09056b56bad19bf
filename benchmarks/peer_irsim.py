"""Peer benchmark against IR-SIM: `python benchmarks/peer_irsim.py [--repeats 3]`.

Times, whole process (interpreter start, imports, setup, loop, outputs), alternating in one
session, median of ``--repeats``:

  * ours: ``bullet-search run --world world2 --strategy sos`` (the design card: PyBullet
    physics, 3 robots, tau = 1421 steps, 144-beam lidar, PNG plots written);
  * ours, grid backend: the same run with ``--backend grid --no-plots``;
  * the peer: IR-SIM (``pip install ir-sim==2.12.*`` into its own virtual environment,
    ``--venv``, default ``~/.cache/bullet-search/irsim-venv``) stepping a same-sized scene:
    3 diff-drive robots (circles, r = 0.2 m) with a 360-beam 1 m lidar each, the 24 x 30 m
    world2 with its 31 obstacles (25 boxes, 4 walls as thin rectangles, 2 cylinders) and the
    boundary, 1421 steps of 0.1 s, kinematic, robots dashing to far goals, no strategy,
    headless (no figure, no rendering);
  * optionally ``--baseline DIR``: our design-card run with ``PYTHONPATH=DIR`` (another
    checkout, e.g. the code before a change), so before/after/peer come from the same session.

Prints one JSON line per run and a summary table with the ratio ours / IR-SIM. Where IR-SIM
cannot be installed (no network, no wheel) the peer is skipped with a message and only our
runs are timed. Timings on a shared machine are noisy: the script reports the load average.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bytecode import ensure_bytecode  # benchmarks/ is on sys.path (a folder of scripts)

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
IRSIM_SPEC = "ir-sim==2.12.*"
STEPS = 1421

# The peer's child: writes nothing but a line with its own peak RSS. Runs in IR-SIM's venv.
PEER_CHILD = r"""
import resource, sys
import irsim
env = irsim.make(sys.argv[1], disable_all_plot=True, display=False)
for _ in range(int(sys.argv[2])):
    env.step()
env.end(0) if hasattr(env, "end") else None
print("maxrss_kb", resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr)
"""

OUR_CHILD = (
    "import resource, sys\n"
    "from bullet_search.cli.main import main\n"
    "code = main(sys.argv[1:])\n"
    "print('maxrss_kb', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr)\n"
    "sys.exit(code)\n"
)


def peer_world_yaml(steps_s: float = 0.1) -> str:
    """IR-SIM world file with world2's obstacles, 3 diff-drive robots, 360-beam 1 m lidars."""
    import math

    sys.path.insert(0, str(REPO))
    from bullet_search.world import load_world

    world = load_world("world2")
    w, h = world.width_m, world.height_m
    lines = [
        "world:",
        f"  height: {h}",
        f"  width: {w}",
        f"  step_time: {steps_s}",
        f"  sample_time: {steps_s}",
        "  offset: [0, 0]",
        "  collision_mode: 'stop'",
        "  control_mode: 'auto'",
        "robot:",
    ]
    sx, sy = world.start_area.center_m
    goals = [(1.5, h - 1.5), (w / 2, h - 1.5), (w - 1.5, h - 1.5)]
    for k, (gx, gy) in enumerate(goals):
        lines += [
            "  - kinematics: {name: 'diff'}",
            "    shape: {name: 'circle', radius: 0.2}",
            f"    state: [{sx - 0.6 + 0.6 * k}, {sy}, 1.57]",
            f"    goal: [{gx}, {gy}, 0]",
            "    vel_max: [0.5, 1.0]",
            "    behavior: {name: 'dash'}",
            "    sensors:",
            "      - name: 'lidar2d'",
            "        range_min: 0",
            "        range_max: 1.0",
            "        angle_range: 6.283185307179586",
            "        number: 360",
            "        noise: False",
        ]
    lines.append("obstacle:")
    for b in world.boxes:
        lines += [
            f"  - shape: {{name: 'rectangle', length: {b.size_m[0]}, width: {b.size_m[1]}}}",
            f"    state: [{b.center_m[0]}, {b.center_m[1]}, {b.yaw_rad}]",
        ]
    for c in world.cylinders:
        lines += [
            f"  - shape: {{name: 'circle', radius: {c.radius_m}}}",
            f"    state: [{c.center_m[0]}, {c.center_m[1]}, 0]",
        ]
    for wall in world.walls:
        (x0, y0), (x1, y1) = wall.start_m, wall.end_m
        length = math.hypot(x1 - x0, y1 - y0)
        yaw = math.atan2(y1 - y0, x1 - x0)
        lines += [
            f"  - shape: {{name: 'rectangle', length: {length}, width: {wall.thickness_m}}}",
            f"    state: [{(x0 + x1) / 2}, {(y0 + y1) / 2}, {yaw}]",
        ]
    border = [[0, 0], [w, 0], [w, h], [0, h], [0, 0]]
    lines += [f"  - shape: {{name: 'linestring', vertices: {border}}}", "    state: [0, 0, 0]"]
    return "\n".join(lines) + "\n"


def ensure_irsim(venv: Path) -> Path | None:
    """The venv's python with IR-SIM importable (installing it once), or None (with a message)."""
    py = venv / "bin" / "python"
    ok = (
        py.exists()
        and subprocess.run([py, "-c", "import irsim"], capture_output=True).returncode == 0
    )
    if ok:
        return py
    print(f"installing {IRSIM_SPEC} into {venv} (once) ...", file=sys.stderr)
    try:
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, capture_output=True)
        pip = subprocess.run(
            [py, "-m", "pip", "install", "-q", IRSIM_SPEC], capture_output=True, text=True
        )
        if pip.returncode != 0:
            pip = subprocess.run(
                [py, "-m", "pip", "install", "-q", "ir-sim"], capture_output=True, text=True
            )
        if pip.returncode != 0:
            print(f"SKIP peer: pip could not install IR-SIM: {pip.stderr.strip()[-300:]}")
            return None
    except (OSError, subprocess.CalledProcessError) as exc:
        print(f"SKIP peer: cannot make a virtual environment at {venv}: {exc}")
        return None
    if subprocess.run([py, "-c", "import irsim"], capture_output=True).returncode != 0:
        print("SKIP peer: IR-SIM installed but does not import")
        return None
    return py


def _children_cpu_s() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _timed(cmd: list[str], env: dict | None = None) -> dict:
    """Wall and CPU seconds (user + system: less sensitive to a loaded machine) and peak RSS."""
    c0, t0 = _children_cpu_s(), time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall, cpu = time.perf_counter() - t0, _children_cpu_s() - c0
    if proc.returncode != 0:
        return {"error": proc.stderr.strip()[-400:]}
    rss = [ln for ln in proc.stderr.splitlines() if ln.startswith("maxrss_kb")]
    peak_mb = round(int(rss[-1].split()[1]) / 1024, 1)
    return {"wall_s": round(wall, 3), "cpu_s": round(cpu, 3), "peak_mb": peak_mb}


def run_ours(pythonpath: Path, extra: list[str]) -> dict:
    env = dict(os.environ, PYTHONPATH=str(pythonpath))
    with tempfile.TemporaryDirectory() as tmp:
        args = ["run", "--world", "world2", "--strategy", "sos", "--quiet", "--out", tmp]
        return _timed([sys.executable, "-c", OUR_CHILD, *args, *extra], env)


def run_peer(py: Path, world_file: Path) -> dict:
    return _timed([str(py), "-c", PEER_CHILD, str(world_file), str(STEPS)])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--venv", type=Path, default=Path.home() / ".cache/bullet-search/irsim-venv")
    ap.add_argument("--baseline", type=Path, default=None, help="another checkout to time too")
    ap.add_argument("--json", type=Path, default=None, help="also write the results here")
    args = ap.parse_args()
    py = ensure_irsim(args.venv)
    ensure_bytecode(REPO)
    if args.baseline is not None:
        ensure_bytecode(args.baseline.resolve())
    configs: list[tuple[str, object]] = [
        ("ours sos bullet", lambda: run_ours(REPO, [])),
        ("ours sos grid --no-plots", lambda: run_ours(REPO, ["--backend", "grid", "--no-plots"])),
    ]
    if args.baseline is not None:
        base = args.baseline.resolve()
        configs.insert(0, ("baseline sos bullet", lambda: run_ours(base, [])))
    with tempfile.TemporaryDirectory() as tmp:
        world_file = Path(tmp) / "peer_world2.yaml"
        world_file.write_text(peer_world_yaml())
        if py is not None:
            configs.append(("IR-SIM 3 robots 360-beam lidar", lambda: run_peer(py, world_file)))
        results: dict[str, list[dict]] = {name: [] for name, _ in configs}
        load = [os.getloadavg()[0]]
        for rep in range(args.repeats):
            for name, fn in configs:  # alternating: one of each per round
                r = fn()
                results[name].append(r)
                print(json.dumps({"round": rep, "run": name, **r}), flush=True)
            load.append(os.getloadavg()[0])
    summary = {}
    for name, rs in results.items():
        ok = [r for r in rs if "wall_s" in r]
        if not ok:
            summary[name] = {"error": rs[0].get("error", "?")[:200]}
            continue
        summary[name] = {
            "wall_s_median": statistics.median(r["wall_s"] for r in ok),
            "cpu_s_median": statistics.median(r["cpu_s"] for r in ok),
            "peak_mb_median": statistics.median(r["peak_mb"] for r in ok),
            "runs": [r["wall_s"] for r in ok],
        }
    peer_s = summary.get("IR-SIM 3 robots 360-beam lidar", {})
    peer, peer_cpu = peer_s.get("wall_s_median"), peer_s.get("cpu_s_median")
    print(f"\nload average (1 min) during the session: {min(load):.2f}-{max(load):.2f}")
    print("| run | wall s (median) | runs | / IR-SIM | CPU s (median) | / IR-SIM | peak MiB |")
    print("|---|---|---|---|---|---|---|")
    for name, s in summary.items():
        if "error" in s:
            print(f"| {name} | error: {s['error']} | | | | | |")
            continue
        ratio = f"{s['wall_s_median'] / peer:.2f}x" if peer else "-"
        cpu_ratio = f"{s['cpu_s_median'] / peer_cpu:.2f}x" if peer_cpu else "-"
        runs = " ".join(f"{w:.2f}" for w in s["runs"])
        print(
            f"| {name} | {s['wall_s_median']:.2f} | {runs} | {ratio} | {s['cpu_s_median']:.2f} "
            f"| {cpu_ratio} | {s['peak_mb_median']} |"
        )
    if py is None:
        print("(IR-SIM skipped: see the message above)")
    if args.json:
        args.json.write_text(json.dumps({"load": load, "summary": summary}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
