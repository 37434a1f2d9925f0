//! The co-simulation check of a model: every flexible body runs as its FMU (Model Exchange,
//! loaded through the C ABI by `fmi::host`), the rigid bodies are integrated by this host,
//! and every joint, driver and force element acts through forces: the joints and drivers
//! as stiff spring-dampers on their own equations (penalty forces), the force elements as
//! themselves. FMU states and rigid-body states are integrated together by the implicit
//! `solver::sdirk` scheme the FMU's co-simulation uses. The monolithic run of the same model
//! is the reference; the two are compared probe by probe (docs/theory.md, "External loop").
//!
//! Penalty joints. A joint's equations Φ (n_eq rows: positions in m, axis dot products) with
//! rows J over the host's velocity columns give the generalized force −Jᵀ (K Φ + C Φ̇),
//! K = k on position rows and k_rot = 1e-2 k L² on orientation rows (L the mechanism's
//! size: stiffer ones make the bodies' small rotary inertias too stiff for Newton), C = τ K with τ = 2 √(m_min / k), critical damping of the lightest body on k.
//! Columns: a rigid body's (Ṙ, ω̄); for each interface of a flexible body its master's
//! (v, ω), global, so that the generalized force on them is the force and moment the FMU
//! takes as inputs there.
//!
//! Tolerance. A joint of stiffness k carrying a force F stretches by F/k, and by M L / k_rot
//! under a moment M, which the monolithic model's joints do not allow; positions and
//! deflections differ by about δ = Σ over joints and drivers of max (|F|/k + |M| L/k_rot),
//! so a length probe's tolerance is 3 δ, an angle's 3 δ / d (d the
//! probe's arm at t = 0), plus a discretization allowance: 1e-3 of the probe's range and 5
//! times the monolithic run's own step-halving difference |x_h − x_{h/2}| (two different
//! second-order integrators at the same step: SDIRK2's error constant is several times
//! generalized-α's, and being L-stable it damps under-resolved vibrations that ρ∞ = 0.8
//! keeps). Temperatures do not depend on the
//! mechanics (one-way coupling): the allowance alone. Probes of velocities, energies and
//! constraint forces are reported but not compared (the penalty joints' own dynamics enter
//! them at first order).

use crate::body::{Config, Marker};
use crate::fmi::host::ModelExchange;
use crate::mechanism::{Attach, JointSide, Mechanism, Pose, driver_row, joint_rows};
use crate::model::{Model, ProbeKind, ProbeState, Recorder, Sampler, simulate};
use crate::scene::{PatchLoad, Signal, SystemScene};
use crate::solver::sdirk::{Ode, Sdirk2};
use nalgebra::{DVector, Matrix3, Quaternion, UnitQuaternion, Vector3};
use std::path::PathBuf;
use std::time::Instant;

/// How the check runs.
#[derive(Clone, Copy, Debug)]
pub struct CheckSettings {
    /// Penalty stiffness k of the joints' position equations, N/m.
    pub joint_stiffness: f64,
    /// Multiplies every tolerance (a tiny value makes the check fail: a test of the test).
    pub tolerance_scale: f64,
}

/// One history column compared.
#[derive(Clone, Debug)]
pub struct ColumnVerdict {
    pub column: String,
    pub max_error: f64,
    /// `None`: reported, not compared.
    pub tolerance: Option<f64>,
    pub compliance: f64,
    pub discretization: f64,
    pub range: f64,
    pub ok: bool,
}

/// The check's result.
#[derive(Clone, Debug)]
pub struct CheckReport {
    pub columns: Vec<ColumnVerdict>,
    /// δ = Σ over joints and drivers of their largest stretch, m.
    pub joint_stretch: f64,
    /// Per joint, then per driver: the largest stretch of its penalty springs,
    /// |F| / k + |M| L / k_rot, m.
    pub max_joint_stretch: Vec<f64>,
    pub joint_damping: f64,
    pub rotational_stiffness: f64,
    pub seconds_external: f64,
    pub seconds_monolithic: f64,
    /// Every compared column within its tolerance.
    pub agree: bool,
}

/// A flexible body's FMU as the host drives it.
struct Fmu {
    body: usize,
    me: ModelExchange,
    /// Offset of its states in the host's state vector, and their number.
    offset: usize,
    n_x: usize,
    n_f: usize,
    /// Per interface: kinematics outputs (position 3, velocity 3, angular velocity 3,
    /// rotation 9 row-major) and load inputs (force 3, moment 3).
    kinematics: Vec<Vec<u32>>,
    loads: Vec<Vec<u32>>,
    /// Thermal inputs and their signals.
    thermal: Vec<(u32, Signal)>,
    /// First host column of each interface's (v, ω).
    columns: Vec<usize>,
    /// Marker kinematics of each interface at the last evaluation (Jacobians over its six
    /// columns).
    markers: Vec<Marker>,
}

struct Rigid {
    body: usize,
    offset: usize,
    column: usize,
}

struct Host<'m> {
    model: &'m Model,
    fmus: Vec<Fmu>,
    rigid: Vec<Rigid>,
    n_cols: usize,
    k: f64,
    c: f64,
    k_rot: f64,
    c_rot: f64,
    /// The mechanism's size L, m.
    size: f64,
    /// Per joint and driver, the largest stretch its penalty forces caused, m.
    max_stretch: Vec<f64>,
    record: bool,
    kin: Vec<f64>,
}

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

impl Host<'_> {
    fn mech(&self) -> &'_ Mechanism {
        &self.model.mechanism
    }

    /// The rigid body's pose and velocity from the host state.
    fn rigid_state(y: &[f64], offset: usize) -> (Pose, [f64; 6]) {
        let q = UnitQuaternion::from_quaternion(Quaternion::new(
            y[offset + 3],
            y[offset + 4],
            y[offset + 5],
            y[offset + 6],
        ));
        let pose = Pose::rigid(Vector3::new(y[offset], y[offset + 1], y[offset + 2]), q);
        let mut v = [0.0; 6];
        v.copy_from_slice(&y[offset + 7..offset + 13]);
        (pose, v)
    }

    /// A rigid body's configuration from the host state.
    fn rigid_config(y: &[f64], offset: usize) -> Config<'static> {
        let (pose, v) = Self::rigid_state(y, offset);
        Config {
            r: pose.r,
            rot: pose.rot,
            p_f: &[],
            p_t: &[],
            r_dot: Vector3::new(v[0], v[1], v[2]),
            omega: Vector3::new(v[3], v[4], v[5]),
            p_f_dot: &[],
        }
    }

    /// Marker `m` of body `b` with its first column: a rigid body's own marker, or a
    /// flexible body's interface master (turned for a joint-side copy) from its FMU.
    fn marker(&self, b: usize, m: usize, y: &[f64]) -> (Marker, usize) {
        if let Some(r) = self.rigid.iter().find(|r| r.body == b) {
            return (self.mech().body(b).marker(m, &Self::rigid_config(y, r.offset)), r.column);
        }
        let f = self.fmus.iter().find(|f| f.body == b).expect("every body is rigid or an FMU");
        let n_if = f.markers.len();
        let (base, turn) = if m < n_if { (m, Matrix3::identity()) } else { self.model.marker_frames[b][m - n_if] };
        let mut mk = f.markers[base].clone();
        mk.rotation *= turn;
        (mk, f.columns[base])
    }

    fn side<'a>(&self, a: &Attach, slot: &'a Option<(Marker, usize)>) -> JointSide<'a> {
        match (a, slot) {
            (Attach::Ground(fr), _) => JointSide::Ground(*fr),
            (_, Some((mk, off))) => JointSide::Marker { marker: mk, offset: *off },
            _ => unreachable!("a marker side has its marker"),
        }
    }

    fn fetch(&self, a: &Attach, y: &[f64]) -> Option<(Marker, usize)> {
        match a {
            Attach::Marker { body, marker } => Some(self.marker(*body, *marker, y)),
            Attach::Ground(_) => None,
        }
    }

    /// The columns' velocities u.
    fn velocities(&self, y: &[f64]) -> DVector<f64> {
        let mut u = DVector::zeros(self.n_cols);
        for r in &self.rigid {
            for i in 0..6 {
                u[r.column + i] = y[r.offset + 7 + i];
            }
        }
        for f in &self.fmus {
            for (mk, &col) in f.markers.iter().zip(&f.columns) {
                for i in 0..3 {
                    u[col + i] = mk.velocity[i];
                    u[col + 3 + i] = mk.angular_velocity[i];
                }
            }
        }
        u
    }

    /// Add −Jᵀ (K Φ + C Φ̇) of one evaluated joint or driver to `g`; the stretch it causes,
    /// |λ_position| / k + |λ_orientation| L / k_rot (m).
    fn penalty(
        &self,
        ev: &crate::mechanism::ConstraintEval,
        translational: &[bool],
        u: &DVector<f64>,
        g: &mut DVector<f64>,
    ) -> f64 {
        let phi_dot = &ev.jac * u + &ev.phi_t;
        let mut lam = DVector::zeros(ev.phi.len());
        let (mut force, mut moment): (f64, f64) = (0.0, 0.0);
        for i in 0..lam.len() {
            let (k, c) = if translational[i] { (self.k, self.c) } else { (self.k_rot, self.c_rot) };
            lam[i] = k * ev.phi[i] + c * phi_dot[i];
            if translational[i] {
                force += lam[i] * lam[i];
            } else {
                moment += lam[i] * lam[i];
            }
        }
        *g -= ev.jac.transpose() * lam;
        force.sqrt() / self.k + moment.sqrt() * self.size / self.k_rot
    }
}

impl Ode for Host<'_> {
    fn rate(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), String> {
        // The FMUs' interface kinematics at this state.
        for k in 0..self.fmus.len() {
            let f = &mut self.fmus[k];
            f.me.set_time(t).map_err(err)?;
            f.me.set_states(&y[f.offset..f.offset + f.n_x]).map_err(err)?;
            for (vr, signal) in &f.thermal {
                f.me.set_reals(&[*vr], &[signal.at(t)]).map_err(err)?;
            }
            for i in 0..f.kinematics.len() {
                self.kin.resize(f.kinematics[i].len(), 0.0);
                f.me.get_reals(&f.kinematics[i], &mut self.kin).map_err(err)?;
                let kin = &self.kin;
                let m = &mut f.markers[i];
                m.position = Vector3::from_column_slice(&kin[0..3]);
                m.velocity = Vector3::from_column_slice(&kin[3..6]);
                m.angular_velocity = Vector3::from_column_slice(&kin[6..9]);
                m.rotation = Matrix3::from_row_slice(&kin[9..18]);
            }
        }
        let u = self.velocities(y);
        let mut g = DVector::zeros(self.n_cols);
        let model: &Model = self.model;
        let mech = &model.mechanism;
        let mut stretch = Vec::with_capacity(mech.joints().len() + mech.drivers().len());
        for joint in mech.joints() {
            let (ma, mb) = (self.fetch(&joint.a, y), self.fetch(&joint.b, y));
            let ev = joint_rows(&joint.kind, &self.side(&joint.a, &ma), &self.side(&joint.b, &mb), self.n_cols);
            stretch.push(self.penalty(&ev, &joint.kind.translational_rows(), &u, &mut g));
        }
        for d in mech.drivers() {
            let m = Some(self.marker(d.body, d.marker, y));
            let side = self.side(&Attach::Marker { body: d.body, marker: d.marker }, &m);
            let ev = driver_row(&side, d, t, self.n_cols);
            stretch.push(self.penalty(&ev, &[d.slide_from.is_some()], &u, &mut g));
        }
        for f in mech.forces() {
            let (a, b) = f.sides();
            let (ma, mb) = (self.fetch(&a, y), self.fetch(&b, y));
            let empty = Marker::zeros(0);
            let (mka, mkb) = (ma.as_ref().map_or(&empty, |m| &m.0), mb.as_ref().map_or(&empty, |m| &m.0));
            for ((side, slot), (force, moment)) in [(a, &ma), (b, &mb)].iter().zip(f.wrenches(t, mka, mkb)) {
                if let (Attach::Marker { .. }, Some((mk, off))) = (side, slot) {
                    add_wrench(&mut g, mk, *off, &force, &moment);
                }
            }
        }
        if self.record {
            for (m, f) in self.max_stretch.iter_mut().zip(&stretch) {
                *m = m.max(*f);
            }
        }
        // The FMUs: their interface loads in, their derivatives out.
        for f in &mut self.fmus {
            for (i, vrs) in f.loads.iter().enumerate() {
                let c = f.columns[i];
                f.me.set_reals(vrs, &g.as_slice()[c..c + 6]).map_err(err)?;
            }
            f.me.derivatives(&mut dy[f.offset..f.offset + f.n_x]).map_err(err)?;
        }
        // The rigid bodies: M v̇ = h + g, q̇ = ½ q ⊗ (0, ω̄).
        let gravity = mech.gravity;
        for r in &self.rigid {
            let c = Self::rigid_config(y, r.offset);
            let (v, w) = (&y[r.offset + 7..r.offset + 10], c.omega);
            let body = mech.body(r.body);
            let rhs = body.forces(&c, &gravity) + g.rows(r.column, 6);
            let vdot = body.mass_matrix(&c).lu().solve(&rhs).ok_or("a rigid body's mass matrix is singular")?;
            let q = Quaternion::new(y[r.offset + 3], y[r.offset + 4], y[r.offset + 5], y[r.offset + 6]);
            let qd = q * Quaternion::from_parts(0.0, w) * 0.5;
            let o = r.offset;
            dy[o..o + 3].copy_from_slice(v);
            dy[o + 3..o + 7].copy_from_slice(&[qd.w, qd.i, qd.j, qd.k]);
            dy[o + 7..o + 13].copy_from_slice(vdot.as_slice());
        }
        Ok(())
    }
}

/// Add the generalized force of a wrench (global) at marker `m` (Jacobians from column `off`).
fn add_wrench(g: &mut DVector<f64>, m: &Marker, off: usize, force: &Vector3<f64>, moment: &Vector3<f64>) {
    for j in 0..m.jac_v.ncols() {
        g[off + j] += m.jac_v.column(j).dot(force) + m.jac_w.column(j).dot(moment);
    }
}

/// A marker at an interface master whose Jacobians select its own (v, ω) columns.
fn interface_marker() -> Marker {
    let mut m = Marker::zeros(6);
    m.jac_v.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
    m.jac_w.fixed_view_mut::<3, 3>(0, 3).copy_from(&Matrix3::identity());
    m
}

/// The host's state as probes read it.
struct Snapshot<'m> {
    mech: &'m Mechanism,
    t: f64,
    poses: Vec<Pose>,
    v: DVector<f64>,
    p_t: Vec<Vec<f64>>,
}

impl ProbeState for Snapshot<'_> {
    fn time(&self) -> f64 {
        self.t
    }
    fn mechanism(&self) -> &Mechanism {
        self.mech
    }
    fn poses(&self) -> &[Pose] {
        &self.poses
    }
    fn velocities(&self) -> &DVector<f64> {
        &self.v
    }
    fn thermal_outputs(&self) -> &[Vec<f64>] {
        &self.p_t
    }
    fn multipliers(&self) -> Option<&DVector<f64>> {
        None
    }
}

impl<'m> Host<'m> {
    fn snapshot(&self, t: f64, y: &[f64]) -> Snapshot<'m> {
        let mech = &self.model.mechanism;
        let mut poses = mech.initial_poses();
        let mut v = DVector::zeros(mech.n_vel());
        let mut p_t = vec![Vec::new(); mech.n_bodies()];
        for r in &self.rigid {
            let (pose, vel) = Self::rigid_state(y, r.offset);
            poses[r.body] = pose;
            v.rows_mut(mech.vel_range(r.body).start, 6).copy_from_slice(&vel);
        }
        for f in &self.fmus {
            let x = &y[f.offset..f.offset + f.n_x];
            let n_f = f.n_f;
            let q = UnitQuaternion::from_quaternion(Quaternion::new(x[3], x[4], x[5], x[6]));
            poses[f.body] = Pose { r: Vector3::new(x[0], x[1], x[2]), rot: q, p_f: x[7..7 + n_f].to_vec() };
            let v0 = 7 + n_f;
            v.rows_mut(mech.vel_range(f.body).start, 6 + n_f).copy_from_slice(&x[v0..v0 + 6 + n_f]);
            let z = &x[v0 + 6 + n_f..];
            if let Some(fo) = mech.first_order(f.body) {
                p_t[f.body] = fo.p_t(t, z);
            }
        }
        Snapshot { mech, t, poses, v, p_t }
    }
}

/// The FMU start values of body `b` from the monolithic model's consistent initial state.
fn start_values(model: &Model, b: usize) -> Result<Vec<(String, f64)>, String> {
    let solver = model.solver().map_err(err)?;
    let c = solver.config(b);
    let q = c.rot.quaternion();
    let mut v = Vec::new();
    // The FMU has `g` only when its body was reduced with gravity.
    let gravity = model.flexible.iter().any(|(i, f)| *i == b && f.effects().gravity);
    for i in 0..3 {
        v.push((format!("R0[{}]", i + 1), c.r[i]));
        v.push((format!("R_dot0[{}]", i + 1), c.r_dot[i]));
        v.push((format!("omega0[{}]", i + 1), c.omega[i]));
        if gravity {
            v.push((format!("g[{}]", i + 1), model.mechanism.gravity[i]));
        }
    }
    for (i, x) in [q.w, q.i, q.j, q.k].iter().enumerate() {
        v.push((format!("theta0[{}]", i + 1), *x));
    }
    for (i, (p, pd)) in c.p_f.iter().zip(c.p_f_dot).enumerate() {
        v.push((format!("p_f0[{}]", i + 1), *p));
        v.push((format!("p_f_dot0[{}]", i + 1), *pd));
    }
    for (i, z) in solver.first_order_states_of(b).iter().enumerate() {
        v.push((format!("z0[{}]", i + 1), *z));
    }
    Ok(v)
}

/// Whether a probe's column can be compared, and its compliance term (m, or rad for an
/// angle, from the joint stretch δ).
fn compliance(model: &Model, kind: &ProbeKind, delta: f64) -> Option<f64> {
    use ProbeKind as K;
    match kind {
        K::Position { .. } | K::Distance { .. } | K::ChordDeflection { .. } | K::Elongation { .. } => Some(3.0 * delta),
        K::DirectionAngle { from, to, .. } => {
            let solver = model.solver().ok()?;
            let at = |p: &crate::model::Point| match *p {
                crate::model::Point::Ground(x) => x,
                crate::model::Point::Marker { body, marker } => {
                    model.mechanism.body(body).marker(marker, &solver.config(body)).position
                }
            };
            let arm = (at(to) - at(from)).norm().max(1e-6);
            Some(3.0 * delta / arm)
        }
        K::DriverAngle { .. } | K::Temperature { .. } | K::TemperatureRange { .. } | K::ThermalEnergy { .. } => {
            Some(0.0)
        }
        _ => None,
    }
}

/// The monolithic run of `model` at half its step, sampled at the times of its own run.
fn half_step_run(model: &Model) -> Result<Vec<Vec<f64>>, String> {
    let s = &model.settings;
    let mut solver =
        crate::solver::GeneralizedAlpha::new(&model.mechanism, 0.5 * s.step, s.rho_inf, s.solver_options())
            .map_err(err)?;
    let (n, every) = (s.n_steps(), s.every.max(1));
    let mut sampler = Sampler::new(model.probes.len());
    let mut row = Vec::new();
    model.sample(&mut sampler, &solver, &mut row);
    let mut rows = vec![row.clone()];
    for k in 1..=n {
        for _ in 0..2 {
            solver.step().map_err(|e| format!("the monolithic run at half the step failed: {e}"))?;
        }
        if k % every == 0 || k == n {
            model.sample(&mut sampler, &solver, &mut row);
            rows.push(row.clone());
        }
    }
    Ok(rows)
}

/// Run the check: the monolithic run of `model` and the co-simulation of the same model with
/// each flexible body from its FMU unpacked at `fmus[(body, folder)]`; `scene` gives the
/// flexible bodies' patch signals.
pub fn check(
    model: &Model,
    scene: &SystemScene,
    fmus: &[(usize, PathBuf)],
    settings: CheckSettings,
) -> Result<CheckReport, String> {
    let k = settings.joint_stiffness;
    if !(k > 0.0 && k.is_finite()) {
        return Err(format!("joint stiffness {k}: must be positive"));
    }
    // Monolithic reference.
    let t0 = Instant::now();
    let mut reference = Recorder::default();
    let report = simulate(model, &mut reference);
    if let Some(e) = report.failure {
        return Err(format!("the monolithic run failed: {e}"));
    }
    let seconds_monolithic = t0.elapsed().as_secs_f64();
    // The same run at half the step, sampled at the same times: |x_h − x_{h/2}| estimates the
    // monolithic run's own time-discretization error.
    let half = half_step_run(model)?;

    // The host.
    let mech = &model.mechanism;
    let mut y: Vec<f64> = Vec::new();
    let mut scale: Vec<f64> = Vec::new();
    let mut n_cols = 0;
    let mut fmu_sides = Vec::new();
    for (b, dir) in fmus {
        let mut me = ModelExchange::instantiate(dir, &format!("check_{b}")).map_err(err)?;
        for (name, v) in start_values(model, *b)? {
            let vr = me.vr(&name).map_err(err)?;
            me.set_reals(&[vr], &[v]).map_err(err)?;
        }
        let item = &scene.bodies[*b];
        let mut thermal = Vec::new();
        let heated = model.flexible.iter().any(|(i, f)| i == b && f.n_t() > 0);
        if heated {
            for p in &item.patches {
                let (suffix, signal) = match &p.load {
                    PatchLoad::Temperature { temperature } => ("temperature", temperature),
                    PatchLoad::HeatFlux { flux } => ("flux", flux),
                    PatchLoad::Convection { ambient, .. } => ("ambient", ambient),
                };
                thermal.push((me.vr(&format!("patch.{}.{suffix}", p.name)).map_err(err)?, signal.clone()));
            }
        }
        me.setup_experiment(0.0).map_err(err)?;
        me.enter_initialization_mode().map_err(err)?;
        for (vr, signal) in &thermal {
            me.set_reals(&[*vr], &[signal.at(0.0)]).map_err(err)?;
        }
        me.exit_initialization_mode().map_err(err)?;
        let n_if = item.interfaces.len();
        let name = |k: usize, what: &str, i: usize| format!("marker[{}].{what}[{}]", k + 1, i + 1);
        let mut kinematics = Vec::new();
        let mut loads = Vec::new();
        for m in 0..n_if {
            let mut kin = Vec::new();
            for what in ["position", "velocity", "angular_velocity"] {
                for i in 0..3 {
                    kin.push(me.vr(&name(m, what, i)).map_err(err)?);
                }
            }
            for i in 1..=3 {
                for j in 1..=3 {
                    kin.push(me.vr(&format!("marker[{}].rotation[{i},{j}]", m + 1)).map_err(err)?);
                }
            }
            kinematics.push(kin);
            let mut ld = Vec::new();
            for what in ["force", "moment"] {
                for i in 0..3 {
                    ld.push(me.vr(&name(m, what, i)).map_err(err)?);
                }
            }
            loads.push(ld);
        }
        let offset = y.len();
        let n_x = me.n_states();
        y.extend(me.states().map_err(err)?);
        scale.extend(me.nominals().map_err(err)?);
        let columns = (0..n_if).map(|m| n_cols + 6 * m).collect();
        n_cols += 6 * n_if;
        fmu_sides.push(Fmu {
            body: *b,
            me,
            offset,
            n_x,
            n_f: mech.body(*b).n_f(),
            kinematics,
            loads,
            thermal,
            columns,
            markers: vec![interface_marker(); n_if],
        });
    }
    let solver0 = model.solver().map_err(err)?;
    let mut rigid = Vec::new();
    for b in 0..mech.n_bodies() {
        if fmus.iter().any(|(i, _)| *i == b) {
            continue;
        }
        if mech.body(b).n_f() > 0 {
            return Err(format!("body `{}` is flexible but has no FMU", model.bodies[b].name));
        }
        let c = solver0.config(b);
        let q = c.rot.quaternion();
        let offset = y.len();
        y.extend_from_slice(&[c.r.x, c.r.y, c.r.z, q.w, q.i, q.j, q.k]);
        y.extend_from_slice(&[c.r_dot.x, c.r_dot.y, c.r_dot.z, c.omega.x, c.omega.y, c.omega.z]);
        scale.extend_from_slice(&[0.1, 0.1, 0.1, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 100.0, 100.0, 100.0]);
        rigid.push(Rigid { body: b, offset, column: n_cols });
        n_cols += 6;
    }
    // Penalty constants: the mechanism's size and its lightest body.
    let size = (0..mech.n_bodies())
        .flat_map(|b| {
            let c = solver0.config(b);
            (0..mech.body(b).n_markers()).map(move |m| (b, m, c.r))
        })
        .map(|(b, m, _)| mech.body(b).marker(m, &solver0.config(b)).position.norm())
        .fold(0.1, f64::max);
    let m_min = (0..mech.n_bodies()).map(|b| mech.body(b).mass()).fold(f64::INFINITY, f64::min);
    let c = 2.0 * (k * m_min).sqrt();
    let k_rot = 1e-2 * k * size * size;
    let mut host = Host {
        model,
        fmus: fmu_sides,
        rigid,
        n_cols,
        k,
        c,
        k_rot,
        c_rot: k_rot * c / k,
        size,
        max_stretch: vec![0.0; mech.joints().len() + mech.drivers().len()],
        record: false,
        kin: Vec::new(),
    };
    drop(solver0);

    // Run, sampling as the monolithic run does.
    let t0 = Instant::now();
    let (h, n_steps, every) = (model.settings.step, model.settings.n_steps(), model.settings.every.max(1));
    let mut sampler = Sampler::new(model.probes.len());
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut row = Vec::new();
    let mut sample = |host: &mut Host, t: f64, y: &[f64], rows: &mut Vec<Vec<f64>>| -> Result<(), String> {
        // Evaluate once at the sample to record the joint forces.
        host.record = true;
        let mut dy = vec![0.0; y.len()];
        host.rate(t, y, &mut dy)?;
        host.record = false;
        let snap = host.snapshot(t, y);
        model.sample(&mut sampler, &snap, &mut row);
        rows.push(row.clone());
        Ok(())
    };
    sample(&mut host, 0.0, &y, &mut rows)?;
    // A fresh Newton matrix every step, and patience: the penalty springs on the bodies'
    // small rotary inertias are far stiffer than the step (ω h up to 1e3), and modified
    // Newton converges on them linearly.
    let mut integrator = Sdirk2::new(1);
    integrator.max_iterations = 40;
    let theta: Vec<(usize, usize)> =
        host.fmus.iter().map(|f| (f.offset + 3, 4)).chain(host.rigid.iter().map(|r| (r.offset + 3, 4))).collect();
    for s in 0..n_steps {
        let t = s as f64 * h;
        integrator.step(&mut host, t, h, &mut y, &scale).map_err(|e| format!("co-simulation at t = {t} s: {e}"))?;
        // Keep the Euler parameters on the unit sphere.
        for &(o, n) in &theta {
            let norm = y[o..o + n].iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm > 0.0 {
                y[o..o + n].iter_mut().for_each(|x| *x /= norm);
            }
        }
        for f in &mut host.fmus {
            f.me.completed_integrator_step().map_err(err)?;
        }
        let k = s + 1;
        if k % every == 0 || k == n_steps {
            sample(&mut host, k as f64 * h, &y, &mut rows)?;
        }
    }
    let seconds_external = t0.elapsed().as_secs_f64();
    for f in &mut host.fmus {
        f.me.terminate().map_err(err)?;
    }

    // Compare, column by column.
    let delta = host.max_stretch.iter().sum::<f64>();
    let mut columns = Vec::new();
    let mut j = 1;
    for p in &model.probes {
        let comp = compliance(model, &p.kind, delta);
        for name in p.columns() {
            let (a, b): (Vec<f64>, Vec<f64>) = reference.rows.iter().zip(&rows).map(|(r, x)| (r[j], x[j])).unzip();
            let range =
                a.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - a.iter().cloned().fold(f64::INFINITY, f64::min);
            let max_error = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
            let self_convergence =
                reference.rows.iter().zip(&half).map(|(r, x)| (r[j] - x[j]).abs()).fold(0.0, f64::max);
            let discretization = 1e-3 * range + 5.0 * self_convergence;
            let tolerance = comp.map(|c| settings.tolerance_scale * (c + discretization + 1e-12));
            let ok = tolerance.is_none_or(|t| max_error <= t);
            columns.push(ColumnVerdict {
                column: name,
                max_error,
                tolerance,
                compliance: comp.unwrap_or(f64::NAN),
                discretization,
                range,
                ok,
            });
            j += 1;
        }
    }
    let agree = columns.iter().all(|c| c.ok);
    Ok(CheckReport {
        columns,
        joint_stretch: delta,
        max_joint_stretch: host.max_stretch.clone(),
        joint_damping: host.c,
        rotational_stiffness: host.k_rot,
        seconds_external,
        seconds_monolithic,
        agree,
    })
}
