"""The external crank-slider loop: a host that drives the thermoflex rod FMU by hand (FMI 2.0
Model Exchange through fmpy's FMU2Model) and closes the spatial slider-crank around it.

    python examples/external_loop.py path/to/rod.fmu [SCENE.toml] [END_TIME]

The FMU is the free connecting rod (FFRF body): forces and moments at its two interface
markers go in, marker kinematics come out. The host owns

* the driven crank: φ = Ω t about the global x axis, pin at (0, −r sin φ, r cos φ);
* the slider: its own states x_s, v_s on the rail y = −e, z = 0, mass from the scene (half
  the rod mass by default);
* stiff spring-damper joints in place of the mechanism's joints: a 3D spring-damper between
  marker 1 and the pin (spherical joint); a 3D one between marker 2 and the slider point and
  a rotational one on the universal joint's constraint g = a_rod · z (a_rod the rod-side
  cross axis, the rod's body y at t = 0), which holds the rod's spin about its own axis.

FMU states and slider states are integrated together by an L-stable two-stage SDIRK
(γ = 1 − 1/√2) with modified Newton on a finite-difference Jacobian (numpy only).

A joint of stiffness k carrying force F stretches by F/k; that is how far the loop may stray
from the rigid joints of the monolithic solver (see tests/python/test_external_loop.py).
"""

import math
from ctypes import POINTER, c_double
import pathlib
import sys
import time
import tomllib

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model

GAMMA = 1.0 - 1.0 / math.sqrt(2.0)


def _ptr(a):
    """A float64 numpy array as the fmi2Real* fmpy's low-level calls take."""
    return a.ctypes.data_as(POINTER(c_double))


class Scene:
    """The numbers of a slider-crank scene file the host needs."""

    def __init__(self, path):
        with open(path, "rb") as f:
            s = tomllib.load(f)
        mech = s["mechanism"]
        self.r = mech["crank_length"]
        self.omega = mech["crank_speed"]
        self.e = mech["offset"]
        body = s["body"]
        mesh, mat = body["mesh"], body["material"]
        self.t_ref = mat.get("reference_temperature", 293.15)
        if "slider_mass" in mech:
            self.slider_mass = mech["slider_mass"]
        elif mesh.get("kind") == "round_bar":
            rod_mass = mat["density"] * math.pi * mesh["radius"] ** 2 * mesh["length"]
            self.slider_mass = 0.5 * rod_mass
        else:
            raise ValueError(f"{path}: give mechanism.slider_mass (the rod is not a round_bar)")
        self.step = s.get("solver", {}).get("step", 1e-4)
        self.end_time = s.get("solver", {}).get("end_time", 0.2)
        self.gravity = s.get("loads", {}).get("gravity", [0.0, 0.0, 0.0])
        # Patch inputs: FMU variable name -> signal(t).
        self.patch_inputs = {}
        for p in body.get("patches", []):
            load = p["load"]
            kind, key = {"temperature": ("temperature", "temperature"), "heat_flux": ("flux", "flux"),
                         "convection": ("ambient", "ambient")}[load["kind"]]
            self.patch_inputs[f"patch.{p['name']}.{kind}"] = signal(load[key])

    def pin(self, t):
        s, c = math.sin(self.omega * t), math.cos(self.omega * t)
        return (np.array([0.0, -self.r * s, self.r * c]),
                np.array([0.0, -self.r * self.omega * c, -self.r * self.omega * s]))


def signal(spec):
    """A scene signal: a number or a {time, value} table (linear, held outside)."""
    if isinstance(spec, (int, float)):
        return lambda t: float(spec)
    ts, vs = spec["time"], spec["value"]
    return lambda t: float(np.interp(t, ts, vs))


def quat_from_matrix(a):
    """Euler parameters (scalar first) of a rotation matrix."""
    tr = a[0, 0] + a[1, 1] + a[2, 2]
    if tr > 0:
        s = 2.0 * math.sqrt(tr + 1.0)
        return np.array([0.25 * s, (a[2, 1] - a[1, 2]) / s, (a[0, 2] - a[2, 0]) / s, (a[1, 0] - a[0, 1]) / s])
    i = int(np.argmax([a[0, 0], a[1, 1], a[2, 2]]))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * math.sqrt(1.0 + a[i, i] - a[j, j] - a[k, k])
    q = np.zeros(4)
    q[0] = (a[k, j] - a[j, k]) / s
    q[1 + i] = 0.25 * s
    q[1 + j] = (a[j, i] + a[i, j]) / s
    q[1 + k] = (a[k, i] + a[i, k]) / s
    return q


class RodFMU:
    """The rod FMU driven by hand: value references by name, start values, the ME calls."""

    def __init__(self, fmu_path, unzipdir=None, name="rod"):
        self.md = read_model_description(fmu_path, validate=False)  # validation is test_fmu_validate.py's job
        self.unzipped = extract(fmu_path, unzipdir=unzipdir)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.name = name
        self.fmu = self._new()
        self.n = self.md.numberOfContinuousStates
        self.state_names = [d.variable.name[4:-1] for d in self.md.derivatives]  # der(x) -> x
        mk = lambda k, what, n: [self.vr[f"marker[{k}].{what}[{i}]"] for i in range(1, n + 1)]
        self.kin_vrs = [mk(k, "position", 3) + mk(k, "velocity", 3) + mk(k, "angular_velocity", 3)
                        + [self.vr[f"marker[{k}].rotation[{i},{j}]"] for i in (1, 2, 3) for j in (1, 2, 3)]
                        for k in (1, 2)]
        self.load_vrs = [mk(k, "force", 3) + mk(k, "moment", 3) for k in (1, 2)]
        self.instantiated = False

    def _new(self):
        return FMU2Model(guid=self.md.guid, unzipDirectory=self.unzipped,
                         modelIdentifier=self.md.modelExchange.modelIdentifier, instanceName=self.name)

    def start(self, start_values, inputs):
        """Instantiate, set the start values (parameters) and inputs, initialize, enter
        continuous-time mode."""
        if self.instantiated:
            self.fmu.terminate()
            self.fmu.freeInstance()  # fmpy also unloads the library here: load a fresh one
            self.fmu = self._new()
        self.fmu.instantiate()
        self.instantiated = True
        self.fmu.setupExperiment(startTime=0.0)
        for k, v in start_values.items():
            self.fmu.setReal([self.vr[k]], [float(v)])
        self.fmu.enterInitializationMode()
        for k, v in inputs.items():
            self.fmu.setReal([self.vr[k]], [float(v)])
        self.fmu.exitInitializationMode()
        info = self.fmu.newDiscreteStates()
        while info[0]:
            info = self.fmu.newDiscreteStates()
        self.fmu.enterContinuousTimeMode()

    def markers(self, t, x):
        self.fmu.setTime(t)
        xc = np.ascontiguousarray(x, dtype=float)
        self.fmu.setContinuousStates(_ptr(xc), self.n)
        out = []
        for vrs in self.kin_vrs:
            v = np.array(self.fmu.getReal(vrs))
            out.append((v[0:3], v[3:6], v[6:9], v[9:18].reshape(3, 3)))
        return out

    def get(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])


class ExternalLoop:
    """The crank, the slider and the joints around the rod FMU."""

    def __init__(self, rod, scene, k=1e8, given=None):
        """`given`: an initial state made elsewhere (the monolithic model's consistent one,
        as `thermoflex study` passes it), a dict with `start` (FMU start values by name),
        `slider` ([x_s, v_s]) and `rod_axis` (the universal joint's rod-side axis, global);
        without it the loop sets up its own (undeformed rod, rigid-body velocities)."""
        self.rod, self.scene = rod, scene
        m_s = scene.slider_mass
        self.k = k
        self.c = 2.0 * math.sqrt(k * m_s)  # critical for the slider mass; τ = c/k
        self.max_force = [0.0, 0.0]
        if given is None:
            self.initial_state()
        else:
            self.start_from(given["start"], given["slider"], np.array(given["rod_axis"], dtype=float))
        L = self.length
        self.k_rot = 1e-4 * k * L * L  # ~500× the torsional stiffness GJ/L of the default rod
        self.c_rot = self.k_rot * self.c / k

    def initial_state(self):
        """Rod from the pin (0, 0, r) to the slider (x_s(0), −e, 0), undeformed, body x along
        it, body y = z × u (the universal joint's rod-side axis), velocities from the crank
        speed (the monolithic model's consistent initial state)."""
        sc, rod = self.scene, self.rod
        # The FMU has g only when its body was reduced with gravity (loads.gravity given).
        g = dict(zip(["g[1]", "g[2]", "g[3]"], sc.gravity)) if "g[1]" in rod.vr else {}
        if not g and any(sc.gravity):
            raise SystemExit("the scene has gravity but the FMU has no g: its body was reduced without it")
        inputs0 = {k: f(0.0) for k, f in sc.patch_inputs.items()}
        # Marker 1's body position: read it with the identity pose.
        rod.start({**g, "theta0[1]": 1.0}, inputs0)
        x0 = np.array(rod.get(rod.state_names))
        (m0, _, _, _), (m1, _, _, _) = rod.markers(0.0, x0)
        self.length = L = float(np.linalg.norm(m1 - m0))
        x_s = math.sqrt(L * L - sc.e ** 2 - sc.r ** 2)
        pin, pin_v = sc.pin(0.0)
        slider = np.array([x_s, -sc.e, 0.0])
        u = (slider - pin) / L
        y = np.cross([0.0, 0.0, 1.0], u)
        y /= np.linalg.norm(y)
        a = np.column_stack([u, y, np.cross(u, y)])
        R0 = pin - a @ m0
        v_s = sc.e * sc.r * sc.omega / x_s  # ẋ_s = e r Ω cos φ / x_s at φ = 0
        v1 = np.array([v_s, 0.0, 0.0])
        w_perp = np.cross(u, v1 - pin_v) / L
        lever = np.cross(y, [0.0, 0.0, 1.0])  # ġ = ω · (a_rod × z) must vanish
        w = w_perp - (w_perp @ lever) / (u @ lever) * u
        R_dot = pin_v - np.cross(w, a @ m0)
        omega_body = a.T @ w
        q = quat_from_matrix(a)
        start = dict(g)
        for i in range(3):
            start[f"R0[{i + 1}]"] = R0[i]
            start[f"R_dot0[{i + 1}]"] = R_dot[i]
            start[f"omega0[{i + 1}]"] = omega_body[i]
        for i in range(4):
            start[f"theta0[{i + 1}]"] = q[i]
        self.start_from(start, (x_s, v_s), y)

    def start_from(self, start, slider, rod_axis):
        """Start the FMU from `start` (values by name), the slider from (x_s, v_s), with the
        universal joint's rod-side axis `rod_axis` (global, at t = 0)."""
        rod = self.rod
        rod.start(start, {k: f(0.0) for k, f in self.scene.patch_inputs.items()})
        self.y0 = np.concatenate([np.array(rod.get(rod.state_names)), [float(slider[0]), float(slider[1])]])
        (p0, _, _, _), (p1, _, _, rot1) = rod.markers(0.0, self.y0[:rod.n])
        self.length = float(np.linalg.norm(p1 - p0))
        self.axis_rod = rot1.T @ rod_axis  # rod-side cross axis in marker-2 axes
        self.theta = [i for i, n in enumerate(rod.state_names) if n.startswith("theta[")]
        nominals = np.zeros(rod.n)
        rod.fmu.getNominalsOfContinuousStates(_ptr(nominals), rod.n)
        self.scale = np.concatenate([nominals, [0.1, 1.0]])

    def rate(self, t, y, record=False):
        rod, sc, n = self.rod, self.scene, self.rod.n
        x_s, v_s = y[n], y[n + 1]
        pin, pin_v = sc.pin(t)
        targets = [(pin, pin_v), (np.array([x_s, -sc.e, 0.0]), np.array([v_s, 0.0, 0.0]))]
        f_slider = 0.0
        for m, ((p, v, w, rot), (tp, tv)) in enumerate(zip(rod.markers(t, y[:n]), targets)):
            force = -self.k * (p - tp) - self.c * (v - tv)
            moment = np.zeros(3)
            if m == 1:
                a_rod = rot @ self.axis_rod
                lever = np.cross(a_rod, [0.0, 0.0, 1.0])
                g = a_rod[2]
                moment = -(self.k_rot * g + self.c_rot * (w @ lever)) * lever
                f_slider = -force[0]
            if record:
                self.max_force[m] = max(self.max_force[m], float(np.linalg.norm(force)))
            rod.fmu.setReal(rod.load_vrs[m], list(force) + list(moment))
        for name, f in sc.patch_inputs.items():
            rod.fmu.setReal([rod.vr[name]], [f(t)])
        dx = np.zeros(rod.n)
        rod.fmu.getDerivatives(_ptr(dx), rod.n)
        return np.concatenate([dx, [v_s, f_slider / sc.slider_mass]])

    def jacobian(self, t, y):
        f0 = self.rate(t, y)
        jac = np.empty((len(y), len(y)))
        for j in range(len(y)):
            eps = 1e-7 * max(self.scale[j], abs(y[j]))
            yp = y.copy()
            yp[j] += eps
            jac[:, j] = (self.rate(t, yp) - f0) / eps
        return jac

    def sdirk_step(self, t, y, h, lu_solve):
        stages = []
        for c, a in ((GAMMA, []), (1.0, [1.0 - GAMMA])):
            base = y + sum(h * aj * kj for aj, kj in zip(a, stages))
            Y = base + (h * GAMMA * stages[-1] if stages else 0.0)
            for _ in range(12):
                k = self.rate(t + c * h, Y)
                delta = lu_solve(base + h * GAMMA * k - Y)
                Y = Y + delta
                worst = np.max(np.abs(delta) / self.scale)
                if not np.isfinite(worst):
                    return None
                if worst < 1e-9:
                    break
            else:
                return None
            stages.append(self.rate(t + c * h, Y))
        return Y

    def sample(self, t, y):
        self.rate(t, y, record=True)
        dy, dz, t_max, t_mean = self.rod.get(["body.midspan_deflection[1]", "body.midspan_deflection[2]",
                                              "body.T_max", "body.T_mean"])
        return [t, self.scene.omega * t, y[self.rod.n], dy, dz, t_max, t_mean]

    def run(self, end_time, h):
        """Integrate to end_time at step h; rows of (time, crank_angle, slider_position,
        rod_midspan_deflection_y/_z, rod_T_max, rod_T_mean), and the wall time."""
        t0 = time.perf_counter()
        y = self.y0.copy()
        rows = [self.sample(0.0, y)]
        steps = max(1, round(end_time / h))
        solve, age = None, 0
        for s in range(steps):
            t = s * h
            for attempt in range(2):
                if solve is None or age >= 20:
                    m = np.eye(len(y)) - h * GAMMA * self.jacobian(t, y)
                    inv = np.linalg.inv(m)  # small dense system; the inverse is the cheap LU here
                    solve, age = (lambda r, inv=inv: inv @ r), 0
                nxt = self.sdirk_step(t, y, h, solve)
                if nxt is not None:
                    break
                solve = None
            else:
                raise RuntimeError(f"Newton did not converge at t = {t} s")
            y, age = nxt, age + 1
            norm = math.sqrt(sum(y[i] ** 2 for i in self.theta))
            for i in self.theta:
                y[i] /= norm
            self.rod.fmu.completedIntegratorStep()
            rows.append(self.sample((s + 1) * h, y))
        return np.array(rows), time.perf_counter() - t0

    def close(self):
        self.rod.fmu.terminate()
        self.rod.fmu.freeInstance()


COLUMNS = ["time", "crank_angle", "slider_position", "rod_midspan_deflection_y", "rod_midspan_deflection_z",
           "rod_T_max", "rod_T_mean"]


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    repo = pathlib.Path(__file__).resolve().parents[1]
    scene_path = argv[2] if len(argv) > 2 else repo / "scenes" / "slider_crank_heated.toml"
    scene = Scene(scene_path)
    end = float(argv[3]) if len(argv) > 3 else 0.02
    loop = ExternalLoop(RodFMU(argv[1]), scene)
    rows, wall = loop.run(end, scene.step)
    loop.close()
    print(",".join(COLUMNS))
    for r in rows[:: max(1, len(rows) // 20)]:
        print(",".join(f"{v:.9g}" for v in r))
    print(f"# {len(rows) - 1} steps of {scene.step} s in {wall:.2f} s wall time; max joint forces "
          f"{loop.max_force[0]:.2f} N (pin), {loop.max_force[1]:.2f} N (slider)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
