//! The FFRF flexible body (seed eq. 3, weakly coupled form of docs/theory.md): mass
//! matrix, quadratic velocity vector, elastic, thermal-stress, damping and gravity forces,
//! and the interface markers, all evaluated from the inertia invariants at a cost of O(n²)
//! in the number of reduced coordinates and nothing per FE node.
//!
//! Symbols follow docs/theory.md, section "FFRF body". Body-frame position of node `a`:
//! `u_a = x̄_a + Φ_f,a p_f + Φ_T,a p_T`; `p_T` is not a mechanical coordinate (it comes from
//! the heat equation, see [`super::ThermalModel`]) and its rate is neglected in the
//! kinematics.

use super::{Body, Config, Marker};
use crate::kernels;
use crate::reduction::Effects;
use crate::reduction::{FieldRows, ReducedBody};
use nalgebra::{DMatrix, DMatrixViewMut, DVector, DVectorViewMut, Matrix3, Rotation3, Vector3};

mod points;
pub use points::BodyPoint;

/// Why a body model could not be built or evaluated.
#[derive(Debug, thiserror::Error)]
pub enum BodyError {
    /// The reduced body is internally inconsistent (dimensions, indices).
    #[error("reduced body `{body}`: {message}")]
    Inconsistent { body: String, message: String },
    /// An input vector has the wrong length or a non-finite value.
    #[error("{what}: {message}")]
    Input { what: String, message: String },
    /// A matrix that must be positive definite (or invertible) is not.
    #[error("{what} is singular or not positive definite")]
    Singular { what: String },
}

/// The rows of one structural interface, split by coordinate group.
#[derive(Clone, Debug)]
struct Interface {
    /// Undeformed master position x̄_k (body frame).
    x: Vector3<f64>,
    /// Translation rows over p_f (3 × n_f) and over p_T (3 × n_t, or 3 × 0 when thermal
    /// expansion is off).
    t_f: DMatrix<f64>,
    t_t: DMatrix<f64>,
    /// Small-rotation rows over p_f and p_T.
    r_f: DMatrix<f64>,
    r_t: DMatrix<f64>,
}

/// Scratch buffers for one evaluation, so that repeated evaluations do not allocate
/// ([`Body::workspace`]; a rigid body's is empty).
#[derive(Clone, Debug)]
pub struct Workspace {
    /// Inertia coordinates p_i = (p_f, p_T if thermal inertia coupling).
    p: DVector<f64>,
    /// Stacked E_ij = i2_ij p_i (9 n_i).
    e: DVector<f64>,
    /// C_ij = Σ_ab m_ab u_a,i Φ_f,b,j over the structural columns: row 3i+j (9 × n_f).
    c: DMatrix<f64>,
}

impl Default for Workspace {
    /// The empty workspace (for bodies without structural coordinates).
    fn default() -> Self {
        Workspace { p: DVector::zeros(0), e: DVector::zeros(0), c: DMatrix::zeros(9, 0) }
    }
}

/// Deformation-dependent inertia quantities at one configuration.
struct Inertia {
    /// First moment s = Σ_ab m_ab u_b.
    s: Vector3<f64>,
    /// Second moment Π_ij = Σ_ab m_ab u_a,i u_b,j.
    pi: Matrix3<f64>,
}

/// A reduced thermomechanical flexible body in the floating frame of reference.
#[derive(Clone, Debug)]
pub struct FlexibleBody {
    name: String,
    effects: Effects,
    /// Structural coordinates used (0 when elasticity is off).
    n_f: usize,
    /// Thermal coordinates accepted in `Config::p_t` (0 when heat conduction is off).
    n_t: usize,
    /// p_T enters the displacement (thermal expansion on).
    disp_t: bool,
    /// Inertia coordinates n_i = n_f + (n_t if inertia_t).
    n_i: usize,
    mass: f64,
    s0: Vector3<f64>,
    /// 3 × n_i.
    s1: DMatrix<f64>,
    i0: Matrix3<f64>,
    /// 9 × n_i: row 3i+j is i1_ij.
    i1: DMatrix<f64>,
    /// 9 n_i × n_i: block row 3i+j is i2_ij.
    i2: DMatrix<f64>,
    /// Constant M_ff = Φ_fᵀ M Φ_f.
    m_ff: DMatrix<f64>,
    /// Gyroscopic matrices Γ_k = Σ_ij ε_kij i2_ij over the structural block (skew).
    gyro: [DMatrix<f64>; 3],
    k_ff: DMatrix<f64>,
    /// None when structural damping is off.
    d_ff: Option<DMatrix<f64>>,
    /// None when thermal expansion is off.
    k_ft: Option<DMatrix<f64>>,
    interfaces: Vec<Interface>,
    /// rb.n_f: where the thermal columns start in the probe and field rows.
    n_f_rb: usize,
    /// The mid-span point: half-way between the first two interface masters (in the element
    /// that contains it, else the nearest node); `None` with fewer than two interfaces.
    midspan: Option<BodyPoint>,
    field: FieldRows,
    t_ref: f64,
    /// Total heat capacity m c, J/K.
    heat_capacity: f64,
    /// The strain energy's p_T block (n_t × n_t); None when thermal expansion is off.
    k_tt_strain: Option<DMatrix<f64>>,
}

/// Components (j, l) with ε_ijl = +1 for each i: the cross-product pattern.
const EPS: [(usize, usize); 3] = [(1, 2), (2, 0), (0, 1)];

impl FlexibleBody {
    /// Build the body from a reduced body, honouring its effects.
    ///
    /// # Panics
    /// When the reduced body is inconsistent (use [`FlexibleBody::try_new`] for data that
    /// has not been validated).
    pub fn new(rb: &ReducedBody) -> FlexibleBody {
        match Self::try_new(rb) {
            Ok(b) => b,
            Err(e) => panic!("{e}"),
        }
    }

    /// Build the body, checking the reduced body's dimensions.
    pub fn try_new(rb: &ReducedBody) -> Result<FlexibleBody, BodyError> {
        let bad = |message: String| BodyError::Inconsistent { body: rb.name.clone(), message };
        let inv = &rb.invariants;
        // Checked: a body built in code (or read by another loader) may carry any counts.
        let n_p =
            rb.n_f.checked_add(rb.n_t).ok_or_else(|| bad(format!("n_f = {} + n_t = {} overflows", rb.n_f, rb.n_t)))?;
        if inv.n_p() != n_p || inv.i1.len() != 9 || inv.i2.len() != 9 {
            return Err(bad(format!(
                "invariants have {} columns (and {} i1, {} i2 entries), expected n_f + n_t = {} (and 9, 9)",
                inv.n_p(),
                inv.i1.len(),
                inv.i2.len(),
                n_p
            )));
        }
        for (k, (a, b)) in inv.i1.iter().zip(&inv.i2).enumerate() {
            if a.len() != n_p || b.nrows() != n_p || b.ncols() != n_p {
                return Err(bad(format!("invariant i1/i2 entry {k} is not over {n_p} coordinates")));
            }
        }
        let dims = [
            ("k_ff", &rb.k_ff, rb.n_f, rb.n_f),
            ("d_ff", &rb.d_ff, rb.n_f, rb.n_f),
            ("k_ft", &rb.k_ft, rb.n_f, rb.n_t),
        ];
        let ef = rb.effects;
        let n_f = if ef.elasticity { rb.n_f } else { 0 };
        let n_t = if ef.heat_conduction { rb.n_t } else { 0 };
        for (what, m, r, c) in dims {
            // Only the blocks that are used must have the right shape.
            let used = match what {
                "k_ff" => n_f > 0,
                "d_ff" => n_f > 0 && ef.structural_damping,
                _ => n_f > 0 && n_t > 0 && ef.thermal_expansion,
            };
            if used && (m.nrows() != r || m.ncols() != c) {
                return Err(bad(format!("{what} is {}×{}, expected {r}×{c}", m.nrows(), m.ncols())));
            }
        }
        let disp_t = ef.thermal_expansion && n_t > 0;
        let inertia_t = disp_t && ef.thermal_inertia_coupling;
        // Column selections into Φ = [B_ff B_fT]: structural, thermal, inertia.
        let cols_f: Vec<usize> = (0..n_f).collect();
        let cols_t: Vec<usize> = if disp_t { (rb.n_f..rb.n_f + n_t).collect() } else { Vec::new() };
        let mut cols_i = cols_f.clone();
        if inertia_t {
            cols_i.extend_from_slice(&cols_t);
        }
        let n_i = cols_i.len();

        let s1 = inv.s1.select_columns(&cols_i);
        let i1 = DMatrix::from_fn(9, n_i, |ij, k| inv.i1[ij][cols_i[k]]);
        let mut i2 = DMatrix::zeros(9 * n_i, n_i);
        for ij in 0..9 {
            let sub = inv.i2[ij].select_rows(&cols_i).select_columns(&cols_i);
            i2.view_mut((ij * n_i, 0), (n_i, n_i)).copy_from(&sub);
        }
        let ff = |ij: usize| i2.view((ij * n_i, 0), (n_f, n_f)).into_owned();
        let m_ff = ff(0) + ff(4) + ff(8);
        let gyro = [0, 1, 2].map(|k| {
            let (j, l) = EPS[k];
            ff(3 * j + l) - ff(3 * l + j)
        });

        let mut interfaces = Vec::with_capacity(rb.interfaces.len());
        for (k, it) in rb.interfaces.iter().enumerate() {
            if it.translation.shape() != (3, n_p) || it.rotation.shape() != (3, n_p) {
                return Err(bad(format!("interface {k} (`{}`) rows are not 3 × {n_p}", it.name)));
            }
            interfaces.push(Interface {
                x: Vector3::from(it.position),
                t_f: it.translation.select_columns(&cols_f),
                t_t: it.translation.select_columns(&cols_t),
                r_f: it.rotation.select_columns(&cols_f),
                r_t: it.rotation.select_columns(&cols_t),
            });
        }
        let nn = rb.field.nodes.len();
        if rb.field.displacement.shape() != (3 * nn, n_p)
            || rb.field.temperature.shape() != (nn, rb.n_t)
            || rb.field.mean_temperature.len() != rb.n_t
        {
            return Err(bad(format!("field rows do not match {nn} nodes and {n_p} coordinates")));
        }

        let mut body = FlexibleBody {
            name: rb.name.clone(),
            effects: ef,
            n_f,
            n_t,
            disp_t,
            n_i,
            mass: inv.mass,
            s0: inv.s0,
            s1,
            i0: inv.i0,
            i1,
            i2,
            m_ff,
            gyro,
            k_ff: rb.k_ff.view((0, 0), (n_f, n_f)).into_owned(),
            d_ff: (ef.structural_damping && n_f > 0).then(|| rb.d_ff.clone()),
            k_ft: (disp_t && n_f > 0).then(|| rb.k_ft.clone()),
            interfaces,
            n_f_rb: rb.n_f,
            midspan: None,
            field: rb.field.clone(),
            t_ref: rb.material.reference_temperature,
            heat_capacity: inv.mass * rb.material.specific_heat,
            k_tt_strain: (disp_t && rb.k_tt_strain.shape() == (rb.n_t, rb.n_t)).then(|| rb.k_tt_strain.clone()),
        };
        if body.interfaces.len() >= 2 {
            let mid = 0.5 * (body.interfaces[0].x + body.interfaces[1].x);
            body.midspan = Some(body.point_or_nearest_node(mid.into()));
        }
        Ok(body)
    }

    /// The body's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The effects the body runs with.
    pub fn effects(&self) -> Effects {
        self.effects
    }

    /// Number of thermal coordinates expected in `Config::p_t` (0 when heat conduction is
    /// off). An empty `p_t` is read as all zeros.
    pub fn n_t(&self) -> usize {
        self.n_t
    }

    /// Scratch buffers for [`FlexibleBody::evaluate_into`].
    pub fn workspace(&self) -> Workspace {
        Workspace { p: DVector::zeros(self.n_i), e: DVector::zeros(9 * self.n_i), c: DMatrix::zeros(9, self.n_f) }
    }

    /// p_T as given, or zero when the configuration carries none.
    fn p_t_at(p_t: &[f64], k: usize) -> f64 {
        p_t.get(k).copied().unwrap_or(0.0)
    }

    /// Fill the inertia coordinates, E_ij and C_ij; return s and Π.
    /// (Inlined into the evaluation, which has the AVX2 twin; the moment getters below are
    /// not hot.)
    #[inline(always)]
    fn inertia(&self, p_f: &[f64], p_t: &[f64], ws: &mut Workspace) -> Inertia {
        let (n_f, n_i) = (self.n_f, self.n_i);
        for k in 0..n_f {
            ws.p[k] = p_f[k];
        }
        for k in n_f..n_i {
            ws.p[k] = Self::p_t_at(p_t, k - n_f);
        }
        kernels::gemv(self.i2.as_slice(), ws.p.as_slice(), ws.e.as_mut_slice());
        // s1 p and i1 p into fixed arrays (nalgebra's product would allocate two vectors).
        let (mut s1p, mut i1p) = ([0.0; 3], [0.0; 9]);
        kernels::gemv(self.s1.as_slice(), ws.p.as_slice(), &mut s1p);
        kernels::gemv(self.i1.as_slice(), ws.p.as_slice(), &mut i1p);
        let s = self.s0 + Vector3::from(s1p);
        let mut pi = self.i0;
        for i in 0..3 {
            for j in 0..3 {
                let ij = 3 * i + j;
                let quad = kernels::dot(ws.p.as_slice(), &ws.e.as_slice()[ij * n_i..(ij + 1) * n_i]);
                pi[(i, j)] += i1p[ij] + i1p[3 * j + i] + quad;
                // C_ij (structural columns) = i1_ij + E_ji.
                let ji = 3 * j + i;
                let (c, i1, e) = (ws.c.as_mut_slice(), self.i1.as_slice(), ws.e.as_slice());
                for k in 0..n_f {
                    c[9 * k + ij] = i1[9 * k + ij] + e[ji * n_i + k];
                }
            }
        }
        // Π is symmetric in exact arithmetic; remove round-off asymmetry.
        let pi = 0.5 * (pi + pi.transpose());
        Inertia { s, pi }
    }

    /// First moment s(p) = Σ_ab m_ab u_b (body axes, kg m), from the invariants.
    pub fn first_moment(&self, p_f: &[f64], p_t: &[f64]) -> Vector3<f64> {
        self.inertia(p_f, p_t, &mut self.workspace()).s
    }

    /// Second moment Π(p) = Σ_ab m_ab u_a u_bᵀ (body axes, kg m²), from the invariants;
    /// the inertia tensor about the frame origin is tr(Π) I − Π.
    pub fn second_moment(&self, p_f: &[f64], p_t: &[f64]) -> Matrix3<f64> {
        self.inertia(p_f, p_t, &mut self.workspace()).pi
    }

    /// Mass matrix and generalized forces in one pass, into preallocated outputs
    /// (`m`: n_vel × n_vel, `h`: n_vel), without allocating.
    pub fn evaluate_into(
        &self,
        c: &Config,
        g: &Vector3<f64>,
        ws: &mut Workspace,
        m: &mut DMatrix<f64>,
        h: &mut DVector<f64>,
    ) {
        let n = self.n_vel();
        self.evaluate_views(c, g, ws, &mut m.view_mut((0, 0), (n, n)), &mut h.rows_mut(0, n));
    }

    /// [`FlexibleBody::evaluate_into`] into views (a mechanism's diagonal blocks).
    fn evaluate_views(
        &self,
        c: &Config,
        g: &Vector3<f64>,
        ws: &mut Workspace,
        m: &mut DMatrixViewMut<f64>,
        h: &mut DVectorViewMut<f64>,
    ) {
        #[cfg(target_arch = "x86_64")]
        if kernels::has_avx2() {
            // SAFETY: the CPU has AVX2.
            return unsafe { self.evaluate_views_avx2(c, g, ws, m, h) };
        }
        self.evaluate_views_with(c, g, ws, m, h)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn evaluate_views_avx2(
        &self,
        c: &Config,
        g: &Vector3<f64>,
        ws: &mut Workspace,
        m: &mut DMatrixViewMut<f64>,
        h: &mut DVectorViewMut<f64>,
    ) {
        self.evaluate_views_with(c, g, ws, m, h)
    }

    #[inline(always)]
    fn evaluate_views_with(
        &self,
        c: &Config,
        g: &Vector3<f64>,
        ws: &mut Workspace,
        m: &mut DMatrixViewMut<f64>,
        h: &mut DVectorViewMut<f64>,
    ) {
        let inr = self.inertia(c.p_f, c.p_t, ws);
        let a = c.rot.to_rotation_matrix().into_inner();
        self.fill_mass(&a, &inr, ws, m);
        self.fill_forces(c, g, &a, &inr, ws, h);
    }

    #[inline(always)]
    fn fill_mass(&self, a: &Matrix3<f64>, inr: &Inertia, ws: &Workspace, m: &mut DMatrixViewMut<f64>) {
        let n_f = self.n_f;
        let m_rw = -a * inr.s.cross_matrix();
        let j = inr.pi.trace() * Matrix3::identity() - inr.pi;
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&(self.mass * Matrix3::identity()));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&m_rw);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&m_rw.transpose());
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&j);
        for k in 0..n_f {
            // M_Rf = A S̄_f, M_ωf row i = ε_ijl C_jl.
            let sk = Vector3::new(self.s1[(0, k)], self.s1[(1, k)], self.s1[(2, k)]);
            let mrf = a * sk;
            let mwf = Vector3::from_fn(|i, _| {
                let (jj, ll) = EPS[i];
                ws.c[(3 * jj + ll, k)] - ws.c[(3 * ll + jj, k)]
            });
            for i in 0..3 {
                m[(i, 6 + k)] = mrf[i];
                m[(6 + k, i)] = mrf[i];
                m[(3 + i, 6 + k)] = mwf[i];
                m[(6 + k, 3 + i)] = mwf[i];
            }
        }
        m.view_mut((6, 6), (n_f, n_f)).copy_from(&self.m_ff);
    }

    #[inline(always)]
    fn fill_forces(
        &self,
        c: &Config,
        g: &Vector3<f64>,
        a: &Matrix3<f64>,
        inr: &Inertia,
        ws: &mut Workspace,
        h: &mut DVectorViewMut<f64>,
    ) {
        let n_f = self.n_f;
        let w = c.omega;
        let s = inr.s;
        let j = inr.pi.trace() * Matrix3::identity() - inr.pi;
        // Body-frame gravity.
        let gb = a.transpose() * g;
        // S̄_f ṗ_f and G_jl = C_jl ṗ_f, on the column-major slices (s1: 3 × n_i, C: 9 × n_f).
        let (s1, cm) = (self.s1.as_slice(), ws.c.as_slice());
        let (mut sfd, mut gm) = ([0.0; 3], [0.0; 9]);
        for (k, &pd) in c.p_f_dot.iter().enumerate().take(n_f) {
            for i in 0..3 {
                sfd[i] += s1[3 * k + i] * pd;
            }
            for ij in 0..9 {
                gm[ij] += cm[9 * k + ij] * pd;
            }
        }
        let (sfd, gm) = (Vector3::from(sfd), Matrix3::from_row_slice(&gm));
        let h_r = -a * (w.cross(&w.cross(&s)) + 2.0 * w.cross(&sfd)) + self.mass * g;
        let h_w = -w.cross(&(j * w)) - 2.0 * (w * gm.trace() - gm.transpose() * w) + s.cross(&gb);
        h.fixed_rows_mut::<3>(0).copy_from(&h_r);
        h.fixed_rows_mut::<3>(3).copy_from(&h_w);
        if n_f == 0 {
            return;
        }
        // W = ω̃ω̃ = ωωᵀ − |ω|² I, row-major like the rows 3i + j of C.
        let wm = w * w.transpose() - w.norm_squared() * Matrix3::identity();
        let wm: [f64; 9] = std::array::from_fn(|ij| wm[(ij / 3, ij % 3)]);
        let hf = &mut h.as_mut_slice()[6..6 + n_f];
        // −Σ_ij W_ij C_ij,k + s̄_k · g_b.
        for (k, x) in hf.iter_mut().enumerate() {
            let sk = &s1[3 * k..3 * k + 3];
            *x = sk[0] * gb[0] + sk[1] * gb[1] + sk[2] * gb[2] - kernels::dot(&wm, &cm[9 * k..9 * k + 9]);
        }
        for k in 0..3 {
            kernels::gemv_add(2.0 * w[k], self.gyro[k].as_slice(), c.p_f_dot, hf);
        }
        kernels::gemv_add(-1.0, self.k_ff.as_slice(), c.p_f, hf);
        if let Some(d) = &self.d_ff {
            kernels::gemv_add(-1.0, d.as_slice(), c.p_f_dot, hf);
        }
        if let Some(kft) = &self.k_ft {
            if !c.p_t.is_empty() {
                kernels::gemv_add(-1.0, kft.as_slice(), &c.p_t[..self.n_t], hf);
            }
        }
    }

    /// Body-frame position and small rotation of interface `k` (deformed).
    fn interface_deformed(&self, k: usize, p_f: &[f64], p_t: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
        let it = &self.interfaces[k];
        // t_t / r_t have no columns when thermal expansion is off.
        let u = it.x + rows_times(&it.t_f, p_f) + rows_times(&it.t_t, p_t);
        let th = rows_times(&it.r_f, p_f) + rows_times(&it.r_t, p_t);
        (u, th)
    }

    /// Generalized force (over v) of a force and a moment, both global, applied at the
    /// master of interface `k`: `jac_vᵀ F + jac_wᵀ M`.
    pub fn interface_load(
        &self,
        k: usize,
        c: &Config,
        force_global: Vector3<f64>,
        moment_global: Vector3<f64>,
    ) -> DVector<f64> {
        let mk = self.marker(k, c);
        mk.jac_v.transpose() * force_global + mk.jac_w.transpose() * moment_global
    }

    /// Mid-span deflection: the displacement of the point half-way between the first two
    /// interface masters relative to the chord through them (see
    /// [`FlexibleBody::chord_deflection`]), body y and z, m. Zero when the body has fewer
    /// than two interfaces.
    pub fn midspan_deflection(&self, c: &Config) -> [f64; 2] {
        match &self.midspan {
            Some(p) => {
                let d = self.chord_deflection(p, 0, 1, c);
                [d[1], d[2]]
            }
            None => [0.0; 2],
        }
    }

    /// Change of the distance between the first two interface masters, m (0 with fewer
    /// than two interfaces).
    pub fn elongation(&self, c: &Config) -> f64 {
        if self.interfaces.len() < 2 {
            return 0.0;
        }
        let (u0, _) = self.interface_deformed(0, c.p_f, c.p_t);
        let (u1, _) = self.interface_deformed(1, c.p_f, c.p_t);
        (u1 - u0).norm() - (self.interfaces[1].x - self.interfaces[0].x).norm()
    }

    /// Global positions of all FE nodes (from the field rows; O(N), for pictures).
    pub fn nodal_positions(&self, c: &Config) -> Vec<[f64; 3]> {
        let a = c.rot.to_rotation_matrix().into_inner();
        let n_f_rb = self.n_f_rb;
        let mut p = DVector::zeros(self.field.displacement.ncols());
        for k in 0..self.n_f {
            p[k] = c.p_f[k];
        }
        if self.disp_t {
            for k in 0..self.n_t {
                p[n_f_rb + k] = Self::p_t_at(c.p_t, k);
            }
        }
        let d = &self.field.displacement * p;
        self.field
            .nodes
            .iter()
            .enumerate()
            .map(|(i, x)| {
                let u = Vector3::from(*x) + Vector3::new(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
                (c.r + a * u).into()
            })
            .collect()
    }

    /// Absolute nodal temperatures T_ref + B_TT,a p_T, K (T_ref everywhere when heat
    /// conduction is off or `p_t` is empty).
    pub fn nodal_temperatures(&self, p_t: &[f64]) -> Vec<f64> {
        let nn = self.field.nodes.len();
        if self.n_t == 0 || p_t.is_empty() {
            return vec![self.t_ref; nn];
        }
        let rise = &self.field.temperature * DVector::from_column_slice(&p_t[..self.n_t]);
        rise.iter().map(|r| self.t_ref + r).collect()
    }

    /// (maximum nodal temperature, capacity-weighted mean temperature), K.
    pub fn temperature_summary(&self, p_t: &[f64]) -> (f64, f64) {
        if self.n_t == 0 || p_t.is_empty() {
            return (self.t_ref, self.t_ref);
        }
        let t = self.nodal_temperatures(p_t);
        let t_max = t.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mean = self.t_ref
            + self.field.mean_temperature.as_slice()[..self.n_t].iter().zip(p_t).map(|(a, b)| a * b).sum::<f64>();
        (t_max, mean)
    }

    /// Kinetic energy ½ vᵀ M v, J.
    pub fn kinetic_energy(&self, c: &Config) -> f64 {
        let v = velocity_vector(c);
        0.5 * v.dot(&(self.mass_matrix(c) * &v))
    }

    /// Elastic and thermal-stress potential ½ p_fᵀ K̄_ff p_f + p_fᵀ K̄_fT p_T, J: with p_T
    /// held fixed its gradient is minus the structural forces.
    pub fn potential_energy(&self, c: &Config) -> f64 {
        if self.n_f == 0 {
            return 0.0;
        }
        let pf = DVector::from_column_slice(c.p_f);
        let mut e = 0.5 * pf.dot(&(&self.k_ff * &pf));
        if let (Some(kft), false) = (&self.k_ft, c.p_t.is_empty()) {
            e += pf.dot(&(kft * DVector::from_column_slice(c.p_t)));
        }
        e
    }

    /// Linear momentum (global) and angular momentum about the global origin (global).
    pub fn momentum(&self, c: &Config) -> (Vector3<f64>, Vector3<f64>) {
        let mv = self.mass_matrix(c) * velocity_vector(c);
        let a = c.rot.to_rotation_matrix().into_inner();
        let l = Vector3::new(mv[0], mv[1], mv[2]);
        // The ω̄ rows of M v are the body-frame angular momentum about R.
        let h_r = Vector3::new(mv[3], mv[4], mv[5]);
        (l, c.r.cross(&l) + a * h_r)
    }
}

/// v = (Ṙ, ω̄, ṗ_f) as one vector.
pub(crate) fn velocity_vector(c: &Config) -> DVector<f64> {
    let mut v = DVector::zeros(6 + c.p_f_dot.len());
    v.fixed_rows_mut::<3>(0).copy_from(&c.r_dot);
    v.fixed_rows_mut::<3>(3).copy_from(&c.omega);
    v.rows_mut(6, c.p_f_dot.len()).copy_from_slice(c.p_f_dot);
    v
}

/// `rows · v` for 3 × n rows.
fn rows_times(rows: &DMatrix<f64>, v: &[f64]) -> Vector3<f64> {
    let mut out = [0.0; 3];
    for (col, &x) in rows.as_slice().chunks_exact(3).zip(v) {
        for i in 0..3 {
            out[i] += col[i] * x;
        }
    }
    Vector3::from(out)
}

/// Left Jacobian of SO(3): for E = exp(θ̃), Ė Eᵀ = (J_l(θ) θ̇)~.
fn left_jacobian(th: &Vector3<f64>) -> Matrix3<f64> {
    let (a, b, _, _) = jacobian_coefficients(th.norm());
    let t = th.cross_matrix();
    Matrix3::identity() + a * t + b * t * t
}

/// d/dε [J_l(θ + ε d)] d at ε = 0 (the angular acceleration bias of a rotating exp map).
fn left_jacobian_rate(th: &Vector3<f64>, d: &Vector3<f64>) -> Vector3<f64> {
    let (_, b, da, db) = jacobian_coefficients(th.norm());
    let td = th.dot(d);
    let t = th.cross_matrix();
    da * td * (t * d) + db * td * (t * (t * d)) + b * d.cross(&(t * d))
}

/// Coefficients a = (1−cos t)/t², b = (t−sin t)/t³, a'/t, b'/t of the left Jacobian, with
/// series below t = 0.05 where the closed forms cancel.
fn jacobian_coefficients(t: f64) -> (f64, f64, f64, f64) {
    if t < 0.05 {
        let t2 = t * t;
        let t4 = t2 * t2;
        (
            0.5 - t2 / 24.0 + t4 / 720.0,
            1.0 / 6.0 - t2 / 120.0 + t4 / 5040.0,
            -1.0 / 12.0 + t2 / 180.0 - t4 / 6720.0,
            -1.0 / 60.0 + t2 / 1260.0 - t4 / 60480.0,
        )
    } else {
        let (s, co) = t.sin_cos();
        let t2 = t * t;
        (
            (1.0 - co) / t2,
            (t - s) / (t2 * t),
            (t * s - 2.0 * (1.0 - co)) / (t2 * t2),
            ((1.0 - co) * t - 3.0 * (t - s)) / (t2 * t2 * t),
        )
    }
}

impl Body for FlexibleBody {
    fn n_f(&self) -> usize {
        self.n_f
    }

    fn mass(&self) -> f64 {
        self.mass
    }

    fn mass_matrix(&self, c: &Config) -> DMatrix<f64> {
        let n = self.n_vel();
        let (mut m, mut h) = (DMatrix::zeros(n, n), DVector::zeros(n));
        self.evaluate_into(c, &Vector3::zeros(), &mut self.workspace(), &mut m, &mut h);
        m
    }

    fn forces(&self, c: &Config, g: &Vector3<f64>) -> DVector<f64> {
        let n = self.n_vel();
        let (mut m, mut h) = (DMatrix::zeros(n, n), DVector::zeros(n));
        self.evaluate_into(c, g, &mut self.workspace(), &mut m, &mut h);
        h
    }

    fn workspace(&self) -> Workspace {
        FlexibleBody::workspace(self)
    }

    fn evaluate(
        &self,
        c: &Config,
        g: &Vector3<f64>,
        ws: &mut Workspace,
        mass: &mut DMatrixViewMut<f64>,
        forces: &mut DVectorViewMut<f64>,
    ) {
        // One pass over the inertia invariants for both (they are most of the cost).
        self.evaluate_views(c, g, ws, mass, forces);
    }

    fn add_structural_tangent(&self, k: f64, d: f64, out: &mut nalgebra::DMatrixViewMut<f64>) {
        let n = self.n_f;
        if n == 0 {
            return;
        }
        let mut block = out.view_mut((6, 6), (n, n));
        block += &self.k_ff * k;
        if let Some(d_ff) = &self.d_ff {
            block += d_ff * d;
        }
    }

    fn n_markers(&self) -> usize {
        self.interfaces.len()
    }

    fn marker(&self, k: usize, c: &Config) -> Marker {
        let mut m = Marker::zeros(self.n_vel());
        self.marker_into(k, c, &mut m);
        m
    }

    fn marker_into(&self, k: usize, c: &Config, out: &mut Marker) {
        let it = &self.interfaces[k];
        let n_f = self.n_f;
        let (u, th) = self.interface_deformed(k, c.p_f, c.p_t);
        let a = c.rot.to_rotation_matrix().into_inner();
        let w = c.omega;
        // Body-frame rates of the master's translation and small rotation (ṗ_T neglected).
        let ud = rows_times(&it.t_f, c.p_f_dot);
        let thd = rows_times(&it.r_f, c.p_f_dot);
        let jl = left_jacobian(&th);
        let e = Rotation3::new(th).into_inner();

        let (jac_v, jac_w) = (&mut out.jac_v, &mut out.jac_w);
        jac_v.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
        jac_v.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-a * u.cross_matrix()));
        jac_w.fixed_view_mut::<3, 3>(0, 0).fill(0.0);
        jac_w.fixed_view_mut::<3, 3>(0, 3).copy_from(&a);
        let ajl = a * jl;
        // Structural columns A t_f,j and A J_l r_f,j, on the column-major slices.
        let (jv, jw) = (&mut jac_v.as_mut_slice()[18..18 + 3 * n_f], &mut jac_w.as_mut_slice()[18..18 + 3 * n_f]);
        let cols = it.t_f.as_slice().chunks_exact(3).zip(it.r_f.as_slice().chunks_exact(3));
        for ((cv, cw), (tf, rf)) in jv.chunks_exact_mut(3).zip(jw.chunks_exact_mut(3)).zip(cols) {
            cv.copy_from_slice((a * Vector3::new(tf[0], tf[1], tf[2])).as_slice());
            cw.copy_from_slice((ajl * Vector3::new(rf[0], rf[1], rf[2])).as_slice());
        }
        let jthd = jl * thd;
        out.position = c.r + a * u;
        out.rotation = a * e;
        out.velocity = c.r_dot + a * (w.cross(&u) + ud);
        out.angular_velocity = a * (w + jthd);
        out.accel_bias = a * (w.cross(&w.cross(&u)) + 2.0 * w.cross(&ud));
        out.ang_accel_bias = a * (w.cross(&jthd) + left_jacobian_rate(&th, &thd));
    }
}
