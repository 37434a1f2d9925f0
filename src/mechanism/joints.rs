//! Joints and drivers as sets of scalar constraint equations built from three primitives
//! (coincident points, perpendicular axes, an axis perpendicular to a separation), each
//! giving its residual Φ, its velocity Jacobian row over v, and the velocity-dependent
//! acceleration term, from the markers' Jacobians and biases.
//!
//! Conventions: a joint connects frame `a` to frame `b` (a body marker or a ground frame);
//! the joint axis of revolute, cylindrical and prismatic joints is the z axis of both
//! marker frames; d = p_b − p_a.
//!
//! For every scalar equation Φ(q, t) = 0 the evaluation provides
//! * Φ,
//! * the row J with Φ̇ = J v + Φ_t,
//! * Φ_t (only the driver depends on time),
//! * the bias b with Φ̈ = J v̇ + b, stored as γ = −b so that the acceleration-level
//!   constraint reads J v̇ = γ.

use nalgebra::{DMatrix, Matrix3, Vector3};
use std::fmt;

/// A frame fixed to the ground: origin (global, m) and rotation (frame → global).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub position: Vector3<f64>,
    pub rotation: Matrix3<f64>,
}

impl Frame {
    /// A ground frame at `position` with axes parallel to the global axes.
    pub fn at(position: Vector3<f64>) -> Self {
        Frame { position, rotation: Matrix3::identity() }
    }
}

/// What one side of a joint is attached to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Attach {
    /// A frame fixed to the ground.
    Ground(Frame),
    /// Marker `marker` of body `body` (indices into the mechanism's bodies and that body's
    /// markers).
    Marker { body: usize, marker: usize },
}

/// Kinds of joints, with the equations they impose (a, b the two frames).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// p_a = p_b (3 equations).
    Spherical,
    /// Spherical plus (A_a axis_a) · (A_b axis_b) = 0 (4 equations); the axes are given in
    /// the marker frames and must be perpendicular in the assembled configuration.
    Universal { axis_a: Vector3<f64>, axis_b: Vector3<f64> },
    /// Spherical plus z_a ⟂ x_b, z_a ⟂ y_b: rotation about the common z axis (5 equations).
    Revolute,
    /// z_a ⟂ x_b, z_a ⟂ y_b, x_a · d = 0, y_a · d = 0: slide along and turn about z_a
    /// (4 equations).
    Cylindrical,
    /// Cylindrical plus x_a ⟂ y_b (no relative rotation): slide along z_a (5 equations).
    Prismatic,
    /// Spherical plus z_a ⟂ x_b, z_a ⟂ y_b, x_a ⟂ y_b: no relative motion (6 equations).
    Fixed,
}

impl JointKind {
    /// For each equation (in the order the rows are written): whether it is a position
    /// equation (m) rather than an orientation one (a dot product of unit axes).
    pub fn translational_rows(&self) -> Vec<bool> {
        match self {
            JointKind::Spherical => vec![true; 3],
            JointKind::Universal { .. } => vec![true, true, true, false],
            JointKind::Revolute => vec![true, true, true, false, false],
            JointKind::Fixed => vec![true, true, true, false, false, false],
            JointKind::Cylindrical => vec![false, false, true, true],
            JointKind::Prismatic => vec![false, false, true, true, false],
        }
    }

    /// Number of scalar constraint equations.
    pub fn n_equations(&self) -> usize {
        match self {
            JointKind::Spherical => 3,
            JointKind::Universal { .. } | JointKind::Cylindrical => 4,
            JointKind::Revolute | JointKind::Prismatic => 5,
            JointKind::Fixed => 6,
        }
    }
}

/// A joint between two frames.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    pub kind: JointKind,
    pub a: Attach,
    pub b: Attach,
}

/// A prescribed angle (rad) or position (m) φ(t) with its first two derivatives.
pub enum AngleLaw {
    /// φ = φ₀ + ω t.
    ConstantSpeed { phi0: f64, speed: f64 },
    /// Any law: returns (φ, φ̇, φ̈) at t.
    Custom(Box<dyn Fn(f64) -> (f64, f64, f64) + Send + Sync>),
}

impl AngleLaw {
    /// (φ, φ̇, φ̈) at time t.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        match self {
            AngleLaw::ConstantSpeed { phi0, speed } => (phi0 + speed * t, *speed, 0.0),
            AngleLaw::Custom(f) => f(t),
        }
    }
}

impl fmt::Debug for AngleLaw {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AngleLaw::ConstantSpeed { phi0, speed } => {
                write!(f, "ConstantSpeed {{ phi0: {phi0}, speed: {speed} }}")
            }
            AngleLaw::Custom(_) => write!(f, "Custom(..)"),
        }
    }
}

/// A driver: one equation prescribing the motion of marker `marker` of body `body` relative
/// to a ground frame (rotation `ground`) by the law φ(t).
///
/// Rotation (`slide_from` `None`): the angle of the marker's x axis about the ground z axis,
/// measured from the ground x axis towards the ground y axis, is φ(t). One equation,
/// Φ = x_m · (y_g cos φ − x_g sin φ) = sin(θ − φ) for a marker turned by θ about z_g; it is
/// meant for a body whose rotation axis is already fixed (revolute joint to ground about the
/// same axis).
///
/// Translation (`slide_from` the ground point o): the marker's position along the ground z
/// axis is φ(t), Φ = z_g · (p_m − o) − φ(t), m; meant for a body already on a prismatic
/// joint to ground along z_g.
#[derive(Debug)]
pub struct Driver {
    pub body: usize,
    pub marker: usize,
    pub ground: Matrix3<f64>,
    pub law: AngleLaw,
    pub slide_from: Option<Vector3<f64>>,
}

/// Kinematics of one side of a joint, global frame, borrowing the marker's Jacobians.
pub(crate) struct Kin<'m> {
    /// Velocity offset of the body and the marker's 3 × n_vel Jacobians (velocity, angular
    /// velocity); `None` for the ground.
    pub jac: Option<(usize, &'m DMatrix<f64>, &'m DMatrix<f64>)>,
    pub p: Vector3<f64>,
    pub rot: Matrix3<f64>,
    pub v: Vector3<f64>,
    pub w: Vector3<f64>,
    pub bias_v: Vector3<f64>,
    pub bias_w: Vector3<f64>,
}

impl<'m> Kin<'m> {
    pub fn ground(f: &Frame) -> Self {
        Kin {
            jac: None,
            p: f.position,
            rot: f.rotation,
            v: Vector3::zeros(),
            w: Vector3::zeros(),
            bias_v: Vector3::zeros(),
            bias_w: Vector3::zeros(),
        }
    }

    /// A body marker at velocity offset `offset`.
    pub fn marker(m: &'m crate::body::Marker, offset: usize) -> Self {
        Kin {
            jac: Some((offset, &m.jac_v, &m.jac_w)),
            p: m.position,
            rot: m.rotation,
            v: m.velocity,
            w: m.angular_velocity,
            bias_v: m.accel_bias,
            bias_w: m.ang_accel_bias,
        }
    }

    fn axis(&self, local: &Vector3<f64>) -> Vector3<f64> {
        self.rot * local
    }
}

/// One side of a joint evaluated outside a mechanism ([`joint_rows`]): a ground frame, or
/// a marker's kinematics whose Jacobians cover the caller's columns from `offset` on.
pub enum JointSide<'m> {
    Ground(Frame),
    Marker { marker: &'m crate::body::Marker, offset: usize },
}

impl<'m> JointSide<'m> {
    fn kin(&self) -> Kin<'m> {
        match self {
            JointSide::Ground(f) => Kin::ground(f),
            JointSide::Marker { marker, offset } => Kin::marker(marker, *offset),
        }
    }
}

fn empty_eval(n: usize, n_cols: usize) -> ConstraintEval {
    ConstraintEval {
        phi: nalgebra::DVector::zeros(n),
        jac: DMatrix::zeros(n, n_cols),
        phi_t: nalgebra::DVector::zeros(n),
        gamma: nalgebra::DVector::zeros(n),
    }
}

/// The equations of a joint of `kind` between `a` and `b`, with J over `n_cols` columns: what
/// a host that joins bodies by penalty forces instead of constraints needs
/// (docs/theory.md, "Joints").
pub fn joint_rows(kind: &JointKind, a: &JointSide, b: &JointSide, n_cols: usize) -> ConstraintEval {
    let mut ev = empty_eval(kind.n_equations(), n_cols);
    Rows { ev: &mut ev, row: 0 }.joint(kind, &a.kin(), &b.kin());
    ev
}

/// The equation of driver `d` with its marker side `m` (see [`Driver`]).
pub fn driver_row(m: &JointSide, d: &Driver, t: f64, n_cols: usize) -> ConstraintEval {
    let mut ev = empty_eval(1, n_cols);
    Rows { ev: &mut ev, row: 0 }.driver(&m.kin(), d, t);
    ev
}

/// Output of a constraint evaluation, rows in joint order then driver order.
#[derive(Clone, Debug)]
pub struct ConstraintEval {
    /// Φ(q, t).
    pub phi: nalgebra::DVector<f64>,
    /// Velocity Jacobian J = ∂Φ̇/∂v, n_c × n_vel.
    pub jac: DMatrix<f64>,
    /// Φ_t: Φ̇ = J v + Φ_t.
    pub phi_t: nalgebra::DVector<f64>,
    /// γ: Φ̈ = 0 ⇔ J v̇ = γ.
    pub gamma: nalgebra::DVector<f64>,
}

/// Writes constraint rows into a [`ConstraintEval`].
pub(crate) struct Rows<'e> {
    pub ev: &'e mut ConstraintEval,
    pub row: usize,
}

impl Rows<'_> {
    /// J[row] += sign cᵀ jac_v (`angular` false) or sign cᵀ jac_w (`angular` true) of `k`.
    /// (Every equation's row is one of the two for each side: a point or an axis.)
    fn add_jac(&mut self, k: &Kin, angular: bool, c: &Vector3<f64>, sign: f64) {
        if let Some((off, jac_v, jac_w)) = k.jac {
            // Column-major slices: this is the innermost loop of every constraint evaluation.
            let nc = self.ev.jac.nrows();
            let row = self.row;
            let jac = if angular { jac_w.as_slice() } else { jac_v.as_slice() };
            let out = &mut self.ev.jac.as_mut_slice()[off * nc..];
            let (c0, c1, c2) = (sign * c[0], sign * c[1], sign * c[2]);
            for (j, col) in jac.chunks_exact(3).enumerate() {
                out[j * nc + row] += c0 * col[0] + c1 * col[1] + c2 * col[2];
            }
        }
    }

    /// J[row] += sign · (row `i` of `k`'s jac_v).
    fn add_jac_component(&mut self, k: &Kin, i: usize, sign: f64) {
        if let Some((off, jac_v, _)) = k.jac {
            let nc = self.ev.jac.nrows();
            let row = self.row;
            let out = &mut self.ev.jac.as_mut_slice()[off * nc..];
            for (j, col) in jac_v.as_slice().chunks_exact(3).enumerate() {
                out[j * nc + row] += sign * col[i];
            }
        }
    }

    fn finish(&mut self, phi: f64, phi_t: f64, bias: f64) {
        self.ev.phi[self.row] = phi;
        self.ev.phi_t[self.row] = phi_t;
        self.ev.gamma[self.row] = -bias;
        self.row += 1;
    }

    /// Component `i` of p_b − p_a = 0.
    fn position(&mut self, ka: &Kin, kb: &Kin, i: usize) {
        self.add_jac_component(kb, i, 1.0);
        self.add_jac_component(ka, i, -1.0);
        self.finish(kb.p[i] - ka.p[i], 0.0, kb.bias_v[i] - ka.bias_v[i]);
    }

    /// (A_a ā) · (A_b b̄) = 0: Φ̇ = (a × b) · (ω_a − ω_b).
    fn dot1(&mut self, ka: &Kin, abar: &Vector3<f64>, kb: &Kin, bbar: &Vector3<f64>) {
        let a = ka.axis(abar);
        let b = kb.axis(bbar);
        let axb = a.cross(&b);
        self.add_jac(ka, true, &axb, 1.0);
        self.add_jac(kb, true, &axb, -1.0);
        let dw = ka.w - kb.w;
        let d_axb = ka.w.cross(&a).cross(&b) + a.cross(&kb.w.cross(&b));
        let bias = axb.dot(&(ka.bias_w - kb.bias_w)) + d_axb.dot(&dw);
        self.finish(a.dot(&b), 0.0, bias);
    }

    /// (A_a ā) · (p_b − p_a) = 0: Φ̇ = ω_a · (a × d) + a · (ṗ_b − ṗ_a).
    fn dot2(&mut self, ka: &Kin, abar: &Vector3<f64>, kb: &Kin) {
        let a = ka.axis(abar);
        let d = kb.p - ka.p;
        let d_dot = kb.v - ka.v;
        let axd = a.cross(&d);
        self.add_jac(ka, true, &axd, 1.0);
        self.add_jac(kb, false, &a, 1.0);
        self.add_jac(ka, false, &a, -1.0);
        let wxa = ka.w.cross(&a);
        let bias =
            axd.dot(&ka.bias_w) + ka.w.dot(&wxa.cross(&d)) + 2.0 * wxa.dot(&d_dot) + a.dot(&(kb.bias_v - ka.bias_v));
        self.finish(a.dot(&d), 0.0, bias);
    }

    /// The joint's equations.
    pub fn joint(&mut self, kind: &JointKind, ka: &Kin, kb: &Kin) {
        let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
        match kind {
            JointKind::Spherical => (0..3).for_each(|i| self.position(ka, kb, i)),
            JointKind::Universal { axis_a, axis_b } => {
                (0..3).for_each(|i| self.position(ka, kb, i));
                self.dot1(ka, axis_a, kb, axis_b);
            }
            JointKind::Revolute | JointKind::Fixed => {
                (0..3).for_each(|i| self.position(ka, kb, i));
                self.dot1(ka, &z, kb, &x);
                self.dot1(ka, &z, kb, &y);
                if *kind == JointKind::Fixed {
                    self.dot1(ka, &x, kb, &y);
                }
            }
            JointKind::Cylindrical | JointKind::Prismatic => {
                self.dot1(ka, &z, kb, &x);
                self.dot1(ka, &z, kb, &y);
                self.dot2(ka, &x, kb);
                self.dot2(ka, &y, kb);
                if *kind == JointKind::Prismatic {
                    self.dot1(ka, &x, kb, &y);
                }
            }
        }
    }

    /// The driver's equation (see [`Driver`]).
    pub fn driver(&mut self, km: &Kin, d: &Driver, t: f64) {
        match d.slide_from {
            None => self.rotation_driver(km, &d.ground, &d.law, t),
            Some(o) => self.translation_driver(km, &d.ground, &o, &d.law, t),
        }
    }

    /// Φ = z_g · (p_m − o) − s(t): Φ̇ = z_g · v_m − ṡ, Φ̈ = z_g · (a_m) − s̈.
    fn translation_driver(&mut self, km: &Kin, ground: &Matrix3<f64>, o: &Vector3<f64>, law: &AngleLaw, t: f64) {
        let (s, s_d, s_dd) = law.eval(t);
        let z: Vector3<f64> = ground.column(2).into();
        self.add_jac(km, false, &z, 1.0);
        self.finish(z.dot(&(km.p - o)) - s, -s_d, z.dot(&km.bias_v) - s_dd);
    }

    /// The rotation driver's equation Φ = e · c(t), e = x axis of the marker,
    /// c = y_g cos φ − x_g sin φ.
    fn rotation_driver(&mut self, km: &Kin, ground: &Matrix3<f64>, law: &AngleLaw, t: f64) {
        let (phi, phi_d, phi_dd) = law.eval(t);
        let (s, c) = phi.sin_cos();
        let xg: Vector3<f64> = ground.column(0).into();
        let yg: Vector3<f64> = ground.column(1).into();
        let cv = yg * c - xg * s;
        let dv = xg * c + yg * s;
        let c_dot = -phi_d * dv;
        let c_ddot = -phi_dd * dv - phi_d * phi_d * cv;
        let e = km.axis(&Vector3::x());
        let exc = e.cross(&cv);
        self.add_jac(km, true, &exc, 1.0);
        let wxe = km.w.cross(&e);
        let bias = exc.dot(&km.bias_w) + km.w.dot(&wxe.cross(&cv)) + 2.0 * wxe.dot(&c_dot) + e.dot(&c_ddot);
        self.finish(e.dot(&cv), e.dot(&c_dot), bias);
    }
}
