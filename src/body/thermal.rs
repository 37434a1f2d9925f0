//! The reduced heat equation `C̄_TT ṗ_T + K̄_TT p_T = Q̄_T(t)` of a body (docs/theory.md, "Reduced heat equation"),
//! written as a first-order system in states that never need an input derivative.
//!
//! p_T splits into state coordinates `s` (thermal modes and free patch coordinates) and the
//! trailing `n_t_inputs` prescribed patch coordinates `c` (inputs). The `s` rows read
//! `C_ss ṗ_s + C_sc ṗ_c + K_ss p_s + K_sc p_c = Q_s`; with `z = p_s + G p_c`,
//! `G = C_ss⁻¹ C_sc`, they become
//! `ż = C_ss⁻¹ (Q_s − K_ss z + (K_ss G − K_sc) p_c)`, and `p_s = z − G p_c`. The `c` rows
//! only give the heat flow needed to hold the prescribed temperatures and are not solved.

use super::BodyError;
use crate::reduction::{PatchKind, ReducedBody};
use nalgebra::{DMatrix, DVector};

/// The inputs of the heat equation at one instant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ThermalInputs {
    /// Temperature rise over T_ref of each `Temperature` patch, in `rb.patches` order, K.
    pub patch_temperature_rise: Vec<f64>,
    /// Heat flux into each `HeatFlux` patch, in `rb.patches` order, W/m².
    pub flux: Vec<f64>,
    /// Ambient temperature rise over T_ref of each `Convection` patch, in order, K.
    pub ambient_rise: Vec<f64>,
}

impl ThermalInputs {
    /// All inputs zero for the patches of `model`.
    pub fn zeros(model: &ThermalModel) -> ThermalInputs {
        ThermalInputs {
            patch_temperature_rise: vec![0.0; model.temperature_patches.len()],
            flux: vec![0.0; model.flux_loads.len()],
            ambient_rise: vec![0.0; model.convection_loads.len()],
        }
    }
}

/// The reduced heat equation of one body in z-form (see the module docs).
#[derive(Clone, Debug)]
pub struct ThermalModel {
    /// Number of thermal coordinates p_T (0 when heat conduction is off).
    n_t: usize,
    /// Number of state coordinates (n_t − n_t_inputs).
    n_s: usize,
    /// For each Temperature patch, the prescribed coordinates it sets (indices into p_c).
    temperature_patches: Vec<Vec<usize>>,
    /// C_ss⁻¹ times the state rows of each flux / convection patch's load.
    flux_loads: Vec<DVector<f64>>,
    convection_loads: Vec<DVector<f64>>,
    /// ∂ż/∂z = −C_ss⁻¹ K_ss.
    jacobian: DMatrix<f64>,
    /// ∂ż/∂p_c = C_ss⁻¹ (K_ss G − K_sc).
    input_map: DMatrix<f64>,
    /// G = C_ss⁻¹ C_sc.
    g: DMatrix<f64>,
    /// K_ss and K_sc, for the steady state.
    k_ss: DMatrix<f64>,
    k_sc: DMatrix<f64>,
    /// Unscaled state rows of the patch loads, for the steady state.
    flux_rows: Vec<DVector<f64>>,
    convection_rows: Vec<DVector<f64>>,
    /// K_ss is positive definite (a steady state exists).
    has_steady_state: bool,
}

impl ThermalModel {
    /// Build the z-form from a reduced body (no states when heat conduction is off).
    pub fn new(rb: &ReducedBody) -> Result<ThermalModel, BodyError> {
        let bad = |message: String| BodyError::Inconsistent { body: rb.name.clone(), message };
        let n_t = if rb.effects.heat_conduction { rb.n_t } else { 0 };
        let n_c = if n_t > 0 { rb.n_t_inputs } else { 0 };
        if n_c > n_t {
            return Err(bad(format!("{n_c} prescribed thermal coordinates but only {n_t} in total")));
        }
        let n_s = n_t - n_c;
        if n_t > 0 && (rb.c_tt.shape() != (n_t, n_t) || rb.k_tt.shape() != (n_t, n_t)) {
            return Err(bad(format!("c_tt / k_tt are not {n_t}×{n_t}")));
        }
        let mut temperature_patches = Vec::new();
        let mut flux_rows = Vec::new();
        let mut convection_rows = Vec::new();
        let mut covered = vec![false; n_c];
        for p in &rb.patches {
            if n_t == 0 {
                // Heat conduction off: patches cost nothing, but keep the input counts.
                match p.kind {
                    PatchKind::Temperature => temperature_patches.push(Vec::new()),
                    PatchKind::HeatFlux => flux_rows.push(DVector::zeros(0)),
                    PatchKind::Convection => convection_rows.push(DVector::zeros(0)),
                }
                continue;
            }
            if p.load.len() != n_t {
                return Err(bad(format!("patch `{}` load has length {}, expected {n_t}", p.name, p.load.len())));
            }
            let rows = p.load.rows(0, n_s).into_owned();
            match p.kind {
                PatchKind::Temperature => {
                    let mut idx = Vec::with_capacity(p.coordinates.len());
                    for &k in &p.coordinates {
                        if k < n_s || k >= n_t {
                            return Err(bad(format!(
                                "temperature patch `{}` coordinate {k} is not a prescribed coordinate ({n_s}..{n_t})",
                                p.name
                            )));
                        }
                        covered[k - n_s] = true;
                        idx.push(k - n_s);
                    }
                    temperature_patches.push(idx);
                }
                PatchKind::HeatFlux => flux_rows.push(rows),
                PatchKind::Convection => convection_rows.push(rows),
            }
        }
        if let Some(k) = covered.iter().position(|c| !c) {
            return Err(bad(format!("prescribed thermal coordinate {} belongs to no temperature patch", n_s + k)));
        }
        let c_ss = rb.c_tt.view((0, 0), (n_s, n_s)).into_owned();
        let c_sc = rb.c_tt.view((0, n_s), (n_s, n_c)).into_owned();
        let k_ss = rb.k_tt.view((0, 0), (n_s, n_s)).into_owned();
        let k_sc = rb.k_tt.view((0, n_s), (n_s, n_c)).into_owned();
        let chol = c_ss
            .clone()
            .cholesky()
            .ok_or_else(|| BodyError::Singular { what: format!("reduced heat capacity C̄_ss of `{}`", rb.name) })?;
        let g = chol.solve(&c_sc);
        let jacobian = -chol.solve(&k_ss);
        let input_map = chol.solve(&(&k_ss * &g - &k_sc));
        let flux_loads = flux_rows.iter().map(|r| if n_s > 0 { chol.solve(r) } else { r.clone() }).collect();
        let convection_loads =
            convection_rows.iter().map(|r| if n_s > 0 { chol.solve(r) } else { r.clone() }).collect();
        // K_ss must be clearly positive definite (a Cholesky succeeds on round-off-positive
        // pivots too, so look at the eigenvalues).
        let has_steady_state = n_s == 0 || {
            let ev = k_ss.clone().symmetric_eigenvalues();
            let max = ev.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            ev.iter().all(|&v| v > 1e-10 * max)
        };
        Ok(ThermalModel {
            n_t,
            n_s,
            temperature_patches,
            flux_loads,
            convection_loads,
            jacobian,
            input_map,
            g,
            has_steady_state,
            k_ss,
            k_sc,
            flux_rows,
            convection_rows,
        })
    }

    /// Number of states z (thermal modes plus free patch coordinates).
    pub fn n_states(&self) -> usize {
        self.n_s
    }

    /// Number of thermal coordinates p_T (states plus prescribed).
    pub fn n_t(&self) -> usize {
        self.n_t
    }

    /// Check the input vector lengths and values.
    fn check(&self, u: &ThermalInputs) -> Result<(), BodyError> {
        let lists = [
            ("patch_temperature_rise", &u.patch_temperature_rise, self.temperature_patches.len()),
            ("flux", &u.flux, self.flux_loads.len()),
            ("ambient_rise", &u.ambient_rise, self.convection_loads.len()),
        ];
        for (what, v, n) in lists {
            if v.len() != n {
                return Err(BodyError::Input {
                    what: format!("thermal input `{what}`"),
                    message: format!("has {} values, the body has {n} such patches", v.len()),
                });
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(BodyError::Input {
                    what: format!("thermal input `{what}`[{i}]"),
                    message: "is not finite".into(),
                });
            }
        }
        Ok(())
    }

    /// Prescribed coordinates p_c from the patch temperature rises.
    fn prescribed(&self, u: &ThermalInputs) -> DVector<f64> {
        let mut pc = DVector::zeros(self.n_t - self.n_s);
        for (idx, &v) in self.temperature_patches.iter().zip(&u.patch_temperature_rise) {
            for &k in idx {
                pc[k] = v;
            }
        }
        pc
    }

    /// C_ss⁻¹ Q_s.
    fn scaled_load(&self, u: &ThermalInputs) -> DVector<f64> {
        let mut q = DVector::zeros(self.n_s);
        for (l, &v) in self.flux_loads.iter().zip(&u.flux) {
            q.axpy(v, l, 1.0);
        }
        for (l, &v) in self.convection_loads.iter().zip(&u.ambient_rise) {
            q.axpy(v, l, 1.0);
        }
        q
    }

    fn check_z(&self, z: &[f64]) -> Result<(), BodyError> {
        if z.len() != self.n_s {
            return Err(BodyError::Input {
                what: "thermal state z".into(),
                message: format!("has {} values, expected {}", z.len(), self.n_s),
            });
        }
        Ok(())
    }

    /// ż = C_ss⁻¹(Q_s − K_ss z + (K_ss G − K_sc) p_c).
    pub fn rate(&self, z: &[f64], inputs: &ThermalInputs) -> Result<DVector<f64>, BodyError> {
        self.check_z(z)?;
        self.check(inputs)?;
        let mut zd = self.scaled_load(inputs);
        zd.gemv(1.0, &self.jacobian, &DVector::from_column_slice(z), 1.0);
        zd.gemv(1.0, &self.input_map, &self.prescribed(inputs), 1.0);
        Ok(zd)
    }

    /// The full p_T = (z − G p_c, p_c).
    pub fn p_t(&self, z: &[f64], inputs: &ThermalInputs) -> Result<DVector<f64>, BodyError> {
        self.check_z(z)?;
        self.check(inputs)?;
        let pc = self.prescribed(inputs);
        let ps = DVector::from_column_slice(z) - &self.g * &pc;
        let mut p = DVector::zeros(self.n_t);
        p.rows_mut(0, self.n_s).copy_from(&ps);
        p.rows_mut(self.n_s, self.n_t - self.n_s).copy_from(&pc);
        Ok(p)
    }

    /// z = p_s + G p_c from a full initial p_T (its prescribed part gives p_c).
    pub fn initial_state(&self, p_t0: &[f64]) -> Result<DVector<f64>, BodyError> {
        if p_t0.len() != self.n_t {
            return Err(BodyError::Input {
                what: "initial p_T".into(),
                message: format!("has {} values, expected {}", p_t0.len(), self.n_t),
            });
        }
        let pc = DVector::from_column_slice(&p_t0[self.n_s..]);
        Ok(DVector::from_column_slice(&p_t0[..self.n_s]) + &self.g * pc)
    }

    /// The constant Jacobian ∂ż/∂z = −C_ss⁻¹ K_ss (n_states × n_states).
    pub fn jacobian(&self) -> &DMatrix<f64> {
        &self.jacobian
    }

    /// The steady state z for constant inputs: p_s = K_ss⁻¹(Q_s − K_sc p_c). Fails when no
    /// steady state exists (K_ss singular: no convection and no prescribed temperature).
    pub fn steady_state(&self, inputs: &ThermalInputs) -> Result<DVector<f64>, BodyError> {
        self.check(inputs)?;
        if !self.has_steady_state {
            return Err(BodyError::Singular { what: "reduced conductivity K̄_ss (no steady state)".into() });
        }
        let pc = self.prescribed(inputs);
        let mut q = -(&self.k_sc * &pc);
        for (l, &v) in self.flux_rows.iter().zip(&inputs.flux) {
            q.axpy(v, l, 1.0);
        }
        for (l, &v) in self.convection_rows.iter().zip(&inputs.ambient_rise) {
            q.axpy(v, l, 1.0);
        }
        let ps = self
            .k_ss
            .clone()
            .lu()
            .solve(&q)
            .ok_or_else(|| BodyError::Singular { what: "reduced conductivity K̄_ss (no steady state)".into() })?;
        Ok(ps + &self.g * pc)
    }
}
