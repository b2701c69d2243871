#!/usr/bin/env python3
"""helicam against OpenCAMLib on the same machine and the same work, in one run (bench/README.md).

For each mesh size (about 20k, 200k and 2M triangles of one wave of the D2 cam face):
  1. helicam_cl_grid meshes the wave, writes it as binary STL, times helicam's 3-axis ball CL (exact surface,
     early-exit gouge check against that mesh) on its grid at 1 and 2 threads, and writes the reference CL
     heights of the peer's grid (the exact answer, bench/cl_reference.hpp);
  2. a worker process of this script reads the STL into OpenCAMLib and times BatchDropCutter (ball of the same
     radius, setBucketSize(64), setThreads(1) and (2)) on the peer's grid, and compares its CL heights with the
     reference;
then prints one side-by-side table. Peak memory is each process's own (os.wait4). OpenCAMLib gets a smaller grid
on the larger meshes (it is far slower there); points/s are rates, so they compare across grid sizes.

Run with the venv bench/setup_venv.sh makes:  bench/.venv/bin/python bench/compare_opencamlib.py [--build DIR]
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

# (target triangles, peer grid rows, peer grid columns): the peer's grid shrinks with the mesh so that its run
# takes seconds; helicam's grid is the same for all sizes.
SIZES = [(20_000, 20, 200), (200_000, 10, 80), (2_000_000, 5, 24)]
HELICAM_GRID = (200, 4000)  # rows (radii) x columns (angles), 800 000 points
RADIUS_MM = 3.0             # ball of diameter 6, the D2 cam finishing tool
GOUGE_TOLERANCE_MM = 1e-3   # above every mesh's faceting error (checked by helicam_cl_grid)
BUCKET_SIZE = 64


def run_measured(cmd):
    """Runs cmd, returns (stdout, peak RSS of that process in MB)."""
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE)
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        sys.exit(f"{cmd[0]} failed with exit status {proc.returncode}")
    return out.decode(), usage.ru_maxrss / 1024.0


def peer_worker(args):
    """OpenCAMLib's side, in its own process: prints one JSON object."""
    import opencamlib as ocl

    t = time.perf_counter()
    surf = ocl.STLSurf()
    ocl.STLReader(args.stl, surf)
    load_s = time.perf_counter() - t
    points = []
    with open(args.grid) as f:
        next(f)
        for line in f:
            x, y, z = (float(v) for v in line.split(","))
            points.append((x, y, z))
    cutter = ocl.BallCutter(2.0 * args.radius, 20.0)
    runs = []
    errors = []
    for threads in (1, 2):
        bdc = ocl.BatchDropCutter()
        bdc.setBucketSize(BUCKET_SIZE)  # before setSTL, which builds the kd-tree with it
        t = time.perf_counter()
        bdc.setSTL(surf)
        index_s = time.perf_counter() - t
        bdc.setCutter(cutter)
        bdc.setThreads(threads)
        for x, y, _ in points:
            bdc.appendPoint(ocl.CLPoint(x, y, -50.0))
        t = time.perf_counter()
        bdc.run()
        seconds = time.perf_counter() - t
        cl = bdc.getCLPoints()
        # OpenCAMLib's CL point is the cutter's tip; the ball centre is R above it.
        errors = [abs(p.z + args.radius - ref[2]) for p, ref in zip(cl, points)]
        runs.append({"threads": threads, "index_build_s": index_s, "seconds": seconds,
                     "points_per_s": len(points) / seconds})
    print(json.dumps({
        "version": ocl.version(), "triangles": surf.size(), "stl_load_s": load_s, "points": len(points),
        "runs": runs, "cl_error_max_mm": max(errors),
        "cl_error_rms_mm": math.sqrt(sum(e * e for e in errors) / len(errors)),
    }))


def compare(args):
    helicam = os.path.join(args.build, "bench", "helicam_cl_grid")
    if not os.access(helicam, os.X_OK):
        sys.exit(f"{helicam} not found: cmake --build {args.build} --target helicam_cl_grid")
    rows = []
    with tempfile.TemporaryDirectory(prefix="helicam-ocl-") as work:
        for triangles, peer_rows, peer_columns in SIZES:
            if args.max_triangles and triangles > args.max_triangles:
                continue
            stl = os.path.join(work, f"cam_wave_{triangles}.stl")
            grid = os.path.join(work, f"peer_grid_{triangles}.csv")
            out, h_rss = run_measured([
                helicam, "--triangles", str(triangles), "--rows", str(HELICAM_GRID[0]),
                "--columns", str(HELICAM_GRID[1]), "--peer-rows", str(peer_rows),
                "--peer-columns", str(peer_columns), "--threads", "1,2", "--radius", str(RADIUS_MM),
                "--gouge-tolerance", str(GOUGE_TOLERANCE_MM), "--stl", stl, "--peer-grid", grid])
            h = json.loads(out)
            h["peak_rss_mb"] = h_rss
            out, p_rss = run_measured([sys.executable, __file__, "--peer-worker", "--stl", stl, "--grid", grid,
                                       "--radius", str(RADIUS_MM)])
            p = json.loads(out)
            p["peak_rss_mb"] = p_rss
            os.remove(stl)
            rows.append({"helicam": h, "opencamlib": p})
            print(f"done: {h['triangles']} triangles", file=sys.stderr)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)
    print_table(rows)


def rate(side, threads):
    return next(r["points_per_s"] for r in side["runs"] if r["threads"] == threads)


def print_table(rows):
    p0 = rows[0]["opencamlib"]
    print(f"OpenCAMLib {p0['version']} (BatchDropCutter, bucket size {BUCKET_SIZE}) against helicam; ball R "
          f"{RADIUS_MM} mm, one wave of the D2 cam; helicam: exact CL + early-exit gouge check at "
          f"{GOUGE_TOLERANCE_MM * 1e3:g} um against the same mesh\n")
    head = ["triangles", "mesh dev", "helicam pts/s 1T", "2T", "OCL pts/s 1T", "2T", "ratio 1T", "ratio 2T",
            "index build h / OCL", "peak MB h / OCL", "CL err helicam max / rms", "CL err OCL max / rms",
            "points h / OCL", "gouges, deep caught"]
    lines = []
    for row in rows:
        h, p = row["helicam"], row["opencamlib"]
        ocl_index = next(r["index_build_s"] for r in p["runs"] if r["threads"] == 2)
        lines.append([
            f"{h['triangles']:,}", f"{h['mesh_deviation_mm']:.1e}",
            f"{rate(h, 1):,.0f}", f"{rate(h, 2):,.0f}", f"{rate(p, 1):,.1f}", f"{rate(p, 2):,.1f}",
            f"{rate(h, 1) / rate(p, 1):,.0f}x", f"{rate(h, 2) / rate(p, 2):,.0f}x",
            f"{h['index_build_s']:.3f} / {ocl_index:.3f} s", f"{h['peak_rss_mb']:.0f} / {p['peak_rss_mb']:.0f}",
            f"{h['peer_cl_error_max_mm']:.1e} / {h['peer_cl_error_rms_mm']:.1e}",
            f"{p['cl_error_max_mm']:.1e} / {p['cl_error_rms_mm']:.1e}",
            f"{h['points']:,} / {p['points']:,}", f"{h['gouges']}, {h['deep_poses_caught']:,}"])
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for line in lines:
        print("| " + " | ".join(line) + " |")
    first, last = rows[0]["helicam"], rows[-1]["helicam"]
    if len(rows) > 1:
        print(f"\nhelicam throughput from {first['triangles']:,} to {last['triangles']:,} triangles (2 threads): "
              f"falls {rate(first, 2) / rate(last, 2):.2f}x; OpenCAMLib: "
              f"{rate(rows[0]['opencamlib'], 2) / rate(rows[-1]['opencamlib'], 2):.0f}x")
    print("helicam CL error on its own grid (max / rms): " + ", ".join(
        f"{r['helicam']['cl_error_max_mm']:.1e} / {r['helicam']['cl_error_rms_mm']:.1e} mm" for r in rows))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build", help="CMake build folder holding bench/helicam_cl_grid")
    ap.add_argument("--json", help="also write every figure to this JSON file")
    ap.add_argument("--max-triangles", type=int, default=0, help="skip the meshes larger than this (0: none)")
    ap.add_argument("--peer-worker", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--stl", help=argparse.SUPPRESS)
    ap.add_argument("--grid", help=argparse.SUPPRESS)
    ap.add_argument("--radius", type=float, default=RADIUS_MM, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.peer_worker:
        peer_worker(args)
    else:
        compare(args)


if __name__ == "__main__":
    main()
