//! Distributing (RBE3-like) interfaces: a free bar heated uniformly grows by α L ΔT when its
//! end faces may expand sideways; rigid (RBE2-like) faces hold them, and the bar grows more
//! (the held faces push the Poisson expansion into the length).

use nalgebra::DVector;
use std::path::Path;
use thermoflex::reduction::{self, ReducedBody};
use thermoflex::scene::{Scene, from_toml_str};

const DT: f64 = 100.0;

fn bar(coupling: &str) -> Scene {
    let toml = format!(
        r#"
name = "free_bar"
[body]
mesh = {{ kind = "round_bar", length = 0.2, radius = 0.01, axial_divisions = 20, section_divisions = 2, element = "hex20" }}
material = {{ youngs_modulus = 200e9, poisson_ratio = 0.3, density = 7870.0, conductivity = 45.0, specific_heat = 460.0, expansion = 1.2e-5, reference_temperature = 293.15 }}
[[body.interfaces]]
name = "end0"
faces = {{ set = "end0" }}
coupling = "{coupling}"
[[body.interfaces]]
name = "end1"
faces = {{ set = "end1" }}
coupling = "{coupling}"
[[body.patches]]
name = "skin"
faces = {{ set = "lateral" }}
load = {{ kind = "temperature", temperature = {} }}
[reduction]
structural_modes = 4
thermal_modes = 2
"#,
        293.15 + DT
    );
    from_toml_str(&toml, "free_bar.toml").expect("valid scene")
}

/// The free bar's static state under the uniform rise ΔT (the lateral patch's steady field,
/// which is uniform without convection): K̄_ff p_f + K̄_fT p_T = 0, and the chord frame's
/// elongation, end1's master translation along x.
fn elongation(rb: &ReducedBody) -> f64 {
    let mut p_t = DVector::zeros(rb.n_t);
    p_t[rb.n_t - 1] = DT;
    let field = &rb.field.temperature * &p_t;
    assert!(field.iter().all(|v| (v - DT).abs() < 1e-9 * DT), "uniform field");
    let p_f = -rb.k_ff.clone().cholesky().expect("K̄_ff is positive definite").solve(&(&rb.k_ft * &p_t));
    let p = DVector::from_iterator(rb.n_f + rb.n_t, p_f.iter().chain(p_t.iter()).copied());
    (rb.interfaces[1].translation.row(0) * p)[0]
}

#[test]
fn uniformly_heated_free_bar_grows_by_alpha_l_dt_with_distributing_interfaces() {
    let exact = 1.2e-5 * 0.2 * DT;
    let reduce = |s: &Scene| reduction::reduce(&s.body_input(), Path::new("."), &mut |_| {}).expect("reduces").0;
    let (rb_d, rb_r) = (reduce(&bar("distributing")), reduce(&bar("rigid")));
    let (distributing, rigid) = (elongation(&rb_d), elongation(&rb_r));
    // The coupling changes the basis, not the body: the same mass; and fewer constraints on
    // the faces can only lower the fixed-interface frequencies (Rayleigh).
    assert!((rb_d.invariants.mass - rb_r.invariants.mass).abs() < 1e-12 * rb_r.invariants.mass);
    for (fd, fr) in rb_d.frequencies_hz.iter().zip(&rb_r.frequencies_hz) {
        assert!(*fd <= fr * (1.0 + 1e-9), "distributing {fd} Hz above rigid {fr} Hz");
    }
    println!(
        "fixed-interface frequencies: distributing {:?} Hz, rigid {:?} Hz",
        rb_d.frequencies_hz, rb_r.frequencies_hz
    );
    let (e_d, e_r) = ((distributing - exact) / exact, (rigid - exact) / exact);
    println!("uniform ΔT = {DT} K: elongation vs α L ΔT: distributing {e_d:+.3e}, rigid {e_r:+.3e}");
    assert!(e_d.abs() < 1e-3, "distributing interfaces: {e_d:+e} of α L ΔT");
    // Rigid faces are reported, not hidden: they make the bar grow more.
    assert!(e_r > 1e-3, "rigid interfaces: {e_r:+e}");
}
