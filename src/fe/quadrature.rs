//! Gauss quadrature rules on the reference elements, chosen per element kind so that the
//! consistent mass/capacity (the highest-degree integrand, N_a N_b) is exact on undistorted
//! elements:
//!
//! | element | rule | exact for |
//! |---|---|---|
//! | Hex8 | 2×2×2 Gauss | degree 3 per direction (N_a N_b is 2) |
//! | Hex20 | 3×3×3 Gauss | degree 5 per direction (N_a N_b is 4) |
//! | Tet4 | 4-point | total degree 2 (N_a N_b) |
//! | Tet10 | 14-point, positive weights | total degree 5 (N_a N_b is 4) |
//! | Quad4 / Quad8 | 2×2 / 3×3 Gauss | as the hexahedra |
//! | Tri3 / Tri6 | 3-point / 6-point | total degree 2 / 4 |
//!
//! For Tet10 one rule serves stiffness and mass: the 14 points cost 3.5× the 4-point
//! stiffness rule, but keep one code path and are exact for curved-edge elements to a
//! higher degree.

use super::{ElementKind, FaceKind};
use std::sync::OnceLock;

/// A quadrature point: natural coordinates and weight.
pub type Point3 = ([f64; 3], f64);
/// A face quadrature point.
pub type Point2 = ([f64; 2], f64);

const GAUSS2: [(f64, f64); 2] = [(-0.577_350_269_189_625_8, 1.0), (0.577_350_269_189_625_8, 1.0)];
const GAUSS3: [(f64, f64); 3] =
    [(-0.774_596_669_241_483_4, 5.0 / 9.0), (0.0, 8.0 / 9.0), (0.774_596_669_241_483_4, 5.0 / 9.0)];

fn tensor3(g: &[(f64, f64)]) -> Vec<Point3> {
    let mut v = Vec::new();
    for &(z, wz) in g {
        for &(y, wy) in g {
            for &(x, wx) in g {
                v.push(([x, y, z], wx * wy * wz));
            }
        }
    }
    v
}

fn tensor2(g: &[(f64, f64)]) -> Vec<Point2> {
    let mut v = Vec::new();
    for &(y, wy) in g {
        for &(x, wx) in g {
            v.push(([x, y], wx * wy));
        }
    }
    v
}

/// Points with barycentric coordinates (a, a, a, 1−3a) and all their permutations.
fn tet_orbit4(a: f64, w: f64, out: &mut Vec<Point3>) {
    let b = 1.0 - 3.0 * a;
    for k in 0..4 {
        let mut l = [a; 4];
        l[k] = b;
        out.push(([l[1], l[2], l[3]], w));
    }
}

/// Points with barycentric coordinates (a, a, b, b), b = 1/2 − a, all 6 permutations.
fn tet_orbit6(a: f64, w: f64, out: &mut Vec<Point3>) {
    let b = 0.5 - a;
    for (i, j) in [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)] {
        let mut l = [b; 4];
        l[i] = a;
        l[j] = a;
        out.push(([l[1], l[2], l[3]], w));
    }
}

/// Points with barycentric coordinates (a, a, 1−2a) on the triangle, all 3 permutations.
fn tri_orbit3(a: f64, w: f64, out: &mut Vec<Point2>) {
    let b = 1.0 - 2.0 * a;
    for k in 0..3 {
        let mut l = [a; 3];
        l[k] = b;
        out.push(([l[1], l[2]], w));
    }
}

/// The quadrature rule of a solid element kind (weights sum to the reference volume).
pub fn solid_rule(kind: ElementKind) -> &'static [Point3] {
    static RULES: OnceLock<[Vec<Point3>; 4]> = OnceLock::new();
    let r = RULES.get_or_init(|| {
        let mut tet4 = Vec::new();
        tet_orbit4(0.138_196_601_125_010_5, 1.0 / 24.0, &mut tet4);
        // Degree-5 rule with 14 points (Walkington's orbits; weights sum to 1/6).
        let mut tet14 = Vec::new();
        tet_orbit4(0.092_735_250_310_891_2, 0.012_248_840_519_393_66, &mut tet14);
        tet_orbit4(0.310_885_919_263_300_6, 0.018_781_320_953_002_64, &mut tet14);
        tet_orbit6(0.045_503_704_125_649_6, 0.007_091_003_462_846_911, &mut tet14);
        [tensor3(&GAUSS2), tensor3(&GAUSS3), tet4, tet14]
    });
    match kind {
        ElementKind::Hex8 => &r[0],
        ElementKind::Hex20 => &r[1],
        ElementKind::Tet4 => &r[2],
        ElementKind::Tet10 => &r[3],
    }
}

/// The quadrature rule of a face kind (weights sum to the reference area).
pub fn face_rule(kind: FaceKind) -> &'static [Point2] {
    static RULES: OnceLock<[Vec<Point2>; 4]> = OnceLock::new();
    let r = RULES.get_or_init(|| {
        let mut tri3 = Vec::new();
        tri_orbit3(1.0 / 6.0, 1.0 / 6.0, &mut tri3);
        // Degree-4 rule with 6 points (Dunavant); weights sum to 1/2.
        let mut tri6 = Vec::new();
        tri_orbit3(0.445_948_490_915_965, 0.5 * 0.223_381_589_678_011, &mut tri6);
        tri_orbit3(0.091_576_213_509_771, 0.5 * 0.109_951_743_655_322, &mut tri6);
        [tri3, tri6, tensor2(&GAUSS2), tensor2(&GAUSS3)]
    });
    match kind {
        FaceKind::Tri3 => &r[0],
        FaceKind::Tri6 => &r[1],
        FaceKind::Quad4 => &r[2],
        FaceKind::Quad8 => &r[3],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fact(n: u32) -> f64 {
        (1..=n).map(f64::from).product()
    }

    /// Every rule integrates every monomial up to its stated degree exactly (to 1e-13
    /// relative; the tabulated points carry ~16 digits, the rules of Dunavant 15).
    #[test]
    fn rules_are_exact_to_their_degree() {
        // Simplex: ∫ x^a y^b z^c = a! b! c! / (a+b+c+3)!.
        let tet = |rule: &[Point3], deg: u32, tol: f64| {
            for a in 0..=deg {
                for b in 0..=deg - a {
                    for c in 0..=deg - a - b {
                        let q: f64 = rule
                            .iter()
                            .map(|(x, w)| w * x[0].powi(a as i32) * x[1].powi(b as i32) * x[2].powi(c as i32))
                            .sum();
                        let exact = fact(a) * fact(b) * fact(c) / fact(a + b + c + 3);
                        assert!((q - exact).abs() < tol * exact, "tet x^{a} y^{b} z^{c}: {q} vs {exact}");
                    }
                }
            }
        };
        tet(solid_rule(ElementKind::Tet4), 2, 1e-13);
        tet(solid_rule(ElementKind::Tet10), 5, 1e-13);
        let tri = |rule: &[Point2], deg: u32, tol: f64| {
            for a in 0..=deg {
                for b in 0..=deg - a {
                    let q: f64 = rule.iter().map(|(x, w)| w * x[0].powi(a as i32) * x[1].powi(b as i32)).sum();
                    let exact = fact(a) * fact(b) / fact(a + b + 2);
                    assert!((q - exact).abs() < tol * exact, "tri x^{a} y^{b}: {q} vs {exact}");
                }
            }
        };
        tri(face_rule(FaceKind::Tri3), 2, 1e-13);
        tri(face_rule(FaceKind::Tri6), 4, 1e-12);
        // Cube/square: ∫_{-1}^{1} x^a = 2/(a+1) for even a, 0 for odd.
        let m1 = |a: u32| if a % 2 == 0 { 2.0 / (a as f64 + 1.0) } else { 0.0 };
        for (kind, deg) in [(ElementKind::Hex8, 3), (ElementKind::Hex20, 5)] {
            for a in 0..=deg {
                for b in 0..=deg {
                    for c in 0..=deg {
                        let q: f64 =
                            solid_rule(kind).iter().map(|(x, w)| w * x[0].powi(a) * x[1].powi(b) * x[2].powi(c)).sum();
                        let exact = m1(a as u32) * m1(b as u32) * m1(c as u32);
                        assert!((q - exact).abs() < 1e-13, "{kind:?} x^{a} y^{b} z^{c}");
                    }
                }
            }
        }
        for (kind, deg) in [(FaceKind::Quad4, 3), (FaceKind::Quad8, 5)] {
            for a in 0..=deg {
                for b in 0..=deg {
                    let q: f64 = face_rule(kind).iter().map(|(x, w)| w * x[0].powi(a) * x[1].powi(b)).sum();
                    assert!((q - m1(a as u32) * m1(b as u32)).abs() < 1e-13, "{kind:?} x^{a} y^{b}");
                }
            }
        }
    }
}
