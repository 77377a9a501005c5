#!/usr/bin/env python3
"""Writes cases/edr-synthetic.yaml, the worked example of event data recorder evidence: the
right-angle intersection collision of tools/scripts/make_synthetic_intersection.py (the same two cars),
reconstructed from V1's EDR download (delta-V pulse and pre-crash record) and both crush
profiles. Rest positions are left out: intersection-synthetic.yaml shows the fit of those, and
the simulated rest positions move roughly with the speeds at the millimetre-per-second scale,
which would hide what the EDR does for the fit.

The case is SYNTHETIC and says so: its evidence is made by `smacfit simulate` from a "truth"
run of the engine (the truth below). The EDR download is computed here from the run's trace,
independently of the fitter's own code, as the recorder would see it: the velocity change of
the module point (v_cg + omega x r), rotated into the vehicle axes step by step, from the first
step with a collision force on V1, every 10 ms from the recorder's time zero (5 ms after first
contact) for 250 ms; and a pre-crash record every 0.5 s for 5 s before it, driven backwards from
the impact speed with the brake on for the last second (at 0.62 g), coasting before that
(rolling resistance 0.013 and drag, C_d A = 0.75 m^2, as fit/fit.md) and the accelerator held
until 2.5 s. The recorder is given a gain error of +4 % and its values are rounded to its
resolution of 1 km/h (49 CFR 563.8, Table III), the pre-crash speeds after a normal error of
1 km/h from a fixed seed. The truth differs from what the case tells the fitter, as an accident
differs from its reconstruction: other stiffness (V1 x 1.1, V2 x 0.9) and road friction 0.72
against the measured 0.75.

Usage: python3 tools/scripts/make_synthetic_edr.py [--smacfit build/tools/smacfit]
"""
import argparse
import math
import os
import random
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_synthetic_intersection import VEHICLES, start_yaml, truth_run, vehicle_yaml  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

TRUTH = {"V1": {"speed": 17.0, "x": 0.0, "y": 0.0, "heading": 0.0},
         "V2": {"speed": 8.5, "x": 3.3, "y": -0.5, "heading": 90.0}}
TRUE_STIFFNESS = {"V1": 1.1, "V2": 0.9}
TRUE_FRICTION = 0.72
CASE_FRICTION = 0.75
SEED = 20261217
MODULE = (0.3, 0.0)      # m, vehicle axes: the airbag control module ahead of the CG
TIME_ZERO = 0.005        # s, recorder time zero after first contact
GAIN = 1.04              # the recorder's delta-V gain error
BRAKING_G = 0.62         # braking deceleration before contact
BRAKE_FROM = -1.0        # s, recorder time from which the brake is on
ACCELERATOR_UNTIL = -2.5  # s, the accelerator is held (speed constant) up to here
KMH = 3.6
G = 9.80665
ROLLING = 0.013
AIR_DENSITY = 1.2
DRAG_AREA = 0.75


def module_velocity(row, vid):
    """Earth velocity of the module point: v_cg + omega x r (planar, SAE X, Y)."""
    h = math.radians(float(row[f"{vid}.heading_deg"]))
    u, v = float(row[f"{vid}.u_mps"]), float(row[f"{vid}.v_mps"])
    r = math.radians(float(row[f"{vid}.r_degps"]))
    c, s = math.cos(h), math.sin(h)
    arm = (c * MODULE[0] - s * MODULE[1], s * MODULE[0] + c * MODULE[1])
    return (c * u - s * v - r * arm[1], s * u + c * v + r * arm[0]), h


def delta_v_pulse(rows, vid):
    """(contact time, forward speed at contact, [(t, dv_x, dv_y)] cumulative from contact)."""
    start = next(i for i, row in enumerate(rows)
                 if float(row[f"{vid}.Fcx_N"]) != 0.0 or float(row[f"{vid}.Fcy_N"]) != 0.0)
    contact_time = float(rows[start]["t_s"])
    impact_speed = float(rows[start][f"{vid}.u_mps"])
    history = [(contact_time, 0.0, 0.0)]
    previous, previous_heading = module_velocity(rows[start], vid)
    dv = [0.0, 0.0]
    for row in rows[start + 1:]:
        velocity, heading = module_velocity(row, vid)
        mean = 0.5 * (heading + previous_heading)
        change = (velocity[0] - previous[0], velocity[1] - previous[1])
        dv[0] += math.cos(mean) * change[0] + math.sin(mean) * change[1]
        dv[1] += -math.sin(mean) * change[0] + math.cos(mean) * change[1]
        history.append((float(row["t_s"]), dv[0], dv[1]))
        previous, previous_heading = velocity, heading
    return contact_time, impact_speed, history


def sample(history, t):
    for (t0, x0, y0), (t1, x1, y1) in zip(history, history[1:]):
        if t0 <= t <= t1:
            f = (t - t0) / (t1 - t0) if t1 > t0 else 0.0
            return x0 + f * (x1 - x0), y0 + f * (y1 - y0)
    return history[-1][1], history[-1][2]


def speed_back(v0, a0, k, s):
    """Speed after going back a time s under a deceleration a0 + k v^2."""
    if s <= 0 or a0 <= 0:
        return v0
    c = math.sqrt(a0 / k)
    return c * math.tan(math.atan(v0 / c) + math.sqrt(a0 * k) * s)


def pre_crash(times, impact_speed, mass):
    """Speeds at the recorder times, backwards from contact at recorder time -TIME_ZERO."""
    k = AIR_DENSITY * DRAG_AREA / (2 * mass)
    speeds = []
    speed, end = impact_speed, -TIME_ZERO
    for t in reversed(times):
        if t >= end:
            speeds.append(impact_speed)
            continue
        a0 = BRAKING_G * G if t >= BRAKE_FROM else (0.0 if t <= ACCELERATOR_UNTIL else ROLLING * G)
        speed = speed_back(speed, a0, k, end - t)
        speeds.append(speed)
        end = t
    return list(reversed(speeds))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--smacfit", default=os.path.join(ROOT, "build", "tools", "smacfit"))
    args = parser.parse_args()
    rng = random.Random(SEED)
    result, rows = truth_run(args.smacfit, "EDR", TRUTH, TRUE_STIFFNESS, TRUE_FRICTION)

    gauss = rng.gauss
    evidence = ["evidence:", "  crush:"]
    for v, side in ((result["vehicles"][0], "front"), (result["vehicles"][1], "right")):
        profile = v["crush"][side]["profile"]
        depths = ", ".join(f"{max(0.0, d + gauss(0, 0.03)):.2f}" for d in profile["depths"])
        evidence.append(f"    - {{vehicle: {v['id']}, side: {side}, width: "
                        f"{profile['width']:.2f}, offset: {round(profile['offset'], 2) + 0.0:.2f},\n"
                        f"       depths: [{depths}], sigma: 0.03}}")

    contact_time, impact_speed, history = delta_v_pulse(rows, "V1")
    longitudinal, lateral = [], []
    for k in range(26):
        t = 0.01 * k
        dx, dy = sample(history, contact_time + TIME_ZERO + t) if t + TIME_ZERO > 0 else (0, 0)
        longitudinal.append(f"[{t:.2f}, {round(GAIN * dx * KMH):.0f} km/h]")
        lateral.append(f"[{t:.2f}, {round(GAIN * dy * KMH):.0f} km/h]")
    times = [0.5 * k for k in range(-10, 1)]
    speeds = pre_crash(times, impact_speed, VEHICLES["V1"]["mass"])
    pre_rows = []
    for t, v in zip(times, speeds):
        brake = "On" if t >= BRAKE_FROM else "Off"
        accelerator = 0.12 if t <= ACCELERATOR_UNTIL else 0.0
        pre_rows.append(f"[{t:.1f}, {round((v + gauss(0, 1 / KMH)) * KMH):.0f} km/h, {brake}, "
                        f"{accelerator}]")
    evidence += ["  edr:", "    - vehicle: V1", f"      module: [{MODULE[0]}, {MODULE[1]}]",
                 "      time_zero: {min: -20 ms, max: 20 ms}", "      delta_v:",
                 "        longitudinal: [" + ", ".join(longitudinal) + "]",
                 "        lateral: [" + ", ".join(lateral) + "]",
                 "      # t (s), indicated speed, service brake, accelerator (fraction of full)",
                 "      pre_crash: [" + ",\n                  ".join(pre_rows) + "]"]

    notes = f"""SYNTHETIC, generated by tools/scripts/make_synthetic_edr.py from a run of the engine, to
  show the fit of event data recorder evidence; not a real collision. The right-angle
  intersection collision of intersection-synthetic.yaml: V1 eastbound strikes the right side
  of V2. Evidence: V1's EDR download (delta-V pulse, longitudinal and lateral, every 10 ms for
  250 ms; pre-crash record every 0.5 s for 5 s, brake on for the last second) and both crush
  profiles (sigma 0.03 m); the road friction was measured at {CASE_FRICTION}. Rest positions
  are left out (intersection-synthetic.yaml shows them). The TRUTH the evidence was made from (kept
  here so the result can be judged): impact speeds V1 {TRUTH['V1']['speed']} m/s, V2
  {TRUTH['V2']['speed']} m/s; recorder time zero {TIME_ZERO * 1000:.0f} ms after first contact,
  recorder gain {GAIN}, braking before contact {BRAKING_G} g; stiffness V1 x
  {TRUE_STIFFNESS['V1']}, V2 x {TRUE_STIFFNESS['V2']} of the values below; road friction
  {TRUE_FRICTION}; the EDR values rounded to 1 km/h, the pre-crash speeds and crush depths with
  normal errors of their sigma, from seed {SEED}."""
    case = ("format: smacfit/1\nname: Intersection collision with an EDR download "
            "(synthetic worked example)\n"
            f"notes: >\n  {notes}\n"
            f"surface: {{friction: {CASE_FRICTION}}}\nvehicles:\n"
            + "".join(vehicle_yaml(v, 1.0) for v in VEHICLES)
            + "start:\n" + start_yaml({vid: dict(TRUTH[vid], speed=10.0) for vid in TRUTH})
            + "simulation:\n  max_time: 10\n" + "\n".join(evidence) + "\n"
            + "fit:\n  unknowns:\n    - {name: V1.speed, min: 0, max: 40}\n"
              "    - {name: V2.speed, min: 0, max: 40}\n  starts: 8\n  random_seed: 1\n")
    out = os.path.join(ROOT, "cases", "edr-synthetic.yaml")
    open(out, "w").write(case)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
