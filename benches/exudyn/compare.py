#!/usr/bin/env python3
"""Side-by-side run of scene (c), the slider-crank with an elastic rod, in thermoflex and in
Exudyn (1.13.6): the same FE rod (exported by `examples/export_fe.rs`), the same number of
fixed-interface modes, the same step and generalized-alpha rho_inf. Prints and writes a table
of wall time per step (median of RUNS runs of each, interleaved) and the max differences of
slider position and rod mid-span deflection.

Run from the repository root with a Python that has exudyn, numpy and scipy:

    /tmp/exu/bin/python benches/exudyn/compare.py --modes 14 --end 0.1 --runs 3

(the binaries are built in $CARGO_TARGET_DIR, default ./target)

Options: --scene (default scenes/slider_crank_elastic.toml), --modes, --step (default the
scene's), --end, --runs, --damping (modal damping ratio in both, default 0), --every,
--frame chord|first_interface|both (default both), --exudyn tuned|default (default tuned:
Exudyn's fast module and a Jacobian update per step, its fastest settings that keep the
answers), --exudyn-full-newton, --tf-newton RTOL ATOL, --exudyn-newton REL ABS, --newton-error
(each tool's Newton error against a run of itself at 1e-12 / 1e-14), --out (work
folder, default $CARGO_TARGET_DIR/exudyn-compare), --md (Markdown table, default
benches/exudyn/results.md; '' for none), --no-build.

Each thermoflex frame is compared with Exudyn in the same frame (README.md explains why the
frame matters): `first_interface` = Exudyn's default Hurty-Craig-Bampton basis (RBE2 end
faces, the first boundary's rigid motion excluded: 6 static + MODES eigenmodes, frame = end0
face); `chord` = all 12 static modes with thermoflex's six chord reference coordinates held
at zero by coordinate constraints. Rod = ObjectFFRFreducedOrder; crank = rigid body on a
revolute joint about global x (ObjectJointGeneric) driven at constant speed by a
velocity-level coordinate constraint on its first Tait-Bryan angle; spherical joint
crank-rod (MarkerSuperElementPosition on the end0 face nodes); universal joint rod-slider
(ObjectJointGeneric locking one rotation: rod y axis perpendicular to global z, on a
MarkerSuperElementRigid of the end1 face nodes); slider on ObjectJointPrismaticX along
global x at y = -e, z = 0. Initial state: the closed-form configuration with the rod moving
as a rigid body, elastic coordinates and their rates zero (as thermoflex).
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]


def log(*a):
    print(*a, flush=True)


# --------------------------------------------------------------------------------------
# Scene and thermoflex side
# --------------------------------------------------------------------------------------

QUANTITIES = ('slider_position', 'rod_midspan_deflection_y', 'rod_midspan_deflection_z', 'rod_elongation')


def comparison_scene(src_text, modes, damping, step, end, every, frame, newton=None):
    """The scene's text with [reduction], [solver], [output] replaced, body.frame set and a
    new name; `newton` = (newton_rtol, newton_atol) or None for thermoflex's defaults."""
    out, skip, section = [], False, None
    for line in src_text.splitlines():
        s = line.strip()
        if s.startswith('['):
            section = s
            skip = s in ('[reduction]', '[solver]', '[output]')
        if skip:
            continue
        if section is None and s.startswith('name') and '=' in s:
            line = 'name = "exudyn_compare"'
        if section == '[body]' and s.split('=')[0].strip() == 'frame':
            continue
        out.append(line)
        if s == '[body]':
            out.append(f'frame = "{frame}"')
    out += [
        '', '[reduction]', f'structural_modes = {modes}', f'damping_ratio = {damping!r}',
        '', '[solver]', f'end_time = {end!r}', f'step = {step!r}', f'rho_inf = {{rho}}',
    ] + ([f'newton_rtol = {newton[0]!r}', f'newton_atol = {newton[1]!r}'] if newton else []) + [
        '', '[output]', f'every = {every}', 'vtk = false', 'plots = false', '',
    ]
    return '\n'.join(out)


def build(target):
    log('building thermoflex (release) and examples/export_fe ...')
    subprocess.run(['cargo', 'build', '--release', '--bin', 'thermoflex', '--example', 'export_fe'],
                   cwd=REPO, check=True, env=dict(os.environ, CARGO_TARGET_DIR=str(target)))


def read_history(path):
    with open(path) as f:
        head = f.readline().strip().split(',')
    data = np.loadtxt(path, delimiter=',', skiprows=1, ndmin=2)
    return {name: data[:, j] for j, name in enumerate(head)}


def run_thermoflex(tf, scene, body, out):
    if out.exists():
        shutil.rmtree(out)
    r = subprocess.run([str(tf), 'simulate', str(scene), '--body', str(body), '--out', str(out)],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f'thermoflex simulate failed:\n{r.stdout}\n{r.stderr}')
    summary = json.loads((out / 'summary.json').read_text())
    return summary, read_history(out / 'history.csv')


# --------------------------------------------------------------------------------------
# Exudyn side
# --------------------------------------------------------------------------------------

def load_fe(folder):
    import scipy.sparse as sp
    info = json.loads((folder / 'fe.json').read_text())
    n = info['nodes']
    nodes = np.fromfile(folder / 'nodes.f64', dtype='<f8').reshape(n, 3)

    def sparse(name, size):
        r = np.fromfile(folder / f'{name}_rows.u64', dtype='<u8').astype(np.int64)
        c = np.fromfile(folder / f'{name}_cols.u64', dtype='<u8').astype(np.int64)
        v = np.fromfile(folder / f'{name}_vals.f64', dtype='<f8')
        return sp.csr_matrix((v, (r, c)), shape=(size, size))

    m = sparse('mass', n)
    k = sparse('stiffness', 3 * n)
    mass3 = sp.kron(m, sp.identity(3), format='csr')  # M = m ⊗ I3, dofs 3a+i
    return info, nodes, mass3, k


def closed_form_start(r, e, omega, p0_body, p1_body):
    """Rod pose and velocities at t = 0 as in src/mechanism/slider_crank.rs."""
    L = np.linalg.norm(p1_body - p0_body)
    xs = np.sqrt(L * L - e * e - r * r)
    pin = np.array([0.0, 0.0, r])
    slider = np.array([xs, -e, 0.0])
    u = (slider - pin) / np.linalg.norm(slider - pin)
    y = np.cross([0.0, 0.0, 1.0], u)
    y /= np.linalg.norm(y)
    A = np.column_stack([u, y, np.cross(u, y)])
    v_pin = np.array([0.0, -r * omega, 0.0])
    v_slider = np.array([e * r * omega / xs, 0.0, 0.0])
    # omega_rod: v_pin + w x (slider - pin) = v_slider and (w x y) . z = 0 (universal joint).
    d = slider - pin
    skew = lambda a: np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    G = np.vstack([-skew(d), np.cross(y, [0.0, 0.0, 1.0])[None, :]])
    rhs = np.concatenate([v_slider - v_pin, [0.0]])
    w, *_ = np.linalg.lstsq(G, rhs, rcond=None)
    assert np.linalg.norm(G @ w - rhs) < 1e-10 * (1 + abs(omega)), 'inconsistent start velocities'
    R = pin - A @ p0_body
    v_frame = v_pin + np.cross(w, R - pin)
    return dict(L=L, xs=xs, A=A, R=R, v_frame=v_frame, w=w, v_slider=v_slider, slider=slider)


# Exudyn's RBE2 static modes come first in its mode basis: boundary b's rigid motion
# (translations x, y, z, then rotations about x, y, z at the face centroid) is modal
# coordinate 6 b + k. Without the first boundary excluded, thermoflex's chord-frame reference
# conditions are these coordinates held at zero: end0 translations and roll, end1 transverse
# translations.
CHORD_FIXED = [0, 1, 2, 3, 7, 8]


class ExudynModel:
    """The rod in Exudyn, in one of two frames:

    * `first_interface`: ComputeHurtyCraigBamptonModes with the first boundary's rigid motion
      excluded (its default): 6 + MODES modal coordinates, the frame is the end0 face, as
      thermoflex's `frame = "first_interface"`;
    * `chord`: all 12 static modes kept (12 + MODES modal coordinates) and the 6 coordinates
      CHORD_FIXED held at zero by coordinate constraints, which is thermoflex's chord frame.
    """

    def __init__(self, fe_dir, modes, mech, damping, frames):
        from exudyn.FEM import FEMinterface, HCBstaticModeSelection, ObjectFFRFreducedOrderInterface
        self.info, nodes, M, K = load_fe(fe_dir)
        ifs = self.info['interfaces']
        self.boundary = [list(ifs[0]['nodes']), list(ifs[1]['nodes'])]
        self.cms, self.n_modes, self.n_free, self.damping_matrix, self.eigen_hz = {}, {}, {}, {}, None
        t0 = time.perf_counter()
        for frame in frames:
            fem = FEMinterface()
            fem.nodes = {'Position': nodes}
            fem.massMatrix = M
            fem.stiffnessMatrix = K
            fem.ComputeHurtyCraigBamptonModes(boundaryNodesList=self.boundary, nEigenModes=modes,
                                              useSparseSolver=True,
                                              computationMode=HCBstaticModeSelection.RBE2,
                                              excludeRigidBodyMotion=(frame == 'first_interface'))
            self.eigen_hz = np.sort(np.asarray(fem.GetEigenFrequenciesHz()))
            cms = ObjectFFRFreducedOrderInterface(fem)
            self.cms[frame] = cms
            self.n_modes[frame] = cms.nModes
            fixed = CHORD_FIXED if frame == 'chord' else []
            free = [k for k in range(cms.nModes) if k not in fixed]
            self.n_free[frame] = len(free)
            self.damping_matrix[frame] = None
            if damping > 0:
                # thermoflex's rule D = M V diag(2 zeta w) V^T M on the pencil of the free
                # coordinates (the same pencil as thermoflex's in the same frame).
                from scipy.linalg import eigh
                Mr = cms.massMatrixReduced[np.ix_(free, free)]
                Kr = cms.stiffnessMatrixReduced[np.ix_(free, free)]
                lam, V = eigh(Kr, Mr)
                MV = Mr @ V
                D = np.zeros((cms.nModes, cms.nModes))
                D[np.ix_(free, free)] = MV @ np.diag(2 * damping * np.sqrt(np.maximum(lam, 0))) @ MV.T
                self.damping_matrix[frame] = D
        self.hcb_seconds = time.perf_counter() - t0
        self.nodes = nodes
        self.mech = mech
        p0 = np.array(ifs[0]['master'])
        p1 = np.array(ifs[1]['master'])
        self.p0, self.p1 = p0, p1
        self.probe = self.info['probe']['node']
        xp = nodes[self.probe]
        chord = p1 - p0
        self.xi = float((xp - p0) @ chord / (chord @ chord))
        self.probe_offset = xp - ((1 - self.xi) * p0 + self.xi * p1)  # body frame, ~0 on the axis

    def run(self, frame, h, end, rho, every, modified_newton=None, jacobian_per_step=False, newton_tolerance=None):
        import exudyn as exu
        import exudyn.itemInterface as eii
        r, omega, e, m_s, m_c = (self.mech[k] for k in ('r', 'omega', 'e', 'slider_mass', 'crank_mass'))
        st = closed_form_start(r, e, omega, self.p0, self.p1)
        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        ground = mbs.AddObject(eii.ObjectGround())

        # Crank: slender bar along body z from the axis to the pin, Tait-Bryan angles so that
        # the first angle is the crank angle.
        ic = m_c * r * r / 12.0
        n_crank = mbs.AddNode(eii.NodeRigidBodyRxyz(referenceCoordinates=[0.0] * 6,
                                                    initialVelocities=[0, 0, 0, omega, 0, 0]))
        o_crank = mbs.AddObject(eii.ObjectRigidBody(nodeNumber=n_crank, mass=m_c,
                                                    inertia=[ic + m_c * (r / 2) ** 2, ic + m_c * (r / 2) ** 2, 1e-3 * ic, 0, 0, 0],
                                                    centerOfMass=[0, 0, r / 2]))
        m_g0 = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=[0, 0, 0]))
        m_c0 = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=o_crank, localPosition=[0, 0, 0]))
        mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[m_g0, m_c0], constrainedAxes=[1, 1, 1, 0, 1, 1]))
        n_gc = mbs.AddNode(eii.NodePointGround(referenceCoordinates=[0, 0, 0]))
        m_gc = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=n_gc, coordinate=0))
        m_phi = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=n_crank, coordinate=3))
        mbs.AddObject(eii.ObjectConnectorCoordinate(markerNumbers=[m_gc, m_phi], velocityLevel=True,
                                                    offset=omega))
        m_pin = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=o_crank, localPosition=[0, 0, r]))

        # Rod.
        A = st['A']
        w = st['w']
        v_frame = st['v_frame']
        rod = self.cms[frame].AddObjectFFRFreducedOrder(mbs, positionRef=list(st['R']), initialVelocity=list(v_frame),
                                                 rotationMatrixRef=A, initialAngularVelocity=list(w))
        o_rod = rod['oFFRFreducedOrder']
        if self.damping_matrix[frame] is not None:
            mc = exu.MatrixContainer()
            mc.SetWithDenseMatrix(self.damping_matrix[frame], useDenseMatrix=False)
            mbs.SetObjectParameter(o_rod, 'dampingMatrixReduced', mc)
        if frame == 'chord':
            for k in CHORD_FIXED:
                m_q = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=rod['nGenericODE2'], coordinate=k))
                mbs.AddObject(eii.ObjectConnectorCoordinate(markerNumbers=[m_gc, m_q]))
        n_b0, n_b1 = len(self.boundary[0]), len(self.boundary[1])
        m_r0 = mbs.AddMarker(eii.MarkerSuperElementPosition(bodyNumber=o_rod, meshNodeNumbers=self.boundary[0],
                                                            weightingFactors=[1.0 / n_b0] * n_b0))
        m_r1 = mbs.AddMarker(eii.MarkerSuperElementRigid(bodyNumber=o_rod, meshNodeNumbers=self.boundary[1],
                                                         weightingFactors=[1.0 / n_b1] * n_b1,
                                                         offset=[0.0, 0.0, 0.0]))
        mbs.AddObject(eii.ObjectJointSpherical(markerNumbers=[m_pin, m_r0]))

        # Slider.
        i_s = m_s * 0.02 * 0.02 / 6.0
        n_sl = mbs.AddNode(eii.NodeRigidBodyEP(referenceCoordinates=list(st['slider']) + [1, 0, 0, 0],
                                               initialVelocities=list(st['v_slider']) + [0, 0, 0, 0]))
        o_sl = mbs.AddObject(eii.ObjectRigidBody(nodeNumber=n_sl, mass=m_s, inertia=[i_s, i_s, i_s, 0, 0, 0]))
        m_sl = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=o_sl, localPosition=[0, 0, 0]))
        # Universal joint: rod (end1 face) y axis perpendicular to the slider's z axis.
        mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[m_r1, m_sl], constrainedAxes=[1, 1, 1, 1, 0, 0]))
        m_rail = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=[0, -e, 0]))
        mbs.AddObject(eii.ObjectJointPrismaticX(markerNumbers=[m_rail, m_sl]))

        # Sensors (in memory), every `every` steps.
        ovt = exu.OutputVariableType
        sens = {
            'slider': mbs.AddSensor(eii.SensorNode(nodeNumber=n_sl, outputVariableType=ovt.Position, storeInternal=True, writeToFile=False)),
            'crank': mbs.AddSensor(eii.SensorNode(nodeNumber=n_crank, outputVariableType=ovt.Rotation, storeInternal=True, writeToFile=False)),
            'p0': mbs.AddSensor(eii.SensorMarker(markerNumber=m_r0, outputVariableType=ovt.Position, storeInternal=True, writeToFile=False)),
            'p1': mbs.AddSensor(eii.SensorMarker(markerNumber=m_r1, outputVariableType=ovt.Position, storeInternal=True, writeToFile=False)),
            'probe': mbs.AddSensor(eii.SensorSuperElement(bodyNumber=o_rod, meshNodeNumber=self.probe, outputVariableType=ovt.Position, storeInternal=True, writeToFile=False)),
            'rot': mbs.AddSensor(eii.SensorNode(nodeNumber=rod['nRigidBody'], outputVariableType=ovt.RotationMatrix, storeInternal=True, writeToFile=False)),
        }
        mbs.Assemble()

        s = exu.SimulationSettings()
        n_steps = int(round(end / h))
        s.timeIntegration.numberOfSteps = n_steps
        s.timeIntegration.endTime = n_steps * h
        s.timeIntegration.generalizedAlpha.spectralRadius = rho
        s.timeIntegration.generalizedAlpha.useNewmark = False
        s.timeIntegration.generalizedAlpha.useIndex2Constraints = False
        if modified_newton is not None:
            s.timeIntegration.newton.useModifiedNewton = modified_newton
        # A fresh Jacobian at each step's start: Exudyn's default keeps the last step's, which
        # diverges at the second iteration on this rod and costs ~4 iterations before it is
        # updated (20-25 % slower, same answers to 1e-10 m).
        s.timeIntegration.newton.modifiedNewtonJacUpdatePerStep = jacobian_per_step
        if newton_tolerance is not None:  # (relative, absolute); Exudyn's default (1e-8, 1e-10)
            s.timeIntegration.newton.relativeTolerance, s.timeIntegration.newton.absoluteTolerance = newton_tolerance
        s.timeIntegration.verboseMode = 0
        try:  # the names of 1.13.6 (the older ones still work, with a deprecation warning)
            s.show.statistics = False
            s.show.computationTime = False
            s.solution.file.write = False
            s.solution.sensors.writePeriod = every * h
        except AttributeError:
            s.displayStatistics = False
            s.displayComputationTime = False
            s.solutionSettings.writeSolutionToFile = False
            s.solutionSettings.sensorsWritePeriod = every * h
        s.parallel.numberOfThreads = 1

        solver = exu.MainSolverImplicitSecondOrder()
        t0 = time.perf_counter()
        solver.InitializeSolver(mbs, s)
        t1 = time.perf_counter()
        c1 = time.process_time()
        ok = solver.SolveSteps(mbs, s)
        t2 = time.perf_counter()
        c2 = time.process_time()
        solver.FinalizeSolver(mbs, s)
        it = solver.it
        timer = {}
        for line in str(solver.timer).splitlines():
            k, _, v = line.partition('=')
            try:
                timer[k.strip()] = float(v)
            except ValueError:
                pass
        stats = dict(newton_iterations=int(it.newtonStepsCount), jacobians=int(it.newtonJacobiCount),
                     init_s=t1 - t0, steps_s=t2 - t1, cpu_s=c2 - c1, timer=timer, ok=bool(ok), steps=n_steps)
        data = {k: np.asarray(mbs.GetSensorStoredData(v)) for k, v in sens.items()}
        return stats, self.outputs(data)

    def outputs(self, d):
        """Histories; the deflection in the rod frame's axes (the same frame as the
        thermoflex run it is compared with), relative to the chord between the joints."""
        t = d['slider'][:, 0]
        p0, p1, pp = d['p0'][:, 1:4], d['p1'][:, 1:4], d['probe'][:, 1:4]
        rot = d['rot'][:, 1:10].reshape(-1, 3, 3)  # row-major A (body -> global)
        chord = p1 - p0
        wv = pp - ((1 - self.xi) * p0 + self.xi * p1)
        return {'time': t, 'crank_angle': d['crank'][:, 1], 'slider_position': d['slider'][:, 1],
                'rod_midspan_deflection_y': np.sum(wv * rot[:, :, 1], axis=1) - self.probe_offset[1],
                'rod_midspan_deflection_z': np.sum(wv * rot[:, :, 2], axis=1) - self.probe_offset[2],
                'rod_elongation': np.linalg.norm(chord, axis=1) - np.linalg.norm(self.p1 - self.p0)}


# --------------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--scene', default=str(REPO / 'scenes' / 'slider_crank_elastic.toml'))
    ap.add_argument('--modes', type=int, default=14)
    ap.add_argument('--step', type=float, default=None)
    ap.add_argument('--end', type=float, default=0.1)
    ap.add_argument('--runs', type=int, default=3)
    ap.add_argument('--damping', type=float, default=0.0)
    ap.add_argument('--every', type=int, default=10)
    ap.add_argument('--frame', choices=['chord', 'first_interface', 'both'], default='both',
                    help="thermoflex's body frame (Exudyn's is always the first interface's face); "
                         "both: a thermoflex run of each against the same Exudyn runs")
    ap.add_argument('--exudyn-full-newton', action='store_true', help='Exudyn with full (not modified) Newton')
    ap.add_argument('--exudyn', choices=['tuned', 'default'], default='tuned',
                    help="tuned (default): Exudyn's fast module (exudynCPPfast, no range checks) and a "
                         "Jacobian update at every step, the fastest settings found that keep its answers "
                         "(docs/performance.md); default: its regular module and default solver settings")
    ap.add_argument('--tf-newton', type=float, nargs=2, metavar=('RTOL', 'ATOL'), default=None,
                    help="thermoflex's Newton tolerances (scene solver.newton_rtol, newton_atol; default its defaults 1e-9, 1e-11)")
    ap.add_argument('--exudyn-newton', type=float, nargs=2, metavar=('REL', 'ABS'), default=None,
                    help="Exudyn's newton.relativeTolerance and absoluteTolerance (default its defaults 1e-8, 1e-10)")
    ap.add_argument('--newton-error', action='store_true',
                    help='also run each tool once per frame at tight Newton tolerances (1e-12, 1e-14) and report '
                         'the Newton error of the timed runs (their max difference from the tight run)')
    ap.add_argument('--out', default=None)
    ap.add_argument('--md', default=str(REPO / 'benches' / 'exudyn' / 'results.md'))
    ap.add_argument('--no-build', action='store_true')
    a = ap.parse_args()
    if a.exudyn == 'tuned':
        os.environ['EXUDYN_MODULE'] = 'fast'  # read by `import exudyn`, which comes later
    frames = ['chord', 'first_interface'] if a.frame == 'both' else [a.frame]

    target = Path(os.environ.get('CARGO_TARGET_DIR', REPO / 'target'))
    out = Path(a.out) if a.out else target / 'exudyn-compare'
    out.mkdir(parents=True, exist_ok=True)
    scene_path = Path(a.scene).resolve()
    src = tomllib.loads(scene_path.read_text())
    mechd = src['mechanism']
    h = a.step if a.step is not None else src.get('solver', {}).get('step', 1e-4)
    rho = src.get('solver', {}).get('rho_inf', 0.8)

    if not a.no_build:
        build(target)
    # Private copies, so a concurrent build in the shared target folder cannot swap them.
    tf = out / 'thermoflex'
    exporter = out / 'export_fe'
    shutil.copy2(target / 'release' / 'thermoflex', tf)
    shutil.copy2(target / 'release' / 'examples' / 'export_fe', exporter)

    scene_files, reports = {}, {}

    def write_scene(fr, newton, suffix=''):
        """The comparison scene of frame `fr`, next to the original so that relative mesh paths
        still resolve (removed at the end); returns its text."""
        text = comparison_scene(scene_path.read_text(), a.modes, a.damping, h, a.end, a.every, fr, newton).replace('{rho}', repr(rho))
        scene_files[fr + suffix] = scene_path.parent / f'.exudyn_compare_{fr}{suffix}.toml'
        scene_files[fr + suffix].write_text(text)
        return text

    # Exudyn's solver options of every run but the tolerances.
    ex_opts = dict(modified_newton=False if a.exudyn_full_newton else None, jacobian_per_step=a.exudyn == 'tuned')
    try:
        for fr in frames:
            text = write_scene(fr, a.tf_newton)
            (out / f'scene_{fr}.toml').write_text(text)
            r = subprocess.run([str(tf), 'reduce', str(scene_files[fr]), '--out', str(out / f'body_{fr}')], capture_output=True, text=True)
            if r.returncode != 0:
                sys.exit(f'thermoflex reduce failed:\n{r.stdout}\n{r.stderr}')
            reports[fr] = json.loads((out / f'body_{fr}' / 'report.json').read_text())
        # Node coordinates relative to the first master with the mesh axes: the same for both
        # frames of a bar along x (export_fe refuses anything else).
        subprocess.run([str(exporter), str(scene_files[frames[0]]), str(out / 'fe')], check=True)
        tf_hz = np.array(reports[frames[0]]['structural']['frequencies_hz'])
        n_pf = reports[frames[0]]['coordinates']['p_f']

        fe_info = json.loads((out / 'fe' / 'fe.json').read_text())
        mech = dict(r=mechd['crank_length'], omega=mechd['crank_speed'], e=mechd['offset'],
                    slider_mass=mechd.get('slider_mass', 0.5 * fe_info['rod_mass_kg']),
                    crank_mass=mechd.get('crank_mass', 0.5))
        log(f'Exudyn: Hurty-Craig-Bampton modes ({a.modes} eigen + static, RBE2) ...')
        exm = ExudynModel(out / 'fe', a.modes, mech, a.damping, frames)
        log('  Exudyn modal coordinates ' + ', '.join(f'{fr}: {exm.n_modes[fr]} ({exm.n_free[fr]} free)' for fr in frames)
            + f'; thermoflex p_f: {n_pf}; HCB {exm.hcb_seconds:.1f} s')
        freq_dev = float(np.max(np.abs(exm.eigen_hz - tf_hz) / tf_hz))
        log(f'  fixed-interface frequencies, max relative difference thermoflex vs Exudyn: {freq_dev:.2e}')

        tf_us = {fr: [] for fr in frames}
        tf_cpu = {fr: [] for fr in frames}
        ex_us = {fr: [] for fr in frames}
        ex_cpu = {fr: [] for fr in frames}
        ex_init = []
        tf_sum, tf_hist, ex_stats, ex_hist = {}, {}, {}, {}
        for k in range(a.runs):
            for fr in frames:
                tf_sum[fr], tf_hist[fr] = run_thermoflex(tf, scene_files[fr], out / f'body_{fr}' / 'body.tfbody', out / f'tf_{fr}_run{k}')
                if not tf_sum[fr]['completed']:
                    sys.exit(f'thermoflex ({fr}) did not finish: {tf_sum[fr]["error"]}')
                tf_us[fr].append(tf_sum[fr]['us_per_step'])
                tf_cpu[fr].append(1e6 * tf_sum[fr]['cpu_s'] / max(tf_sum[fr]['steps'], 1))
                ex_stats[fr], ex_hist[fr] = exm.run(fr, h, a.end, rho, a.every, newton_tolerance=a.exudyn_newton, **ex_opts)
                if not ex_stats[fr]['ok']:
                    sys.exit(f'Exudyn ({fr}) did not finish the run')
                ex_us[fr].append(1e6 * ex_stats[fr]['steps_s'] / ex_stats[fr]['steps'])
                ex_cpu[fr].append(1e6 * ex_stats[fr]['cpu_s'] / ex_stats[fr]['steps'])
                ex_init.append(ex_stats[fr]['init_s'])
            log(f'  run {k + 1}/{a.runs}: ' + ', '.join(f'{fr}: thermoflex {tf_us[fr][-1]:.1f}, Exudyn {ex_us[fr][-1]:.1f}' for fr in frames)
                + ' us/step')
        # Each tool's Newton error: the timed run against one at tight tolerances.
        newton_err = {}
        if a.newton_error:
            tight = (1e-12, 1e-14)
            for fr in frames:
                write_scene(fr, tight, '_tight')
                _, tf_tight = run_thermoflex(tf, scene_files[fr + '_tight'], out / f'body_{fr}' / 'body.tfbody', out / f'tf_{fr}_tight')
                _, ex_tight = exm.run(fr, h, a.end, rho, a.every, newton_tolerance=tight, **ex_opts)
                for q in QUANTITIES:
                    newton_err[fr, q] = (float(np.max(np.abs(tf_hist[fr][q] - tf_tight[q]))),
                                         float(np.max(np.abs(ex_hist[fr][q] - ex_tight[q]))))
    finally:
        for f in scene_files.values():
            f.unlink(missing_ok=True)

    # Differences at the common sample times.
    diffs = {}
    for fr in frames:
        t = tf_hist[fr]['time']
        for q in QUANTITIES:
            ex_q = np.interp(t, ex_hist[fr]['time'], ex_hist[fr][q])
            diffs[fr, q] = (float(np.max(np.abs(tf_hist[fr][q] - ex_q))), float(np.max(np.abs(tf_hist[fr][q]))), float(np.max(np.abs(ex_q))))
    t_ex = ex_hist[frames[0]]['time']
    crank_err = max(float(np.max(np.abs(ex_hist[fr]['crank_angle'] - mech['omega'] * ex_hist[fr]['time']))) for fr in frames)
    med = lambda v: statistics.median(v)
    steps = tf_sum[frames[0]]['steps']

    cmd = ' '.join(['CARGO_TARGET_DIR=' + str(target), Path(sys.executable).as_posix(),
                    'benches/exudyn/compare.py'] + sys.argv[1:])
    import exudyn
    try:
        scene_name = scene_path.relative_to(REPO)
    except ValueError:
        scene_name = scene_path
    frame_desc = {
        'chord': 'chord frame: thermoflex `frame = "chord"` (the scene default); Exudyn with all 12 RBE2 static '
                 f'modes kept and modal coordinates {CHORD_FIXED} (end0 translations and roll, end1 transverse '
                 'translations) held at zero by coordinate constraints',
        'first_interface': 'first-interface frame: thermoflex `frame = "first_interface"`; Exudyn\'s default '
                           'HCB (first boundary\'s rigid motion excluded), so its frame is the end0 face',
    }
    lines = [
        f'Scene `{scene_name}` (r = {mech["r"]} m, Ω = {mech["omega"]} rad/s, e = {mech["e"]} m, '
        f'rod {fe_info["rod_mass_kg"]:.5f} kg, slider {mech["slider_mass"]:.5f} kg, crank {mech["crank_mass"]} kg), '
        f'{a.modes} fixed-interface modes + 6 interface coordinates (thermoflex p_f = {n_pf}), '
        f'h = {h:g} s, {steps} steps to t = {a.end:g} s, generalized-α ρ∞ = {rho}, '
        f'modal damping ratio {a.damping:g}, no gravity. Exudyn {exudyn.__version__}'
        f'{" (fast module: exudynCPPfast)" if a.exudyn == "tuned" else ""}'
        f'{", full Newton" if a.exudyn_full_newton else (" with modified Newton and a Jacobian update at every step (modifiedNewtonJacUpdatePerStep), otherwise its default solver settings" if a.exudyn == "tuned" else " with its default solver settings (modified Newton)")}. '
        'Both tools run the same rod in the same frame, in each of two frames:',
        '',
    ] + [f'* {frame_desc[fr]} (Exudyn: {exm.n_modes[fr]} modal coordinates, {exm.n_free[fr]} free).' for fr in frames] + [
        '',
        f'Wall time per step, median of {a.runs} interleaved runs each:',
        '',
        '| frame | thermoflex µs/step | Exudyn µs/step | Exudyn / thermoflex | CPU µs/step thermoflex / Exudyn '
        '| all runs thermoflex | all runs Exudyn | Newton iterations / matrix updates thermoflex; Exudyn (last run) |',
        '| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |',
    ]
    for fr in frames:
        lines.append(
            f'| {fr} | {med(tf_us[fr]):.1f} | {med(ex_us[fr]):.1f} | {med(ex_us[fr]) / med(tf_us[fr]):.1f} '
            f'| {med(tf_cpu[fr]):.1f} / {med(ex_cpu[fr]):.1f} '
            f'| {", ".join(f"{x:.0f}" for x in tf_us[fr])} | {", ".join(f"{x:.0f}" for x in ex_us[fr])} '
            f'| {tf_sum[fr]["newton"]["iterations"]} / {tf_sum[fr]["newton"]["jacobian_updates"]}; '
            f'{ex_stats[fr]["newton_iterations"]} / {ex_stats[fr]["jacobians"]} |')
    for fr in frames:
        tm = {k: v for k, v in ex_stats[fr]['timer'].items() if k not in ('total', 'useTimer', 'totalJacobian') and v > 0}
        top = sorted(tm.items(), key=lambda kv: -kv[1])[:5]
        tot = sum(tm.values())
        if tot <= 0:  # the fast module has no timers
            continue
        lines += ['', f'Exudyn\'s own solver timer, {fr} frame, last run (share of {tot:.2f} s): '
                  + ', '.join(f'{k} {100 * v / tot:.0f} %' for k, v in top) + '.']
    lines += [
        '',
        f'Exudyn\'s solver initialisation is not in its per-step figure ({med(ex_init) * 1e3:.1f} ms); '
        'thermoflex\'s model build and consistent start are outside its timed loop. '
        f'Wall seconds per simulated second = µs/step × 1e-6 / h (µs/step ÷ {h * 1e6:g} here).',
        '',
        'Answers: max over the thermoflex history samples (every '
        f'{a.every} steps) of |thermoflex − Exudyn| (Exudyn interpolated to the same times; deflections in the rod '
        'frame\'s y and z axes, relative to the chord between the joints, defined as thermoflex\'s '
        '`rod_midspan_deflection_y/z`):',
        '',
        '| frame | quantity (m) | max abs difference | max abs thermoflex | max abs Exudyn |',
        '| --- | --- | ---: | ---: | ---: |',
    ]
    for fr in frames:
        for q in QUANTITIES:
            dmax, tmax, emax = diffs[fr, q]
            lines.append(f'| {fr} | {q} | {dmax:.3e} | {tmax:.3e} | {emax:.3e} |')
    if newton_err:
        tf_tol = a.tf_newton or (1e-9, 1e-11)
        ex_tol = a.exudyn_newton or (1e-8, 1e-10)
        lines += [
            '',
            f'Newton error of the timed runs (thermoflex newton_rtol, newton_atol = {tf_tol[0]:g}, {tf_tol[1]:g}; Exudyn '
            f'relativeTolerance, absoluteTolerance = {ex_tol[0]:g}, {ex_tol[1]:g}): max over the samples of |timed run − '
            'the same tool at tolerances 1e-12, 1e-14|:',
            '',
            '| frame | quantity (m) | thermoflex | Exudyn |',
            '| --- | --- | ---: | ---: |',
        ]
        for fr in frames:
            for q in QUANTITIES:
                lines.append(f'| {fr} | {q} | {newton_err[fr, q][0]:.2e} | {newton_err[fr, q][1]:.2e} |')
    lines += [
        '',
        f'Fixed-interface eigenfrequencies, max relative difference thermoflex vs Exudyn: {freq_dev:.1e} '
        f'({", ".join(f"{x:.1f}" for x in tf_hz)} Hz).',
        f'Exudyn crank angle against Ω t (velocity-level drive): max error {crank_err:.1e} rad.',
        '',
        'Command:',
        '',
        f'    {cmd}',
    ]
    text = '\n'.join(lines)
    log('')
    log(text)
    arrays = {f'tf_{fr}_{k}': v for fr in frames for k, v in tf_hist[fr].items()}
    arrays.update({f'ex_{fr}_{k}': v for fr in frames for k, v in ex_hist[fr].items()})
    np.savez(out / 'histories.npz', **arrays)
    if a.md:
        md = Path(a.md)
        md.write_text('# thermoflex against Exudyn: scene (c), elastic rod\n\n'
                      f'Generated by `benches/exudyn/compare.py` on {time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())} '
                      f'(shared 2-core machine; 1-minute load average at the end {os.getloadavg()[0]:.1f}).\n\n' + text + '\n')
        log(f'\nwrote {md}')


if __name__ == '__main__':
    main()
