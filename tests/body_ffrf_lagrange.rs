//! The FFRF mass matrix and quadratic velocity vector against the Lagrange
//! (Boltzmann–Hamel) equations of the kinetic energy summed over the NODAL field, and the
//! inertia invariants against nodal sums.

use crate::body_common;

use body_common::*;
use nalgebra::{DMatrix, DVector, Matrix3, UnitQuaternion, Vector3};
use thermoflex::body::{Body, FlexibleBody};

/// The nodal kinetic energy and its ingredients for one synthetic body.
struct Nodal<'a> {
    s: &'a Synth,
    n_f: usize,
    /// p_T enters the inertia.
    inertia_t: bool,
}

/// Configuration part of the state (what the Lagrange derivatives move).
#[derive(Clone)]
struct Q {
    rot: UnitQuaternion<f64>,
    p_f: DVector<f64>,
    p_t: DVector<f64>,
}

impl Nodal<'_> {
    /// u_a for the inertia coordinates (p_T only with thermal inertia coupling).
    fn u(&self, q: &Q) -> Vec<Vector3<f64>> {
        let n_t = q.p_t.len();
        let mut p = DVector::zeros(self.n_f + n_t);
        p.rows_mut(0, self.n_f).copy_from(&q.p_f);
        if self.inertia_t {
            p.rows_mut(self.n_f, n_t).copy_from(&q.p_t);
        }
        nodal_u(self.s, &p)
    }

    /// T(q, v) = ½ Σ_ab m_ab ṙ_a·ṙ_b, ṙ_a = Ṙ + A(ω̄ × u_a + Φ_f,a ṗ_f). (R itself does not
    /// enter T.)
    fn kinetic(&self, q: &Q, v: &DVector<f64>) -> f64 {
        let a = q.rot.to_rotation_matrix().into_inner();
        let u = self.u(q);
        let rd = Vector3::new(v[0], v[1], v[2]);
        let w = Vector3::new(v[3], v[4], v[5]);
        let pd = v.rows(6, self.n_f);
        let d = self.s.phi.columns(0, self.n_f) * pd;
        let vel: Vec<Vector3<f64>> = u
            .iter()
            .enumerate()
            .map(|(i, ui)| rd + a * (w.cross(ui) + Vector3::new(d[3 * i], d[3 * i + 1], d[3 * i + 2])))
            .collect();
        let mut t = 0.0;
        for i in 0..vel.len() {
            for j in 0..vel.len() {
                let mij = self.s.m[(i, j)];
                if mij != 0.0 {
                    t += mij * vel[i].dot(&vel[j]);
                }
            }
        }
        0.5 * t
    }

    /// M = ∂²T/∂v², exactly by polarisation (T is quadratic in v):
    /// M_ij = T(e_i + e_j) − T(e_i) − T(e_j).
    fn mass(&self, q: &Q) -> DMatrix<f64> {
        let n = 6 + self.n_f;
        let e = |i: usize| DVector::from_fn(n, |k, _| if k == i { 1.0 } else { 0.0 });
        let diag: Vec<f64> = (0..n).map(|i| self.kinetic(q, &e(i))).collect();
        DMatrix::from_fn(
            n,
            n,
            |i, j| {
                if i == j { 2.0 * diag[i] } else { self.kinetic(q, &(e(i) + e(j))) - diag[i] - diag[j] }
            },
        )
    }

    /// The configuration moved by ε along the velocity v (v held fixed): R does not
    /// matter, A exp(ε ω̃), p_f + ε ṗ_f.
    fn moved(&self, q: &Q, v: &DVector<f64>, eps: f64) -> Q {
        let w = Vector3::new(v[3], v[4], v[5]);
        Q {
            rot: q.rot * UnitQuaternion::from_scaled_axis(eps * w),
            p_f: &q.p_f + eps * v.rows(6, self.n_f),
            p_t: q.p_t.clone(),
        }
    }

    /// The quadratic velocity vector from the Boltzmann–Hamel equations
    /// d/dt(∂T/∂v) + (0, ω̄ × ∂T/∂ω̄, 0) − (0, ∂T/∂π, ∂T/∂p_f) = Q_ext, with ∂T/∂π the
    /// derivative under a right perturbation A exp(δπ̃): h_quad = −Ṁ v − (0, ω̄ × P_ω, 0)
    /// + (0, ∂T/∂π, ∂T/∂p_f), where P = M v.
    fn h_quadratic(&self, q: &Q, v: &DVector<f64>) -> DVector<f64> {
        let n = 6 + self.n_f;
        let eps = 1e-4;
        let mdot_v = (self.mass(&self.moved(q, v, eps)) * v - self.mass(&self.moved(q, v, -eps)) * v) / (2.0 * eps);
        let p = self.mass(q) * v;
        let w = Vector3::new(v[3], v[4], v[5]);
        let pw = Vector3::new(p[3], p[4], p[5]);
        let mut h = -mdot_v;
        let wx = w.cross(&pw);
        for i in 0..3 {
            h[3 + i] -= wx[i];
        }
        let d = 1e-5;
        for i in 0..3 {
            let mut e = Vector3::zeros();
            e[i] = d;
            let mut qp = q.clone();
            qp.rot = q.rot * UnitQuaternion::from_scaled_axis(e);
            let mut qm = q.clone();
            qm.rot = q.rot * UnitQuaternion::from_scaled_axis(-e);
            h[3 + i] += (self.kinetic(&qp, v) - self.kinetic(&qm, v)) / (2.0 * d);
        }
        for k in 0..self.n_f {
            let mut qp = q.clone();
            qp.p_f[k] += d;
            let mut qm = q.clone();
            qm.p_f[k] -= d;
            h[6 + k] += (self.kinetic(&qp, v) - self.kinetic(&qm, v)) / (2.0 * d);
        }
        assert_eq!(h.len(), n);
        h
    }
}

/// Generalized forces minus the structural (elastic, thermal-stress, damping) terms, with
/// g = 0: the quadratic velocity vector as the body computes it.
fn body_h_quadratic(body: &FlexibleBody, s: &Synth, st: &State) -> DVector<f64> {
    let c = st.config();
    let mut h = body.forces(&c, &Vector3::zeros());
    let n_f = body.n_f();
    if n_f > 0 {
        let pf = DVector::from_column_slice(&st.p_f);
        let pfd = DVector::from_column_slice(&st.p_f_dot);
        let mut structural = -(&s.rb.k_ff * &pf) - &s.rb.d_ff * &pfd;
        if s.rb.effects.thermal_expansion {
            structural -= &s.rb.k_ft * DVector::from_column_slice(&st.p_t);
        }
        let mut hf = h.rows_mut(6, n_f);
        hf -= structural;
    }
    h
}

fn check_lagrange(spec: Spec, n_states: usize) {
    // Large deformations (|Φ p| comparable to the body size) so that every deformation
    // term is far above the tolerance.
    let spec = Spec { phi_scale: 0.2, ..spec };
    let s = build(spec);
    let body = FlexibleBody::new(&s.rb);
    let nodal = Nodal {
        s: &s,
        n_f: body.n_f(),
        inertia_t: spec.effects.thermal_expansion && spec.effects.thermal_inertia_coupling,
    };
    let mut rng = Rng::new(spec.seed + 100);
    for _ in 0..n_states {
        let st = State::random(&mut rng, body.n_f(), spec.n_t);
        let q = Q { rot: st.rot, p_f: DVector::from_column_slice(&st.p_f), p_t: DVector::from_column_slice(&st.p_t) };
        let c = st.config();
        let v = DVector::from_iterator(
            6 + body.n_f(),
            st.r_dot.iter().chain(st.omega.iter()).chain(st.p_f_dot.iter()).copied(),
        );

        // Mass matrix: polarisation is exact, so only round-off separates the two.
        // Tolerance 1e-11 relative to the largest entry.
        let m_nodal = nodal.mass(&q);
        let m_body = body.mass_matrix(&c);
        let err_m = max_abs(&(&m_body - &m_nodal)) / max_abs(&m_nodal);
        assert!(err_m < 1e-11, "mass matrix differs from ∂²T/∂v²: relative {err_m:e}");

        // Quadratic velocity vector: central differences with steps 1e-4 (Ṁv) and 1e-5
        // (∂T/∂q) have truncation errors ~1e-8 relative; tolerance 1e-6 relative.
        let h_nodal = nodal.h_quadratic(&q, &v);
        let h_body = body_h_quadratic(&body, &s, &st);
        let scale = h_nodal.amax();
        let err_h = (&h_body - &h_nodal).amax() / scale;
        assert!(
            err_h < 1e-6,
            "quadratic velocity vector differs from the Lagrange terms: relative {err_h:e}\nbody  {h_body}\nnodal {h_nodal}"
        );
        // The deformation must matter in this test, else it proves little: the rotational
        // rows of the mass matrix differ from the undeformed ones by more than 10 %.
        let m0 = nodal.mass(&Q { rot: q.rot, p_f: q.p_f.clone() * 0.0, p_t: q.p_t.clone() * 0.0 });
        let rows = |m: &DMatrix<f64>| m.rows(3, 3).into_owned();
        let change = max_abs(&(rows(&m_nodal) - rows(&m0))) / max_abs(&rows(&m0));
        assert!(change > 0.1, "deformation changes the inertia by only {change:e}");
        eprintln!("mass matrix error {err_m:.1e}, quadratic velocity error {err_h:.1e}, inertia change {change:.2}");
    }
}

#[test]
fn mass_and_quadratic_velocity_match_nodal_lagrange_all_effects() {
    check_lagrange(Spec::default(), 4);
}

#[test]
fn mass_and_quadratic_velocity_match_nodal_lagrange_without_thermal_inertia() {
    let mut spec = Spec { seed: 7, ..Spec::default() };
    spec.effects.thermal_inertia_coupling = false;
    check_lagrange(spec, 2);
}

#[test]
fn mass_and_quadratic_velocity_match_nodal_lagrange_many_modes() {
    check_lagrange(Spec { n_nodes: 40, n_f: 14, n_t: 12, n_t_inputs: 2, seed: 3, ..Spec::default() }, 2);
}

#[test]
fn invariants_match_nodal_sums() {
    let s = build(Spec { seed: 11, ..Spec::default() });
    let body = FlexibleBody::new(&s.rb);
    let n_f = body.n_f();
    let mut rng = Rng::new(5);
    let st = State::random(&mut rng, n_f, s.rb.n_t);
    let mut p = DVector::zeros(n_f + s.rb.n_t);
    p.rows_mut(0, n_f).copy_from_slice(&st.p_f);
    p.rows_mut(n_f, s.rb.n_t).copy_from_slice(&st.p_t);
    let u = nodal_u(&s, &p);
    let n = u.len();
    let mut s_nodal = Vector3::zeros();
    let mut pi_nodal = Matrix3::zeros();
    let mut mwf_nodal = DMatrix::zeros(3, n_f);
    for a in 0..n {
        for b in 0..n {
            let m = s.m[(a, b)];
            if m == 0.0 {
                continue;
            }
            s_nodal += m * u[b];
            pi_nodal += m * u[a] * u[b].transpose();
            let phib = s.phi.view((3 * b, 0), (3, n_f));
            mwf_nodal += m * u[a].cross_matrix() * phib;
        }
    }
    // Round-off only: the sums are reordered. Tolerance 1e-12 relative.
    let s_body = body.first_moment(&st.p_f, &st.p_t);
    assert!((s_body - s_nodal).amax() < 1e-12 * s_nodal.amax(), "s: {s_body} vs {s_nodal}");
    let pi_body = body.second_moment(&st.p_f, &st.p_t);
    assert!((pi_body - pi_nodal).amax() < 1e-12 * pi_nodal.amax(), "Π: {pi_body} vs {pi_nodal}");
    let m = body.mass_matrix(&st.config());
    let mwf_body = m.view((3, 6), (3, n_f)).into_owned();
    assert!(max_abs(&(&mwf_body - &mwf_nodal)) < 1e-12 * max_abs(&mwf_nodal), "M_ωf differs");
}
