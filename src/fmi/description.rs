//! The FMI 2.0 `modelDescription.xml`, generated from the model's variable table: both the
//! ModelExchange and CoSimulation elements, units, ModelVariables (index = value reference
//! + 1) and the ModelStructure with Outputs, Derivatives and InitialUnknowns and their
//! dependencies (see [`Model::derivative_deps`] and [`Model::output_deps`]).

use super::MODEL_IDENTIFIER;
use super::core::{Causality, Dep, Initial, Model, Slot, Variability};
use std::fmt::Write;

/// Units used by the variable table, with their SI base-unit exponents (kg, m, s, K, rad).
const UNITS: &[(&str, [i32; 5])] = &[
    ("1", [0, 0, 0, 0, 0]),
    ("1/s", [0, 0, -1, 0, 0]),
    ("1/s2", [0, 0, -2, 0, 0]),
    ("m", [0, 1, 0, 0, 0]),
    ("m/s", [0, 1, -1, 0, 0]),
    ("m/s2", [0, 1, -2, 0, 0]),
    ("rad/s", [0, 0, -1, 0, 1]),
    ("rad/s2", [0, 0, -2, 0, 1]),
    ("N", [1, 1, -2, 0, 0]),
    ("N.m", [1, 2, -2, 0, 0]),
    ("s", [0, 0, 1, 0, 0]),
    ("K", [0, 0, 0, 1, 0]),
    ("W/m2", [1, 0, -3, 0, 0]),
];

/// Escape text for an XML attribute value.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            '\n' => o.push_str("&#10;"),
            '\t' => o.push_str("&#9;"),
            '\r' => o.push_str("&#13;"),
            c if (c as u32) < 0x20 => {}
            c => o.push(c),
        }
    }
    o
}

/// A real as xs:double: shortest round-trip form, exponent notation for extreme sizes.
fn real(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-4 || v.abs() >= 1e7) { format!("{v:e}") } else { format!("{v}") }
}

/// The model description of `model` with GUID `guid`; `name` is the modelName and
/// `description` a one-line description of the body.
pub fn model_description(model: &Model, guid: &str, name: &str, description: &str) -> String {
    let vars = model.variables();
    let l = model.layout();
    // 1-based ScalarVariable index of a state, input or parameter dependency.
    let index_of = |slot: Slot| -> usize {
        vars.iter().position(|v| v.slot == slot).map_or(0, |i| i + 1)
    };
    let state_index: Vec<usize> = (0..l.n_x()).map(|i| index_of(Slot::State(i))).collect();
    let input_index: Vec<usize> = (0..l.n_inputs()).map(|i| index_of(Slot::Input(i))).collect();
    let param_index: Vec<usize> = (0..l.n_parameters()).map(|i| index_of(Slot::Parameter(i))).collect();

    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" generationTool="thermoflex {}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        escape(name),
        escape(guid),
        escape(description),
        env!("CARGO_PKG_VERSION")
    );
    let caps = r#"canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true" canNotUseMemoryManagementFunctions="true""#;
    let _ = writeln!(w, r#"  <ModelExchange modelIdentifier="{MODEL_IDENTIFIER}" completedIntegratorStepNotNeeded="true" {caps}/>"#);
    let _ = writeln!(w, r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" {caps}/>"#);
    let _ = writeln!(w, "  <UnitDefinitions>");
    for (u, [kg, m, s, kelvin, rad]) in UNITS {
        let mut attrs = String::new();
        for (k, e) in [("kg", kg), ("m", m), ("s", s), ("K", kelvin), ("rad", rad)] {
            if *e != 0 {
                let _ = write!(attrs, r#" {k}="{e}""#);
            }
        }
        let _ = writeln!(w, r#"    <Unit name="{}"><BaseUnit{attrs}/></Unit>"#, escape(u));
    }
    let _ = writeln!(w, "  </UnitDefinitions>");
    let _ = writeln!(w, "  <LogCategories>");
    let _ = writeln!(w, r#"    <Category name="logStatusError" description="Errors: illegal calls, bad arguments, failed evaluations"/>"#);
    let _ = writeln!(w, r#"    <Category name="logCalls" description="Every FMI function call (when debug logging is on)"/>"#);
    let _ = writeln!(w, "  </LogCategories>");
    let _ = writeln!(w, r#"  <DefaultExperiment startTime="0" stopTime="1" stepSize="{}"/>"#, real(model.internal_step()));
    let _ = writeln!(w, "  <ModelVariables>");
    for (i, v) in vars.iter().enumerate() {
        let causality = match v.causality {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        };
        let variability = match v.variability {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Continuous => "continuous",
        };
        let initial = match v.initial {
            Some(Initial::Exact) => r#" initial="exact""#,
            Some(Initial::Calculated) => r#" initial="calculated""#,
            None => "",
        };
        let _ = writeln!(
            w,
            r#"    <!-- index {} -->"#,
            i + 1
        );
        let _ = writeln!(
            w,
            r#"    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{causality}" variability="{variability}"{initial}>"#,
            escape(&v.name),
            v.value_reference,
            escape(&v.description)
        );
        let mut attrs = String::new();
        if let Some(u) = v.unit {
            let _ = write!(attrs, r#" unit="{}""#, escape(u));
        }
        if let Some(s) = v.start {
            let _ = write!(attrs, r#" start="{}""#, real(s));
        }
        if let Some(n) = v.nominal {
            let _ = write!(attrs, r#" nominal="{}""#, real(n));
        }
        if let Slot::Derivative(s) = v.slot {
            let _ = write!(attrs, r#" derivative="{}""#, state_index[s]);
        }
        let _ = writeln!(w, "      <Real{attrs}/>");
        let _ = writeln!(w, "    </ScalarVariable>");
    }
    let _ = writeln!(w, "  </ModelVariables>");

    // Dependencies as 1-based indices, sorted and unique.
    let deps_attr = |deps: &[Dep], initial: bool| -> String {
        let mut idx: Vec<usize> = Vec::new();
        for d in deps {
            match *d {
                Dep::State(s) if initial => idx.extend(model.start_parameters_of_state(s).into_iter().map(|p| param_index[p])),
                Dep::State(s) => idx.push(state_index[s]),
                Dep::Input(u) => idx.push(input_index[u]),
                Dep::Parameter(p) if initial => idx.push(param_index[p]),
                Dep::Parameter(_) => {}
            }
        }
        idx.sort_unstable();
        idx.dedup();
        let list: Vec<String> = idx.iter().map(|i| i.to_string()).collect();
        format!(r#" dependencies="{}""#, list.join(" "))
    };
    let mut outputs = Vec::new();
    let mut derivatives = Vec::new();
    let mut initial_unknowns = Vec::new();
    for (i, v) in vars.iter().enumerate() {
        match v.slot {
            Slot::Output(o) => {
                let d = model.output_deps(o);
                outputs.push((i + 1, deps_attr(&d, false)));
                initial_unknowns.push((i + 1, deps_attr(&d, true)));
            }
            Slot::Derivative(s) => {
                let d = model.derivative_deps(s);
                derivatives.push((i + 1, deps_attr(&d, false)));
                initial_unknowns.push((i + 1, deps_attr(&d, true)));
            }
            Slot::State(s) => initial_unknowns.push((i + 1, deps_attr(&[Dep::State(s)], true))),
            _ => {}
        }
    }
    initial_unknowns.sort();
    let _ = writeln!(w, "  <ModelStructure>");
    for (tag, list) in [("Outputs", &outputs), ("Derivatives", &derivatives), ("InitialUnknowns", &initial_unknowns)] {
        if list.is_empty() {
            continue;
        }
        let _ = writeln!(w, "    <{tag}>");
        for (i, d) in list.iter() {
            let _ = writeln!(w, r#"      <Unknown index="{i}"{d}/>"#);
        }
        let _ = writeln!(w, "    </{tag}>");
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}
