//! Assembly of the body matrices (mass pattern, K, K_uT, C, K_T) from the element kernels.
//!
//! The sparsity pattern is built once from node adjacency (nodes sharing an element) and the
//! element matrices are added straight into the compressed-column value arrays of all five
//! matrices: no triplet lists (for a 100k-dof Hex20 model those would need several GB).
//! The 3N×3N and 3N×N patterns are the node pattern with every entry expanded to a 3×3 or
//! 3×1 block, so one node-pair position serves all matrices.

use super::Material;
use super::element::Kernel;
use super::shape::node_count;
use super::{ElementKind, FeError, FeModel, Mesh, Sparse};
use faer::sparse::SymbolicSparseColMat;

/// Checks the material: every value that must be positive is, and ν ∈ (−1, 0.5).
pub fn validate_material(m: &Material) -> Result<(), FeError> {
    let positive = [
        ("Young's modulus E", m.youngs_modulus, "Pa"),
        ("density ρ", m.density, "kg/m³"),
        ("thermal conductivity k", m.conductivity, "W/(m K)"),
        ("specific heat c", m.specific_heat, "J/(kg K)"),
    ];
    for (name, v, unit) in positive {
        if !(v.is_finite() && v > 0.0) {
            return Err(FeError::Mesh(format!("invalid material: {name} = {v} {unit} (must be > 0)")));
        }
    }
    let nu = m.poisson_ratio;
    if !(nu > -1.0 && nu < 0.5) {
        return Err(FeError::Mesh(format!("invalid material: Poisson's ratio ν = {nu} (must be in (−1, 0.5))")));
    }
    if !m.expansion.is_finite() {
        return Err(FeError::Mesh(format!("invalid material: expansion coefficient α = {} 1/K", m.expansion)));
    }
    Ok(())
}

/// Checks node counts and node indices of every element, then the geometry (det J at Gauss
/// points and nodes). Errors name the element and its nodes.
pub fn validate_elements(mesh: &Mesh) -> Result<(), FeError> {
    let nn = mesh.nodes.len();
    let mut kernels: [Option<Kernel>; 4] = Default::default();
    let mut x = Vec::with_capacity(20);
    for (e, el) in mesh.elements.iter().enumerate() {
        let name = mesh.element_origins.get(e).cloned().unwrap_or_else(|| e.to_string());
        let err = |message: String| FeError::Element {
            element: e,
            name: name.clone(),
            message: format!("{message}; nodes {:?}", el.nodes),
        };
        if el.nodes.len() != node_count(el.kind) {
            return Err(err(format!("{:?} needs {} nodes, has {}", el.kind, node_count(el.kind), el.nodes.len())));
        }
        if let Some(&bad) = el.nodes.iter().find(|&&a| a >= nn) {
            return Err(err(format!("node index {bad} out of range (the mesh has {nn} nodes)")));
        }
        for (k, a) in el.nodes.iter().enumerate() {
            if el.nodes[..k].contains(a) {
                return Err(err(format!("degenerate element (node {a} appears twice)")));
            }
        }
        x.clear();
        x.extend(el.nodes.iter().map(|&a| mesh.nodes[a]));
        kernel(&mut kernels, el.kind).check(&x).map_err(err)?;
    }
    Ok(())
}

fn kind_index(kind: ElementKind) -> usize {
    match kind {
        ElementKind::Hex8 => 0,
        ElementKind::Hex20 => 1,
        ElementKind::Tet4 => 2,
        ElementKind::Tet10 => 3,
    }
}

fn kernel(kernels: &mut [Option<Kernel>; 4], kind: ElementKind) -> &mut Kernel {
    kernels[kind_index(kind)].get_or_insert_with(|| Kernel::new(kind))
}

/// Node adjacency in compressed-column form: column b lists, sorted, every node sharing an
/// element with b (b included).
struct NodePattern {
    col_ptr: Vec<usize>,
    rows: Vec<usize>,
}

impl NodePattern {
    fn new(mesh: &Mesh) -> Self {
        let n = mesh.nodes.len();
        // Elements of each node (CSR).
        let mut count = vec![0usize; n + 1];
        for el in &mesh.elements {
            for &a in &el.nodes {
                count[a + 1] += 1;
            }
        }
        for a in 0..n {
            count[a + 1] += count[a];
        }
        let mut fill = count.clone();
        let mut elems = vec![0usize; count[n]];
        for (e, el) in mesh.elements.iter().enumerate() {
            for &a in &el.nodes {
                elems[fill[a]] = e;
                fill[a] += 1;
            }
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0);
        let mut rows = Vec::new();
        let mut scratch = Vec::new();
        for b in 0..n {
            scratch.clear();
            for &e in &elems[count[b]..count[b + 1]] {
                scratch.extend_from_slice(&mesh.elements[e].nodes);
            }
            scratch.sort_unstable();
            scratch.dedup();
            rows.extend_from_slice(&scratch);
            col_ptr.push(rows.len());
        }
        NodePattern { col_ptr, rows }
    }

    fn degree(&self, b: usize) -> usize {
        self.col_ptr[b + 1] - self.col_ptr[b]
    }

    /// Offset of node a within column b.
    fn offset(&self, a: usize, b: usize) -> usize {
        let col = &self.rows[self.col_ptr[b]..self.col_ptr[b + 1]];
        col.binary_search(&a).unwrap_or(0)
    }

    /// The N×N symbolic matrix.
    fn scalar(&self) -> SymbolicSparseColMat<usize> {
        let n = self.col_ptr.len() - 1;
        SymbolicSparseColMat::new_checked(n, n, self.col_ptr.clone(), None, self.rows.clone())
    }

    /// The 3N×(c·N) symbolic matrix whose column c·b + j holds rows 3a, 3a+1, 3a+2 for every
    /// neighbour a of b (c = 3 for K, 1 for K_uT).
    fn blocked(&self, c: usize) -> SymbolicSparseColMat<usize> {
        let n = self.col_ptr.len() - 1;
        let mut col_ptr = Vec::with_capacity(c * n + 1);
        col_ptr.push(0);
        let mut rows = Vec::with_capacity(3 * c * self.rows.len());
        for b in 0..n {
            for _ in 0..c {
                for &a in &self.rows[self.col_ptr[b]..self.col_ptr[b + 1]] {
                    rows.extend_from_slice(&[3 * a, 3 * a + 1, 3 * a + 2]);
                }
                col_ptr.push(rows.len());
            }
        }
        SymbolicSparseColMat::new_checked(3 * n, c * n, col_ptr, None, rows)
    }
}

/// Mass m, first moment ∫ρ x dV and second moment ∫ρ x xᵀ dV of `mesh` at uniform
/// `density` (kg/m³), from the consistent mass pattern: with the isoparametric geometry
/// x = Σ N_a x_a these are Σ_ab m_ab, Σ_ab m_ab x_b and Σ_ab m_ab x_a x_bᵀ exactly.
pub fn mass_properties(mesh: &Mesh, density: f64) -> Result<MassProperties, FeError> {
    validate_elements(mesh)?;
    let mut kernels: [Option<Kernel>; 4] = Default::default();
    let (mut m, mut s, mut pi) = (0.0, [0.0; 3], [[0.0; 3]; 3]);
    let mut x = Vec::with_capacity(20);
    for el in &mesh.elements {
        x.clear();
        x.extend(el.nodes.iter().map(|&a| mesh.nodes[a]));
        let kern = kernel(&mut kernels, el.kind);
        kern.integrate(&x);
        for la in 0..kern.nn {
            for lb in 0..kern.nn {
                let w = density * kern.m(la, lb);
                m += w;
                for i in 0..3 {
                    s[i] += w * x[lb][i];
                    for j in 0..3 {
                        pi[i][j] += w * x[la][i] * x[lb][j];
                    }
                }
            }
        }
    }
    Ok(MassProperties { mass: m, first_moment: s, second_moment: pi })
}

/// A body's mass, first moment ∫ρ x dV (kg m) and second moment ∫ρ x xᵀ dV (kg m²), mesh
/// coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    pub mass: f64,
    pub first_moment: [f64; 3],
    pub second_moment: [[f64; 3]; 3],
}

/// Assembles mass pattern, stiffness, thermal stress coupling, heat capacity and
/// conductivity of `mesh` for `material`, after validating both.
pub fn assemble(mesh: &Mesh, material: &Material) -> Result<FeModel, FeError> {
    validate_material(material)?;
    validate_elements(mesh)?;
    let e_mod = material.youngs_modulus;
    let nu = material.poisson_ratio;
    let lambda = e_mod * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let mu = e_mod / (2.0 * (1.0 + nu));
    let beta = (3.0 * lambda + 2.0 * mu) * material.expansion;
    let rho = material.density;

    let pattern = NodePattern::new(mesh);
    let nnz = pattern.rows.len();
    let mut m_val = vec![0.0; nnz];
    let mut l_val = vec![0.0; nnz];
    let mut k_val = vec![0.0; 9 * nnz];
    let mut p_val = vec![0.0; 3 * nnz];
    let mut lumped = vec![0.0; mesh.nodes.len()];

    let mut kernels: [Option<Kernel>; 4] = Default::default();
    let mut x = Vec::with_capacity(20);
    // Per element: column start and degree of each node b, offset of a in column b.
    let mut offsets = Vec::with_capacity(400);
    for el in &mesh.elements {
        x.clear();
        x.extend(el.nodes.iter().map(|&a| mesh.nodes[a]));
        let kern = kernel(&mut kernels, el.kind);
        kern.integrate(&x);
        let nn = kern.nn;
        // Row-sum lumping gives quadratic elements negative corner capacities; HRZ scales
        // the diagonal to the element's volume instead, so every entry stays positive.
        let diag: f64 = (0..nn).map(|a| kern.m(a, a)).sum();
        for (a, &node) in el.nodes.iter().enumerate() {
            lumped[node] += kern.m(a, a) * kern.volume / diag;
        }
        offsets.clear();
        for &b in &el.nodes {
            for &a in &el.nodes {
                offsets.push(pattern.offset(a, b));
            }
        }
        for (lb, &b) in el.nodes.iter().enumerate() {
            let start = pattern.col_ptr[b];
            let deg = pattern.degree(b);
            let offs = &offsets[lb * nn..(lb + 1) * nn];
            for (la, &k) in offs.iter().enumerate() {
                m_val[start + k] += kern.m(la, lb);
                l_val[start + k] += kern.l(la, lb);
                let p = &mut p_val[3 * (start + k)..3 * (start + k) + 3];
                for (i, v) in p.iter_mut().enumerate() {
                    *v += beta * kern.p(la, i, lb);
                }
            }
            for j in 0..3 {
                let col = &mut k_val[9 * start + 3 * j * deg..9 * start + 3 * (j + 1) * deg];
                for (la, &k) in offs.iter().enumerate() {
                    let block = kern.stiffness_column(la, lb, j, lambda, mu);
                    for (dst, v) in col[3 * k..3 * k + 3].iter_mut().zip(block) {
                        *dst += v;
                    }
                }
            }
        }
    }
    let scalar = pattern.scalar();
    let c = rho * material.specific_heat;
    let k_t = material.conductivity;
    Ok(FeModel {
        capacity: Sparse::new(scalar.clone(), m_val.iter().map(|v| c * v).collect()),
        lumped_capacity: lumped.into_iter().map(|v| c * v).collect(),
        conductivity: Sparse::new(scalar.clone(), l_val.into_iter().map(|v| k_t * v).collect()),
        mass: Sparse::new(scalar, m_val.into_iter().map(|v| rho * v).collect()),
        stiffness: Sparse::new(pattern.blocked(3), k_val),
        thermal_stress: Sparse::new(pattern.blocked(1), p_val),
    })
}
