#!/usr/bin/env python3
"""scripts/lib/fleet-summary.py OUT_DIR MISSION_YAML START_REALTIME_S NAME...: the fleet SIL's summary.

Reads each vehicle's OUT_DIR/<name>/{sim_trajectory.csv, sim_summary.json, lfcd_stats.json}
(the simulator's truth and the daemon's statistics; every process ran on this one machine, so
the simulators' CLOCK_MONOTONIC starts, t0_mono_ns, put the tracks on one time line) and writes
OUT_DIR/summary.json:
  min_inter_vehicle_distance_m  centre to centre, every pair, every 20 ms sample of the flight
  min_inter_vehicle_margin_m    that minus the pair's body radii (goal >= 0.20 m)
  formation_rms_error_m         over the mission from its start + 5 s, while no slot L + d_i is in
                                the obstacle's detection zone nor within the vehicles' zone of
                                another slot: the RMS of p_i - d_i about its mean over the vehicles,
                                from formation_acquired_s on (as lfc-scenario's fleet summary)
  formation_acquired_s          mission time of the first such sample with every vehicle within
                                0.10 m of its place (-1: never, and the RMS is then over all of them)
  collision                     a vehicle with the obstacle (the simulator's own check) or two
                                vehicles closer than their body radii
  vehicles                      per vehicle: name, landed, final_state, deadline_misses (sum over
                                lfcd's RT threads), collision, min_clearance_m, mission figures,
                                fleet counters
                                mission_cost (from DIR/measure.txt: lfcd's CPU percent of one
                                core and the bytes per second on the vehicle's link, over the mission)
and OUT_DIR/tracks.dat (columns t_s, then x y z per vehicle) for the plot.
Exit 0; 1 when a file is missing.
"""
import bisect
import csv
import json
import math
import os
import re
import sys

ACQUIRED_M = 0.10  # lfc::scenario::FleetRunner::kFormationAcquired_m


def load_track(path):
    ts, xs, ys, zs = [], [], [], []
    with open(path) as f:
        for row in csv.DictReader(f):
            ts.append(float(row["t_s"]))
            xs.append(float(row["x_m"]))
            ys.append(float(row["y_m"]))
            zs.append(float(row["z_m"]))
    return ts, xs, ys, zs


def at(track, t):
    ts, xs, ys, zs = track
    if not ts or t < ts[0] or t > ts[-1]:
        return None
    i = bisect.bisect_left(ts, t)
    if i == 0:
        return (xs[0], ys[0], zs[0])
    t0, t1 = ts[i - 1], ts[i]
    a = 0.0 if t1 == t0 else (t - t0) / (t1 - t0)
    return tuple(v[i - 1] + a * (v[i] - v[i - 1]) for v in (xs, ys, zs))


def numbers(text):
    return [float(v) for v in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", text)]


def mission_of(path):
    text = open(path).read()
    ref = re.search(r"^reference:\s*\{([^}]*)\}", text, re.M).group(1)
    circle = {}
    for key in ("radius_m", "rate_radps", "phase_rad"):
        circle[key] = float(re.search(key + r":\s*(-?[\d.]+)", ref).group(1))
    circle["center"] = numbers(re.search(r"center_m:\s*\[([^\]]*)\]", ref).group(1))
    duration = float(re.search(r"^duration_s:\s*([\d.]+)", text, re.M).group(1))
    obstacles = []
    for m in re.finditer(r"position_m:\s*\[([^\]]*)\][^}]*radius_m:\s*([\d.]+)[^}]*zone_radius_m:\s*([\d.]+)", text):
        obstacles.append((numbers(m.group(1)), float(m.group(2)), float(m.group(3))))
    offsets = {}
    for m in re.finditer(r"\{name:\s*(\w+),\s*offset_m:\s*\[([^\]]*)\]", text):
        offsets[m.group(1)] = numbers(m.group(2))
    return circle, duration, obstacles, offsets


def leader(circle, t):
    a = circle["phase_rad"] + circle["rate_radps"] * max(0.0, t)
    c = circle["center"]
    return (c[0] + circle["radius_m"] * math.cos(a), c[1] + circle["radius_m"] * math.sin(a), c[2])


def main():
    out, mission_path, start_realtime_s, names = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4:]
    circle, duration, obstacles, offsets = mission_of(mission_path)
    tracks, sims, stats = {}, {}, {}
    for n in names:
        try:
            tracks[n] = load_track(f"{out}/{n}/sim_trajectory.csv")
            sims[n] = json.load(open(f"{out}/{n}/sim_summary.json"))
        except (OSError, ValueError, KeyError) as e:
            print(f"fleet-summary: {n}: {e}", file=sys.stderr)
            return 1
        try:
            stats[n] = json.load(open(f"{out}/{n}/lfcd_stats.json"))
        except (OSError, ValueError):
            stats[n] = {}
    # One time line: seconds on CLOCK_MONOTONIC from the first simulator's start.
    base = min(sims[n]["t0_mono_ns"] for n in names)
    shift = {n: (sims[n]["t0_mono_ns"] - base) * 1e-9 for n in names}
    tracks = {n: ([t + shift[n] for t in tr[0]], tr[1], tr[2], tr[3]) for n, tr in tracks.items()}
    # The mission's t = 0 on that line (the realtime-to-monotonic offset of the first simulator).
    n0 = min(names, key=lambda n: sims[n]["t0_mono_ns"])
    start_s = start_realtime_s - sims[n0]["t0_realtime_ns"] * 1e-9
    radius = {n: sims[n]["body_radius_m"] for n in names}
    t_begin = max(tr[0][0] for tr in tracks.values())
    t_end = min(tr[0][-1] for tr in tracks.values())
    min_d, min_margin, pair_collision = float("inf"), float("inf"), False
    err_sq, err_n = 0.0, 0  # from the formation's acquisition on
    all_sq, all_n = 0.0, 0  # from the mission's start + 5 s on
    acquired_s = None
    rows = []
    t = t_begin
    zone_vehicle = 0.40 + 0.15  # lfc.vehicle_zone_m + vehicle_margin_m beyond the radii (defaults)
    while t <= t_end:
        p = {n: at(tracks[n], t) for n in names}
        if all(v is not None for v in p.values()):
            rows.append((t, p))
            for i, a in enumerate(names):
                for b in names[i + 1:]:
                    d = math.dist(p[a], p[b])
                    min_d = min(min_d, d)
                    min_margin = min(min_margin, d - radius[a] - radius[b])
                    pair_collision = pair_collision or d < radius[a] + radius[b]
            tm = t - start_s
            if 5.0 <= tm <= duration and len(names) > 1:
                lead = leader(circle, tm)
                slots = {n: tuple(lead[k] + offsets.get(n, [0, 0, 0])[k] for k in range(3)) for n in names}
                in_zone = any(math.hypot(s[0] - o[0][0], s[1] - o[0][1]) < o[2] for s in slots.values() for o in obstacles)
                for i, a in enumerate(names):
                    for b in names[i + 1:]:
                        in_zone = in_zone or math.dist(slots[a], slots[b]) < radius[a] + radius[b] + zone_vehicle
                if not in_zone:
                    q = {n: tuple(p[n][k] - offsets.get(n, [0, 0, 0])[k] for k in range(3)) for n in names}
                    mean = tuple(sum(q[n][k] for n in names) / len(names) for k in range(3))
                    e_sq = {n: sum((q[n][k] - mean[k]) ** 2 for k in range(3)) for n in names}
                    all_sq += sum(e_sq.values())
                    all_n += len(names)
                    if acquired_s is not None:
                        err_sq += sum(e_sq.values())
                        err_n += len(names)
                    elif max(e_sq.values()) <= ACQUIRED_M ** 2:
                        acquired_s = tm
        t += 0.02
    # DIR/measure.txt (scripts/fleet): "start|end NAME epoch_s cpu_ticks tx_bytes rx_bytes".
    cost = {}
    try:
        marks = {}
        for line in open(f"{out}/measure.txt"):
            label, n, t, cpu, tx, rx = line.split()
            marks[(label, n)] = (float(t), float(cpu), float(tx), float(rx))
        hz = float(os.sysconf("SC_CLK_TCK"))
        for n in names:
            if ("start", n) in marks and ("end", n) in marks:
                a, b = marks[("start", n)], marks[("end", n)]
                dt = b[0] - a[0]
                cost[n] = {"window_s": dt, "lfcd_cpu_percent": 100.0 * (b[1] - a[1]) / hz / dt,
                           "dds_tx_bytes_per_s": (b[2] - a[2]) / dt, "dds_rx_bytes_per_s": (b[3] - a[3]) / dt}
    except (OSError, ValueError, ZeroDivisionError):
        pass
    if acquired_s is None:  # never in formation: the error over the whole mission, not a silent gap
        err_sq, err_n = all_sq, all_n
    vehicles = []
    for n in names:
        s, st = sims[n], stats[n]
        vehicles.append({
            "name": n,
            "landed": bool(s.get("landed")),
            "final_state": st.get("final_state", "unknown (no lfcd_stats.json)"),
            "deadline_misses": sum(th.get("deadline_misses", 0) for th in st.get("threads", [])),
            "collision": bool(s.get("collision")),
            "min_clearance_m": s.get("min_clearance_m"),
            "body_radius_m": radius[n],
            "mission": st.get("mission"),
            "fleet": st.get("fleet"),
            "alloc_violations": st.get("alloc_guard", {}).get("violations"),
            "mission_cost": cost.get(n),
        })
    summary = {
        "vehicles_flown": len(names),
        "min_inter_vehicle_distance_m": None if math.isinf(min_d) else min_d,
        "min_inter_vehicle_margin_m": None if math.isinf(min_margin) else min_margin,
        "formation_rms_error_m": math.sqrt(err_sq / err_n) if err_n > 0 else None,
        "formation_acquired_s": acquired_s if acquired_s is not None else -1.0,
        "formation_samples": err_n,
        "collision": pair_collision or any(v["collision"] for v in vehicles),
        "all_landed": all(v["landed"] and v["final_state"] == "DISARMED" for v in vehicles),
        "mission_start_s": start_s,
        "vehicles": vehicles,
    }
    with open(f"{out}/summary.json", "w") as f:
        json.dump(summary, f, indent=2)
    with open(f"{out}/tracks.dat", "w") as f:
        f.write("# t_s " + " ".join(f"x_{n} y_{n} z_{n}" for n in names) + "\n")
        for t, p in rows[::5]:
            f.write(f"{t:.2f} " + " ".join(f"{p[n][0]:.4f} {p[n][1]:.4f} {p[n][2]:.4f}" for n in names) + "\n")
    print(json.dumps({k: v for k, v in summary.items() if k != "vehicles"}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
