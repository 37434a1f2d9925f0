//! The thermomechanical Craig-Bampton reduction: from a body's description ([`BodyInput`])
//! to a [`ReducedBody`].
//!
//! Steps (docs/theory.md, "Reduction", derives each):
//! 1. mesh and FE matrices (`fe`), moved into the body frame;
//! 2. structural interfaces: RBE2 coupling of each face set to a 6-dof master, the reference
//!    conditions of the body frame removed, the other master dofs kept as interface
//!    coordinates `c`; all other dofs internal `i`;
//! 3. thermal patches: one uniform (or one per node) interface temperature each;
//! 4. structural fixed-interface modes Φ_ff (lowest eigenpairs of (K_ii, M_ii)) and
//!    constraint modes Ψ_ff = −K_ii⁻¹ K_ic, sharing one factorisation of K_ii;
//! 5. thermal fixed-interface modes Φ_TT of (K_T,ii + H_ii, C_ii) and thermal constraint
//!    modes Ψ_TT;
//! 6. thermally induced deformation modes: K_ii Φ_fT = (K_uT B_TT)_i with the structural
//!    interfaces fixed;
//! 7. reduced matrices and inertia invariants.

use super::eigen::{self, EigenOptions, EigenProgress};
use super::linalg::{self, Cholesky};
use super::{BodyInput, FrameSpec};
use super::{FieldRows, InterfaceRows, Invariants, PatchKind, PatchRows, ReducedBody};
use crate::fe::{self, Face, FeError, Mesh, Sparse};
use faer::sparse::Triplet;
use nalgebra::{DMatrix, DVector, Matrix3, SymmetricEigen, Vector3};
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// Why a body could not be reduced.
#[derive(Debug, thiserror::Error)]
pub enum ReductionError {
    #[error(transparent)]
    Fe(#[from] FeError),
    #[error("{stage}: {message}")]
    Numerics { stage: &'static str, message: String },
    #[error("body.{key}: {message}")]
    Setup { key: String, message: String },
    /// The body cache or the body's record could not be read or written.
    #[error("{0}")]
    Cache(String),
}

/// The stages of a reduction, reported to a progress callback as they start.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    Mesh,
    Assembly,
    StructuralConstraintModes,
    StructuralModes,
    ThermalModes,
    ThermallyInducedModes,
    ReducedMatrices,
}

impl Stage {
    /// All stages in order.
    pub const ALL: [Stage; 7] = [
        Stage::Mesh,
        Stage::Assembly,
        Stage::StructuralConstraintModes,
        Stage::StructuralModes,
        Stage::ThermalModes,
        Stage::ThermallyInducedModes,
        Stage::ReducedMatrices,
    ];

    /// A human-readable name.
    pub fn label(self) -> &'static str {
        match self {
            Stage::Mesh => "mesh",
            Stage::Assembly => "FE assembly",
            Stage::StructuralConstraintModes => "structural constraint modes",
            Stage::StructuralModes => "structural fixed-interface modes",
            Stage::ThermalModes => "thermal modes and constraint modes",
            Stage::ThermallyInducedModes => "thermally induced deformation modes",
            Stage::ReducedMatrices => "reduced matrices and invariants",
        }
    }
}

/// What a reduction did: sizes, coordinates, and the time of each stage.
#[derive(Clone, Debug, Serialize)]
pub struct ReductionReport {
    pub nodes: usize,
    pub elements: usize,
    pub structural_dofs: usize,
    pub thermal_dofs: usize,
    /// Seconds per stage, in order.
    pub stage_seconds: Vec<(Stage, f64)>,
    pub total_seconds: f64,
}

/// Reduce the scene's body. `base_dir` resolves relative mesh paths; `progress` is told
/// when each stage starts.
pub fn reduce(
    input: &BodyInput,
    base_dir: &Path,
    progress: &mut dyn FnMut(Stage),
) -> Result<(ReducedBody, ReductionReport), ReductionError> {
    reduce_with_progress(input, base_dir, &mut |stage, detail| {
        if detail.is_none() {
            progress(stage)
        }
    })
}

/// As [`reduce`], with progress inside the eigensolver stages too: `progress(stage, None)`
/// when a stage starts, then `progress(stage, Some(p))` after each block iteration of the
/// structural and thermal eigensolvers (`p.converged` of `p.requested` pairs so far).
pub fn reduce_with_progress(
    input: &BodyInput,
    base_dir: &Path,
    progress: &mut dyn FnMut(Stage, Option<EigenProgress>),
) -> Result<(ReducedBody, ReductionReport), ReductionError> {
    let t_start = Instant::now();
    let mut times = Vec::new();
    let mut clock = Instant::now();
    let lap = |stage: Stage, times: &mut Vec<(Stage, f64)>, clock: &mut Instant| {
        times.push((stage, clock.elapsed().as_secs_f64()));
        *clock = Instant::now();
    };
    let effects = input.effects;
    let body = input;
    let settings = &input.settings;

    progress(Stage::Mesh, None);
    let mut mesh = fe::build_mesh(&body.mesh, base_dir)?;
    super::budget::check(mesh.nodes.len()).map_err(|message| ReductionError::Setup { key: "mesh".into(), message })?;
    // Face selections are in mesh coordinates: resolve them before moving to the body frame.
    let mut interfaces = Vec::new();
    for (k, spec) in body.interfaces.iter().enumerate() {
        let faces = fe::select_faces(&mesh, &spec.faces)
            .map_err(|e| ReductionError::Setup { key: format!("interfaces[{k}].faces"), message: e.to_string() })?;
        let nodes = fe::face_nodes(&faces);
        let master = spec.master.map(Vector3::from).unwrap_or_else(|| centroid(&mesh, &nodes));
        let distributing = spec.coupling == super::Coupling::Distributing;
        interfaces.push(Interface { name: spec.name.clone(), nodes, master, distributing });
    }
    if interfaces.is_empty() {
        return Err(ReductionError::Setup {
            key: "interfaces".into(),
            message: "a body needs at least one structural interface (its frame is attached there)".into(),
        });
    }
    check_disjoint(interfaces.iter().map(|i| (i.name.as_str(), i.nodes.as_slice())), "interfaces")?;
    let mut patches = Vec::new();
    for (k, spec) in body.patches.iter().enumerate() {
        let faces = fe::select_faces(&mesh, &spec.faces)
            .map_err(|e| ReductionError::Setup { key: format!("patches[{k}].faces"), message: e.to_string() })?;
        patches.push(Patch { index: k, nodes: fe::face_nodes(&faces), faces });
    }
    let frame = body_frame(body.frame, &interfaces)?;
    for x in mesh.nodes.iter_mut() {
        *x = frame.to_body(&Vector3::from(*x)).into();
    }
    for i in interfaces.iter_mut() {
        i.master = frame.to_body(&i.master);
    }
    check_attached(&mesh, &interfaces)?;
    lap(Stage::Mesh, &mut times, &mut clock);

    progress(Stage::Assembly, None);
    let model = fe::assemble(&mesh, &body.material)?;
    let n_nodes = mesh.nodes.len();
    lap(Stage::Assembly, &mut times, &mut clock);

    // ---- thermal part (needed first: the thermally induced modes are driven by B_TT) ----
    let thermal = if effects.heat_conduction {
        progress(Stage::ThermalModes, None);
        let t = reduce_thermal(&mesh, &model, input, &patches, &mut |p| progress(Stage::ThermalModes, Some(p)))?;
        lap(Stage::ThermalModes, &mut times, &mut clock);
        Some(t)
    } else {
        None
    };
    let n_t = thermal.as_ref().map_or(0, |t| t.b_tt.ncols());

    // ---- structural part ----
    let structure = StructuralDofs::new(&mesh, &interfaces, body.frame)?;
    let elastic = effects.elasticity && !body.rigid;
    let expands = effects.thermal_expansion && !body.rigid && thermal.is_some();
    let n_red = structure.n_red();
    let mut b_ff = DMatrix::zeros(n_red, 0);
    let mut b_ft = DMatrix::zeros(n_red, n_t);
    let mut frequencies_hz = Vec::new();
    let mut k_ff = DMatrix::zeros(0, 0);
    let mut k_ft = DMatrix::zeros(0, n_t);
    let mut k_tt_strain = DMatrix::zeros(n_t, n_t);
    if elastic || expands {
        progress(Stage::StructuralConstraintModes, None);
        let k_red = structure.transform(&model.stiffness);
        let parts = structure.partition(&k_red);
        // One factorisation of K_ii (all interfaces fixed) serves the constraint modes, the
        // eigensolver and the thermally induced modes.
        let k_ii_factor = Cholesky::new(&parts.ii).map_err(|e| ReductionError::Numerics {
            stage: "structural constraint modes",
            message: format!("K_ii (all interfaces fixed) cannot be factored: {e}; is every part of the mesh attached to an interface?"),
        })?;
        if elastic {
            let psi = -k_ii_factor.solve(&parts.ic);
            lap(Stage::StructuralConstraintModes, &mut times, &mut clock);
            progress(Stage::StructuralModes, None);
            let m_ii = structure.partition(&structure.transform(&mass_3d(&model.mass))).ii;
            let pairs = eigen::lowest_eigenpairs_with_progress(
                &k_ii_factor,
                &parts.ii,
                &m_ii,
                settings.structural_modes,
                &fe_pencil_options(0.0),
                &mut |p| progress(Stage::StructuralModes, Some(p)),
            )
            .map_err(|e| ReductionError::Numerics { stage: "structural modes", message: e.to_string() })?;
            frequencies_hz = pairs.values.iter().map(|l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)).collect();
            lap(Stage::StructuralModes, &mut times, &mut clock);
            let (n_k, n_c) = (pairs.values.len(), structure.n_c());
            b_ff = DMatrix::zeros(n_red, n_k + n_c);
            structure.scatter_internal(&pairs.vectors, &mut b_ff, 0);
            structure.scatter_internal(&psi, &mut b_ff, n_k);
            for c in 0..n_c {
                b_ff[(structure.n_i() + c, n_k + c)] = 1.0;
            }
        }
        // Tᵀ K_uT B_TT: the thermal-stress load of every thermal basis field.
        let thermal_load = match (&thermal, expands) {
            (Some(t), true) => Some(structure.transform_rows(&linalg::sparse_times(&model.thermal_stress, &t.b_tt))),
            _ => None,
        };
        if let (Some(load), true) = (&thermal_load, settings.thermally_induced_modes) {
            progress(Stage::ThermallyInducedModes, None);
            // K_ii Φ_fT = (K_uT B_TT)_i with the interfaces fixed (zero rows at c).
            let x = k_ii_factor.solve(&load.rows(0, structure.n_i()).into_owned());
            structure.scatter_internal(&x, &mut b_ft, 0);
            lap(Stage::ThermallyInducedModes, &mut times, &mut clock);
        }
        // The strain energy's p_T block (docs/theory.md, "Strain energy"):
        // B_fTᵀ K B_fT − B_fTᵀ K_uT B_TT − (…)ᵀ + B_TTᵀ K_θθ B_TT, K_θθ = 9 K_b α²/ρ · m.
        if let (Some(t), Some(load)) = (&thermal, &thermal_load) {
            let m = &body.material;
            let bulk = m.youngs_modulus / (3.0 * (1.0 - 2.0 * m.poisson_ratio));
            let own = (9.0 * bulk * m.expansion * m.expansion / m.density)
                * (t.b_tt.transpose() * linalg::sparse_times(&model.mass, &t.b_tt));
            let cross = b_ft.transpose() * load;
            let stiff = b_ft.transpose() * linalg::sparse_times(&k_red, &b_ft);
            k_tt_strain = symmetrize(&(stiff - &cross - cross.transpose() + own));
        }
        if elastic {
            k_ff = symmetrize(&(b_ff.transpose() * linalg::sparse_times(&k_red, &b_ff)));
            k_ft = match &thermal_load {
                Some(load) => b_ff.transpose() * (linalg::sparse_times(&k_red, &b_ft) - load),
                None => DMatrix::zeros(b_ff.ncols(), n_t),
            };
        }
    }
    let n_f = b_ff.ncols();
    let n_f_modes = frequencies_hz.len();

    // ---- reduced matrices and invariants ----
    progress(Stage::ReducedMatrices, None);
    let mut basis = DMatrix::zeros(n_red, n_f + n_t);
    basis.columns_mut(0, n_f).copy_from(&b_ff);
    basis.columns_mut(n_f, n_t).copy_from(&b_ft);
    let phi_nodal = structure.to_nodal(&basis);
    let invariants = Invariants::from_nodal(&model.mass, &mesh.nodes, &phi_nodal);
    let m_ff = mass_ff(&invariants, n_f);
    let d_ff = if effects.structural_damping && n_f > 0 {
        modal_damping(&k_ff, &m_ff, settings.damping_ratio)
    } else {
        DMatrix::zeros(n_f, n_f)
    };

    let interface_rows = interfaces
        .iter()
        .enumerate()
        .map(|(k, i)| {
            let (translation, rotation) = structure.master_rows(k, &basis);
            InterfaceRows { name: i.name.clone(), position: i.master.into(), translation, rotation }
        })
        .collect::<Vec<_>>();

    let (c_tt, k_tt, patch_rows, time_constants_s, n_t_modes, n_t_inputs, b_tt, mean_t) = match thermal {
        Some(t) => (t.c_tt, t.k_tt, t.patches, t.time_constants, t.n_modes, t.n_inputs, t.b_tt, t.mean),
        None => (
            DMatrix::zeros(0, 0),
            DMatrix::zeros(0, 0),
            Vec::new(),
            Vec::new(),
            0,
            0,
            DMatrix::zeros(n_nodes, 0),
            DVector::zeros(0),
        ),
    };
    let cells = mesh
        .elements
        .iter()
        .map(|e| {
            let (code, perm) = fe::vtk_cell(e.kind);
            (code, perm.iter().map(|&p| e.nodes[p]).collect())
        })
        .collect();
    let reduced = ReducedBody {
        name: input.name.clone(),
        source: None,
        effects,
        material: body.material,
        n_f,
        n_f_modes,
        n_t,
        n_t_modes,
        n_t_inputs,
        frequencies_hz,
        time_constants_s,
        invariants,
        k_ff,
        d_ff,
        k_ft,
        k_tt_strain,
        c_tt,
        k_tt,
        interfaces: interface_rows,
        patches: patch_rows,
        field: FieldRows {
            nodes: mesh.nodes.clone(),
            cells,
            displacement: phi_nodal,
            temperature: b_tt,
            mean_temperature: mean_t,
            surface: fe::boundary_faces(&mesh).iter().map(cyclic_face).collect(),
        },
    };
    lap(Stage::ReducedMatrices, &mut times, &mut clock);
    let report = ReductionReport {
        nodes: n_nodes,
        elements: mesh.elements.len(),
        structural_dofs: 3 * n_nodes,
        thermal_dofs: if effects.heat_conduction { n_nodes } else { 0 },
        stage_seconds: times,
        total_seconds: t_start.elapsed().as_secs_f64(),
    };
    Ok((reduced, report))
}

struct Interface {
    name: String,
    nodes: Vec<usize>,
    master: Vector3<f64>,
    distributing: bool,
}

struct Patch {
    index: usize,
    nodes: Vec<usize>,
    faces: Vec<Face>,
}

/// A face's nodes in cyclic order around its boundary (Gmsh lists quadratic faces'
/// corners first, then the mid-side nodes).
fn cyclic_face(face: &Face) -> Vec<usize> {
    let n = &face.nodes;
    match face.kind {
        fe::FaceKind::Tri3 | fe::FaceKind::Quad4 => n.clone(),
        fe::FaceKind::Tri6 => vec![n[0], n[3], n[1], n[4], n[2], n[5]],
        fe::FaceKind::Quad8 => vec![n[0], n[4], n[1], n[5], n[2], n[6], n[3], n[7]],
    }
}

fn centroid(mesh: &Mesh, nodes: &[usize]) -> Vector3<f64> {
    let sum: Vector3<f64> = nodes.iter().map(|&a| Vector3::from(mesh.nodes[a])).sum();
    sum / nodes.len().max(1) as f64
}

fn check_disjoint<'a>(sets: impl Iterator<Item = (&'a str, &'a [usize])>, key: &str) -> Result<(), ReductionError> {
    let mut owner = std::collections::HashMap::new();
    for (name, nodes) in sets {
        for &a in nodes {
            if let Some(other) = owner.insert(a, name) {
                if other != name {
                    return Err(ReductionError::Setup {
                        key: key.into(),
                        message: format!("`{other}` and `{name}` share node {a}; their face sets must not touch"),
                    });
                }
            }
        }
    }
    Ok(())
}

/// Every connected part of the mesh must touch a structural interface, or K_ii is singular.
fn check_attached(mesh: &Mesh, interfaces: &[Interface]) -> Result<(), ReductionError> {
    let attached: std::collections::HashSet<usize> = interfaces.iter().flat_map(|i| i.nodes.iter().copied()).collect();
    for part in fe::element_components(mesh) {
        let touches = part.iter().any(|&e| mesh.elements[e].nodes.iter().any(|a| attached.contains(a)));
        if !touches {
            return Err(ReductionError::Setup {
                key: "interfaces".into(),
                message: format!(
                    "a part of the mesh ({} elements, e.g. element {}) touches no structural interface, so nothing holds it; add an interface on it or remove it",
                    part.len(),
                    part[0]
                ),
            });
        }
    }
    Ok(())
}

/// The body frame: origin at the first interface's master; for the chord frame, x axis
/// towards the second interface's master.
struct Frame {
    origin: Vector3<f64>,
    /// Columns: body axes in mesh coordinates.
    axes: Matrix3<f64>,
}

impl Frame {
    fn to_body(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.axes.transpose() * (x - self.origin)
    }
}

fn body_frame(spec: FrameSpec, interfaces: &[Interface]) -> Result<Frame, ReductionError> {
    let origin = interfaces[0].master;
    match spec {
        FrameSpec::FirstInterface => Ok(Frame { origin, axes: Matrix3::identity() }),
        FrameSpec::Chord => {
            let Some(second) = interfaces.get(1) else {
                return Err(ReductionError::Setup {
                    key: "frame".into(),
                    message:
                        "the chord frame needs two structural interfaces; add one or set frame = \"first_interface\""
                            .into(),
                });
            };
            let d = second.master - origin;
            if d.norm() == 0.0 {
                return Err(ReductionError::Setup {
                    key: "interfaces".into(),
                    message: "the first two interface masters coincide; the chord frame needs them apart".into(),
                });
            }
            let e1 = d / d.norm();
            // Keep the mesh's y axis as far as possible (identity for bars along x).
            let trial = if e1.y.abs() < 0.9 { Vector3::y() } else { Vector3::z() };
            let e2 = (trial - e1 * e1.dot(&trial)).normalize();
            let e3 = e1.cross(&e2);
            Ok(Frame { origin, axes: Matrix3::from_columns(&[e1, e2, e3]) })
        }
    }
}

/// Structural dof bookkeeping: reduced dofs are [internal dofs (i) | retained master dofs
/// (c)]; the reference-condition master dofs are dropped (zero). Face nodes of a rigid
/// interface follow its master rigidly: u_s = u_m + θ_m × (x_s − x_m). Face nodes of a
/// distributing interface are internal dofs, but for six of them (the best-conditioned
/// choice), which the interface's equations m = G u_face (the master motion is the
/// least-squares rigid fit of the face's) express through the master and the others.
struct StructuralDofs {
    n_i: usize,
    /// For each interface and each of its 6 master dofs: reduced index, or None if it is a
    /// reference condition.
    master_index: Vec<[Option<usize>; 6]>,
    n_c: usize,
    /// Rows of the transformation T (full dofs = T · reduced dofs).
    rows: Vec<Vec<(usize, f64)>>,
}

impl StructuralDofs {
    fn new(mesh: &Mesh, interfaces: &[Interface], frame: FrameSpec) -> Result<Self, ReductionError> {
        let n = mesh.nodes.len();
        let mut slave_of = vec![None; n];
        for (k, i) in interfaces.iter().enumerate().filter(|(_, i)| !i.distributing) {
            for &a in &i.nodes {
                slave_of[a] = Some(k);
            }
        }
        // The six dependent dofs of each distributing interface and its equations.
        let mut fits: Vec<Option<DistributingFit>> = Vec::new();
        for (k, i) in interfaces.iter().enumerate() {
            fits.push(match i.distributing {
                true => {
                    Some(DistributingFit::new(mesh, i).map_err(|message| ReductionError::Setup {
                        key: format!("interfaces[{k}].coupling"),
                        message,
                    })?)
                }
                false => None,
            });
        }
        let mut dependent = vec![None; 3 * n];
        for (k, f) in fits.iter().enumerate() {
            if let Some(f) = f {
                for (j, &d) in f.dependent.iter().enumerate() {
                    dependent[d] = Some((k, j));
                }
            }
        }
        let mut dof_index = vec![None; 3 * n];
        let mut n_i = 0;
        for d in 0..3 * n {
            if slave_of[d / 3].is_none() && dependent[d].is_none() {
                dof_index[d] = Some(n_i);
                n_i += 1;
            }
        }
        // Reference conditions: chord frame = end0 translations + end0 roll + end1
        // transverse translations; first-interface frame = all six of end0.
        let reference = |k: usize, d: usize| match frame {
            FrameSpec::FirstInterface => k == 0,
            FrameSpec::Chord => (k == 0 && d <= 3) || (k == 1 && (d == 1 || d == 2)),
        };
        let mut master_index = Vec::new();
        let mut n_c = 0;
        for k in 0..interfaces.len() {
            let mut idx = [None; 6];
            for (d, slot) in idx.iter_mut().enumerate() {
                if !reference(k, d) {
                    *slot = Some(n_i + n_c);
                    n_c += 1;
                }
            }
            master_index.push(idx);
        }
        let masters: Vec<Vector3<f64>> = interfaces.iter().map(|i| i.master).collect();
        // Rows of T: full dof 3a + d as a combination of reduced dofs.
        let mut rows = Vec::with_capacity(3 * n);
        for a in 0..n {
            for d in 0..3 {
                let mut row = Vec::new();
                if let Some(i) = dof_index[3 * a + d] {
                    row.push((i, 1.0));
                } else if let Some((k, j)) = dependent[3 * a + d] {
                    // u_D = H (m − G_I u_I): H_j· on the retained master dofs, −(H G_I)_j·
                    // on the face's other dofs (all internal).
                    let f = fits[k].as_ref().expect("a distributing interface's fit");
                    for (e, slot) in master_index[k].iter().enumerate() {
                        if let (Some(m), true) = (slot, f.h[(j, e)] != 0.0) {
                            row.push((*m, f.h[(j, e)]));
                        }
                    }
                    for (c, &dof) in f.independent.iter().enumerate() {
                        let v = f.e[(j, c)];
                        if v != 0.0 {
                            row.push((dof_index[dof].expect("an independent face dof is internal"), -v));
                        }
                    }
                } else if let Some(k) = slave_of[a] {
                    let r = Vector3::from(mesh.nodes[a]) - masters[k];
                    let idx: &[Option<usize>; 6] = &master_index[k];
                    if let Some(j) = idx[d] {
                        row.push((j, 1.0));
                    }
                    // u_s,d gains (θ × r)_d: the coefficient of θ_e is (e_e × r)_d.
                    for e in 0..3 {
                        let c = Vector3::ith(e, 1.0).cross(&r)[d];
                        if let (Some(j), true) = (idx[3 + e], c != 0.0) {
                            row.push((j, c));
                        }
                    }
                }
                rows.push(row);
            }
        }
        Ok(StructuralDofs { n_i, master_index, n_c, rows })
    }

    fn n_i(&self) -> usize {
        self.n_i
    }
    fn n_c(&self) -> usize {
        self.n_c
    }
    fn n_red(&self) -> usize {
        self.n_i + self.n_c
    }

    /// Tᵀ A T for a full structural matrix A (3N × 3N).
    fn transform(&self, a: &Sparse) -> Sparse {
        let sym = a.symbolic();
        let (cp, ri, val) = (sym.col_ptr(), sym.row_idx(), a.val());
        let mut trips = Vec::with_capacity(val.len() + val.len() / 2);
        for col in 0..a.ncols() {
            for e in cp[col]..cp[col + 1] {
                for &(rr, cr) in &self.rows[ri[e]] {
                    for &(rc, cc) in &self.rows[col] {
                        trips.push(Triplet::new(rr, rc, cr * cc * val[e]));
                    }
                }
            }
        }
        Sparse::try_new_from_triplets(self.n_red(), self.n_red(), &trips).expect("indices in range")
    }

    /// Tᵀ B for a dense B over the full dofs (3N × m). Column by column on the
    /// column-major slices: T has one to four entries per row.
    fn transform_rows(&self, b: &DMatrix<f64>) -> DMatrix<f64> {
        let mut out = DMatrix::zeros(self.n_red(), b.ncols());
        let (n_full, n_red) = (b.nrows(), self.n_red());
        if n_red == 0 || n_full == 0 {
            return out;
        }
        for (src, dst) in b.as_slice().chunks_exact(n_full).zip(out.as_mut_slice().chunks_exact_mut(n_red)) {
            for (row, &x) in self.rows.iter().zip(src) {
                for &(r, c) in row {
                    dst[r] += c * x;
                }
            }
        }
        out
    }

    /// T B: reduced-dof columns to nodal displacement rows (3N × m).
    fn to_nodal(&self, b: &DMatrix<f64>) -> DMatrix<f64> {
        let mut out = DMatrix::zeros(self.rows.len(), b.ncols());
        let (n_full, n_red) = (self.rows.len(), b.nrows());
        if n_red == 0 || n_full == 0 {
            return out;
        }
        for (src, dst) in b.as_slice().chunks_exact(n_red).zip(out.as_mut_slice().chunks_exact_mut(n_full)) {
            for (row, y) in self.rows.iter().zip(dst.iter_mut()) {
                *y = row.iter().map(|&(r, c)| c * src[r]).sum();
            }
        }
        out
    }

    /// Split a reduced matrix into the sparse internal block and the dense internal-interface
    /// coupling.
    fn partition(&self, a: &Sparse) -> Partitioned {
        let n_i = self.n_i;
        let sym = a.symbolic();
        let (cp, ri, val) = (sym.col_ptr(), sym.row_idx(), a.val());
        let mut ii = Vec::new();
        let mut ic = DMatrix::zeros(n_i, self.n_c);
        for col in 0..a.ncols() {
            for e in cp[col]..cp[col + 1] {
                let row = ri[e];
                if row < n_i && col < n_i {
                    ii.push(Triplet::new(row, col, val[e]));
                } else if row < n_i {
                    ic[(row, col - n_i)] += val[e];
                }
            }
        }
        Partitioned { ii: Sparse::try_new_from_triplets(n_i, n_i, &ii).expect("indices in range"), ic }
    }

    /// Write internal-dof columns `x` (n_i × m) into `b` starting at column `col0`.
    fn scatter_internal(&self, x: &DMatrix<f64>, b: &mut DMatrix<f64>, col0: usize) {
        b.view_mut((0, col0), (self.n_i, x.ncols())).copy_from(x);
    }

    /// Translation and rotation rows (3 × n_p each) of interface k's master.
    fn master_rows(&self, k: usize, basis: &DMatrix<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
        let mut t = DMatrix::zeros(3, basis.ncols());
        let mut r = DMatrix::zeros(3, basis.ncols());
        for d in 0..6 {
            if let Some(j) = self.master_index[k][d] {
                let target = if d < 3 { &mut t } else { &mut r };
                target.row_mut(d % 3).copy_from(&basis.row(j));
            }
        }
        (t, r)
    }
}

/// A distributing interface's equations m = G u_face: m = (t, θ) minimises
/// Σ_a |u_a − t − θ × (x_a − x_m)|² over the face nodes a (equal weights), so
/// G = N⁻¹ [R_1ᵀ … R_nᵀ] with R_a = [I | −[r_a]×], N = Σ R_aᵀ R_a (exact for rigid motions).
/// Six face dofs D with a well-conditioned G_D are eliminated: u_D = H (m − G_I u_I),
/// H = G_D⁻¹; `e` = H G_I.
struct DistributingFit {
    dependent: Vec<usize>,
    independent: Vec<usize>,
    h: DMatrix<f64>,
    e: DMatrix<f64>,
}

impl DistributingFit {
    fn new(mesh: &Mesh, interface: &Interface) -> Result<Self, String> {
        let dofs: Vec<usize> = interface.nodes.iter().flat_map(|&a| [3 * a, 3 * a + 1, 3 * a + 2]).collect();
        let mut rt = DMatrix::zeros(6, dofs.len());
        for (c, &a) in interface.nodes.iter().enumerate() {
            let r = Vector3::from(mesh.nodes[a]) - interface.master;
            for d in 0..3 {
                // Column 3c + d of [R_aᵀ]: the unit translation e_d, and (−[r]×)ᵀ e_d = r × e_d.
                rt[(d, 3 * c + d)] = 1.0;
                let w = r.cross(&Vector3::ith(d, 1.0));
                for e in 0..3 {
                    rt[(3 + e, 3 * c + d)] = w[e];
                }
            }
        }
        let normal = &rt * rt.transpose();
        // N is singular for fewer than three nodes or nodes on one line: the face's motion
        // then does not fix the master's rotation about that line.
        let scale = normal.diagonal().amax();
        let singular = || {
            format!(
                "interface `{}`: a distributing coupling needs at least three face nodes not on one line ({} nodes)",
                interface.name,
                interface.nodes.len()
            )
        };
        let eig = nalgebra::SymmetricEigen::new(normal.clone());
        if !(scale > 0.0) || eig.eigenvalues.min() <= 1e-12 * scale {
            return Err(singular());
        }
        let g = normal.lu().solve(&rt).ok_or_else(singular)?;
        // Greedy full pivoting picks six columns of G that are well conditioned together.
        let mut work = g.clone();
        let mut chosen: Vec<usize> = Vec::new();
        for r in 0..6 {
            let mut best = (0.0, r, 0);
            for row in r..6 {
                for col in (0..dofs.len()).filter(|c| !chosen.contains(c)) {
                    if work[(row, col)].abs() > best.0 {
                        best = (work[(row, col)].abs(), row, col);
                    }
                }
            }
            let (_, pr, pc) = best;
            work.swap_rows(r, pr);
            let pivot = work[(r, pc)];
            if pivot != 0.0 {
                for row in r + 1..6 {
                    let f = work[(row, pc)] / pivot;
                    if f != 0.0 {
                        for col in 0..dofs.len() {
                            work[(row, col)] -= f * work[(r, col)];
                        }
                    }
                }
            }
            chosen.push(pc);
        }
        let others: Vec<usize> = (0..dofs.len()).filter(|c| !chosen.contains(c)).collect();
        let g_d = DMatrix::from_fn(6, 6, |i, j| g[(i, chosen[j])]);
        let g_i = DMatrix::from_fn(6, others.len(), |i, j| g[(i, others[j])]);
        let h = g_d.lu().try_inverse().ok_or_else(singular)?;
        let e = &h * g_i;
        Ok(DistributingFit {
            dependent: chosen.iter().map(|&c| dofs[c]).collect(),
            independent: others.iter().map(|&c| dofs[c]).collect(),
            h,
            e,
        })
    }
}

struct Partitioned {
    ii: Sparse,
    ic: DMatrix<f64>,
}

/// M = m ⊗ I₃ from the scalar mass pattern.
fn mass_3d(m: &Sparse) -> Sparse {
    let sym = m.symbolic();
    let (cp, ri, val) = (sym.col_ptr(), sym.row_idx(), m.val());
    let mut trips = Vec::with_capacity(3 * val.len());
    for col in 0..m.ncols() {
        for e in cp[col]..cp[col + 1] {
            for d in 0..3 {
                trips.push(Triplet::new(3 * ri[e] + d, 3 * col + d, val[e]));
            }
        }
    }
    Sparse::try_new_from_triplets(3 * m.nrows(), 3 * m.ncols(), &trips).expect("indices in range")
}

fn symmetrize(a: &DMatrix<f64>) -> DMatrix<f64> {
    (a + a.transpose()) * 0.5
}

/// M̄_ff from the invariants: Σ_i i2_ii restricted to the structural columns.
fn mass_ff(inv: &Invariants, n_f: usize) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(n_f, n_f);
    for i in 0..3 {
        m += inv.i2[4 * i].view((0, 0), (n_f, n_f));
    }
    symmetrize(&m)
}

/// Modal damping D = M V diag(2 ζ ω) Vᵀ M, with (ω², V) the eigenpairs of the reduced
/// pencil (K̄_ff, M̄_ff), V M̄-orthonormal: every reduced mode gets the damping ratio ζ.
fn modal_damping(k: &DMatrix<f64>, m: &DMatrix<f64>, zeta: f64) -> DMatrix<f64> {
    let n = k.nrows();
    let Some(l) = m.clone().cholesky() else {
        return DMatrix::zeros(n, n);
    };
    let l_inv = l.l().try_inverse().expect("Cholesky factor is invertible");
    let a = symmetrize(&(&l_inv * k * l_inv.transpose()));
    let eig = SymmetricEigen::new(a);
    // V = L⁻ᵀ Q, so M V = L Q.
    let mv = l.l() * &eig.eigenvectors;
    let w = DVector::from_iterator(n, eig.eigenvalues.iter().map(|&lam| 2.0 * zeta * lam.max(0.0).sqrt()));
    symmetrize(&(&mv * DMatrix::from_diagonal(&w) * mv.transpose()))
}

/// The thermal reduction's results.
struct ThermalBasis {
    /// Nodal temperature rows B_TT (N × n_t).
    b_tt: DMatrix<f64>,
    c_tt: DMatrix<f64>,
    k_tt: DMatrix<f64>,
    patches: Vec<PatchRows>,
    time_constants: Vec<f64>,
    n_modes: usize,
    n_inputs: usize,
    mean: DVector<f64>,
}

/// Thermal fixed-interface modes and constraint modes. Thermal coordinates are ordered
/// [modes | free patch coordinates (heat flux) | prescribed patch coordinates].
fn reduce_thermal(
    mesh: &Mesh,
    model: &fe::FeModel,
    input: &BodyInput,
    patches: &[Patch],
    progress: &mut dyn FnMut(EigenProgress),
) -> Result<ThermalBasis, ReductionError> {
    let n = mesh.nodes.len();
    let settings = &input.settings;
    let specs = &input.patches;
    let capacity = model.capacity_matrix(settings.heat_capacity);
    // Conduction plus convection, and the per-patch loads (nodal, per unit patch value).
    let mut k_full = model.conductivity.clone();
    let mut nodal_loads: Vec<Option<Vec<f64>>> = vec![None; patches.len()];
    for p in patches {
        match specs[p.index].kind {
            PatchKind::Convection => {
                let film_coefficient = &specs[p.index].film_coefficient;
                let (h, load) = fe::convection(mesh, &p.faces, *film_coefficient);
                k_full = linalg::sparse_add(&k_full, 1.0, &h);
                nodal_loads[p.index] = Some(load);
            }
            PatchKind::HeatFlux => nodal_loads[p.index] = Some(fe::surface_load(mesh, &p.faces)),
            PatchKind::Temperature => {}
        }
    }
    // Interface patches: prescribed temperature always; heat flux when constraint modes are asked for.
    let is_interface = |p: &Patch| match specs[p.index].kind {
        PatchKind::Temperature => true,
        PatchKind::HeatFlux => settings.thermal_constraint_modes == Some(true),
        PatchKind::Convection => false,
    };
    for p in patches.iter() {
        if specs[p.index].kind == PatchKind::Temperature && settings.thermal_constraint_modes == Some(false) {
            return Err(ReductionError::Setup {
                key: format!("patches[{}]", p.index),
                message: "a prescribed patch temperature is a thermal interface coordinate, so reduction.thermal_constraint_modes must be true".into(),
            });
        }
    }
    check_disjoint(
        patches.iter().filter(|p| is_interface(p)).map(|p| (specs[p.index].name.as_str(), p.nodes.as_slice())),
        "patches",
    )?;
    // Coordinates: free (flux) patches first, then prescribed ones.
    let ordered: Vec<&Patch> = patches
        .iter()
        .filter(|p| is_interface(p) && specs[p.index].kind == PatchKind::HeatFlux)
        .chain(patches.iter().filter(|p| specs[p.index].kind == PatchKind::Temperature))
        .collect();
    // Map node → (coordinate) for interface nodes; uniform patch = one coordinate.
    let mut coord_of = vec![None::<usize>; n];
    let mut patch_coords: Vec<(usize, Vec<usize>)> = Vec::new(); // (patch index, coords)
    let mut n_c = 0;
    for p in &ordered {
        let mut coords = Vec::new();
        if specs[p.index].nodal {
            for &a in &p.nodes {
                coord_of[a] = Some(n_c);
                coords.push(n_c);
                n_c += 1;
            }
        } else {
            for &a in &p.nodes {
                coord_of[a] = Some(n_c);
            }
            coords.push(n_c);
            n_c += 1;
        }
        patch_coords.push((p.index, coords));
    }
    let n_inputs: usize = ordered
        .iter()
        .zip(&patch_coords)
        .filter(|(p, _)| specs[p.index].kind == PatchKind::Temperature)
        .map(|(_, (_, c))| c.len())
        .sum();
    let internal: Vec<usize> = (0..n).filter(|&a| coord_of[a].is_none()).collect();
    let mut internal_index = vec![usize::MAX; n];
    for (i, &a) in internal.iter().enumerate() {
        internal_index[a] = i;
    }
    let n_i = internal.len();
    // Partition K (conduction + convection) and C into ii (sparse) and ic (dense): an
    // interface coordinate's column is the sum of its nodes' columns.
    let split = |a: &Sparse| -> (Sparse, DMatrix<f64>) {
        let sym = a.symbolic();
        let (cp, ri, val) = (sym.col_ptr(), sym.row_idx(), a.val());
        let mut ii = Vec::new();
        let mut ic = DMatrix::zeros(n_i, n_c);
        for col in 0..a.ncols() {
            for e in cp[col]..cp[col + 1] {
                let row = ri[e];
                if coord_of[row].is_some() {
                    continue;
                }
                match coord_of[col] {
                    None => ii.push(Triplet::new(internal_index[row], internal_index[col], val[e])),
                    Some(c) => ic[(internal_index[row], c)] += val[e],
                }
            }
        }
        (Sparse::try_new_from_triplets(n_i, n_i, &ii).expect("indices in range"), ic)
    };
    let (k_ii, k_ic) = split(&k_full);
    let (c_ii, c_ic) = split(&capacity);
    // Insulated body without thermal interfaces: K_ii is singular (uniform temperature is
    // free), so shift below zero.
    let shift = if n_c == 0 {
        let kd = diag_mean(&k_ii);
        let cd = diag_mean(&c_ii);
        -1e-3 * kd / cd
    } else {
        0.0
    };
    let shifted = if shift != 0.0 { linalg::sparse_add(&k_ii, -shift, &c_ii) } else { k_ii.clone() };
    let factor = Cholesky::new(&shifted).map_err(|e| ReductionError::Numerics {
        stage: "thermal modes",
        message: format!("K_T,ii cannot be factored: {e}"),
    })?;
    let n_modes_wanted = settings.thermal_modes.min(n_i);
    let pairs = eigen::lowest_eigenpairs_with_progress(
        &factor,
        &k_ii,
        &c_ii,
        n_modes_wanted,
        &fe_pencil_options(shift),
        progress,
    )
    .map_err(|e| ReductionError::Numerics { stage: "thermal modes", message: e.to_string() })?;
    let n_eigen = pairs.values.len();
    let psi = if n_c > 0 { -factor.solve(&k_ic) } else { DMatrix::zeros(n_i, 0) };
    // Interior loads of the free heat-flux patches that are not interface coordinates.
    let flux_interior: Vec<DVector<f64>> = patches
        .iter()
        .filter(|p| !is_interface(p) && specs[p.index].kind == PatchKind::HeatFlux)
        .filter_map(|p| nodal_loads[p.index].as_ref())
        .map(|f| DVector::from_iterator(n_i, internal.iter().map(|&a| f[a])))
        .collect();
    let shifted_modes = shifted_constraint_modes(
        &k_ii,
        &c_ii,
        &k_ic,
        &c_ic,
        &psi,
        &flux_interior,
        &pairs.vectors,
        settings.thermal_time_scales.as_deref().unwrap_or(&[]),
    )?;
    // The interior fields: eigenmodes, then the shifted constraint modes.
    let interior = DMatrix::from_fn(n_i, n_eigen + shifted_modes.ncols(), |i, k| {
        if k < n_eigen { pairs.vectors[(i, k)] } else { shifted_modes[(i, k - n_eigen)] }
    });
    let n_modes = interior.ncols();
    let n_t = n_modes + n_c;
    let mut b_tt = DMatrix::zeros(n, n_t);
    for (i, &a) in internal.iter().enumerate() {
        for k in 0..n_modes {
            b_tt[(a, k)] = interior[(i, k)];
        }
        for c in 0..n_c {
            b_tt[(a, n_modes + c)] = psi[(i, c)];
        }
    }
    for a in 0..n {
        if let Some(c) = coord_of[a] {
            b_tt[(a, n_modes + c)] = 1.0;
        }
    }
    let c_b = linalg::sparse_times(&capacity, &b_tt);
    let k_b = linalg::sparse_times(&k_full, &b_tt);
    let c_tt = symmetrize(&(b_tt.transpose() * &c_b));
    let k_tt = symmetrize(&(b_tt.transpose() * &k_b));
    let ones = DMatrix::from_element(n, 1, 1.0_f64);
    let c1 = linalg::sparse_times(&capacity, &ones);
    let total_capacity: f64 = c1.sum();
    let mean = (b_tt.transpose() * &c1).column(0) / total_capacity;
    let mut rows = Vec::new();
    for p in patches {
        let spec = &specs[p.index];
        let kind = spec.kind;
        let coordinates = patch_coords
            .iter()
            .find(|(i, _)| *i == p.index)
            .map(|(_, c)| c.iter().map(|c| n_modes + c).collect())
            .unwrap_or_default();
        let load = match &nodal_loads[p.index] {
            Some(f) => b_tt.transpose() * DVector::from_column_slice(f),
            None => DVector::zeros(n_t),
        };
        rows.push(PatchRows { name: spec.name.clone(), kind, coordinates, load, area: fe::face_area(mesh, &p.faces) });
    }
    Ok(ThermalBasis {
        b_tt,
        c_tt,
        k_tt,
        patches: rows,
        time_constants: pairs.values.iter().map(|&l| if l > 0.0 { 1.0 / l } else { f64::INFINITY }).collect(),
        n_modes,
        n_inputs,
        mean,
    })
}

/// Shifted thermal constraint modes (docs/theory.md, "Shifted thermal constraint modes"):
/// for each time scale τ, s = 1/τ, the interior response (K_ii + s C_ii)⁻¹ (−K_ic − s C_ic)
/// to each interface coordinate varying as e^{st}, less its static part Ψ (so the column is
/// zero on the interface, like a mode), and (K_ii + s C_ii)⁻¹ f_i for each free flux load.
/// Galerkin projection on a basis holding them matches the FE transfer function at s
/// (rational interpolation), which the static Ψ (s = 0) and the slow modes cannot do for
/// inputs faster than the slowest kept mode. The columns are made C_ii-orthonormal and
/// C_ii-orthogonal to the kept eigenmodes; a column that the others already span (to 1e-8 of
/// its C-norm) is dropped.
#[allow(clippy::too_many_arguments)]
fn shifted_constraint_modes(
    k_ii: &Sparse,
    c_ii: &Sparse,
    k_ic: &DMatrix<f64>,
    c_ic: &DMatrix<f64>,
    psi: &DMatrix<f64>,
    flux_interior: &[DVector<f64>],
    modes: &DMatrix<f64>,
    time_scales: &[f64],
) -> Result<DMatrix<f64>, ReductionError> {
    let n_i = k_ii.nrows();
    let mut raw: Vec<DVector<f64>> = Vec::new();
    for &tau in time_scales {
        let s = 1.0 / tau;
        let factor = Cholesky::new(&linalg::sparse_add(k_ii, s, c_ii)).map_err(|e| ReductionError::Numerics {
            stage: "shifted thermal constraint modes",
            message: format!("K_T,ii + C_ii/τ (τ = {tau} s) cannot be factored: {e}"),
        })?;
        let mut rhs = DMatrix::zeros(n_i, k_ic.ncols() + flux_interior.len());
        rhs.columns_mut(0, k_ic.ncols()).copy_from(&(-(k_ic + c_ic * s)));
        for (j, f) in flux_interior.iter().enumerate() {
            rhs.set_column(k_ic.ncols() + j, f);
        }
        let d = factor.solve(&rhs);
        for c in 0..d.ncols() {
            let col = d.column(c).into_owned();
            raw.push(if c < k_ic.ncols() { col - psi.column(c) } else { col });
        }
    }
    // C-orthonormalisation (Gram–Schmidt, twice) against the modes and each other; each
    // basis vector u is kept with C u.
    let times_c = |x: &DVector<f64>| {
        linalg::sparse_times(c_ii, &DMatrix::from_column_slice(n_i, 1, x.as_slice())).column(0).into_owned()
    };
    let mut basis: Vec<(DVector<f64>, DVector<f64>)> = modes
        .column_iter()
        .map(|u| {
            let u = u.into_owned();
            let cu = times_c(&u);
            (u, cu)
        })
        .collect();
    let n_modes = basis.len();
    for mut v in raw {
        let norm0 = v.dot(&times_c(&v)).sqrt();
        if !(norm0 > 0.0) {
            continue;
        }
        for _ in 0..2 {
            for (u, cu) in &basis {
                v.axpy(-cu.dot(&v) / cu.dot(u), u, 1.0);
            }
        }
        let cv = times_c(&v);
        let norm = v.dot(&cv).sqrt();
        if norm > 1e-8 * norm0 {
            basis.push((v / norm, cv / norm));
        }
    }
    let kept: Vec<DVector<f64>> = basis.into_iter().skip(n_modes).map(|(u, _)| u).collect();
    Ok(DMatrix::from_fn(n_i, kept.len(), |i, k| kept[k][i]))
}

/// Eigensolver options for an assembled FE pencil. The mass and capacity matrices are
/// consistent FE matrices with ρ > 0, c > 0 and elements of positive Jacobian (the
/// assembly refuses anything else), integrated exactly, so they are positive definite by
/// construction and the Cholesky of M that would prove it (as costly as the factorisation
/// of K_ii) is skipped; the eigensolver's cheap checks (positive diagonal, yᵀMy > 0 per
/// block) stay.
fn fe_pencil_options(shift: f64) -> EigenOptions {
    EigenOptions { shift, check_mass: false, ..EigenOptions::default() }
}

fn diag_mean(a: &Sparse) -> f64 {
    let d = linalg::diagonal(a);
    d.iter().sum::<f64>() / d.len().max(1) as f64
}
