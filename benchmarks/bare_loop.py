"""Bare loop of the bullet backend: `python benchmarks/bare_loop.py`.

Times what a bullet run costs before any strategy runs: the world's scene with N robots, each
control step = ``physics_substeps`` physics steps + one batched ray call for all robots +
footprint rasterisation. Commands are random-ish (v, ω) from a seeded generator, drawn afresh
every 20 steps. Returns seconds per part; the CLI prints a table for N = 2, 4, 8, 16 with τ
control steps each (the paper's formula, k = 0.6).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from bullet_search.backends.base import BackendParams
from bullet_search.backends.bullet import BulletBackend
from bullet_search.backends.bullet.scan_footprint import scan_footprints
from bullet_search.metrics.budget import search_time_steps
from bullet_search.world import load_world, rasterize_obstacles, start_poses

COMMAND_PERIOD_STEPS = 20


def bare_loop(
    world_name: str,
    n_robots: int,
    steps: int,
    *,
    seed: int = 0,
    physics_substeps: int = 6,
    lidar_beams: int = 144,
) -> dict:
    """Seconds spent on physics, rays and rasterisation over ``steps`` control steps."""
    world = load_world(world_name)
    truth = rasterize_obstacles(world)
    params = BackendParams(
        dt_s=0.1,
        max_speed_mps=0.5,
        max_turn_rps=2.0,
        sensing_range_m=1.0,
        robot_radius_m=0.15,
        physics_substeps=physics_substeps,
        lidar_beams=lidar_beams,
    )
    rng = np.random.default_rng(seed)
    backend = BulletBackend()
    t0 = time.perf_counter()
    backend.reset(world, truth, start_poses(world, n_robots), params)
    setup_s = time.perf_counter() - t0
    physics_s = rays_s = raster_s = 0.0
    commands = np.zeros((n_robots, 2))
    try:
        for step in range(steps):
            if step % COMMAND_PERIOD_STEPS == 0:
                commands = np.column_stack(
                    [rng.uniform(0.1, 0.5, n_robots), rng.uniform(-1.0, 1.0, n_robots)]
                )
            t0 = time.perf_counter()
            backend.command_velocities(commands)
            poses = backend.poses()
            t1 = time.perf_counter()
            scan = backend.lidar.scan(poses)
            t2 = time.perf_counter()
            scan_footprints(
                scan.centers_xy_m,
                scan.directions,
                scan.reach_m,
                scan.hits,
                params.sensing_range_m,
                world.cell_m,
                world.shape,
            )
            t3 = time.perf_counter()
            physics_s += t1 - t0
            rays_s += t2 - t1
            raster_s += t3 - t2
        tilt_deg = float(np.degrees(backend.robot_tilt_rad()))
    finally:
        backend.close()
    total_s = physics_s + rays_s + raster_s
    per_step = 1e6 / max(steps, 1)
    return {
        "world": world_name,
        "physics_hz": round(physics_substeps / params.dt_s),
        "lidar_beams": lidar_beams,
        "setup_s": setup_s,
        "physics_s": physics_s,
        "rays_s": rays_s,
        "raster_s": raster_s,
        "total_s": total_s,
        "physics_us_per_step": physics_s * per_step,
        "rays_us_per_step": rays_s * per_step,
        "raster_us_per_step": raster_s * per_step,
        "final_tilt_deg": tilt_deg,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--world", default="world2")
    ap.add_argument("--robots", type=int, nargs="+", default=[2, 4, 8, 16])
    ap.add_argument("--steps", type=int, default=None, help="control steps (default: τ for N)")
    ap.add_argument("--substeps", type=int, default=6, help="physics steps per 0.1 s step")
    ap.add_argument("--beams", type=int, default=144, help="lidar beams per robot")
    args = ap.parse_args()
    print(f"world {args.world}, {10 * args.substeps} Hz physics, {args.beams} beams per robot")
    print("| N | steps | physics s | rays s | raster s | total s | µs/step phys / rays / raster |")
    print("|---|---|---|---|---|---|---|")
    for n in args.robots:
        steps = args.steps or search_time_steps(480, 600, 20, 1, n, 0.6)
        r = bare_loop(args.world, n, steps, physics_substeps=args.substeps, lidar_beams=args.beams)
        print(
            f"| {n} | {steps} | {r['physics_s']:.3f} | {r['rays_s']:.3f} | {r['raster_s']:.3f} | "
            f"{r['total_s']:.3f} | {r['physics_us_per_step']:.0f} / {r['rays_us_per_step']:.0f}"
            f" / {r['raster_us_per_step']:.0f} |",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
