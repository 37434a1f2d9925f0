//! Synthetic nodal models for the body tests: random node positions, a random SPD scalar
//! mass pattern, a random basis and random reduced matrices, reduced to a `ReducedBody`
//! through `Invariants::from_nodal` — so that the FFRF terms can be checked against sums
//! over the nodal field.
#![allow(dead_code)]

use nalgebra::{DMatrix, DVector, Matrix3, UnitQuaternion, Vector3};
use thermoflex::fe::Sparse;
use thermoflex::reduction::{FieldRows, InterfaceRows, Invariants, PatchKind, PatchRows, ReducedBody};
use thermoflex::scene::{Effects, Material};

/// xorshift64* — deterministic test randomness without a dependency.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    /// Uniform in [-1, 1).
    pub fn u(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (r >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    pub fn vec3(&mut self) -> Vector3<f64> {
        Vector3::new(self.u(), self.u(), self.u())
    }
    pub fn vec(&mut self, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| scale * self.u()).collect()
    }
    pub fn mat(&mut self, r: usize, c: usize, scale: f64) -> DMatrix<f64> {
        DMatrix::from_fn(r, c, |_, _| scale * self.u())
    }
    /// SPD with eigenvalues roughly in [lo, hi].
    pub fn spd(&mut self, n: usize, lo: f64, hi: f64) -> DMatrix<f64> {
        let q = self.mat(n, n, 1.0).qr().q();
        let d = DVector::from_fn(n, |i, _| lo + (hi - lo) * (i as f64 + 0.5 * (1.0 + self.u())) / n as f64);
        &q * DMatrix::from_diagonal(&d) * q.transpose()
    }
    pub fn rotation(&mut self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_scaled_axis(2.0 * self.vec3())
    }
}

pub fn all_effects() -> Effects {
    Effects {
        elasticity: true,
        heat_conduction: true,
        thermal_expansion: true,
        thermal_inertia_coupling: true,
        thermoelastic_heating: false,
        structural_damping: true,
        gravity: true,
    }
}

/// What to build.
#[derive(Clone, Copy, Debug)]
pub struct Spec {
    pub n_nodes: usize,
    pub n_f: usize,
    pub n_t: usize,
    pub n_t_inputs: usize,
    pub effects: Effects,
    /// Basis entries are uniform in ±phi_scale (m per unit coordinate).
    pub phi_scale: f64,
    /// Eigenvalue range of K̄_ff relative to M_ff (squared circular frequencies, 1/s²).
    pub omega2: (f64, f64),
    pub seed: u64,
}

impl Default for Spec {
    fn default() -> Spec {
        Spec {
            n_nodes: 30,
            n_f: 6,
            n_t: 4,
            n_t_inputs: 1,
            effects: all_effects(),
            phi_scale: 0.05,
            omega2: (400.0, 4000.0),
            seed: 1,
        }
    }
}

/// A synthetic body: the nodal data and the reduced body built from it.
pub struct Synth {
    pub rb: ReducedBody,
    /// Dense scalar mass pattern m_ab (N × N).
    pub m: DMatrix<f64>,
    pub x: Vec<[f64; 3]>,
    /// Φ = [B_ff B_fT] rows, 3N × (n_f + n_t).
    pub phi: DMatrix<f64>,
}

pub fn build(spec: Spec) -> Synth {
    let mut rng = Rng::new(spec.seed);
    let n = spec.n_nodes;
    let (n_f, n_t) = (spec.n_f, spec.n_t);
    let n_p = n_f + n_t;
    // A bar-like cloud along x: node 0 at the origin, node n−1 at the far end.
    let len = 0.3;
    let x: Vec<[f64; 3]> = (0..n)
        .map(|a| {
            if a == 0 {
                [0.0, 0.0, 0.0]
            } else if a == n - 1 {
                [len, 0.0, 0.0]
            } else {
                [len * (0.5 + 0.5 * rng.u()), 0.02 * rng.u(), 0.02 * rng.u()]
            }
        })
        .collect();
    // SPD mass pattern: dominant diagonal plus symmetric random couplings (chain + a few
    // long-range pairs), total about 0.07 kg.
    let mut trip = Vec::new();
    let mut dense = DMatrix::zeros(n, n);
    let unit = 0.07 / n as f64;
    let mut add = |a: usize, b: usize, v: f64, trip: &mut Vec<faer::sparse::Triplet<usize, usize, f64>>| {
        trip.push(faer::sparse::Triplet::new(a, b, v));
        dense[(a, b)] += v;
    };
    for a in 0..n {
        add(a, a, unit * (1.5 + 0.5 * rng.u()), &mut trip);
    }
    for a in 0..n {
        let mut partners = vec![(a + 1) % n];
        partners.push(((a as f64 + 0.5 * n as f64 * (1.0 + rng.u())) as usize) % n);
        for b in partners {
            if b != a {
                let v = 0.2 * unit * rng.u();
                add(a, b, v, &mut trip);
                add(b, a, v, &mut trip);
            }
        }
    }
    let mass = Sparse::try_new_from_triplets(n, n, &trip).expect("triplets");
    let phi = rng.mat(3 * n, n_p, spec.phi_scale);
    let invariants = Invariants::from_nodal(&mass, &x, &phi);

    let m_ff = {
        let mut m = DMatrix::zeros(n_f, n_f);
        for i in 0..3 {
            m += invariants.i2[4 * i].view((0, 0), (n_f, n_f));
        }
        m
    };
    // K̄_ff = M_ff^½ Λ M_ff^½-like: SPD with generalized eigenvalues near the requested band.
    let chol = m_ff.clone().cholesky().expect("M_ff SPD");
    let l = chol.l();
    let k_ff = &l * rng.spd(n_f, spec.omega2.0, spec.omega2.1) * l.transpose();
    let d_ff = &l * rng.spd(n_f, 0.5, 2.0) * l.transpose();
    let k_ft = rng.mat(n_f, n_t, 0.3 * spec.omega2.0 * 0.07 * spec.phi_scale);
    let c_tt = rng.spd(n_t, 1.0, 3.0) * 30.0;
    let k_tt = rng.spd(n_t, 0.5, 2.0) * 10.0;

    let iface = |name: &str, a: usize, rng: &mut Rng| InterfaceRows {
        name: name.into(),
        position: x[a],
        translation: phi.rows(3 * a, 3).into_owned(),
        rotation: rng.mat(3, n_p, 10.0 * spec.phi_scale),
    };
    let interfaces = vec![iface("pin", 0, &mut rng), iface("slider", n - 1, &mut rng), iface("mid", n / 2, &mut rng)];

    let n_s = n_t - spec.n_t_inputs;
    let mut patches = vec![];
    if spec.n_t_inputs > 0 {
        patches.push(PatchRows {
            name: "hot".into(),
            kind: PatchKind::Temperature,
            coordinates: (n_s..n_t).collect(),
            load: DVector::zeros(n_t),
            area: 1e-4,
        });
    }
    patches.push(PatchRows {
        name: "flux".into(),
        kind: PatchKind::HeatFlux,
        coordinates: vec![],
        load: DVector::from_vec(rng.vec(n_t, 1e-4)),
        area: 1e-4,
    });
    patches.push(PatchRows {
        name: "air".into(),
        kind: PatchKind::Convection,
        coordinates: vec![],
        load: DVector::from_vec(rng.vec(n_t, 1.0)),
        area: 1e-3,
    });
    let field = FieldRows {
        nodes: x.clone(),
        cells: vec![],
        displacement: phi.clone(),
        temperature: rng.mat(n, n_t, 1.0),
        mean_temperature: DVector::from_vec(rng.vec(n_t, 0.5)),
        surface: Vec::new(),
    };
    let rb = ReducedBody {
        name: "synthetic".into(),
        source: None,
        effects: spec.effects,
        material: Material::steel(),
        n_f,
        n_f_modes: n_f.saturating_sub(2),
        n_t,
        n_t_modes: n_s,
        n_t_inputs: spec.n_t_inputs,
        frequencies_hz: vec![],
        time_constants_s: vec![],
        invariants,
        k_ff,
        d_ff,
        k_ft,
        k_tt_strain: DMatrix::zeros(n_t, n_t),
        c_tt,
        k_tt,
        interfaces,
        patches,
        field,
    };
    Synth { rb, m: dense, x, phi }
}

/// A random configuration with every coordinate non-zero.
pub struct State {
    pub r: Vector3<f64>,
    pub rot: UnitQuaternion<f64>,
    pub p_f: Vec<f64>,
    pub p_t: Vec<f64>,
    pub r_dot: Vector3<f64>,
    pub omega: Vector3<f64>,
    pub p_f_dot: Vec<f64>,
}

impl State {
    pub fn random(rng: &mut Rng, n_f: usize, n_t: usize) -> State {
        State {
            r: rng.vec3(),
            rot: rng.rotation(),
            p_f: rng.vec(n_f, 0.5),
            p_t: rng.vec(n_t, 0.5),
            r_dot: rng.vec3(),
            omega: 3.0 * rng.vec3(),
            p_f_dot: rng.vec(n_f, 2.0),
        }
    }
    pub fn config(&self) -> thermoflex::body::Config<'_> {
        thermoflex::body::Config {
            r: self.r,
            rot: self.rot,
            p_f: &self.p_f,
            p_t: &self.p_t,
            r_dot: self.r_dot,
            omega: self.omega,
            p_f_dot: &self.p_f_dot,
        }
    }
}

/// Largest absolute entry.
pub fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0f64, |a, v| a.max(v.abs()))
}

/// Body-frame nodal positions u_a = x̄_a + Φ_a p for the given full p (length n_f + n_t).
pub fn nodal_u(s: &Synth, p: &DVector<f64>) -> Vec<Vector3<f64>> {
    let d = &s.phi * p;
    s.x.iter()
        .enumerate()
        .map(|(a, x)| Vector3::from(*x) + Vector3::new(d[3 * a], d[3 * a + 1], d[3 * a + 2]))
        .collect()
}

pub fn identity3() -> Matrix3<f64> {
    Matrix3::identity()
}
