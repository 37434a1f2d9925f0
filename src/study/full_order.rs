//! The full-order FE reference of the study: the transient heat conduction of the whole
//! mesh (C ϑ̇ + (K_T + H) ϑ = q(t), prescribed patch nodes as Dirichlet rows) integrated by
//! Crank–Nicolson on a sparse Cholesky factorisation, independently of the reduction, and
//! the full static thermal deformation K u = K_uT ϑ with the interface nodes clamped (the
//! interfaces fixed, as for the thermally induced modes).

use super::StudyError;
use crate::fe::{self, Sparse};
use crate::reduction::ReducedBody;
use crate::reduction::linalg::{self, Cholesky};
use crate::scene::{PatchLoad, Scene, Signal};
use nalgebra::{DMatrix, DVector};
use std::path::Path;

/// The full-order transient temperature field at the sample times, and the means to
/// compute full static thermal deformations.
pub struct FullOrder {
    /// Nodal temperature rises ϑ (N) at each sample time k·Δ, k = 0..=n.
    pub temperatures: Vec<DVector<f64>>,
    /// Peak and heat-capacity-weighted mean temperature, K, at each sample time (the
    /// summaries the runs sample, so their errors compare directly).
    pub summaries: Vec<[f64; 2]>,
    /// Clamped stiffness factor over the free structural dofs and the free dof list.
    k_free: Cholesky,
    free_dofs: Vec<usize>,
    thermal_stress: Sparse,
    n_nodes: usize,
}

impl FullOrder {
    /// Integrate the full conduction problem of `scene` to `n_samples`·`interval` with
    /// `substeps` Crank–Nicolson steps per sample interval. Node numbering is the mesh's,
    /// which the reduced body's field rows share; the mesh is moved to the reduced body's
    /// frame (`rb.field.nodes`) so displacements compare component by component.
    pub fn new(
        scene: &Scene,
        base_dir: &Path,
        rb: &ReducedBody,
        interval: f64,
        n_samples: usize,
        substeps: usize,
    ) -> Result<FullOrder, StudyError> {
        let fe_err = |e: String| StudyError::FullOrder(e);
        let mut mesh = fe::build_mesh(&scene.body.graded_mesh(), base_dir).map_err(|e| fe_err(e.to_string()))?;
        let mut patches = Vec::new();
        for spec in &scene.body.patches {
            let faces =
                fe::select_faces(&mesh, &spec.faces).map_err(|e| fe_err(format!("patch `{}`: {e}", spec.name)))?;
            patches.push((spec.load.clone(), faces));
        }
        let mut clamped = Vec::new();
        for spec in &scene.body.interfaces {
            let faces =
                fe::select_faces(&mesh, &spec.faces).map_err(|e| fe_err(format!("interface `{}`: {e}", spec.name)))?;
            clamped.extend(fe::face_nodes(&faces));
        }
        if rb.field.nodes.len() != mesh.nodes.len() {
            return Err(fe_err(format!(
                "the reduced body has {} nodes, the scene's mesh {}",
                rb.field.nodes.len(),
                mesh.nodes.len()
            )));
        }
        mesh.nodes = rb.field.nodes.clone();
        let model = fe::assemble(&mesh, &scene.body.material).map_err(|e| fe_err(e.to_string()))?;
        let n = mesh.nodes.len();
        let capacity = model.capacity_matrix(scene.reduction.heat_capacity);
        let t_ref = scene.body.material.reference_temperature;

        // Conduction + convection, and the nodal load of each patch per unit signal.
        let mut k = model.conductivity.clone();
        let mut loads: Vec<(Signal, Vec<f64>, bool)> = Vec::new(); // (signal, load, signal is a temperature)
        let mut prescribed: Vec<(Signal, Vec<usize>)> = Vec::new();
        for (load, faces) in &patches {
            match load {
                PatchLoad::Convection { film_coefficient, ambient } => {
                    let (h, l) = fe::convection(&mesh, faces, *film_coefficient);
                    k = linalg::sparse_add(&k, 1.0, &h);
                    loads.push((ambient.clone(), l, true));
                }
                PatchLoad::HeatFlux { flux } => loads.push((flux.clone(), fe::surface_load(&mesh, faces), false)),
                PatchLoad::Temperature { temperature } => prescribed.push((temperature.clone(), fe::face_nodes(faces))),
            }
        }
        let mut is_prescribed = vec![false; n];
        for (_, nodes) in &prescribed {
            for &a in nodes {
                is_prescribed[a] = true;
            }
        }
        let free: Vec<usize> = (0..n).filter(|&a| !is_prescribed[a]).collect();
        let fixed: Vec<usize> = (0..n).filter(|&a| is_prescribed[a]).collect();
        let theta_p = |t: f64| -> DMatrix<f64> {
            let mut v = DMatrix::zeros(n, 1);
            for (s, nodes) in &prescribed {
                for &a in nodes {
                    v[(a, 0)] = s.at(t) - t_ref;
                }
            }
            v
        };
        let q = |t: f64| -> DMatrix<f64> {
            let mut v = DMatrix::zeros(n, 1);
            for (s, l, is_temp) in &loads {
                let value = if *is_temp { s.at(t) - t_ref } else { s.at(t) };
                for a in 0..n {
                    v[(a, 0)] += value * l[a];
                }
            }
            v
        };
        let h = interval / substeps as f64;
        // Crank–Nicolson: (C/h + K/2) ϑⁿ⁺¹ = (C/h − K/2) ϑⁿ + (qⁿ + qⁿ⁺¹)/2 on the free rows,
        // the prescribed values entering through the full-row products.
        let lhs_full = linalg::sparse_add(&scaled(&capacity, 1.0 / h), 0.5, &k);
        let rhs_full = linalg::sparse_add(&scaled(&capacity, 1.0 / h), -0.5, &k);
        let lhs_ff = linalg::submatrix(&lhs_full, &free, &free);
        let factor = Cholesky::new(&lhs_ff).map_err(|e| fe_err(format!("C/h + K/2 cannot be factored: {e}")))?;
        let mut theta = theta_p(0.0);
        let mut temperatures = vec![DVector::from_column_slice(theta.as_slice())];
        let mut t = 0.0;
        for _ in 0..n_samples {
            for _ in 0..substeps {
                let t1 = t + h;
                let th1 = theta_p(t1);
                // r = (C/h − K/2) ϑⁿ + (qⁿ+qⁿ⁺¹)/2 − (C/h + K/2) ϑ_pⁿ⁺¹ (prescribed part only).
                let mut r = linalg::sparse_times(&rhs_full, &theta) + (q(t) + q(t1)) * 0.5
                    - linalg::sparse_times(&lhs_full, &th1);
                let mut rf = DMatrix::from_fn(free.len(), 1, |i, _| r[(free[i], 0)]);
                factor.solve_in_place(&mut rf);
                r.fill(0.0);
                theta = th1;
                for (i, &a) in free.iter().enumerate() {
                    theta[(a, 0)] = rf[(i, 0)];
                }
                t = t1;
            }
            temperatures.push(DVector::from_column_slice(theta.as_slice()));
        }
        let _ = fixed;
        // Heat-capacity weights: the row sums of C (1ᵀ C ϑ / 1ᵀ C 1 is the weighted mean).
        let ones = DMatrix::from_element(n, 1, 1.0);
        let weights = linalg::sparse_times(&capacity, &ones);
        let total: f64 = weights.iter().sum();
        let summaries = temperatures
            .iter()
            .map(|th| {
                let peak = th.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let mean = th.iter().zip(weights.iter()).map(|(a, w)| a * w).sum::<f64>() / total;
                [t_ref + peak, t_ref + mean]
            })
            .collect();

        // Static thermal deformation: the interface nodes clamped.
        let mut is_clamped = vec![false; n];
        for &a in &clamped {
            is_clamped[a] = true;
        }
        let free_dofs: Vec<usize> = (0..3 * n).filter(|&d| !is_clamped[d / 3]).collect();
        let k_free = Cholesky::new(&linalg::submatrix(&model.stiffness, &free_dofs, &free_dofs))
            .map_err(|e| fe_err(format!("K with the interfaces clamped cannot be factored: {e}")))?;
        Ok(FullOrder { temperatures, summaries, k_free, free_dofs, thermal_stress: model.thermal_stress, n_nodes: n })
    }

    /// Full static thermal deformation u (3N) of the nodal temperature rise ϑ, interfaces
    /// clamped: K_free u_free = (K_uT ϑ)_free.
    pub fn static_deformation(&self, theta: &DVector<f64>) -> DVector<f64> {
        let f =
            linalg::sparse_times(&self.thermal_stress, &DMatrix::from_column_slice(theta.len(), 1, theta.as_slice()));
        let mut rf = DMatrix::from_fn(self.free_dofs.len(), 1, |i, _| f[(self.free_dofs[i], 0)]);
        self.k_free.solve_in_place(&mut rf);
        let mut u = DVector::zeros(3 * self.n_nodes);
        for (i, &d) in self.free_dofs.iter().enumerate() {
            u[d] = rf[(i, 0)];
        }
        u
    }
}

fn scaled(a: &Sparse, s: f64) -> Sparse {
    linalg::sparse_add(a, s - 1.0, a)
}

/// The reduced body's static thermal deformation for thermal coordinates p_T, interfaces
/// fixed (the interface part of p_f zero): K̄_mm q = −K̄_mT p_T over the fixed-interface
/// modal coordinates, u = Φ (q, 0, p_T). Without elasticity (no p_f) u = B_fT p_T.
pub fn reduced_static_deformation(rb: &ReducedBody, p_t: &[f64]) -> DVector<f64> {
    let nm = rb.n_f_modes;
    let mut p = DVector::zeros(rb.n_f + rb.n_t);
    for (i, v) in p_t.iter().enumerate() {
        p[rb.n_f + i] = *v;
    }
    if nm > 0 {
        let k_mm = rb.k_ff.view((0, 0), (nm, nm)).into_owned();
        let rhs = -(rb.k_ft.rows(0, nm) * DVector::from_column_slice(p_t));
        if let Some(ch) = k_mm.cholesky() {
            let q = ch.solve(&rhs);
            for i in 0..nm {
                p[i] = q[i];
            }
        }
    }
    &rb.field.displacement * p
}
