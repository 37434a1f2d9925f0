"""The FMU path of `thermoflex study`: the external crank-slider loop of
examples/external_loop.py (the rod FMU driven through fmpy's FMU2Model, FMI 2.0 Model
Exchange; the host's crank, slider and stiff spring-damper joints), integrated by fmpy's
CVode (SUNDIALS, BDF with its dense direct solver on a difference-quotient Jacobian) at a
given relative tolerance instead of the example's fixed-step SDIRK.

    python examples/study_fmu_cvode.py ROD.fmu SCENE.toml --rtol 1e-4 --end-time 0.05 \
        --interval 8e-4 --out samples.csv [--summary summary.json] [--start start.json] \
        [--joint-stiffness 1e8]

Writes `--out`: one row per sample time k·interval (k = 0 … end/interval) with the columns
of the monolithic solver's samples (time, crank angle, slider position, mid-span deflection
y and z, elongation, T_max, T_mean), so the study compares them with the same error
function; and `--summary`: the CPU time of the integration (process CPU time: the FMU's
code runs in this process), CVode's step and right-hand-side counts, and the largest joint
forces. `--start` gives the initial state (JSON written by `thermoflex study`: FMU start
values, slider state, the universal joint's rod-side axis, slider mass) so that the loop
starts from the monolithic model's consistent state; without it the loop sets up its own.

Absolute tolerances are CVode's rtol × the FMU's state nominals (fmpy's convention). The
joints stretch by F/k under a force F, so the loop cannot agree with the rigid joints of the
monolithic model closer than about (max|F_pin| + max|F_slider|)/k however tight rtol is; the
summary reports that floor as `joint_stretch`.
"""

import argparse
import ctypes
import importlib.util
import json
import pathlib
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent


def _external_loop():
    """examples/external_loop.py as a module (it is a script, not an installed package)."""
    spec = importlib.util.spec_from_file_location("external_loop", HERE / "external_loop.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


ex = _external_loop()

COLUMNS = ["time", "crank_angle", "slider_position", "rod_midspan_deflection_y", "rod_midspan_deflection_z",
           "rod_elongation", "rod_T_max", "rod_T_mean"]


class _NoInputs:
    """fmpy's CVodeSolver applies inputs in its root function only; there are no event
    indicators here and the loop sets its inputs in every right-hand side itself."""

    def apply(self, t):
        pass


def _num_steps(cvode_mem):
    """CVode's internal step count (not bound by fmpy; read through the same library)."""
    try:
        from fmpy.sundials.libraries import sundials_cvode
        f = sundials_cvode.CVodeGetNumSteps
        f.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_long)]
        n = ctypes.c_long(0)
        return int(n.value) if f(cvode_mem, ctypes.byref(n)) == 0 else None
    except (ImportError, AttributeError):
        return None


def sample(loop, t, y):
    """The monolithic solver's sample quantities at (t, y)."""
    rod = loop.rod
    loop.rate(t, y, record=True)  # sets time, states and inputs; records the joint forces
    dy, dz, el = rod.get(["body.midspan_deflection[1]", "body.midspan_deflection[2]", "body.elongation"])
    if "body.T_max" in rod.vr:
        t_max, t_mean = rod.get(["body.T_max", "body.T_mean"])
    else:  # no heat conduction: the rod stays at the reference temperature
        t_max = t_mean = loop.scene.t_ref
    return [t, loop.scene.omega * t, y[rod.n], dy, dz, el, t_max, t_mean]


def run(loop, rtol, end_time, interval):
    """Integrate the loop with CVode to end_time, sampling every interval; returns the rows,
    the process CPU time of the integration, and CVode's counters."""
    from fmpy.sundials import CVodeSolver

    n = len(loop.y0)
    y = loop.y0.copy()
    clock = {"t": 0.0, "rhs": 0}

    def get_x(px, nx):
        np.ctypeslib.as_array(px, (nx,))[:] = y

    def set_x(px, nx):
        y[:] = np.ctypeslib.as_array(px, (nx,))

    def get_dx(pdx, nx):
        clock["rhs"] += 1
        np.ctypeslib.as_array(pdx, (nx,))[:] = loop.rate(clock["t"], y)

    def set_time(t):
        clock["t"] = t

    def get_nominals(px, nx):
        np.ctypeslib.as_array(px, (nx,))[:] = loop.scale

    samples = int(round(end_time / interval))
    cpu0 = time.process_time()
    solver = CVodeSolver(nx=n, nz=0, get_x=get_x, set_x=set_x, get_dx=get_dx, get_z=lambda pz, nz: None,
                         get_nominals=get_nominals, set_time=set_time, input=_NoInputs(), startTime=0.0,
                         maxStep=interval, relativeTolerance=rtol, maxNumSteps=10 ** 7)
    rows = [sample(loop, 0.0, y)]
    t = 0.0
    for k in range(1, samples + 1):
        t_next = k * interval
        _, _, t = solver.step(t, t_next)
        loop.rod.fmu.completedIntegratorStep()
        rows.append(sample(loop, t_next, y))
    cpu = time.process_time() - cpu0
    return rows, cpu, {"cvode_steps": _num_steps(solver.cvode_mem), "rhs_evaluations": clock["rhs"]}


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("fmu")
    ap.add_argument("scene")
    ap.add_argument("--rtol", type=float, required=True)
    ap.add_argument("--end-time", type=float, required=True)
    ap.add_argument("--interval", type=float, required=True, help="sample interval, s")
    ap.add_argument("--out", required=True, help="samples CSV")
    ap.add_argument("--summary", help="JSON: CPU time, CVode counters, joint forces")
    ap.add_argument("--start", help="JSON initial state (from thermoflex study)")
    ap.add_argument("--joint-stiffness", type=float, default=1e8, help="N/m (rotational: k L^2 N m)")
    ap.add_argument("--unzip-dir", help="where to unpack the FMU (default: a temporary folder)")
    a = ap.parse_args(argv[1:])
    for name, v in [("--rtol", a.rtol), ("--end-time", a.end_time), ("--interval", a.interval),
                    ("--joint-stiffness", a.joint_stiffness)]:
        if not (v > 0 and np.isfinite(v)):
            ap.error(f"{name} must be a positive number, not {v}")
    scene = ex.Scene(a.scene)
    given = None
    if a.start:
        with open(a.start) as f:
            given = json.load(f)
        scene.slider_mass = float(given["slider_mass"])  # the monolithic model's (FE rod mass / 2)
    unzip = str(pathlib.Path(a.unzip_dir).resolve()) if a.unzip_dir else None  # fmpy needs an absolute path
    loop = ex.ExternalLoop(ex.RodFMU(a.fmu, unzipdir=unzip), scene, k=a.joint_stiffness, given=given)
    try:
        rows, cpu, counters = run(loop, a.rtol, a.end_time, a.interval)
    finally:
        loop.close()
    with open(a.out, "w") as f:
        f.write(",".join(COLUMNS) + "\n")
        for r in rows:
            f.write(",".join(f"{v:.12e}" for v in r) + "\n")
    summary = {"rtol": a.rtol, "cpu_seconds": cpu, "n_states": len(loop.y0), **counters,
               "joint_stiffness": a.joint_stiffness, "max_force_pin": loop.max_force[0],
               "max_force_slider": loop.max_force[1],
               "joint_stretch": (loop.max_force[0] + loop.max_force[1]) / a.joint_stiffness}
    if a.summary:
        with open(a.summary, "w") as f:
            json.dump(summary, f, indent=1)
    print(json.dumps(summary), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
