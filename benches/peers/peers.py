#!/usr/bin/env python3
"""The peers beside webdyn, in one run: scipy's solve_ivp on the same reduced equations and
MuJoCo on the whirl and the three-string web, each timed and each measured against the
webdyn ODE reference (read from the CSV the webdyn binaries wrote).

Called by benches/peers/run.sh, which first writes the webdyn side (timings in
webdyn.json, reference and engine CSVs); this script adds the peers and writes the table.
Run it through run.sh, not alone.
"""

import argparse
import csv
import json
import math
import platform
import statistics
import sys
import time
from pathlib import Path

import mujoco
import numpy as np
import scipy
from scipy.integrate import solve_ivp

# The shipped scenes' settings (scenes/*.toml, src/scene/ defaults).
RTOL, ATOL, SAMPLE_DT = 1e-10, 1e-12, 1e-3

# ---------------------------------------------------------------------------------------
# The reduced equations, transcribed from src/model/ (same parameters as scenes/*.toml).
# ---------------------------------------------------------------------------------------

K_STRAND = 18.0 * math.pi * 1e-2  # N/m, eq. (27)
SPIDER_MASS = 0.2e-3  # kg, eq. (25)

SHAKE = {
    "fig2-pump": dict(strategy="pump", x0=0.001, t_end=0.5),
    "fig2-damp": dict(strategy="damp", x0=0.09, t_end=1.0),
}
WHIRL = {  # omega, initial (theta, theta_dot, zeta, zeta_dot), t_end
    "fig4a": (5.0, (0.04, 0.01, 0.01, 0.05), 20.0),
    "fig4b": (9.0, (0.04, 0.01, 0.01, 0.05), 20.0),
    "fig4c": (12.0, (0.02, 0.07, -0.05, 0.01), 20.0),
}
VIBRATE = {  # initial (x, vx, y, vy), t_end
    "fig5a": ((0.02, 0.0, 0.05, 0.0), 3.0),
    "fig5b": ((0.0, 0.03, -0.02, 0.0), 3.0),
}
G, LEG, PIVOT_RADIUS = 9.8, 0.05, 0.025  # eq. (34)
WEB_L0, WEB_STRETCH = 0.17, 0.03  # eq. (36)


def grid(t_end):
    n = int(math.floor(t_end / SAMPLE_DT + 1e-9)) + 1
    return np.arange(n) * SAMPLE_DT


class Shake:
    """Eq. (9) with the strategy's switch of φ at every turning point (src/model/shake.rs)."""

    def __init__(self, strategy):
        self.m, self.k, self.l0, self.z0, self.h = SPIDER_MASS, K_STRAND, 0.1, 0.2, 0.025
        self.phi_plus, self.phi_minus = math.radians(30.0), 0.0
        self.strategy = strategy

    def force(self, x, phi):
        u = x - self.h * math.sin(phi)
        length = math.hypot(u, self.z0 - self.h * math.cos(phi))
        return -2.0 * self.k * u * (length - self.l0) / length

    def posture(self, direction):
        pump_up = direction > 0
        if self.strategy == "pump":
            return self.phi_plus if pump_up else self.phi_minus
        return self.phi_minus if pump_up else self.phi_plus

    def departure(self, x, previous):
        up = self.force(x, self.posture(1.0)) > 0.0
        down = self.force(x, self.posture(-1.0)) < 0.0
        if up and not down:
            return 1.0
        if down and not up:
            return -1.0
        if up and down:
            return -previous
        return None

    def rhs(self, t, y):
        return [y[1], self.force(y[0], y[2]) / self.m, 0.0]

    def first_direction(self, x0, phi0):
        previous = -1.0 if (phi0 == self.posture(1.0) and phi0 != self.posture(-1.0)) else 1.0
        return self.departure(x0, previous)


def solve_shake(name, method, rtol=RTOL, atol=ATOL):
    """The shake with restarts at each turning point, as src/model/shake.rs does; samples x."""
    spec = SHAKE[name]
    model = Shake(spec["strategy"])
    t_end = spec["t_end"]
    ts = grid(t_end)
    direction = model.first_direction(spec["x0"], 0.0)
    y = np.array([spec["x0"], 0.0, model.posture(direction)])
    t, out, nfev, steps = 0.0, [], 0, 0
    while True:
        event = lambda t, y: y[1]  # noqa: E731
        event.terminal = True
        event.direction = -direction  # ẋ leaves the sign of this swing
        todo = ts[ts > (out[-1][0] if out else -1.0) + 1e-12]
        sol = solve_ivp(model.rhs, (t, t_end), y, method=method, t_eval=todo, events=event,
                        rtol=rtol, atol=atol)
        nfev += sol.nfev
        for tk, xk in zip(sol.t, sol.y[0]):
            out.append((tk, xk))
        if sol.status != 1:
            break
        t = sol.t_events[0][0]
        ye = sol.y_events[0][0]
        new = model.departure(ye[0], direction)
        if new is None:  # the Filippov halt: the body stays at rest there
            for tk in ts[ts > out[-1][0] + 1e-12]:
                out.append((tk, ye[0]))
            break
        direction = new
        y = np.array([ye[0], 0.0, model.posture(direction)])
    x = np.array([p[1] for p in out])
    return {"positions": x[:, None], "nfev": nfev}


def whirl_initial(omega, initial):
    """Relative position and velocity of the body (eq. 30; whirl::relative_velocity)."""
    theta, theta_dot, zeta, zeta_dot = initial
    st, ct, sa, ca = math.sin(theta), math.cos(theta), math.sin(zeta), math.cos(zeta)
    r = LEG * np.array([st * ca, st * sa, -ct])
    azimuth_dot = omega + zeta_dot
    v = LEG * np.array([ct * ca * theta_dot - st * sa * azimuth_dot,
                        ct * sa * theta_dot + st * ca * azimuth_dot,
                        st * theta_dot])
    return r, v


def solve_whirl(name, method, rtol=RTOL, atol=ATOL):
    """The Cartesian formulation of src/model/whirl.rs; samples the body's position."""
    omega, initial, t_end = WHIRL[name]
    w2 = omega * omega

    def rhs(t, y):
        px, py = PIVOT_RADIUS * math.cos(omega * t), PIVOT_RADIUS * math.sin(omega * t)
        ax, ay, az = w2 * px, w2 * py, -G
        lam = -(y[3] * y[3] + y[4] * y[4] + y[5] * y[5] + y[0] * ax + y[1] * ay + y[2] * az) / (
            y[0] * y[0] + y[1] * y[1] + y[2] * y[2])
        return [y[3], y[4], y[5], ax + lam * y[0], ay + lam * y[1], az + lam * y[2]]

    r, v = whirl_initial(omega, initial)
    ts = grid(t_end)
    sol = solve_ivp(rhs, (0.0, t_end), np.concatenate([r, v]), method=method, t_eval=ts,
                    rtol=rtol, atol=atol)
    pivot = PIVOT_RADIUS * np.stack([np.cos(omega * sol.t), np.sin(omega * sol.t),
                                     np.zeros_like(sol.t)], axis=1)
    return {"positions": sol.y[:3].T + pivot, "nfev": sol.nfev}


def web_anchors():
    """Eq. (35): the regular triangle with one strand straight up (StrandWeb::regular)."""
    p = WEB_L0 + WEB_STRETCH
    return [(p * math.cos(math.pi / 2 + 2 * math.pi * j / 3),
             p * math.sin(math.pi / 2 + 2 * math.pi * j / 3)) for j in (1, 2, 3)]


def solve_vibrate(name, method, rtol=RTOL, atol=ATOL):
    """Eq. (15) with restarts at every slack/taut transition, as src/model/vibrate.rs."""
    (x0, vx0, y0, vy0), t_end = VIBRATE[name]
    anchors = web_anchors()

    def rhs(t, s):
        fx = fy = 0.0
        for zx, zy in anchors:
            length = math.hypot(zx - s[0], zy - s[1])
            tension = K_STRAND * max(length - WEB_L0, 0.0)
            if tension > 0.0:
                fx += tension * (zx - s[0]) / length
                fy += tension * (zy - s[1]) / length
        return [s[2], s[3], fx / SPIDER_MASS, fy / SPIDER_MASS]

    def gap(j):
        zx, zy = anchors[j]
        return lambda t, s: math.hypot(zx - s[0], zy - s[1]) - WEB_L0

    ts = grid(t_end)
    state = np.array([x0, y0, vx0, vy0])
    signs = [math.copysign(1.0, gap(j)(0.0, state)) for j in range(3)]
    t, times, points, nfev = 0.0, [], [], 0
    while True:
        events = []
        for j in range(3):
            e = gap(j)
            e.terminal = True
            e.direction = -signs[j]
            events.append(e)
        todo = ts[ts > (times[-1] if times else -1.0) + 1e-12]
        sol = solve_ivp(rhs, (t, t_end), state, method=method, t_eval=todo, events=events,
                        rtol=rtol, atol=atol)
        nfev += sol.nfev
        times.extend(sol.t)
        points.extend(sol.y[:2].T)
        if sol.status != 1:
            break
        hits = [(te[0], j) for j, te in enumerate(sol.t_events) if len(te)]
        t, j = min(hits)
        state = sol.y_events[j][0]
        signs[j] = -signs[j]
    return {"positions": np.array(points), "nfev": nfev}


def scipy_case(name, method, rtol=RTOL, atol=ATOL):
    if name in SHAKE:
        return solve_shake(name, method, rtol, atol)
    if name in WHIRL:
        return solve_whirl(name, method, rtol, atol)
    return solve_vibrate(name, method, rtol, atol)


# The work–precision tolerances of scipy's DOP853, as the compiled peers' (benches/peers.rs).
PEER_RTOLS = [1e-6, 1e-8, 1e-10, 1e-12]

# The solvers of the work–precision tables, by their id in webdyn.json.
DRIVERS = {
    "webdyn": "webdyn `ode::integrate`",
    "de-dop853": "`differential-equations` DOP853",
    "de-rkv989e": "`differential-equations` Verner 9(8) (rkv989e)",
    "ode_solvers-dop853": "`ode_solvers` Dop853",
    "scipy-dop853": "scipy DOP853",
}


# ---------------------------------------------------------------------------------------
# MuJoCo models.
# ---------------------------------------------------------------------------------------

# The whirl's pivot: the end of an arm of radius b on a hinge about z with an armature
# (rotor inertia) of ARM_ARMATURE kg m², spun up to ω and left free. The leg's pull
# changes ω by ~ m b² ω t / I: ~1e-12 relative over 20 s, far below every error measured,
# and unlike a mocap body (teleported each step, zero velocity in the dynamics) the pivot's
# motion then enters the equations exactly. The leg is a ball joint; the body is a point
# mass ℓ below it with inertia 1e-8 m ℓ², as in the webdyn engine.
WHIRL_MASS = 1.0
ARM_ARMATURE = 1e9
POINT_INERTIA_RATIO = 1e-12


def whirl_xml(integrator, dt):
    inertia = POINT_INERTIA_RATIO * WHIRL_MASS * LEG * LEG
    return f"""
<mujoco model="whirl">
  <option timestep="{dt!r}" integrator="{integrator}" gravity="0 0 {-G!r}">
    <flag contact="disable" constraint="disable"/>
  </option>
  <worldbody>
    <body name="arm">
      <joint name="drive" type="hinge" axis="0 0 1" armature="{ARM_ARMATURE!r}"/>
      <inertial pos="0 0 0" mass="1e-3" diaginertia="1e-9 1e-9 1e-9"/>
      <body name="leg" pos="{PIVOT_RADIUS!r} 0 0">
        <joint name="leg" type="ball"/>
        <inertial pos="0 0 {-LEG!r}" mass="{WHIRL_MASS!r}"
                  diaginertia="{inertia!r} {inertia!r} {inertia!r}"/>
        <site name="body" pos="0 0 {-LEG!r}"/>
      </body>
    </body>
  </worldbody>
</mujoco>"""


def whirl_state(omega, initial):
    """qpos = (arm angle, leg quaternion), qvel = (ω, leg angular velocity in its frame)."""
    theta, theta_dot, zeta, zeta_dot = initial
    st, ct, sz, cz = math.sin(theta), math.cos(theta), math.sin(zeta), math.cos(zeta)
    # The rotation taking the leg's rest direction (0, 0, −1) to d = (sθ cζ, sθ sζ, −cθ):
    # angle θ about (sin ζ, −cos ζ, 0).
    quat = np.array([math.cos(theta / 2), math.sin(theta / 2) * sz,
                     -math.sin(theta / 2) * cz, 0.0])
    d = np.array([st * cz, st * sz, -ct])
    phi_dot = omega + zeta_dot
    d_dot = np.array([ct * cz * theta_dot - st * sz * phi_dot,
                      ct * sz * theta_dot + st * cz * phi_dot, st * theta_dot])
    spin = np.cross(d, d_dot)  # the leg's angular velocity, none about itself
    relative = spin - np.array([0.0, 0.0, omega])  # minus the arm's (world frame, t = 0)
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, quat)
    local = rot.reshape(3, 3).T @ relative
    return np.concatenate([[0.0], quat]), np.concatenate([[omega], local])


def web_xml(integrator, dt):
    sites = "\n".join(f'    <site name="z{j}" pos="{x!r} {y!r} 0"/>'
                      for j, (x, y) in enumerate(web_anchors()))
    # One-sided strands: spatial tendons with a dead-band spring, springlength = [0, ℓ₀]:
    # no force while 0 ≤ length ≤ ℓ₀ (slack), k (length − ℓ₀) pulling beyond — eq. (2).
    tendons = "\n".join(
        f'    <spatial name="s{j}" stiffness="{K_STRAND!r}" springlength="0 {WEB_L0!r}">'
        f'<site site="z{j}"/><site site="spider"/></spatial>' for j in range(3))
    return f"""
<mujoco model="three-string web">
  <option timestep="{dt!r}" integrator="{integrator}" gravity="0 0 0">
    <flag contact="disable" constraint="disable"/>
  </option>
  <worldbody>
{sites}
    <body name="spider">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="y" type="slide" axis="0 1 0"/>
      <inertial pos="0 0 0" mass="{SPIDER_MASS!r}" diaginertia="1e-9 1e-9 1e-9"/>
      <site name="spider" pos="0 0 0"/>
    </body>
  </worldbody>
  <tendon>
{tendons}
  </tendon>
</mujoco>"""


def mujoco_case(scene, integrator, dt, repeats):
    """Step MuJoCo over the scene; returns positions at the 1 ms grid and the timing."""
    if scene in WHIRL:
        omega, initial, t_end = WHIRL[scene]
        model = mujoco.MjModel.from_xml_string(whirl_xml(integrator, dt))
        qpos, qvel = whirl_state(omega, initial)
    else:
        (x0, vx0, y0, vy0), t_end = VIBRATE[scene]
        model = mujoco.MjModel.from_xml_string(web_xml(integrator, dt))
        qpos, qvel = np.array([x0, y0]), np.array([vx0, vy0])
    data = mujoco.MjData(model)
    # Steps up to 1 ms divide the sample spacing; longer ones are multiples of it, and the
    # error is then taken at every step, on every `stride`-th sample of the reference.
    per_sample, stride = max(1, round(SAMPLE_DT / dt)), max(1, round(dt / SAMPLE_DT))
    assert abs(per_sample * dt - stride * SAMPLE_DT) < 1e-15, "a step of 1 ms / n or n ms"
    samples = (len(grid(t_end)) - 1) // stride + 1
    site = model.site("body" if scene in WHIRL else "spider").id

    def reset():
        mujoco.mj_resetData(model, data)
        data.qpos[:] = qpos
        data.qvel[:] = qvel
        mujoco.mj_forward(model, data)

    # The trajectory, sample by sample (positions need mj_kinematics after mj_step: the
    # step's own kinematics are those of the state it started from).
    reset()
    positions = np.empty((samples, 3))
    positions[0] = data.site_xpos[site]
    for k in range(1, samples):
        mujoco.mj_step(model, data, nstep=per_sample)
        mujoco.mj_kinematics(model, data)
        positions[k] = data.site_xpos[site]
    # The cost: the same steps in one call, inside MuJoCo's C loop (no Python per step,
    # no sampling: the least MuJoCo can take).
    steps = per_sample * (samples - 1)
    times = []
    for _ in range(repeats):
        reset()
        start = time.perf_counter()
        mujoco.mj_step(model, data, nstep=steps)
        times.append(time.perf_counter() - start)
    return {"positions": positions[:, :2] if scene in VIBRATE else positions,
            "stride": stride, "steps": steps, "seconds": statistics.median(times)}


def beads_xml(integrator, dt, net):
    """The bead network of benches/engine_step/bead_network.rs: side² beads on the lattice,
    each on three slide joints, a one-sided strand (a dead-band spatial tendon, as the web's)
    to each lattice neighbour and from each rim bead to its anchor; no gravity."""
    side, a = net["side"], net["spacing"]
    l0, k, m = net["natural_fraction"] * a, net["stiffness"], net["bead_mass"]
    origin = -0.5 * a * (side - 1)
    at = lambda i, j: (origin + a * i, origin + a * j)  # noqa: E731
    bodies, anchors, tendons = [], [], []
    for j in range(side):
        for i in range(side):
            x, y = at(i, j)
            bodies.append(
                f'<body name="b{i}_{j}" pos="{x!r} {y!r} 0">'
                '<joint type="slide" axis="1 0 0"/><joint type="slide" axis="0 1 0"/>'
                '<joint type="slide" axis="0 0 1"/>'
                f'<inertial pos="0 0 0" mass="{m!r}" diaginertia="1e-12 1e-12 1e-12"/>'
                f'<site name="s{i}_{j}"/></body>')
            ends = []
            if i + 1 < side:
                ends.append(f"s{i + 1}_{j}")
            if j + 1 < side:
                ends.append(f"s{i}_{j + 1}")
            for (di, dj, on) in [(-1, 0, i == 0), (1, 0, i + 1 == side),
                                 (0, -1, j == 0), (0, 1, j + 1 == side)]:
                if on:
                    name = f"a{i}_{j}_{di}_{dj}"
                    anchors.append(f'<site name="{name}" pos="{x + di * a!r} {y + dj * a!r} 0"/>')
                    ends.append(name)
            for other in ends:
                tendons.append(f'<spatial stiffness="{k!r}" springlength="0 {l0!r}">'
                               f'<site site="{other}"/><site site="s{i}_{j}"/></spatial>')
    return f"""
<mujoco model="bead network">
  <option timestep="{dt!r}" integrator="{integrator}" gravity="0 0 0">
    <flag contact="disable" constraint="disable"/>
  </option>
  <worldbody>
{chr(10).join(anchors)}
{chr(10).join(bodies)}
  </worldbody>
  <tendon>
{chr(10).join(tendons)}
  </tendon>
</mujoco>"""


def mujoco_beads(net, integrator, repeats):
    """MuJoCo's time per step on the bead network (the centre bead lifted, as webdyn's)."""
    model = mujoco.MjModel.from_xml_string(beads_xml(integrator, net["dt"], net))
    data = mujoco.MjData(model)
    side = net["side"]
    centre = model.body(f"b{side // 2}_{side // 2}").jntadr[0]
    times = []
    for _ in range(repeats):
        mujoco.mj_resetData(model, data)
        data.qpos[centre + 2] = net["lift"]
        start = time.perf_counter()
        mujoco.mj_step(model, data, nstep=net["steps"])
        times.append(time.perf_counter() - start)
    return {"seconds": statistics.median(times), "tendons": model.ntendon, "dofs": model.nv}


# ---------------------------------------------------------------------------------------
# References, errors, the table.
# ---------------------------------------------------------------------------------------

def read_positions(path, scene):
    """Positions from a webdyn CSV: x (shake), x, y, z (whirl) or x, y (vibrate)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = ["x"] if scene in SHAKE else (["x", "y", "z"] if scene in WHIRL else ["x", "y"])
    return np.array([[float(r[c]) for c in cols] for r in rows])


def max_error(positions, reference):
    n = min(len(positions), len(reference))
    if len(positions) != len(reference):
        print(f"warning: {len(positions)} samples against {len(reference)}", file=sys.stderr)
    return float(np.max(np.linalg.norm(positions[:n] - reference[:n], axis=1)))


def timed(function, repeats):
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    result["seconds"] = statistics.median(times)
    return result


def fmt_time(seconds):
    if seconds >= 1.0:
        return f"{seconds:.2f} s"
    if seconds >= 1e-3:
        return f"{seconds * 1e3:.3g} ms"
    return f"{seconds * 1e6:.3g} µs"


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--work", type=Path, required=True,
                        help="directory with webdyn.json and the CSVs run.sh wrote")
    parser.add_argument("--out", type=Path, required=True, help="the Markdown to write")
    parser.add_argument("--command", required=True, help="the command that made it")
    parser.add_argument("--smoke", action="store_true", help="one scene per peer, once")
    args = parser.parse_args()
    webdyn = json.loads((args.work / "webdyn.json").read_text())
    repeats = 1 if args.smoke else 3

    def reference(scene):
        return read_positions(args.work / f"ref-{scene}.csv", scene)

    # --- ODE: webdyn against scipy --------------------------------------------------
    ode_rows = []
    scenes = ["fig4b"] if args.smoke else list(SHAKE) + list(WHIRL) + list(VIBRATE)
    methods = ["DOP853"] if args.smoke else ["DOP853", "Radau", "LSODA"]
    for scene in scenes:
        ref = reference(scene)
        ours = webdyn["ode"][scene]
        ours_err = max_error(read_positions(args.work / f"ode-{scene}.csv", scene), ref)
        ode_rows.append((scene, "webdyn `ode::integrate`", ours["seconds"],
                         ours["rhs_evaluations"], ours["steps"], ours_err, 1.0))
        ode_rows.append((scene, "webdyn model `solve`", ours["solve_seconds"],
                         ours["rhs_evaluations"], ours["steps"], ours_err, 1.0))
        for method in methods:
            r = timed(lambda: scipy_case(scene, method), 1 if method != "DOP853" else repeats)
            err = max_error(r["positions"], ref)
            ode_rows.append((scene, f"scipy {method}", r["seconds"], r["nfev"], None, err,
                             r["seconds"] / ours["seconds"]))
            print(f"ode {scene} {method}: {fmt_time(r['seconds'])}, {r['nfev']} RHS, "
                  f"error {err:.2e} m", file=sys.stderr)

    # --- Work–precision: scipy's DOP853 over the peers' tolerances ----------------------
    wp = {}
    for scene in scenes:
        ref = reference(scene)
        points = list(webdyn["ode"][scene]["work_precision"])
        for rtol in ([RTOL] if args.smoke else PEER_RTOLS):
            r = timed(lambda: scipy_case(scene, "DOP853", rtol, rtol * 1e-2), repeats)
            err = max_error(r["positions"], ref)
            points.append({"driver": "scipy-dop853", "rtol": rtol, "atol": rtol * 1e-2,
                           "seconds": r["seconds"], "steps": None,
                           "rhs_evaluations": r["nfev"], "error": err, "complete": True})
            print(f"wp {scene} scipy DOP853 {rtol:g}: {fmt_time(r['seconds'])}, "
                  f"error {err:.2e} m", file=sys.stderr)
        wp[scene] = points

    # --- Engine: webdyn against MuJoCo --------------------------------------------------
    eng_rows = []
    eng_scenes = ["fig4b"] if args.smoke else ["fig4a", "fig4b", "fig4c", "fig5a"]
    mujoco_steps = {
        "Euler": [1e-3] if args.smoke else [1e-3, 5e-4, 2.5e-4, 1.25e-4],
        "RK4": [1e-3] if args.smoke else [8e-3, 4e-3, 2e-3, 1e-3, 5e-4],
    }
    for scene in eng_scenes:
        ref = reference(scene)
        for run in webdyn["engine"].get(scene, []):
            err = max_error(read_positions(args.work / run["csv"], scene), ref)
            eng_rows.append((scene, "webdyn engine", run["dt"], run["steps"], run["seconds"], err))
        for integrator in ["Euler", "RK4"]:
            for dt in mujoco_steps[integrator]:
                r = mujoco_case(scene, integrator, dt, repeats)
                err = max_error(r["positions"], ref[:: r["stride"]])
                eng_rows.append((scene, f"MuJoCo {integrator}", dt, r["steps"], r["seconds"], err))
                print(f"mujoco {scene} {integrator} {dt}: {fmt_time(r['seconds'])}, "
                      f"error {err:.2e} m", file=sys.stderr)

    net = webdyn["beads"]
    bead_rows = [("webdyn engine (rapier)", net["seconds"], None)]
    for integrator in ["Euler", "RK4"]:
        r = mujoco_beads(net, integrator, repeats)
        bead_rows.append((f"MuJoCo {integrator}", r["seconds"], r))
        print(f"mujoco beads {integrator}: {fmt_time(r['seconds'])} for {net['steps']} steps",
              file=sys.stderr)

    write_report(args, webdyn, ode_rows, eng_rows, wp, bead_rows)


def equal_accuracy(eng_rows):
    """Per scene: MuJoCo RK4 at each step against the cheapest webdyn engine run at least as
    accurate (interpolated in log error / log cost between the measured steps)."""
    out = []
    for scene in dict.fromkeys(r[0] for r in eng_rows):
        ours = sorted((r for r in eng_rows if r[0] == scene and r[1] == "webdyn engine"),
                      key=lambda r: r[4])
        for r in (r for r in eng_rows if r[0] == scene and r[1] == "MuJoCo RK4"):
            target = r[5]
            good = [o for o in ours if o[5] <= target]
            if good:
                o = good[0]
                out.append((scene, r[2], target, r[4], o[2], o[5], o[4], r[4] / o[4]))
            else:
                out.append((scene, r[2], target, r[4], None, None, None, None))
    return out


def webdyn_time_at(points, error):
    """webdyn's time to reach `error` (m): log–log interpolation between its two
    work–precision points that bracket it (errors and times of neighbouring tolerances);
    None when every webdyn run is less accurate, its cheapest run's time when every one is
    more accurate."""
    ours = sorted((p for p in points if p["driver"] == "webdyn" and p["complete"]),
                  key=lambda p: -p["error"])  # loosest first
    if not ours or error < ours[-1]["error"]:
        return None
    if error >= ours[0]["error"]:
        return min(p["seconds"] for p in ours)
    for a, b in zip(ours, ours[1:]):
        if a["error"] >= error >= b["error"]:
            if a["error"] == b["error"]:
                return min(a["seconds"], b["seconds"])
            w = (math.log(a["error"]) - math.log(error)) / (math.log(a["error"])
                                                            - math.log(b["error"]))
            return math.exp((1 - w) * math.log(a["seconds"]) + w * math.log(b["seconds"]))
    return None


def cheapest_as_accurate(points, error):
    """The cheapest webdyn run whose error is at most `error` (no interpolation)."""
    good = [p for p in points if p["driver"] == "webdyn" and p["complete"]
            and p["error"] <= error]
    return min(good, key=lambda p: p["seconds"]) if good else None


def work_precision_lines(wp):
    lines = [
        "## Work–precision: webdyn against the compiled peers and scipy",
        "",
        "The same right-hand sides (the model's own closures; scipy's transcribed), the same "
        "1 ms grid from each solver's dense output, the same events (shake and web: restarts "
        "at every turning point and slack/taut transition, located on the dense output), "
        "over a range of tolerances (atol = rtol × 1e-2). webdyn: `ode::integrate` (its "
        "driver of the Verner 9(8) tableau) at half decades from 1e-6 to 1e-12; "
        "`differential-equations`' own driver (`solve_ode`) of its DOP853 and of its Verner "
        "9(8) `rkv989e` (the tableau webdyn drives), its dense output read through a "
        "`Solout` (benches/peers/drivers.rs: its `EventSolout` skips the first step and "
        "cannot switch the shake's leg angle); `ode_solvers`' Dop853 (its dense output on the "
        "grid; it has no event location, so it runs the whirl, and the web straight through "
        "its slack/taut transitions, and not the shake); scipy `solve_ivp` DOP853 — at "
        "decades from 1e-6 to 1e-12. Compiled times are criterion medians (10 samples of "
        "1 s), scipy's the median of 3 runs. Error: the largest position error over the "
        "grid against the rtol = 1e-13 reference.",
        "",
        "| scene | solver | rtol | wall time | RHS evaluations | steps | max error (m) |",
        "|---|---|---|---|---|---|---|",
    ]
    order = list(DRIVERS)
    for scene, points in wp.items():
        for p in sorted(points, key=lambda p: (order.index(p["driver"]), -p["rtol"])):
            err = f"{p['error']:.1e}" + ("" if p["complete"] else " (failed)")
            lines.append(f"| {scene} | {DRIVERS[p['driver']]} | {p['rtol']:.3g} | "
                         f"{fmt_time(p['seconds'])} | {p['rhs_evaluations']} | "
                         f"{p['steps'] if p['steps'] is not None else ''} | {err} |")
    lines += [
        "",
        "### At equal accuracy",
        "",
        "For every peer run: webdyn's time to the same error, interpolated log–log between "
        "the two webdyn tolerances whose errors bracket it (and, in brackets, the cheapest "
        "webdyn run at least as accurate, no interpolation), and the peer's time over "
        "webdyn's. Aim: ≥ 1.5× for every compiled peer, ≥ 300× for scipy.",
        "",
        "| scene | solver | rtol | its error (m) | its time | webdyn at that error | "
        "peer / webdyn (interpolated) | peer / webdyn (cheapest as accurate) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    summary = {}
    for scene, points in wp.items():
        for p in points:
            if p["driver"] == "webdyn" or not p["complete"]:
                continue
            t = webdyn_time_at(points, p["error"])
            c = cheapest_as_accurate(points, p["error"])
            ratio = p["seconds"] / t if t else None
            ratio_c = p["seconds"] / c["seconds"] if c else None
            if ratio:
                summary.setdefault((scene, p["driver"]), []).append(ratio)
            interpolated = f"{ratio:.2f}×" if ratio else ""
            cheapest = f"{ratio_c:.2f}× (rtol {c['rtol']:.3g})" if c else ""
            lines.append(
                f"| {scene} | {DRIVERS[p['driver']]} | {p['rtol']:.3g} | {p['error']:.1e} | "
                f"{fmt_time(p['seconds'])} | {fmt_time(t) if t else 'none as accurate'} | "
                f"{interpolated} | {cheapest} |")
    lines += [
        "",
        "Smallest and largest ratio over each peer's tolerances (interpolated):",
        "",
        "| scene | " + " | ".join(DRIVERS[d] for d in order[1:]) + " |",
        "|---|" + "---|" * (len(order) - 1),
    ]
    for scene in wp:
        cells = []
        for d in order[1:]:
            r = summary.get((scene, d))
            cells.append(f"{min(r):.2f}–{max(r):.2f}×" if r else "—")
        lines.append(f"| {scene} | " + " | ".join(cells) + " |")
    lines.append("")
    return lines


def write_report(args, webdyn, ode_rows, eng_rows, wp, bead_rows):
    lines = [
        "# Benchmarks: webdyn beside scipy and MuJoCo",
        "",
        "Made by one run of",
        "",
        "```",
        args.command,
        "```",
        "",
        f"on {webdyn['machine']} ({platform.python_implementation()} "
        f"{platform.python_version()}, scipy {scipy.__version__}, numpy {np.__version__}, "
        f"mujoco {mujoco.__version__}; webdyn {webdyn['version']}, release profile). The CPU "
        "is shared with other work, so absolute times wander by tens of per cent between "
        "runs; the ratios, measured in the same run, are the figures to read.",
        "",
        "Errors are the largest position error over the whole run on the 1 ms sample grid "
        "against the webdyn ODE at rtol = 1e-13, atol = 1e-15 (the reference CSVs "
        "benches/peers.rs wrote with webdyn's CSV writer). webdyn times are medians of repeated in-process runs "
        "(benches/peers.rs: the model's `solve` or the engine's `run`, sampling every 1 ms "
        "included); scipy times are medians of 3 runs of `solve_ivp` (Radau and LSODA: one "
        "run) with `t_eval` on the same 1 ms grid; MuJoCo times are medians of 3 runs of "
        "`mj_step(model, data, nstep=N)` over the whole horizon — its C loop alone, no "
        "Python per step and no sampling, so the least MuJoCo can take.",
        "",
        "## ODE: webdyn against scipy `solve_ivp` at rtol = 1e-10, atol = 1e-12",
        "",
        "Same equations (transcribed from src/model/ into benches/peers/peers.py), same "
        "tolerance, same 1 ms output grid, and the same event handling: scipy restarts at "
        "each turning point (shake) and each slack/taut transition (web) through terminal "
        "events, as webdyn does.",
        "",
        "`ode::integrate` is the work `solve_ivp` does (the model's right-hand side "
        "integrated to the 1 ms grid, events located and acted on) and the ratios are to "
        "it; the model's `solve` adds building the trajectory from the integrator's states "
        "(the whirl's samples keep the state and compute their angles and pivot only when "
        "a sink or a measure asks: docs/benchmarks.md, \"Samples on demand\").",
        "",
        "| scene | solver | wall time | RHS evaluations | steps | max error (m) | time / webdyn `integrate` |",
        "|---|---|---|---|---|---|---|",
    ]
    for scene, solver, seconds, nfev, steps, err, ratio in ode_rows:
        lines.append(f"| {scene} | {solver} | {fmt_time(seconds)} | {nfev} | "
                     f"{steps if steps is not None else ''} | {err:.1e} | "
                     f"{'' if solver.startswith('webdyn') else f'{ratio:.0f}×'} |")
    lines += [""] + work_precision_lines(wp)
    lines += [
        "",
        "## Engine: webdyn (rapier) against MuJoCo",
        "",
        "The whirl in MuJoCo: the pivot is the end of an arm of radius b on a hinge about z "
        f"with an armature of {ARM_ARMATURE:g} kg m², spun to ω and left free (the leg's "
        "pull changes ω by about 1e-12 relative over 20 s; a mocap pivot would be teleported "
        "each step with zero velocity in the dynamics), the leg a ball joint, the body a "
        f"point mass ℓ below it (m = {WHIRL_MASS:g} kg, inertia {POINT_INERTIA_RATIO:g} mℓ²: the "
        "whirl does not depend on the mass, MuJoCo refuses inertias below 1e-15 kg m², and "
        "at webdyn's engine's 1e-8 mℓ² the physical-pendulum correction alone gave RK4 a "
        "2e-8 m floor); "
        "no contacts or constraints. The three-string web: the spider on two slide joints "
        "(x, y), each strand a spatial tendon from its anchor site to the spider with a "
        "dead-band spring, `springlength=\"0 ℓ₀\"`: no force while slack (length ≤ ℓ₀), "
        "k(length − ℓ₀) pulling when stretched — the one-sided strand of eq. (2). MuJoCo's "
        "`Euler` is its semi-implicit Euler; `RK4` is the classical fourth-order method. "
        "webdyn's engine is rapier with the leapfrog start (second order).",
        "",
        "| scene | solver | step (ms) | steps | wall time | µs / step | max error (m) |",
        "|---|---|---|---|---|---|---|",
    ]
    for scene, solver, dt, steps, seconds, err in eng_rows:
        lines.append(f"| {scene} | {solver} | {dt * 1e3:g} | {steps} | {fmt_time(seconds)} | "
                     f"{seconds / steps * 1e6:.2f} | {err:.1e} |")
    lines += [
        "",
        "### At equal accuracy",
        "",
        "For each MuJoCo RK4 run, the cheapest webdyn engine run in the table above whose "
        "error is at most MuJoCo's, and the ratio of their wall times.",
        "",
        "| scene | MuJoCo RK4 step (ms) | its error (m) | its time | webdyn step (ms) | "
        "webdyn error (m) | webdyn time | MuJoCo / webdyn |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for scene, mdt, merr, mt, wdt, werr, wt, ratio in equal_accuracy(eng_rows):
        if wdt is None:
            lines.append(f"| {scene} | {mdt * 1e3:g} | {merr:.1e} | {fmt_time(mt)} | "
                         "none as accurate | | | |")
        else:
            lines.append(f"| {scene} | {mdt * 1e3:g} | {merr:.1e} | {fmt_time(mt)} | "
                         f"{wdt * 1e3:g} | {werr:.1e} | {fmt_time(wt)} | {ratio:.1f}× |")
    net = webdyn["beads"]
    lines += [
        "",
        "### The bead network: cost per step",
        "",
        f"benches/engine_step/bead_network.rs: {net['beads']} beads ({net['side']} × "
        f"{net['side']}, spacing {net['spacing'] * 1e3:g} mm, {net['bead_mass']:g} kg each) on "
        f"{net['strands']} one-sided strands (k = {net['stiffness']:.4g} N/m, natural length "
        f"{net['natural_fraction']:g} of the spacing, so taut), the rim tied to anchors, the "
        f"centre bead lifted {net['lift'] * 1e3:g} mm; {net['steps']} steps of "
        f"{net['dt'] * 1e3:g} ms. webdyn: criterion's median (the network's construction "
        "outside the timing); MuJoCo: each bead on three slide joints, each strand a "
        "dead-band spatial tendon as in the web above, `mj_step(nstep)` median of 3. A cost "
        "comparison only (no reference solution for the network).",
        "",
        "| solver | wall time | µs / step | µs / step / bead |",
        "|---|---|---|---|",
    ]
    for solver, seconds, _ in bead_rows:
        per = seconds / net["steps"] * 1e6
        lines.append(f"| {solver} | {fmt_time(seconds)} | {per:.1f} | "
                     f"{per / net['beads']:.3f} |")
    lines.append("")
    write_between_markers(args.out, "\n".join(lines))
    print(f"wrote {args.out}", file=sys.stderr)


BEGIN = "<!-- BEGIN benches/peers/run.sh: everything up to END is generated -->"
END = "<!-- END benches/peers/run.sh -->"


def write_between_markers(path, generated):
    """Replace what lies between the markers, keeping the hand-written text around them
    (the profiles and their reading), or write a new file."""
    block = f"{BEGIN}\n{generated}\n{END}\n"
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.exists():
        text = path.read_text()
        if BEGIN in text and END in text:
            head, rest = text.split(BEGIN, 1)
            tail = rest.split(END, 1)[1].lstrip("\n")
            path.write_text(head + block + ("\n" + tail if tail else ""))
            return
    path.write_text(block)


if __name__ == "__main__":
    main()
