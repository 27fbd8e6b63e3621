#!/usr/bin/env python3
"""The whole web's bead network in MuJoCo beside webdyn's two solvers (issue 19, item 7).

Reads the bead system and webdyn's runs that `examples/network_scale.rs --export DIR` wrote
(beads.csv, segments.csv, runs.json, the spider's trajectory of each run), builds the same
bead network in MuJoCo — every free bead a body on three slide joints with its lumped mass,
every segment a two-site spatial tendon with a dead-band spring, `springlength="0 ℓ₀"`
(pull-only: no force while slack, k(ℓ − ℓ₀) when stretched, eq. 2), anchors world sites,
gravity MuJoCo's — and runs it from the same start over the same span with:

- `Euler` (MuJoCo's semi-implicit Euler) at its stability limit, found by bisection on the
  steps per sample (stable: no MuJoCo warning, finite, no bead further than 10 × the
  spider's start offset from its start), and at finer steps;
- `implicitfast` at the same steps (implicit in the velocity-dependent forces only; this web
  has none, so it is Euler with a costlier step);
- `discrete` (implicit in the tendons' stiffness) at its own stability limit and finer.

Every run's error is the largest distance of the spider from the fine webdyn reference
over the span's samples; its cost the median wall time of `mj_step(model, data, nstep=N)`
over the span (MuJoCo's C loop alone). Called by benches/peers/network.sh.
"""

import argparse
import csv
import json
import math
import statistics
import sys
import time
from pathlib import Path

import mujoco
import numpy as np


INTEGRATORS = {
    "Euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "discrete": mujoco.mjtIntegrator.mjINT_DISCRETE,
}


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def load(work):
    beads = read_csv(work / "beads.csv")
    segments = read_csv(work / "segments.csv")
    runs = json.loads((work / "runs.json").read_text())
    for r in runs["runs"]:
        rows = read_csv(work / r["csv"])
        r["positions"] = np.array([[float(p["x"]), float(p["y"]), float(p["z"])] for p in rows])
    return beads, segments, runs


def xml(beads, segments, gravity, integrator, dt):
    """The MJCF of the bead network (see the module doc)."""
    used = {int(s[k]) for s in segments for k in ("a", "b")}
    sites, bodies = [], []
    for b in beads:
        i = int(b["bead"])
        pos = f'{float(b["x"])!r} {float(b["y"])!r} {float(b["z"])!r}'
        if int(b["fixed"]):
            if i in used:
                sites.append(f'<site name="b{i}" pos="{pos}"/>')
        else:
            m = float(b["mass_kg"])
            # Rotation has no joint: the inertia only keeps MuJoCo's checks happy.
            bodies.append(
                f'<body pos="{pos}"><joint type="slide" axis="1 0 0"/>'
                f'<joint type="slide" axis="0 1 0"/><joint type="slide" axis="0 0 1"/>'
                f'<inertial pos="0 0 0" mass="{m!r}" diaginertia="1e-12 1e-12 1e-12"/>'
                f'<site name="b{i}"/></body>')
    tendons = [
        f'<spatial stiffness="{float(s["stiffness_n_per_m"])!r}" '
        f'springlength="0 {float(s["natural_length_m"])!r}">'
        f'<site site="b{int(s["a"])}"/><site site="b{int(s["b"])}"/></spatial>'
        for s in segments]
    g = " ".join(repr(float(x)) for x in gravity)
    return (f'<mujoco model="bead web"><option timestep="{dt!r}" integrator="{integrator}" '
            f'gravity="{g}"><flag contact="disable" constraint="disable"/></option>'
            # The default arena is too small for 10⁴ tendons ("Could not allocate memory").
            f'<size memory="{max(64, len(segments) // 10)}M"/>'
            f'<worldbody>{"".join(sites)}{"".join(bodies)}</worldbody>'
            f'<tendon>{"".join(tendons)}</tendon></mujoco>')


class Web:
    def __init__(self, beads, segments, runs):
        self.beads, self.segments, self.runs = beads, segments, runs
        self.sample_dt, self.span = runs["sample_dt"], runs["span"]
        self.samples = int(round(self.span / self.sample_dt)) + 1
        self.spider = runs["spider_bead"]
        self.velocity = np.array([[float(b["vx"]), float(b["vy"]), float(b["vz"])]
                                  for b in beads if not int(b["fixed"])]).ravel()
        # The spider's start offset (examples/network_scale.rs: 1 mm out of the plane).
        self.offset = 1e-3
        self.compiled = None

    def model(self, integrator, dt):
        """The model, compiled once (10⁴ tendons take tens of seconds); the integrator and
        the step are options set on it."""
        if self.compiled is None:
            started = time.perf_counter()
            self.compiled = mujoco.MjModel.from_xml_string(
                xml(self.beads, self.segments, self.runs["gravity"], integrator, dt))
            m = self.compiled
            print(f"  compiled ({m.nbody - 1} bodies, {m.nv} dofs, {m.ntendon} tendons) in "
                  f"{time.perf_counter() - started:.1f} s", file=sys.stderr)
        m = self.compiled
        m.opt.timestep = dt
        m.opt.integrator = INTEGRATORS[integrator]
        return m

    def run(self, integrator, per_sample, repeats):
        """The spider's trajectory on the sample grid, stability, and the timed span."""
        dt = self.sample_dt / per_sample
        m = self.model(integrator, dt)
        d = mujoco.MjData(m)
        site = m.site(f"b{self.spider}").id

        def reset():
            mujoco.mj_resetData(m, d)
            d.qvel[:] = self.velocity
            mujoco.mj_forward(m, d)

        reset()
        x0 = d.site_xpos.copy()
        positions = np.empty((self.samples, 3))
        positions[0] = d.site_xpos[site]
        stable = True
        for k in range(1, self.samples):
            mujoco.mj_step(m, d, nstep=per_sample)
            mujoco.mj_kinematics(m, d)
            positions[k] = d.site_xpos[site]
            warned = any(w.number > 0 for w in d.warning)
            far = np.max(np.linalg.norm(d.site_xpos - x0, axis=1))
            if warned or not np.isfinite(far) or far > 10 * self.offset:
                stable = False
                break
        result = {"integrator": integrator, "dt": dt, "per_sample": per_sample,
                  "stable": stable, "positions": positions if stable else None}
        if stable and repeats:
            steps = per_sample * (self.samples - 1)
            times, cpu = [], []
            for _ in range(repeats):
                reset()
                started, started_cpu = time.perf_counter(), time.process_time()
                mujoco.mj_step(m, d, nstep=steps)
                times.append(time.perf_counter() - started)
                cpu.append(time.process_time() - started_cpu)
            result.update(steps=steps, seconds=statistics.median(times),
                          cpu_seconds=statistics.median(cpu))
        return result

    def limit(self, integrator, stable_at, unstable_at):
        """The fewest steps per sample at which `integrator` is stable: bisection between a
        stable and an unstable count."""
        lo, hi = unstable_at, stable_at  # lo unstable, hi stable
        while hi - lo > max(1, hi // 50):
            mid = (lo + hi) // 2
            ok = self.run(integrator, mid, 0)["stable"]
            print(f"  {integrator} {mid} steps per sample (dt {self.sample_dt / mid:.3e} s): "
                  f"{'stable' if ok else 'unstable'}", file=sys.stderr)
            lo, hi = (lo, mid) if ok else (mid, hi)
        return hi


def error(a, b):
    return float(np.max(np.linalg.norm(a - b, axis=1)))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--work", type=Path, required=True)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--repeats", type=int, default=1)
    p.add_argument("--samples", type=int, default=0,
                   help="compare over the first N samples only (a shorter span; 0: all)")
    args = p.parse_args()
    beads, segments, runs = load(args.work)
    if args.samples:
        for r in runs["runs"]:
            r["positions"] = r["positions"][:args.samples]
        runs["span"] = (args.samples - 1) * runs["sample_dt"]
    web = Web(beads, segments, runs)
    by_name = {r["name"]: r for r in runs["runs"]}
    truth = by_name.get("fine reference", by_name["reference"])
    n_segments = runs["segments"]
    omega = runs["omega_bound"]
    rows = []
    for r in runs["runs"]:
        if r is truth:
            continue
        rows.append((f"webdyn {r['name']}", r["dt"], r["steps"], r["seconds"],
                     r["cpu_seconds"], error(r["positions"], truth["positions"])))
    # ω_bound dt = 2 is stable for any method stable to ω_max dt < 2 (the bound is above the
    # true fastest mode); start the search there and at a third of it.
    bound = math.ceil(runs["sample_dt"] * omega / 2.0)
    euler = web.limit("Euler", bound, max(1, bound // 3))
    discrete_stable = euler
    if not web.run("discrete", discrete_stable, 0)["stable"]:
        discrete_stable = bound
    discrete = web.limit("discrete", discrete_stable, max(1, euler // 8))
    plan = [("Euler", euler), ("Euler", 2 * euler), ("implicitfast", euler),
            ("discrete", discrete), ("discrete", 2 * discrete)]
    if not args.samples:
        plan += [("Euler", 4 * euler), ("discrete", 4 * discrete)]
    for integrator, n in plan:
        r = web.run(integrator, n, args.repeats)
        if not r["stable"]:
            print(f"  {integrator} at {n} steps per sample: unstable over the span",
                  file=sys.stderr)
            continue
        err = error(r["positions"], truth["positions"])
        label = f"MuJoCo {integrator}" + (" (its stability limit)"
                                          if n in (euler, discrete) and integrator != "implicitfast"
                                          else "")
        rows.append((label, r["dt"], r["steps"], r["seconds"], r["cpu_seconds"], err))
        print(f"  {label} dt {r['dt']:.3e} s: {r['seconds']:.2f} s, error {err:.2e} m",
              file=sys.stderr)
    lines = [
        f"{n_segments} segments ({runs['beads']} beads), {runs['span'] * 1e3:g} ms from the "
        f"loaded equilibrium, the spider 1 mm out of the plane; error: the spider's largest "
        f"distance from webdyn's reference at {truth['dt']:.3e} s over the span's "
        f"{web.samples} samples; ω_bound = {omega:.4e} rad/s (2/ω_bound = "
        f"{2 / omega:.3e} s); mujoco {mujoco.__version__}.",
        "",
        "| solver | step (s) | ω_bound·dt | steps | wall time (s) | CPU time (s) | "
        "ns / segment-step (wall) | ns / segment-step (CPU) | spider error (m) | "
        "0.1 s at this step, CPU (s) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for label, dt, steps, seconds, cpu, err in rows:
        per = seconds / (steps * n_segments)
        per_cpu = cpu / (steps * n_segments)
        lines.append(f"| {label} | {dt:.3e} | {omega * dt:.3f} | {steps} | {seconds:.2f} | "
                     f"{cpu:.2f} | {per * 1e9:.0f} | {per_cpu * 1e9:.0f} | {err:.2e} | "
                     f"{per_cpu * n_segments * 0.1 / dt:.0f} |")
    text = "\n".join(lines) + "\n"
    args.out.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
