//! A single free flexible body driven by forces and moments at its interfaces: the model
//! core the FMI unit wraps, as a first-order system `ẋ = f(t, x, inputs)`.
//!
//! State layout `x = (R (3), θ (4: e0, e1, e2, e3), p_f, Ṙ, ω̄, ṗ_f, z)`, with `z` the
//! thermal states of [`ThermalModel`]. `θ̇ = ½ θ ⊗ (0, ω̄)` is tangent to the unit sphere, so
//! the exact flow keeps |θ| = 1, but a Model Exchange host integrates θ as four free numbers
//! and its truncation error lets |θ| drift. [`FreeBody::derivatives`] builds the rotation from
//! θ/|θ| (so the dynamics never see the drift) and integrates the raw θ; hosts that may
//! change states (FMI 2 ME after a completed step, or any co-simulation step) should call
//! [`FreeBody::normalize`] — no Baumgarte term is added, which would make the ODE stiff.

use super::flexible::{BodyError, FlexibleBody, Workspace};
use super::thermal::{ThermalInputs, ThermalModel};
use super::{Body, Config};
use crate::reduction::ReducedBody;
use nalgebra::{DMatrix, DVector, Quaternion, UnitQuaternion, Vector3};

/// Offsets of the state groups in `x`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StateLayout {
    pub r: usize,
    pub theta: usize,
    pub p_f: usize,
    pub r_dot: usize,
    pub omega: usize,
    pub p_f_dot: usize,
    pub z: usize,
    /// Total number of states.
    pub n: usize,
    pub n_f: usize,
    pub n_z: usize,
}

/// Inputs of the free body at one instant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FreeInputs {
    /// Force at each interface master, global, N (one per interface).
    pub forces: Vec<Vector3<f64>>,
    /// Moment at each interface master, global, N m (one per interface).
    pub moments: Vec<Vector3<f64>>,
    /// Heat-equation inputs.
    pub thermal: ThermalInputs,
    /// Gravity, global, m/s² (ignored when the gravity effect is off).
    pub gravity: Vector3<f64>,
}

/// A free flexible body with its heat equation.
#[derive(Clone, Debug)]
pub struct FreeBody {
    body: FlexibleBody,
    thermal: ThermalModel,
    layout: StateLayout,
}

impl FreeBody {
    /// Build the body and its heat equation from a reduced body.
    pub fn new(rb: &ReducedBody) -> Result<FreeBody, BodyError> {
        let body = FlexibleBody::try_new(rb)?;
        let thermal = ThermalModel::new(rb)?;
        let n_f = body.n_f();
        let n_z = thermal.n_states();
        let layout = StateLayout {
            r: 0,
            theta: 3,
            p_f: 7,
            r_dot: 7 + n_f,
            omega: 10 + n_f,
            p_f_dot: 13 + n_f,
            z: 13 + 2 * n_f,
            n: 13 + 2 * n_f + n_z,
            n_f,
            n_z,
        };
        Ok(FreeBody { body, thermal, layout })
    }

    /// The mechanical model.
    pub fn body(&self) -> &FlexibleBody {
        &self.body
    }

    /// The heat equation.
    pub fn thermal(&self) -> &ThermalModel {
        &self.thermal
    }

    /// Where each state group sits in `x`.
    pub fn layout(&self) -> StateLayout {
        self.layout
    }

    /// Number of continuous states.
    pub fn n_states(&self) -> usize {
        self.layout.n
    }

    /// Inputs with zero forces, moments, gravity and thermal loads.
    pub fn zero_inputs(&self) -> FreeInputs {
        let k = self.body.n_markers();
        FreeInputs {
            forces: vec![Vector3::zeros(); k],
            moments: vec![Vector3::zeros(); k],
            thermal: ThermalInputs::zeros(&self.thermal),
            gravity: Vector3::zeros(),
        }
    }

    /// Assemble a state vector; `p_t0` is the full initial p_T (its prescribed part fixes
    /// the z change of variables; pass the prescribed values the inputs will have at t0).
    #[allow(clippy::too_many_arguments)]
    pub fn initial_state(
        &self,
        r: Vector3<f64>,
        rot: UnitQuaternion<f64>,
        p_f: &[f64],
        r_dot: Vector3<f64>,
        omega: Vector3<f64>,
        p_f_dot: &[f64],
        p_t0: &[f64],
    ) -> Result<DVector<f64>, BodyError> {
        let l = self.layout;
        for (what, v) in [("p_f", p_f), ("p_f_dot", p_f_dot)] {
            if v.len() != l.n_f {
                return Err(BodyError::Input {
                    what: format!("initial {what}"),
                    message: format!("has {} values, expected n_f = {}", v.len(), l.n_f),
                });
            }
        }
        let z = self.thermal.initial_state(p_t0)?;
        let mut x = DVector::zeros(l.n);
        x.fixed_rows_mut::<3>(l.r).copy_from(&r);
        let q = rot.quaternion();
        x.fixed_rows_mut::<4>(l.theta).copy_from(&nalgebra::Vector4::new(q.w, q.i, q.j, q.k));
        x.rows_mut(l.p_f, l.n_f).copy_from_slice(p_f);
        x.fixed_rows_mut::<3>(l.r_dot).copy_from(&r_dot);
        x.fixed_rows_mut::<3>(l.omega).copy_from(&omega);
        x.rows_mut(l.p_f_dot, l.n_f).copy_from_slice(p_f_dot);
        x.rows_mut(l.z, l.n_z).copy_from(&z);
        Ok(x)
    }

    fn check_state(&self, x: &[f64]) -> Result<(), BodyError> {
        if x.len() != self.layout.n {
            return Err(BodyError::Input {
                what: "state vector".into(),
                message: format!("has {} values, expected {}", x.len(), self.layout.n),
            });
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(BodyError::Input { what: format!("state x[{i}]"), message: "is not finite".into() });
        }
        let l = self.layout;
        if x[l.theta..l.theta + 4].iter().all(|&v| v == 0.0) {
            return Err(BodyError::Input { what: "Euler parameters θ".into(), message: "are all zero".into() });
        }
        Ok(())
    }

    /// The full thermal coordinates p_T at state `x` and the given inputs.
    pub fn p_t(&self, x: &[f64], thermal: &ThermalInputs) -> Result<DVector<f64>, BodyError> {
        self.check_state(x)?;
        let l = self.layout;
        self.thermal.p_t(&x[l.z..l.z + l.n_z], thermal)
    }

    /// The body configuration at state `x` (rotation from θ/|θ|), with `p_t` from
    /// [`FreeBody::p_t`]. `x` must have [`FreeBody::n_states`] entries.
    pub fn config<'a>(&self, x: &'a [f64], p_t: &'a [f64]) -> Config<'a> {
        let l = self.layout;
        let v3 = |o: usize| Vector3::new(x[o], x[o + 1], x[o + 2]);
        let th = Quaternion::new(x[l.theta], x[l.theta + 1], x[l.theta + 2], x[l.theta + 3]);
        Config {
            r: v3(l.r),
            rot: UnitQuaternion::from_quaternion(th),
            p_f: &x[l.p_f..l.p_f + l.n_f],
            p_t,
            r_dot: v3(l.r_dot),
            omega: v3(l.omega),
            p_f_dot: &x[l.p_f_dot..l.p_f_dot + l.n_f],
        }
    }

    /// ẋ at time `t` (the inputs are those at `t`).
    pub fn derivatives(&self, _t: f64, x: &[f64], inputs: &FreeInputs) -> Result<DVector<f64>, BodyError> {
        self.check_state(x)?;
        let l = self.layout;
        let k = self.body.n_markers();
        for (what, v) in [("forces", &inputs.forces), ("moments", &inputs.moments)] {
            if v.len() != k {
                return Err(BodyError::Input {
                    what: format!("interface {what}"),
                    message: format!("has {} entries, the body has {k} interfaces", v.len()),
                });
            }
            if let Some(i) = v.iter().position(|f| !f.iter().all(|c| c.is_finite())) {
                return Err(BodyError::Input {
                    what: format!("interface {what}[{i}]"),
                    message: "is not finite".into(),
                });
            }
        }
        if !inputs.gravity.iter().all(|c| c.is_finite()) {
            return Err(BodyError::Input { what: "gravity".into(), message: "is not finite".into() });
        }
        let z = &x[l.z..l.z + l.n_z];
        let p_t = self.thermal.p_t(z, &inputs.thermal)?;
        let c = self.config(x, p_t.as_slice());
        let g = if self.body.effects().gravity { inputs.gravity } else { Vector3::zeros() };

        let n = self.body.n_vel();
        let mut ws: Workspace = self.body.workspace();
        let mut m = DMatrix::zeros(n, n);
        let mut h = DVector::zeros(n);
        self.body.evaluate_into(&c, &g, &mut ws, &mut m, &mut h);
        for (i, (f, mo)) in inputs.forces.iter().zip(&inputs.moments).enumerate() {
            if f.iter().any(|v| *v != 0.0) || mo.iter().any(|v| *v != 0.0) {
                h += self.body.interface_load(i, &c, *f, *mo);
            }
        }
        let vdot = m
            .cholesky()
            .ok_or_else(|| BodyError::Singular { what: format!("mass matrix of `{}`", self.body.name()) })?
            .solve(&h);

        let mut xd = DVector::zeros(l.n);
        xd.fixed_rows_mut::<3>(l.r).copy_from(&c.r_dot);
        let th = Quaternion::new(x[l.theta], x[l.theta + 1], x[l.theta + 2], x[l.theta + 3]);
        let thd = th * Quaternion::from_imag(c.omega) * 0.5;
        xd.fixed_rows_mut::<4>(l.theta).copy_from(&nalgebra::Vector4::new(thd.w, thd.i, thd.j, thd.k));
        xd.rows_mut(l.p_f, l.n_f).copy_from_slice(c.p_f_dot);
        xd.rows_mut(l.r_dot, n).copy_from(&vdot);
        if l.n_z > 0 {
            xd.rows_mut(l.z, l.n_z).copy_from(&self.thermal.rate(z, &inputs.thermal)?);
        }
        Ok(xd)
    }

    /// Rescale the Euler parameters of `x` to unit norm (call after accepted steps).
    pub fn normalize(&self, x: &mut [f64]) {
        let l = self.layout;
        let th = &mut x[l.theta..l.theta + 4];
        let n = th.iter().map(|v| v * v).sum::<f64>().sqrt();
        if n > 0.0 && n.is_finite() {
            th.iter_mut().for_each(|v| *v /= n);
        }
    }
}
