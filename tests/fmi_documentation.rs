//! The FMU's documentation/index.html: it names every variable of the model description
//! (FMI 2 scalars and FMI 3 arrays), states the validity range, and its fastest eigenvalue
//! agrees with the eigenvalues of a finite-difference Jacobian of the FMU's own ODE at rest
//! (an independent route: no reduced matrices, no condensation, a general eigensolver).

use crate::fmi_common;

use nalgebra::{Complex, DMatrix};
use thermoflex::fmi::FmiVersion;
use thermoflex::fmi::core::Model;
use thermoflex::fmi::description::escape;
use thermoflex::fmi::documentation::Spectrum;
use thermoflex::fmi::package::{documentation_of, model_description_of};

/// The `name` attributes of the variables in a model description.
fn variable_names(xml: &str) -> Vec<String> {
    let vars = xml.split("<ModelVariables>").nth(1).unwrap().split("</ModelVariables>").next().unwrap();
    vars.split(" name=\"").skip(1).map(|s| s.split('"').next().unwrap().to_string()).collect()
}

/// The number after `label` in `text`, up to the next space or `<`.
fn number_after(text: &str, label: &str) -> f64 {
    let rest = text.split(label).nth(1).unwrap_or_else(|| panic!("no {label:?} in the documentation"));
    rest.split([' ', '<']).next().unwrap().parse().unwrap()
}

#[test]
fn documentation_lists_every_variable_and_the_validity_range() {
    let body = fmi_common::default_body();
    for version in [FmiVersion::V2, FmiVersion::V3] {
        let xml = model_description_of(body, "rod", version).unwrap();
        let doc = documentation_of(body, "rod", version).unwrap();
        let names = variable_names(&xml);
        assert!(names.len() > 30, "{} variables", names.len());
        for name in &names {
            assert!(
                doc.contains(&format!("<code>{}</code>", escape(name))),
                "FMI {}: {name} is not documented",
                version.number()
            );
        }
        for phrase in
            ["Linear elastic", "small elastic deformation", "nodes", "fixed-interface modes", "time constants"]
        {
            assert!(doc.contains(phrase), "the documentation lacks {phrase:?}");
        }
        assert!(doc.len() > 5_000, "documentation of {} bytes", doc.len());
    }
}

/// The eigenvalues of the FMU's ODE linearised at its start state (at rest) by central
/// differences of ẋ = f(x, u), each state perturbed by 1e-6 of its nominal.
fn jacobian_eigenvalues(m: &Model) -> Vec<Complex<f64>> {
    let n = m.n_states();
    let x0 = m.states().to_vec();
    let u = m.inputs().to_vec();
    let mut jac = DMatrix::zeros(n, n);
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    for j in 0..n {
        let d = 1e-6 * m.nominals()[j];
        let mut x = x0.clone();
        x[j] = x0[j] + d;
        m.derivatives_of(&x, &u, &mut fp).unwrap();
        x[j] = x0[j] - d;
        m.derivatives_of(&x, &u, &mut fm).unwrap();
        for i in 0..n {
            jac[(i, j)] = (fp[i] - fm[i]) / (2.0 * d);
        }
    }
    // In nominal units, N⁻¹ J N (N = diag(nominals)): a similarity, so the same eigenvalues,
    // but balanced. Raw, its entries span 1 to 1e11 and the Schur iteration loses 1e-3 of ω.
    let nom = m.nominals();
    for i in 0..n {
        for j in 0..n {
            jac[(i, j)] *= nom[j] / nom[i];
        }
    }
    jac.complex_eigenvalues().iter().copied().collect()
}

#[test]
fn documented_fastest_eigenvalue_matches_the_odes_jacobian() {
    let body = fmi_common::default_body();
    assert!(body.effects.structural_damping, "the default rod is damped; the test reads both cases");
    let m = Model::new(body).unwrap();
    let ev = jacobian_eigenvalues(&m);
    let fastest = ev.iter().map(|l| l.norm()).fold(0.0, f64::max);
    let is_real = |l: &&Complex<f64>| l.im.abs() <= 1e-9 * l.norm();
    let rate = ev.iter().filter(is_real).map(|l| -l.re).fold(0.0, f64::max);
    // The vibration's eigenvalues (the rigid-body ones are zero to round-off).
    let oscillatory: Vec<Complex<f64>> =
        ev.iter().filter(|l| !is_real(l) && l.norm() > 1e-6 * fastest).copied().collect();
    let euler = oscillatory.iter().map(|l| -2.0 * l.re / l.norm_sqr()).fold(2.0 / rate, f64::min);
    // Undamped: the same rod without structural damping.
    let mut undamped = body.clone();
    undamped.effects.structural_damping = false;
    let omega = jacobian_eigenvalues(&Model::new(&undamped).unwrap()).iter().map(|l| l.im.abs()).fold(0.0, f64::max);
    println!(
        "Jacobian: |λ|max = {fastest:.6e} 1/s, undamped ω_max = {omega:.6e} rad/s, thermal r_max = {rate:.6e} 1/s, forward Euler h ≤ {euler:.4e} s"
    );

    let s = Spectrum::of(&m, body).unwrap();
    let close =
        |a: f64, b: f64, what: &str| assert!((a - b).abs() < 1e-4 * b.abs(), "{what}: {a} vs the Jacobian's {b}");
    close(s.fastest(), fastest, "|λ|max");
    close(s.omega_max, omega, "undamped ω_max");
    close(s.thermal_rate_max, rate, "r_max");
    close(s.forward_euler_limit().unwrap(), euler, "forward Euler limit");
    let s_undamped = Spectrum::of(&Model::new(&undamped).unwrap(), &undamped).unwrap();
    assert_eq!(s_undamped.forward_euler_limit(), None, "undamped vibration: forward Euler is unstable");
    close(s_undamped.rk4_limit(), 2.0 * 2f64.sqrt() / omega, "undamped RK4 limit");
    println!("RK4 limit {:.4e} s (damped), {:.4e} s (undamped)", s.rk4_limit(), s_undamped.rk4_limit());

    // The documentation prints 4 significant digits.
    let doc = documentation_of(body, "rod", FmiVersion::V2).unwrap();
    let near = |a: f64, b: f64, what: &str| assert!((a - b).abs() < 1e-3 * b.abs(), "documented {what} {a} vs {b}");
    near(number_after(&doc, "|λ|<sub>max</sub> = "), fastest, "|λ|max");
    near(number_after(&doc, "ω<sub>max</sub> = "), omega, "ω_max");
    near(number_after(&doc, "2√2/ω<sub>max</sub> ≈ "), 2.0 * 2f64.sqrt() / omega, "RK4 limit");
    near(number_after(&doc, "forward Euler h ≤ 2/r<sub>max</sub> = "), 2.0 / rate, "thermal forward Euler limit");
    assert!(doc.contains("Forward Euler is unstable for an undamped vibration"));
    let doc = documentation_of(&undamped, "rod", FmiVersion::V2).unwrap();
    assert!(doc.contains("forward Euler is unstable at every step"));
}
