#!/usr/bin/env python3
"""Writes cases/intersection-synthetic.yaml, the worked example of the classic reconstruction:
a right-angle intersection collision reconstructed from rest positions and headings, tire marks
of both cars and both crush profiles, with an uncertain point of impact.

The case is SYNTHETIC and says so: its evidence is made by `smacfit simulate` from a "truth"
run of the engine (the truth below), with measurement noise drawn from a fixed seed. The truth
differs from what the case tells the fitter, as an accident differs from its reconstruction:
other stiffness (V1 x 1.15, V2 x 0.85), road friction 0.71 against the measured 0.75, and a
point of impact 12 cm and 1.5 deg away from where the scene evidence puts it.

Usage: python3 tools/scripts/make_synthetic_intersection.py [--smacfit build/tools/smacfit]
"""
import argparse
import csv
import json
import math
import os
import random
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

TRUTH = {"V1": {"speed": 15.6, "x": 0.0, "y": 0.0, "heading": 0.0},
         "V2": {"speed": 9.4, "x": 3.37, "y": -0.52, "heading": 91.5}}
# What the scene evidence gives for the point of impact (gouges, debris, the crush offsets).
SCENE = {"V1": {"x": 0.0, "y": 0.0, "heading": 0.0},
         "V2": {"x": 3.25, "y": -0.50, "heading": 90.0}}
TRUE_STIFFNESS = {"V1": 1.15, "V2": 0.85}
TRUE_FRICTION = 0.71
CASE_FRICTION = 0.75
SEED = 20261216

# The road under the collision, for the scene diagram only (no result depends on it), in the
# case's SAE earth axes (X east, Y south): two streets of two 3.5 m lanes, one each way with
# right-hand traffic, crossing at right angles with 4 m kerb radii. V1's eastbound lane is
# centred on Y = 0 and V2's southbound lane on X = 3.25, as the point of impact puts them; V2 comes
# to rest beyond the kerb of the south-east corner, on its footway.
SITE = """site:
  lines:
    - {name: NW kerb, points: [[-6, -5.25], [-2.5, -5.25], [-0.5, -5.79], [0.96, -7.25], [1.5, -9.25], [1.5, -12]]}
    - {name: NE kerb, points: [[8.5, -12], [8.5, -9.25], [9.04, -7.25], [10.5, -5.79], [12.5, -5.25], [17, -5.25]]}
    - {name: SW kerb, points: [[-6, 1.75], [-2.5, 1.75], [-0.5, 2.29], [0.96, 3.75], [1.5, 5.75], [1.5, 11]]}
    - [[-6, -1.75], [-2.5, -1.75]]
    - [[12.5, -1.75], [17, -1.75]]
    - [[5, -12], [5, -9.25]]
    - [[5, 5.75], [5, 11]]
  polygons:
    - {name: SE corner footway, points: [[8.5, 11], [8.5, 5.75], [9.04, 3.75], [10.5, 2.29], [12.5, 1.75], [17, 1.75], [17, 11]]}
"""

# Vehicles: a mid-size sedan striking, a compact struck in its right side. Kv per side and
# CRASH3 A, B of the damaged sides (front like RICSAC 1's Chevelle, side like its Pinto).
VEHICLES = {
    "V1": {"description": "mid-size sedan (striking, front damage)", "mass": 1650,
           "yaw_inertia": 2900,
           "geometry": {"length": 4.9, "width": 1.82, "cg_to_front": 2.25, "wheelbase": 2.8,
                        "cg_to_front_axle": 1.2, "track": 1.55},
           "kv": {"front": 1.1e6, "rear": 1.2e6, "left": 7.0e5, "right": 7.0e5},
           "crash3": {"front": {"A": 62400, "B": 230000}}, "brake": 0.7},
    "V2": {"description": "compact car (struck, right side damage)", "mass": 1250,
           "yaw_inertia": 1900,
           "geometry": {"length": 4.3, "width": 1.72, "cg_to_front": 2.0, "wheelbase": 2.55,
                        "cg_to_front_axle": 1.1, "track": 1.45},
           "kv": {"front": 1.0e6, "rear": 1.1e6, "left": 6.5e5, "right": 6.5e5},
           "crash3": {"right": {"A": 24600, "B": 460000}}, "brake": 0.4},
}


def vehicle_yaml(vid, stiffness_factor):
    v = VEHICLES[vid]
    g = v["geometry"]
    kv = ", ".join(f"{side}: {value * stiffness_factor:.6g}" for side, value in v["kv"].items())
    crash3 = ", ".join(
        f"{side}: {{A: {ab['A'] * stiffness_factor:.6g}, B: {ab['B'] * stiffness_factor:.6g}}}"
        for side, ab in v["crash3"].items())
    return (f"  - id: {vid}\n    description: {v['description']}\n    mass: {v['mass']}\n"
            f"    yaw_inertia: {v['yaw_inertia']}\n"
            f"    geometry: {{length: {g['length']}, width: {g['width']}, cg_to_front: "
            f"{g['cg_to_front']}, wheelbase: {g['wheelbase']},\n"
            f"               cg_to_front_axle: {g['cg_to_front_axle']}, track: {g['track']}}}\n"
            f"    structure:\n      kv: {{{kv}}}\n      crash3: {{{crash3}}}\n"
            f"    controls:\n      brake: {{all: [[0, {v['brake']}]]}}\n")


def start_yaml(state):
    return "\n".join(f"  {vid}: {{x: {s['x']}, y: {s['y']}, heading: {s['heading']}, speed: "
                     f"{s['speed']}}}" for vid, s in state.items()) + "\n"


def wheel_position(row, vid, wheel):
    """Earth position of a wheel centre from the trace's CG position and heading."""
    g = VEHICLES[vid]["geometry"]
    along = g["cg_to_front_axle"] if wheel[1] == "F" else g["cg_to_front_axle"] - g["wheelbase"]
    across = (0.5 if wheel[0] == "R" else -0.5) * g["track"]
    x, y = float(row[f"{vid}.X_m"]), float(row[f"{vid}.Y_m"])
    h = math.radians(float(row[f"{vid}.heading_deg"]))
    return (x + along * math.cos(h) - across * math.sin(h),
            y + along * math.sin(h) + across * math.cos(h))


def truth_run(smacfit, label, truth, stiffness, friction):
    """Simulates the truth of a synthetic case (its vehicles with `stiffness` factors on the
    road of `friction`, from the `truth` start states) and returns the `simulate --json` result
    and the trace rows."""
    truth_text = (f"format: smacfit/1\nname: truth of the synthetic {label} case\n"
                  f"surface: {{friction: {friction}}}\nvehicles:\n"
                  + "".join(vehicle_yaml(v, stiffness[v]) for v in VEHICLES)
                  + "start:\n" + start_yaml(truth) + "simulation:\n  max_time: 10\n")
    with tempfile.TemporaryDirectory() as tmp:
        truth_path = os.path.join(tmp, "truth.yaml")
        open(truth_path, "w").write(truth_text)
        result_path = os.path.join(tmp, "truth.json")
        trace_path = os.path.join(tmp, "truth.csv")
        subprocess.run([smacfit, "simulate", truth_path, "--json", result_path, "--trace",
                        trace_path], check=True, capture_output=True)
        return json.load(open(result_path)), list(csv.DictReader(open(trace_path)))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--smacfit", default=os.path.join(ROOT, "build", "tools", "smacfit"))
    args = parser.parse_args()
    rng = random.Random(SEED)
    result, rows = truth_run(args.smacfit, "intersection", TRUTH, TRUE_STIFFNESS, TRUE_FRICTION)

    gauss = rng.gauss
    evidence = ["evidence:", "  rest:"]
    for v in result["vehicles"]:
        assert v["at_rest"], v["id"]
        r = v["rest"]
        evidence.append(f"    - {{vehicle: {v['id']}, x: {r['x'] + gauss(0, 0.15):.2f}, "
                        f"y: {r['y'] + gauss(0, 0.15):.2f}, heading: {r['heading'] + gauss(0, 3):.0f}, "
                        "sigma: {position: 0.15, heading: 3}}")
    # Post-impact tire marks: the struck-side wheels that left visible marks, every 0.15 s from
    # separation for 0.9 s. Every measured value carries a normal error of its stated sigma.
    separation = {v["id"]: v["separation"]["time"] for v in result["vehicles"]}
    evidence.append("  marks:")
    for vid, wheel in (("V1", "LF"), ("V2", "RR")):
        points = []
        for k in range(6):
            t = separation[vid] + 0.15 * (k + 1)
            row = min(rows, key=lambda row: abs(float(row["t_s"]) - t))
            x, y = wheel_position(row, vid, wheel)
            points.append(f"[{x + gauss(0, 0.1):.2f}, {y + gauss(0, 0.1):.2f}]")
        evidence.append(f"    - {{vehicle: {vid}, wheel: {wheel}, points: [{', '.join(points)}], "
                        "sigma: 0.1}")
    evidence.append("  crush:")
    for v, side in ((result["vehicles"][0], "front"), (result["vehicles"][1], "right")):
        profile = v["crush"][side]["profile"]
        depths = ", ".join(f"{max(0.0, d + gauss(0, 0.03)):.2f}" for d in profile["depths"])
        evidence.append(f"    - {{vehicle: {v['id']}, side: {side}, width: "
                        f"{profile['width']:.2f}, offset: {round(profile['offset'], 2) + 0.0:.2f},\n"
                        f"       depths: [{depths}], sigma: 0.03}}")

    notes = f"""SYNTHETIC, generated by tools/scripts/make_synthetic_intersection.py from a run of the
  engine, to show the classic use of smacfit fit; not a real collision. A right-angle
  intersection collision: V1 eastbound strikes the right side of V2 crossing from its left.
  Evidence as a police survey would give it: both rest positions and headings (surveyed,
  sigma 0.15 m and 3 deg), a post-impact tire mark of V1's left front and V2's right rear wheel
  (six points each, sigma 0.1 m) and both crush profiles (sigma 0.03 m); the road friction was
  measured at {CASE_FRICTION}. The point of impact comes from gouges and debris: V2's position
  and heading carry priors (sd 0.15 m and 3 deg). The TRUTH the evidence was made from (kept
  here so the result can be judged): impact speeds V1 {TRUTH['V1']['speed']} m/s, V2
  {TRUTH['V2']['speed']} m/s; V2 at ({TRUTH['V2']['x']}, {TRUTH['V2']['y']}) heading
  {TRUTH['V2']['heading']} deg; stiffness V1 x {TRUE_STIFFNESS['V1']}, V2 x
  {TRUE_STIFFNESS['V2']} of the values below; road friction {TRUE_FRICTION}; measurement noise
  from seed {SEED}. The site (drawn for the example, not surveyed): two streets of two 3.5 m
  lanes, one each way with right-hand traffic, crossing at right angles with 4 m kerb radii; V2
  comes to rest beyond the kerb of the south-east corner."""
    case = ("format: smacfit/1\nname: Right-angle intersection collision (synthetic worked example)\n"
            f"notes: >\n  {notes}\n"
            f"surface: {{friction: {CASE_FRICTION}}}\nvehicles:\n"
            + "".join(vehicle_yaml(v, 1.0) for v in VEHICLES)
            + "start:\n" + start_yaml({vid: dict(SCENE[vid], speed=10.0) for vid in SCENE})
            + "simulation:\n  max_time: 10\n" + "\n".join(evidence) + "\n" + SITE
            + "fit:\n  unknowns:\n    - {name: V1.speed, min: 0, max: 40}\n"
              "    - {name: V2.speed, min: 0, max: 40}\n"
              "    - {name: V2.x, prior: {sd: 0.15}}\n    - {name: V2.y, prior: {sd: 0.15}}\n"
              "    - {name: V2.heading, prior: {sd: 3}}\n  starts: 16\n  random_seed: 1\n")
    out = os.path.join(ROOT, "cases", "intersection-synthetic.yaml")
    open(out, "w").write(case)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
