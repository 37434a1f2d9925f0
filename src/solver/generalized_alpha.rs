//! Generalized-α for the index-3 constrained system of a [`Mechanism`], after Arnold &
//! Brüls (2007), with body configurations updated on R³ × SO(3) × Rⁿ:
//!
//!   M(q₁) v̇₁ + J(q₁)ᵀ λ₁ = h(q₁, v₁),  Φ(q₁, t₁) = 0,
//!   q₁ = q₀ ∘ exp(Δq),  Δq = h v₀ + h²(½ − β) a₀ + h² β a₁,
//!   v₁ = v₀ + h(1 − γ) a₀ + h γ a₁,  (1 − α_m) a₁ + α_m a₀ = (1 − α_f) v̇₁ + α_f v̇₀,
//!
//! and the first-order states by the first-order form of the same recurrence,
//!
//!   ż₁ = f(t₁, z₁),  z₁ = z₀ + h(1 − γ) w₀ + h γ w₁,  (1 − α_m) w₁ + α_m w₀ = (1 − α_f) ż₁ + α_f ż₀,
//!
//! which is second-order accurate (γ = ½ + α_f − α_m) and A-stable with spectral radius ρ∞
//! at infinity for ρ∞ ∈ [0.5, 1] (1/3 at ρ∞ = 0).
//!
//! Newton unknowns: the tangent increment Δq (v, v̇, a follow linearly: ∂v̇/∂Δq = β',
//! ∂v/∂Δq = γ'), λ, and z. The mechanical rows are divided by β' = (1 − α_m)/(β h² (1 − α_f))
//! and the multipliers scaled by 1/β', so that the iteration matrix
//!   [M + (γ'/β') C_t + K_t/β'   Jᵀ]
//!   [J                          0 ]
//! is O(1) for any h (Bottasso, Bauchau & Cardona's scaling). C_t and K_t are the bodies'
//! structural damping and stiffness by default when a body has structural coordinates
//! ([`Tangent::Structural`]), with the finite-difference tangents of the whole residual as a
//! per-step fallback ([`Tangent`]); the matrix is LU-factorised and reused across
//! iterations and steps until convergence slows (modified Newton). The first-order block I − F/κ is
//! factorised once (F = ∂f/∂z is constant). The small coupling of z into the mechanical
//! residual (through p_T) is left out of the iteration matrix.

use super::saddle::BlockSaddle;
use crate::body::Config;
use crate::kernels;
use crate::mechanism::{ConstraintEval, Dynamics, Mechanism, MechanismError, Pose, Workspace};
use nalgebra::{DMatrix, DVector, Dyn, LU, Matrix3, Vector3};

/// Rotation increments per step below which the iteration matrix uses T = I (rad).
const T_NEGLIGIBLE: f64 = 0.02;

/// Right Jacobian of SO(3): exp(x + δ) ≈ exp(x) exp(T(x) δ).
fn so3_right_jacobian(x: &Vector3<f64>) -> Matrix3<f64> {
    let th = x.norm();
    let xt = x.cross_matrix();
    let (c1, c2) = if th < 1e-6 {
        (0.5 - th * th / 24.0, 1.0 / 6.0 - th * th / 120.0)
    } else {
        ((1.0 - th.cos()) / (th * th), (th - th.sin()) / (th * th * th))
    };
    Matrix3::identity() - xt * c1 + xt * xt * c2
}

/// Why the integrator stopped.
#[derive(Debug, thiserror::Error)]
pub enum SolverError {
    #[error("generalized-α: invalid settings: {0}")]
    InvalidSettings(String),
    #[error("generalized-α: inconsistent initial state: {0}")]
    Initial(#[from] MechanismError),
    #[error(
        "generalized-α: Newton did not converge at t = {time} s (step {step} s): scaled residual \
         {residual:e} after {iterations} iterations; {hint}"
    )]
    NewtonFailure { time: f64, step: f64, residual: f64, iterations: usize, hint: &'static str },
    #[error("generalized-α: singular iteration matrix at t = {time} s; {hint}")]
    SingularMatrix { time: f64, hint: &'static str },
}

const HINT_STEP: &str = "reduce the step size h, or check the joint geometry and the initial conditions";
const HINT_FLOOR: &str = "the step failed even when split down to the solver's smallest substep \
     (SolverOptions::max_halvings); check the joint geometry, the initial conditions and whether the loads \
     drive the bodies outside the model's range";
const HINT_SINGULAR: &str =
    "redundant or degenerate constraints (check the joint axes, e.g. a universal joint at gimbal lock)";

/// Newton settings.
#[derive(Clone, Debug)]
pub struct SolverOptions {
    /// Convergence: every component of the Newton correction of Δq (m, rad, p_f units) is at
    /// most `atol + rtol ‖Δq‖∞`, and of z at most `atol_first_order + rtol |z_i|`.
    pub atol: f64,
    pub rtol: f64,
    pub atol_first_order: f64,
    /// Iterations before a step is declared failed.
    pub max_iterations: usize,
    /// A step whose Newton iteration fails is redone in substeps: halved (h/2, h/4, …) down
    /// to h/2^max_halvings, growing back by doubling once substeps succeed, so that the
    /// step still ends on the grid t = k h. 0: no substeps, a failed step is an error.
    pub max_halvings: u32,
    /// The tangent terms of the iteration matrix; `None`: [`Tangent::Structural`] when some
    /// body has structural coordinates (stiff elastic modes need K_ff), else
    /// [`Tangent::Mass`].
    pub tangent: Option<Tangent>,
    /// When Newton fails on a step with a matrix lacking terms ([`Tangent::Mass`] or
    /// [`Tangent::Structural`]), retry the step once with [`Tangent::FiniteDifference`].
    pub fallback_to_finite_difference: bool,
    /// Reuse the factorised iteration matrix across iterations (and, without
    /// `refresh_each_step`, across steps).
    pub reuse_jacobian: bool,
    /// Rebuild the matrix at the first iteration of every step; `None`: when some body has
    /// structural coordinates. With the structured
    /// factorisation a rebuild costs about one residual evaluation, while a matrix kept from
    /// the last step slows the contraction from θ ≈ 0.02 to 0.3–0.6 on a flexible rod (its
    /// light twist coordinate sees the mass matrix change by percents per step), which
    /// costs more iterations than the rebuild.
    pub refresh_each_step: Option<bool>,
    /// Rebuild the matrix when the corrections contract by a factor θ larger than this per
    /// iteration (at once within a step, and at the start of the next step).
    pub refresh_contraction: f64,
    /// Rebuild the matrix at the next step when a step needed more iterations than this.
    pub refresh_iterations: usize,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            atol: 1e-11,
            rtol: 1e-9,
            atol_first_order: 1e-9,
            max_iterations: 20,
            max_halvings: 10,
            tangent: None,
            fallback_to_finite_difference: true,
            reuse_jacobian: true,
            refresh_each_step: None,
            refresh_contraction: 0.25,
            refresh_iterations: 4,
        }
    }
}

/// Which tangent terms the iteration matrix
///   [M + (γ'/β') C_t + K_t/β'   Jᵀ]
///   [J T                        0 ]
/// carries in C_t and K_t (M, J and the SO(3) tangent operator T are always exact).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tangent {
    /// None (C_t = K_t = 0): what rigid bodies need, the left-out terms are O(h).
    Mass,
    /// The bodies' structural stiffness and damping, K_t = K_ff, C_t = D_ff: analytic and
    /// free to build (M comes with the residual). Left out: the inertia, gyroscopic and
    /// constraint-force (geometric) tangents, small against M β' at the steps used.
    Structural,
    /// Finite-difference C_t, K_t of the whole mechanical residual: exact, at 2 n_vel
    /// residual evaluations per matrix.
    FiniteDifference,
}

/// Statistics of one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepStats {
    /// Newton iterations.
    pub iterations: usize,
    /// Iteration-matrix factorisations.
    pub jacobian_updates: usize,
    /// Last Newton correction relative to the tolerance.
    pub correction: f64,
    /// The step was retried with the finite-difference matrix (see
    /// [`SolverOptions::fallback_to_finite_difference`]).
    pub fell_back: bool,
    /// Substeps the step was split into after its Newton iteration failed at the full h
    /// (0: it was not split; see [`SolverOptions::max_halvings`]).
    pub substeps: usize,
}

/// Cumulative Newton statistics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NewtonStats {
    pub steps: usize,
    pub iterations: usize,
    pub jacobian_updates: usize,
    pub max_iterations_in_step: usize,
    /// Steps retried with the finite-difference matrix.
    pub fallbacks: usize,
    /// The first step was redone from the plain starting value a₀ = v̇₀ (see
    /// [`GeneralizedAlpha::step`]).
    pub plain_start: bool,
    /// Steps split into substeps, the substeps they took in all, and the smallest substep
    /// (s; 0 when no step was split).
    pub split_steps: usize,
    pub substeps: usize,
    pub smallest_substep: f64,
}

/// The factorised iteration matrix: by its block structure when every body block is
/// positive definite ([`BlockSaddle`]), else a dense LU.
enum Factor {
    /// The solver's [`BlockSaddle`] holds the factorisation.
    Block,
    Dense(LU<f64, Dyn, Dyn>),
}

/// The buffers of one residual evaluation, reused across iterations and steps so that the
/// Newton loop does not allocate for them.
struct Eval {
    ws: Workspace,
    dynamics: Dynamics,
    cons: ConstraintEval,
    /// Mechanical residual M v̇ − h + Jᵀ λ.
    r: DVector<f64>,
    /// Right-hand side [−r/β'; −Φ], overwritten with the Newton correction.
    rhs: DVector<f64>,
    /// J T, the constraint rows of the iteration matrix.
    jt: DMatrix<f64>,
}

impl Eval {
    fn new(mech: &Mechanism) -> Eval {
        let (nv, nc) = (mech.n_vel(), mech.n_constraints());
        Eval {
            ws: mech.workspace(),
            dynamics: Dynamics { mass: DMatrix::zeros(nv, nv), forces: DVector::zeros(nv) },
            cons: ConstraintEval {
                phi: DVector::zeros(nc),
                jac: DMatrix::zeros(nc, nv),
                phi_t: DVector::zeros(nc),
                gamma: DVector::zeros(nc),
            },
            r: DVector::zeros(nv),
            rhs: DVector::zeros(nv + nc),
            jt: DMatrix::zeros(nc, nv),
        }
    }

    /// Evaluate the mechanism at (t, q, v) and the residual r = M v̇ − h + Jᵀ λ.
    #[allow(clippy::too_many_arguments)]
    fn residual(
        &mut self,
        mech: &Mechanism,
        t: f64,
        q: &[Pose],
        v: &DVector<f64>,
        vdot: &DVector<f64>,
        lam: &DVector<f64>,
        p_t: &[Vec<f64>],
    ) {
        mech.dynamics_into(q, v, p_t, &mut self.ws, &mut self.dynamics);
        mech.add_applied_forces(t, q, v, p_t, &mut self.ws, &mut self.dynamics.forces);
        mech.constraints_into(t, q, v, p_t, &mut self.ws, &mut self.cons);
        // r = M v̇ − h + Jᵀ λ, M block diagonal by body; on slices of the column-major
        // buffers (nalgebra's general gemv on views costs more in set-up than in flops here).
        let nv = self.r.len();
        let (mass, forces, vd) = (self.dynamics.mass.as_slice(), self.dynamics.forces.as_slice(), vdot.as_slice());
        let r = self.r.as_mut_slice();
        for (x, f) in r.iter_mut().zip(forces) {
            *x = -f;
        }
        for b in 0..mech.n_bodies() {
            let rg = mech.vel_range(b);
            for j in rg.clone() {
                kernels::axpy(vd[j], &mass[j * nv + rg.start..j * nv + rg.end], &mut r[rg.clone()]);
            }
        }
        let nc = lam.len();
        if nc > 0 {
            for (x, col) in r.iter_mut().zip(self.cons.jac.as_slice().chunks_exact(nc)) {
                *x += kernels::dot(col, lam.as_slice());
            }
        }
    }
}

/// The scheme's variables at one time point besides the configuration: velocities v,
/// accelerations v̇, the acceleration-like a, multipliers λ, and the first-order states z
/// with their rates ż and their a-analogue w.
struct StepVars {
    v: DVector<f64>,
    vdot: DVector<f64>,
    a: DVector<f64>,
    lambda: DVector<f64>,
    z: DVector<f64>,
    zdot: DVector<f64>,
    w: DVector<f64>,
}

/// A converged Newton iterate of one step (before it is committed).
struct Iterate {
    dq: DVector<f64>,
    next: StepVars,
    iterations: usize,
    updates: usize,
    norm: f64,
    max_theta: f64,
}

/// t_k = k h, as the correctly rounded k/n when h is the reciprocal of an integer n (so
/// that a step of 1e-4 s gives t = 0.001, not 0.0010000000000000002 as a sum of steps does).
///
/// ```
/// use thermoflex::solver::grid_time;
/// assert_eq!(grid_time(10, 1e-4), 0.001);
/// assert_eq!(grid_time(3, 0.1), 0.3);
/// assert_eq!(grid_time(3, 0.3), 3.0 * 0.3);
/// ```
pub fn grid_time(k: u64, h: f64) -> f64 {
    let n = (1.0 / h).round();
    if n >= 1.0 && (n * h - 1.0).abs() < 1e-12 { k as f64 / n } else { k as f64 * h }
}

/// The generalized-α integrator over a borrowed mechanism.
pub struct GeneralizedAlpha<'m> {
    mech: &'m Mechanism,
    /// The step of the current (sub)step; `h_grid` except inside a split step.
    h: f64,
    /// The fixed step of the grid t_k = k h.
    h_grid: f64,
    /// Steps of the grid completed.
    k: u64,
    rho_inf: f64,
    alpha_m: f64,
    alpha_f: f64,
    gamma: f64,
    beta: f64,
    opts: SolverOptions,
    tangent: Tangent,
    /// [`SolverOptions::refresh_each_step`] resolved.
    refresh_each_step: bool,
    /// The tangent the factorised matrix was built with.
    lu_tangent: Tangent,
    t: f64,
    poses: Vec<Pose>,
    now: StepVars,
    p_t: Vec<Vec<f64>>,
    factor: Option<Factor>,
    /// The residual's buffers (taken out while a Newton iteration runs).
    eval: Option<Eval>,
    /// The structured factorisation's buffers (used when `factor` is `Block`).
    saddle: BlockSaddle,
    /// I − F/κ factorised, by substep level l (h = h_grid / 2^l; built when first needed).
    thermal_lu: Vec<Option<LU<f64, Dyn, Dyn>>>,
    /// The current substep level (0 on the grid).
    level: u32,
    refresh_next: bool,
    /// The plain starting value a₀ = v̇₀, kept until the first step succeeds.
    plain_start: Option<DVector<f64>>,
    /// v̇ and λ of the last two steps before the current one, most recent first, for the
    /// predictor.
    history: Vec<(DVector<f64>, DVector<f64>)>,
    stats: NewtonStats,
}

impl<'m> GeneralizedAlpha<'m> {
    /// An integrator with fixed step `h` and spectral radius at infinity `rho_inf` ∈ [0, 1],
    /// starting at t = 0 from the mechanism's initial state with consistent accelerations
    /// and multipliers (index-1 system) and ż₀ = f(0, z₀).
    pub fn new(mech: &'m Mechanism, h: f64, rho_inf: f64, opts: SolverOptions) -> Result<Self, SolverError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(SolverError::InvalidSettings(format!("step h = {h} s must be positive and finite")));
        }
        if !(0.0..=1.0).contains(&rho_inf) {
            return Err(SolverError::InvalidSettings(format!("rho_inf = {rho_inf} must lie in [0, 1]")));
        }
        if opts.max_iterations == 0 || !(opts.atol > 0.0) || !(opts.rtol >= 0.0) || !(opts.atol_first_order > 0.0) {
            return Err(SolverError::InvalidSettings(format!("Newton options {opts:?}")));
        }
        let alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
        let alpha_f = rho_inf / (rho_inf + 1.0);
        let gamma = 0.5 + alpha_f - alpha_m;
        let beta = 0.25 * (gamma + 0.5).powi(2);
        let flexible = (0..mech.n_bodies()).any(|b| mech.body(b).n_f() > 0);
        let tangent = opts.tangent.unwrap_or(if flexible { Tangent::Structural } else { Tangent::Mass });
        let refresh_each_step = opts.refresh_each_step.unwrap_or(flexible);
        let poses = mech.initial_poses();
        let v = mech.initial_velocities();
        let z = mech.initial_first_order();
        let p_t = mech.thermal_outputs(0.0, &z);
        let (vdot, lambda) = mech.accelerations(0.0, &poses, &v, &p_t)?;
        let mut zdot = DVector::zeros(z.len());
        mech.first_order_rates(0.0, &z, &mut zdot);
        // Perturbed starting values (Arnold, Brüls & Cardona 2015): a₀ = v̇(Δα h) and
        // w₀ = ż(Δα h), Δα = α_m − α_f, evaluated on the Taylor expansion of the initial
        // state; with a₀ = v̇₀ the accelerations and multipliers would carry an O(h) error.
        let delta = (alpha_m - alpha_f) * h;
        let q_d = mech.retract(&poses, &(&v * delta + &vdot * (0.5 * delta * delta)));
        let v_d = &v + &vdot * delta;
        let z_d = &z + &zdot * delta;
        let (a0, _) = mech.accelerations(delta, &q_d, &v_d, &mech.thermal_outputs(delta, &z_d))?;
        let mut w0 = DVector::zeros(z.len());
        mech.first_order_rates(delta, &z_d, &mut w0);
        let mut s = GeneralizedAlpha {
            mech,
            h,
            h_grid: h,
            k: 0,
            rho_inf,
            alpha_m,
            alpha_f,
            gamma,
            beta,
            opts,
            tangent,
            refresh_each_step,
            lu_tangent: tangent,
            t: 0.0,
            poses,
            plain_start: Some(vdot.clone()),
            now: StepVars { v, vdot, a: a0, lambda, z, zdot, w: w0 },
            p_t,
            factor: None,
            eval: Some(Eval::new(mech)),
            saddle: BlockSaddle::new(
                (0..mech.n_bodies()).map(|b| (mech.vel_range(b), mech.constraint_rows_of(b))).collect(),
                mech.n_constraints(),
            ),
            thermal_lu: Vec::new(),
            level: 0,
            refresh_next: true,
            history: Vec::with_capacity(2),
            stats: NewtonStats::default(),
        };
        s.thermal_lu = vec![s.thermal_factor()];
        Ok(s)
    }

    /// I − F/κ at the current h, factorised (`None` without first-order states).
    fn thermal_factor(&self) -> Option<LU<f64, Dyn, Dyn>> {
        (self.mech.n_first_order() > 0).then(|| {
            let f = self.mech.first_order_jacobian();
            let n = f.nrows();
            (DMatrix::identity(n, n) - f / self.kappa()).lu()
        })
    }

    /// Switch the (sub)step to h_grid / 2^level. The first-order factorisation of each
    /// level is kept; the iteration matrix (β' and γ' depend on h) is rebuilt at the next
    /// iteration, and the predictor's history, spaced by the old step, is dropped.
    fn set_level(&mut self, level: u32) {
        if level == self.level {
            return;
        }
        self.level = level;
        let h = self.h_grid / f64::from(1u32 << level);
        // Each change of step restarts the recurrence from a = v̇ and w = ż, the plain start of
        // t = 0 (an O(h) error in a that the scheme damps out). a carries the old step's shift
        // (a − v̇ ≈ (α_m − α_f) h v̈ for a smooth solution, nothing smooth in the unresolved stiff
        // modes): kept as it is, or rescaled to the new step, it diverged in more of the stiff
        // cases of docs/decisions.md ("Split steps") than the restart.
        self.now.a.copy_from(&self.now.vdot);
        self.now.w.copy_from(&self.now.zdot);
        self.h = h;
        let l = level as usize;
        if self.thermal_lu.len() <= l {
            self.thermal_lu.resize_with(l + 1, || None);
        }
        if self.thermal_lu[l].is_none() {
            self.thermal_lu[l] = self.thermal_factor();
        }
        self.history.clear();
        self.refresh_next = true;
    }

    /// β' = ∂v̇₁/∂Δq.
    fn beta_p(&self) -> f64 {
        (1.0 - self.alpha_m) / (self.beta * self.h * self.h * (1.0 - self.alpha_f))
    }
    /// γ' = ∂v₁/∂Δq.
    fn gamma_p(&self) -> f64 {
        self.gamma / (self.beta * self.h)
    }
    /// κ = ∂ż₁/∂z₁.
    fn kappa(&self) -> f64 {
        (1.0 - self.alpha_m) / (self.h * self.gamma * (1.0 - self.alpha_f))
    }

    /// Build and factorise the iteration matrix with the tangent terms `tangent` at the
    /// iterate Δq (configuration q₀ ∘ exp(Δq)). The constraint rows are J T(Δq), T the
    /// tangent operator of each body's rotation increment, so that the linearisation is
    /// exact in Δq on SO(3).
    #[allow(clippy::too_many_arguments)]
    fn build_matrix(
        &mut self,
        tangent: Tangent,
        t: f64,
        dq: &DVector<f64>,
        v: &DVector<f64>,
        vdot: &DVector<f64>,
        lam: &DVector<f64>,
        p_t: &[Vec<f64>],
        ev: &mut Eval,
    ) {
        let mech = self.mech;
        // The matrix is assembled in the residual's buffers: the mass matrix becomes the
        // (1,1) block (the next residual evaluation overwrites it), J T goes to `jt`.
        let (r, s11, jac, jt) = (&ev.r, &mut ev.dynamics.mass, &ev.cons.jac, &mut ev.jt);
        let (nv, nc) = (jac.ncols(), jac.nrows());
        // The finite-difference tangent couples bodies (the joints' geometric stiffness), so
        // it is built in a copy: the residual's mass buffer must keep zero off-diagonal blocks.
        let mut s11_fd;
        let s11 = if tangent == Tangent::FiniteDifference {
            s11_fd = s11.clone();
            &mut s11_fd
        } else {
            s11
        };
        let (bp, gp) = (self.beta_p(), self.gamma_p());
        if tangent == Tangent::Structural {
            mech.add_structural_tangent(1.0 / bp, gp / bp, s11);
        }
        if tangent == Tangent::FiniteDifference {
            let mut ev = Eval::new(mech);
            let mut dqp = dq.clone();
            let q1 = mech.retract(&self.poses, dq);
            for j in 0..nv {
                // K_t column: perturb Δq itself (includes the tangent operator).
                let eps = 1e-7 * (1.0 + dq[j].abs());
                dqp[j] += eps;
                let qp = mech.retract(&self.poses, &dqp);
                dqp[j] = dq[j];
                ev.residual(mech, t, &qp, v, vdot, lam, p_t);
                let col_k = (&ev.r - r) / eps;
                // C_t column: velocity perturbation.
                let eps_v = 1e-7 * (1.0 + v[j].abs());
                let mut vp = v.clone();
                vp[j] += eps_v;
                ev.residual(mech, t, &q1, &vp, vdot, lam, p_t);
                let col_c = (&ev.r - r) / eps_v;
                let mut col = s11.column_mut(j);
                col += col_k / bp + col_c * (gp / bp);
            }
        }
        jt.copy_from(jac);
        for b in 0..mech.n_bodies() {
            let o = mech.vel_range(b).start + 3;
            let x = Vector3::new(dq[o], dq[o + 1], dq[o + 2]);
            // T(x) = I − x̃/2 + O(|x|²): below |x| = 0.02 rad it changes the matrix by under
            // 1 %, which slows the contraction by as much, and leaving it out keeps the
            // body's block symmetric (half the work of the structured factorisation).
            if x.norm() < T_NEGLIGIBLE {
                continue;
            }
            let tb = so3_right_jacobian(&x);
            for i in 0..nc {
                let row = jac.fixed_view::<1, 3>(i, o) * tb;
                jt.fixed_view_mut::<1, 3>(i, o).copy_from(&row);
            }
        }
        // The structured factorisation needs symmetric positive definite body blocks, which
        // the finite-difference tangent does not give.
        let block = tangent != Tangent::FiniteDifference && self.saddle.factor(s11, jac, jt);
        self.factor = Some(if block {
            Factor::Block
        } else {
            let mut s = DMatrix::zeros(nv + nc, nv + nc);
            s.view_mut((0, 0), (nv, nv)).copy_from(s11);
            s.view_mut((0, nv), (nv, nc)).copy_from(&jac.transpose());
            s.view_mut((nv, 0), (nc, nv)).copy_from(jt);
            Factor::Dense(s.lu())
        });
        self.lu_tangent = tangent;
        self.stats.jacobian_updates += 1;
    }

    /// Advance one step of the grid, to t = (k + 1) h.
    ///
    /// The first step starts from the perturbed starting value a₀ = v̇(Δα h) (second-order
    /// accelerations and multipliers from the start). When a body has light, stiff
    /// coordinates and h is large, that Taylor start can lie far from the discrete
    /// solution (the rod's interface coordinates accelerate at 10⁵–10⁸ at t = 0) and Newton
    /// diverges; the first step is then redone once from the plain a₀ = v̇₀
    /// (`NewtonStats::plain_start`), the textbook start, whose accelerations carry an O(h)
    /// transient instead.
    ///
    /// A step whose Newton iteration still fails is split: redone in substeps h/2, halving
    /// again on each failure down to h/2^max_halvings ([`SolverOptions::max_halvings`]) and
    /// doubling again after each success once the substeps are aligned, so that the step
    /// ends exactly on the grid and the output grid is the user's. Each change of the
    /// substep rebuilds the iteration matrix and restarts the predictor.
    pub fn step(&mut self) -> Result<StepStats, SolverError> {
        let stats = match self.attempt() {
            Ok(st) => st,
            Err(SolverError::NewtonFailure { .. } | SolverError::SingularMatrix { .. })
                if self.opts.max_halvings > 0 =>
            {
                self.split_step()?
            }
            Err(e) => return Err(e),
        };
        self.k += 1;
        self.t = grid_time(self.k, self.h_grid);
        self.p_t = self.mech.thermal_outputs(self.t, &self.now.z);
        self.stats.steps += 1;
        Ok(stats)
    }

    /// The current step redone in substeps (see [`Self::step`]); the state is the last
    /// committed substep's if it fails.
    fn split_step(&mut self) -> Result<StepStats, SolverError> {
        let levels = self.opts.max_halvings.min(30);
        // Progress through the step in units of the smallest substep h/2^levels.
        let total: u64 = 1 << levels;
        let t0 = self.t;
        let unit = self.h_grid / total as f64;
        let (mut done, mut level) = (0u64, 1u32);
        let mut stats = StepStats::default();
        let result = loop {
            if done == total {
                break Ok(());
            }
            self.set_level(level);
            match self.attempt() {
                Ok(st) => {
                    let size = total >> level;
                    done += size;
                    self.t = t0 + done as f64 * unit;
                    self.p_t = self.mech.thermal_outputs(self.t, &self.now.z);
                    stats.iterations += st.iterations;
                    stats.jacobian_updates += st.jacobian_updates;
                    stats.correction = st.correction;
                    stats.fell_back |= st.fell_back;
                    stats.substeps += 1;
                    self.stats.smallest_substep = if self.stats.smallest_substep > 0.0 {
                        self.stats.smallest_substep.min(self.h)
                    } else {
                        self.h
                    };
                    // Grow back once the progress is a multiple of the doubled substep.
                    if level > 1 && done % (2 * size) == 0 {
                        level -= 1;
                    }
                }
                Err(SolverError::NewtonFailure { time, residual, iterations, .. }) if level >= levels => {
                    break Err(SolverError::NewtonFailure {
                        time,
                        step: self.h,
                        residual,
                        iterations,
                        hint: HINT_FLOOR,
                    });
                }
                Err(SolverError::NewtonFailure { .. } | SolverError::SingularMatrix { .. }) if level < levels => {
                    level += 1;
                }
                Err(e) => break Err(e),
            }
        };
        self.set_level(0);
        self.stats.split_steps += 1;
        self.stats.substeps += stats.substeps;
        result.map(|()| stats)
    }

    /// One step of size h from the committed state, with the plain-start retry of the
    /// first step (see [`Self::step`]).
    fn attempt(&mut self) -> Result<StepStats, SolverError> {
        match self.single_step() {
            Err(SolverError::NewtonFailure { .. } | SolverError::SingularMatrix { .. })
                if self.plain_start.is_some() =>
            {
                if let Some(a0) = self.plain_start.take() {
                    self.now.a = a0;
                }
                self.refresh_next = true;
                self.stats.plain_start = true;
                self.single_step()
            }
            other => other,
        }
    }

    /// One step of size h (with the finite-difference fallback).
    fn single_step(&mut self) -> Result<StepStats, SolverError> {
        let (it, fell_back) = match self.newton(self.tangent) {
            Ok(it) => (it, false),
            Err(SolverError::NewtonFailure { .. } | SolverError::SingularMatrix { .. })
                if self.tangent != Tangent::FiniteDifference && self.opts.fallback_to_finite_difference =>
            {
                // The matrix lacks terms this step needs (the iterates diverged, possibly
                // into a degenerate configuration): retry with the exact one.
                self.stats.fallbacks += 1;
                (self.newton(Tangent::FiniteDifference)?, true)
            }
            Err(e) => return Err(e),
        };
        let mech = self.mech;
        self.refresh_next = self.refresh_each_step
            || it.iterations > self.opts.refresh_iterations
            || it.max_theta > self.opts.refresh_contraction;
        self.poses = mech.retract(&self.poses, &it.dq);
        self.plain_start = None;
        let old = std::mem::replace(&mut self.now, it.next);
        if self.history.len() == 2 {
            self.history.pop();
        }
        self.history.insert(0, (old.vdot, old.lambda));
        self.stats.max_iterations_in_step = self.stats.max_iterations_in_step.max(it.iterations);
        Ok(StepStats {
            iterations: it.iterations,
            jacobian_updates: it.updates,
            correction: it.norm,
            fell_back,
            substeps: 0,
        })
    }

    /// The Newton iteration of one step from the predictor, with iteration matrices of
    /// tangent `tangent`; returns the converged iterate (nothing is committed).
    fn newton(&mut self, tangent: Tangent) -> Result<Iterate, SolverError> {
        let mut ev = self.eval.take().unwrap_or_else(|| Eval::new(self.mech));
        let out = self.newton_with(tangent, &mut ev);
        self.eval = Some(ev);
        out
    }

    /// [`Self::newton`] with the evaluation buffers `ev`.
    fn newton_with(&mut self, tangent: Tangent, ev: &mut Eval) -> Result<Iterate, SolverError> {
        let mech = self.mech;
        let (h, am, af, g, b) = (self.h, self.alpha_m, self.alpha_f, self.gamma, self.beta);
        let (bp, gp, kappa) = (self.beta_p(), self.gamma_p(), self.kappa());
        let nv = mech.n_vel();
        let t1 = self.t + h;

        // Predictor: v̇ and λ extrapolated from the last steps — quadratically from three
        // (error O(h³): one Newton iteration fewer per step on the slider-crank than linear
        // extrapolation), linearly from two, constant on the first step — and ż₁ = ż₀.
        let (now_vd, now_l) = (&self.now.vdot, &self.now.lambda);
        let (mut vdot1, mut lam) = match self.history.as_slice() {
            [(vd1, l1), (vd2, l2)] => ((now_vd - vd1) * 3.0 + vd2, (now_l - l1) * 3.0 + l2),
            [(vd1, l1)] => (now_vd * 2.0 - vd1, now_l * 2.0 - l1),
            _ => (now_vd.clone(), now_l.clone()),
        };
        let mut a1 = (&self.now.vdot * af - &self.now.a * am + &vdot1 * (1.0 - af)) / (1.0 - am);
        let mut v1 = &self.now.v + &self.now.a * (h * (1.0 - g)) + &a1 * (h * g);
        let mut dq = &self.now.v * h + &self.now.a * (h * h * (0.5 - b)) + &a1 * (h * h * b);
        let mut zdot1 = self.now.zdot.clone();
        let mut w1 = (&self.now.zdot * af - &self.now.w * am + &zdot1 * (1.0 - af)) / (1.0 - am);
        let mut z1 = &self.now.z + &self.now.w * (h * (1.0 - g)) + &w1 * (h * g);
        // The first-order states do not depend on the mechanical ones (ż = f(t, z)): the
        // step's Jacobian is block triangular, so Newton on the coupled system solves the z
        // block first, to convergence, and then the mechanical block with p_T(t₁, z₁) fixed.
        // (Iterating both together would leave the left-out coupling of p_T into the
        // mechanical residual in every mechanical iteration: 3.8 instead of 2 per step on
        // the heated rod.)
        if let Some(Some(tlu)) = self.thermal_lu.get(self.level as usize) {
            let mut rate = DVector::zeros(z1.len());
            let mut converged = false;
            for _ in 0..self.opts.max_iterations {
                mech.first_order_rates(t1, &z1, &mut rate);
                let rz = (&zdot1 - &rate) / (-kappa);
                let Some(dz) = tlu.solve(&rz) else {
                    return Err(SolverError::SingularMatrix {
                        time: t1,
                        hint: "singular first-order iteration matrix I − F/κ",
                    });
                };
                z1 += &dz;
                zdot1 += &dz * kappa;
                w1 += &dz / (h * g);
                let norm = (0..dz.len())
                    .map(|i| dz[i].abs() / (self.opts.atol_first_order + self.opts.rtol * z1[i].abs()))
                    .fold(0.0, f64::max);
                if !norm.is_finite() {
                    break;
                }
                // F is constant, so one correction solves the affine equations to round-off;
                // the next one confirms it.
                if norm <= 1.0 {
                    converged = true;
                    break;
                }
            }
            if !converged {
                self.refresh_next = true;
                return Err(SolverError::NewtonFailure {
                    time: t1,
                    step: h,
                    residual: f64::NAN,
                    iterations: self.opts.max_iterations,
                    hint: "the first-order (thermal) states did not converge; check the heat-equation inputs",
                });
            }
        }
        let p_t1 = mech.thermal_outputs(t1, &z1);
        let mut q1 = self.poses.clone();

        let mut refresh =
            self.factor.is_none() || self.refresh_next || !self.opts.reuse_jacobian || self.lu_tangent != tangent;
        let mut updates = 0;
        let mut prev = f64::INFINITY;
        let mut last_residual = f64::NAN;
        let mut iterations = 0;
        let mut norm = f64::INFINITY;
        let mut converged = false;
        let mut max_theta: f64 = 0.0;
        while iterations < self.opts.max_iterations {
            iterations += 1;
            mech.retract_into(&self.poses, &dq, &mut q1);
            ev.residual(mech, t1, &q1, &v1, &vdot1, &lam, &p_t1);
            let inv_bp = 1.0 / bp;
            let (rhs_q, rhs_c) = ev.rhs.as_mut_slice().split_at_mut(nv);
            for (x, r) in rhs_q.iter_mut().zip(ev.r.as_slice()) {
                *x = -r * inv_bp;
            }
            for (x, p) in rhs_c.iter_mut().zip(ev.cons.phi.as_slice()) {
                *x = -p;
            }
            last_residual = kernels::amax(ev.rhs.as_slice());
            if !last_residual.is_finite() {
                break;
            }
            let built_now = refresh;
            if refresh {
                self.build_matrix(tangent, t1, &dq, &v1, &vdot1, &lam, &p_t1, ev);
                updates += 1;
                refresh = false;
            }
            let sol = &mut ev.rhs;
            let solved = match &self.factor {
                Some(Factor::Block) => self.saddle.solve_mut(sol),
                Some(Factor::Dense(lu)) => lu.solve_mut(sol),
                None => false,
            };
            if !solved {
                return Err(SolverError::SingularMatrix { time: t1, hint: HINT_SINGULAR });
            }
            // In place (axpy): no temporaries in the iteration.
            let (delta, delta_lam) = sol.as_slice().split_at(nv);
            kernels::axpy(1.0, delta, dq.as_mut_slice());
            kernels::axpy(gp, delta, v1.as_mut_slice());
            kernels::axpy(bp, delta, vdot1.as_mut_slice());
            kernels::axpy(1.0 / (b * h * h), delta, a1.as_mut_slice());
            kernels::axpy(bp, delta_lam, lam.as_mut_slice());
            let tol_q = self.opts.atol + self.opts.rtol * kernels::amax(dq.as_slice());
            norm = kernels::amax(delta) / tol_q;

            if !norm.is_finite() {
                break;
            }
            // Convergence (Hairer & Wanner's test): the remaining error, estimated from the
            // contraction rate θ as θ/(1 − θ) times the last correction, within tolerance.
            // Without a valid θ (first iteration, or a matrix rebuilt in this iteration) the
            // correction itself must be an order below the tolerance.
            let theta = if prev.is_finite() && !built_now { norm / prev } else { f64::NAN };
            if theta.is_nan() {
                if norm <= 0.1 {
                    converged = true;
                }
            } else {
                max_theta = max_theta.max(theta);
                if theta < 1.0 && theta / (1.0 - theta) * norm <= 1.0 {
                    converged = true;
                } else if theta > self.opts.refresh_contraction {
                    // Slow contraction: rebuild the matrix at the next iterate.
                    refresh = true;
                }
            }
            if converged {
                break;
            }
            prev = norm;
        }
        self.stats.iterations += iterations;
        if !converged {
            self.refresh_next = true;
            return Err(SolverError::NewtonFailure {
                time: t1,
                step: h,
                residual: last_residual,
                iterations,
                hint: HINT_STEP,
            });
        }
        let next = StepVars { v: v1, vdot: vdot1, a: a1, lambda: lam, z: z1, zdot: zdot1, w: w1 };
        Ok(Iterate { dq, next, iterations, updates, norm, max_theta })
    }

    /// Step until `t_end` (within h/2); returns the cumulative statistics.
    pub fn run_to(&mut self, t_end: f64) -> Result<NewtonStats, SolverError> {
        while self.t < t_end - 0.5 * self.h_grid {
            self.step()?;
        }
        Ok(self.stats)
    }

    /// Current time, s.
    pub fn time(&self) -> f64 {
        self.t
    }
    /// Step size h of the grid, s.
    pub fn step_size(&self) -> f64 {
        self.h_grid
    }
    /// ρ∞ and the derived (α_m, α_f, γ, β).
    pub fn parameters(&self) -> (f64, f64, f64, f64, f64) {
        (self.rho_inf, self.alpha_m, self.alpha_f, self.gamma, self.beta)
    }
    /// The mechanism.
    pub fn mechanism(&self) -> &'m Mechanism {
        self.mech
    }
    /// Body poses.
    pub fn poses(&self) -> &[Pose] {
        &self.poses
    }
    /// Configuration and velocity of body `b`.
    pub fn config(&self, b: usize) -> Config<'_> {
        self.mech.configs(&self.poses, &self.now.v, &self.p_t)[b]
    }
    /// Global velocity vector v.
    pub fn velocities(&self) -> &DVector<f64> {
        &self.now.v
    }
    /// Global acceleration vector v̇.
    pub fn accelerations(&self) -> &DVector<f64> {
        &self.now.vdot
    }
    /// Lagrange multipliers λ (constraint rows in the mechanism's order; M v̇ + Jᵀλ = h).
    pub fn multipliers(&self) -> &DVector<f64> {
        &self.now.lambda
    }
    /// All first-order states z.
    pub fn first_order_states(&self) -> &DVector<f64> {
        &self.now.z
    }
    /// First-order states of body `b`.
    pub fn first_order_states_of(&self, b: usize) -> &[f64] {
        &self.now.z.as_slice()[self.mech.first_order_range(b)]
    }
    /// The bodies' p_T at the current time.
    pub fn thermal_outputs(&self) -> &[Vec<f64>] {
        &self.p_t
    }
    /// Constraint residuals: position level Φ and velocity level J v + Φ_t.
    pub fn constraint_residuals(&self) -> (DVector<f64>, DVector<f64>) {
        let ev = self.mech.constraints(self.t, &self.poses, &self.now.v, &self.p_t);
        let vel = &ev.jac * &self.now.v + &ev.phi_t;
        (ev.phi, vel)
    }
    /// Kinetic energy plus the potential of gravity, J (elastic strain energy is not part
    /// of the `Body` trait and not included).
    pub fn energy(&self) -> f64 {
        self.mech.kinetic_energy(&self.poses, &self.now.v, &self.p_t)
            + self.mech.gravity_potential(&self.poses, &self.p_t)
    }
    /// Cumulative Newton statistics.
    pub fn stats(&self) -> NewtonStats {
        self.stats
    }
}
