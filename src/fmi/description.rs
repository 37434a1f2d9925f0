//! The FMI 2.0 `modelDescription.xml`, generated from the model's variable table: both the
//! ModelExchange and CoSimulation elements, units, ModelVariables (index = value
//! reference + 1) and the ModelStructure with Outputs, Derivatives and InitialUnknowns and their
//! dependencies (see [`Model::derivative_deps`] and [`Model::output_deps`]).

use super::MODEL_IDENTIFIER;
use super::arrays::Arrays;
use super::core::{Causality, Dep, Initial, Model, Slot, Variability, Variable};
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

/// Display units offered for a unit (FMI `DisplayUnit`: display value = factor · value +
/// offset) and set as the `displayUnit` of its variables: millimetres for lengths and
/// displacements, degrees Celsius for temperatures, degrees for angular rates (the model has
/// no angle variable: orientation is Euler parameters and a rotation matrix).
pub const DISPLAY_UNITS: &[(&str, &str, f64, f64)] = &[
    ("m", "mm", 1e3, 0.0),
    ("K", "degC", 1.0, -273.15),
    ("rad/s", "deg/s", 180.0 / std::f64::consts::PI, 0.0),
    ("rad/s2", "deg/s2", 180.0 / std::f64::consts::PI, 0.0),
];

/// The display unit of variables in `unit`, if it has one.
pub fn display_unit(unit: &str) -> Option<&'static str> {
    DISPLAY_UNITS.iter().find(|d| d.0 == unit).map(|d| d.1)
}

/// The `unit` and `displayUnit` attributes (with their leading spaces) of a variable.
fn unit_attributes(unit: Option<&str>) -> String {
    let Some(u) = unit else { return String::new() };
    match display_unit(u) {
        Some(d) => format!(r#" unit="{}" displayUnit="{}""#, escape(u), escape(d)),
        None => format!(r#" unit="{}""#, escape(u)),
    }
}

/// The attributes both versions put on `fmiModelDescription` after the model's own: the
/// crate's authors, version and licence, the generating tool and `generationDateAndTime`.
fn provenance() -> String {
    format!(
        r#"author="{}" version="{}" license="{}" generationTool="thermoflex {}" generationDateAndTime="{}""#,
        escape(env!("CARGO_PKG_AUTHORS")),
        env!("CARGO_PKG_VERSION"),
        escape(env!("CARGO_PKG_LICENSE")),
        env!("CARGO_PKG_VERSION"),
        generation_date_and_time()
    )
}

/// `generationDateAndTime`: now, UTC, ISO 8601 to the second (`2026-12-24T05:00:00Z`), or
/// the time `SOURCE_DATE_EPOCH` gives (seconds since 1970, the reproducible-builds
/// convention), so that a packaging run can be made byte-identical to another.
pub fn generation_date_and_time() -> String {
    let from_env = std::env::var("SOURCE_DATE_EPOCH").ok().and_then(|s| s.trim().parse::<i64>().ok());
    let secs = from_env.unwrap_or_else(|| {
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs() as i64)
    });
    iso8601_utc(secs)
}

/// Seconds since 1970-01-01T00:00:00Z as an ISO 8601 UTC date and time (proleptic
/// Gregorian calendar; the days-to-civil conversion of H. Hinnant's date algorithms).
pub fn iso8601_utc(secs: i64) -> String {
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z", rem / 3600, rem % 3600 / 60, rem % 60)
}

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
    // 1-based ScalarVariable index (value reference + 1) of the variable in a slot.
    let index_of = |slot: Slot| -> usize { model.value_reference(slot).map_or(0, |vr| vr as usize + 1) };

    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" {} variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        escape(name),
        escape(guid),
        escape(description),
        provenance()
    );
    let caps = r#"canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true" canNotUseMemoryManagementFunctions="true""#;
    let _ = writeln!(
        w,
        r#"  <ModelExchange modelIdentifier="{MODEL_IDENTIFIER}" completedIntegratorStepNotNeeded="true" {caps}/>"#
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" {caps}/>"#
    );
    common_elements(w, model);
    let _ = writeln!(w, "  <ModelVariables>");
    for (i, v) in vars.iter().enumerate() {
        let (causality, variability, initial) = (causality(v), variability(v), initial(v));
        let _ = writeln!(w, r#"    <!-- index {} -->"#, i + 1);
        let _ = writeln!(
            w,
            r#"    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{causality}" variability="{variability}"{initial}>"#,
            escape(&v.name),
            v.value_reference,
            escape(&v.description)
        );
        let mut attrs = unit_attributes(v.unit);
        if let Some(s) = v.start {
            let _ = write!(attrs, r#" start="{}""#, real(s));
        }
        if let Some(n) = v.nominal {
            let _ = write!(attrs, r#" nominal="{}""#, real(n));
        }
        if let Slot::Derivative(s) = v.slot {
            let _ = write!(attrs, r#" derivative="{}""#, index_of(Slot::State(s)));
        }
        let _ = writeln!(w, "      <Real{attrs}/>");
        let _ = writeln!(w, "    </ScalarVariable>");
    }
    let _ = writeln!(w, "  </ModelVariables>");

    // Dependencies as 1-based indices, sorted and unique.
    let deps_attr = |deps: &[Slot]| -> String {
        let mut idx: Vec<usize> = deps.iter().map(|&d| index_of(d)).collect();
        idx.sort_unstable();
        idx.dedup();
        let list: Vec<String> = idx.iter().map(|i| i.to_string()).collect();
        format!(r#" dependencies="{}""#, list.join(" "))
    };
    let s = structure(model);
    let outputs: Vec<(usize, String)> = s.outputs.iter().map(|(u, d)| (index_of(*u), deps_attr(d))).collect();
    let derivatives: Vec<(usize, String)> = s.derivatives.iter().map(|(u, d)| (index_of(*u), deps_attr(d))).collect();
    let mut initial_unknowns: Vec<(usize, String)> =
        s.initial_unknowns.iter().map(|(u, d)| (index_of(*u), deps_attr(d))).collect();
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

/// The elements both versions write between the interface elements and ModelVariables:
/// units, log categories and the default experiment.
fn common_elements(w: &mut String, model: &Model) {
    let _ = writeln!(w, "  <UnitDefinitions>");
    for (u, [kg, m, s, kelvin, rad]) in UNITS {
        let mut attrs = String::new();
        for (k, e) in [("kg", kg), ("m", m), ("s", s), ("K", kelvin), ("rad", rad)] {
            if *e != 0 {
                let _ = write!(attrs, r#" {k}="{e}""#);
            }
        }
        let display: String = DISPLAY_UNITS
            .iter()
            .filter(|d| d.0 == *u)
            .map(|(_, d, factor, offset)| {
                let offset = if *offset == 0.0 { String::new() } else { format!(r#" offset="{}""#, real(*offset)) };
                format!(r#"<DisplayUnit name="{}" factor="{}"{offset}/>"#, escape(d), real(*factor))
            })
            .collect();
        let _ = writeln!(w, r#"    <Unit name="{}"><BaseUnit{attrs}/>{display}</Unit>"#, escape(u));
    }
    let _ = writeln!(w, "  </UnitDefinitions>");
    let _ = writeln!(w, "  <LogCategories>");
    let _ = writeln!(
        w,
        r#"    <Category name="logStatusError" description="Errors: illegal calls, bad arguments, failed evaluations"/>"#
    );
    let _ = writeln!(
        w,
        r#"    <Category name="logCalls" description="Every FMI function call (when debug logging is on)"/>"#
    );
    let _ = writeln!(w, "  </LogCategories>");
    let _ =
        writeln!(w, r#"  <DefaultExperiment startTime="0" stopTime="1" stepSize="{}"/>"#, real(model.internal_step()));
}

/// The unknowns of the ModelStructure and what each depends on, as scalar slots: outputs and
/// state derivatives on states and inputs; initial unknowns (outputs, derivatives and the
/// states, which are computed from their start parameters) on inputs and parameters.
pub(crate) struct Structure {
    pub outputs: Vec<(Slot, Vec<Slot>)>,
    pub derivatives: Vec<(Slot, Vec<Slot>)>,
    pub initial_unknowns: Vec<(Slot, Vec<Slot>)>,
}

/// The [`Structure`] of `model`, unknowns in variable-table order.
pub(crate) fn structure(model: &Model) -> Structure {
    let slots = |deps: &[Dep], initial: bool| -> Vec<Slot> {
        let mut out = Vec::new();
        for d in deps {
            match *d {
                Dep::State(s) if initial => {
                    out.extend(model.start_parameters_of_state(s).into_iter().map(Slot::Parameter))
                }
                Dep::State(s) => out.push(Slot::State(s)),
                Dep::Input(u) => out.push(Slot::Input(u)),
                Dep::Parameter(p) if initial => out.push(Slot::Parameter(p)),
                Dep::Parameter(_) => {}
            }
        }
        out
    };
    let mut s = Structure { outputs: Vec::new(), derivatives: Vec::new(), initial_unknowns: Vec::new() };
    for v in model.variables() {
        match v.slot {
            Slot::Output(o) => {
                let d = model.output_deps(o);
                s.outputs.push((v.slot, slots(&d, false)));
                s.initial_unknowns.push((v.slot, slots(&d, true)));
            }
            Slot::Derivative(i) => {
                let d = model.derivative_deps(i);
                s.derivatives.push((v.slot, slots(&d, false)));
                s.initial_unknowns.push((v.slot, slots(&d, true)));
            }
            Slot::State(i) => s.initial_unknowns.push((v.slot, slots(&[Dep::State(i)], true))),
            _ => {}
        }
    }
    s
}

fn causality(v: &Variable) -> &'static str {
    match v.causality {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

fn variability(v: &Variable) -> &'static str {
    match v.variability {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Continuous => "continuous",
    }
}

/// The `initial` attribute (with its leading space), empty where FMI forbids it.
fn initial(v: &Variable) -> &'static str {
    match v.initial {
        Some(Initial::Exact) => r#" initial="exact""#,
        Some(Initial::Calculated) => r#" initial="calculated""#,
        None => "",
    }
}

/// The FMI 3.0 `modelDescription.xml` of `model` with instantiation token `token`: the same
/// variables as [`model_description`], grouped into arrays ([`Arrays`]) and typed
/// `Float64`, plus the independent variable `time`. An array's `nominal` is the smallest of
/// its elements' (FMI 3 has one nominal per variable; `fmi3GetNominalsOfContinuousStates`
/// returns each element's own).
pub fn model_description_3(model: &Model, token: &str, name: &str, description: &str) -> String {
    let vars = model.variables();
    let arrays = Arrays::of(vars);
    // The FMI 3 value reference of the array holding the variable in a slot.
    let vr_of_slot = |slot: Slot| -> u32 {
        let scalar = model.value_reference(slot).unwrap_or(0);
        arrays.containing(scalar).map_or(scalar, |a| a.value_reference)
    };
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{}" instantiationToken="{}" description="{}" {} variableNamingConvention="structured">"#,
        escape(name),
        escape(token),
        escape(description),
        provenance()
    );
    let caps = r#"canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="true""#;
    let _ = writeln!(w, r#"  <ModelExchange modelIdentifier="{MODEL_IDENTIFIER}" {caps}/>"#);
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" {caps} canHandleVariableCommunicationStepSize="true" hasEventMode="false"/>"#
    );
    common_elements(w, model);
    let _ = writeln!(w, "  <ModelVariables>");
    let _ = writeln!(
        w,
        r#"    <Float64 name="time" valueReference="{}" causality="independent" variability="continuous" unit="s" description="Simulation time"/>"#,
        arrays.time_value_reference
    );
    for a in &arrays.variables {
        let elems = &vars[a.first as usize..a.first as usize + a.len];
        let v = &elems[0];
        let mut attrs = format!(
            r#"name="{}" valueReference="{}" description="{}" causality="{}" variability="{}"{}"#,
            escape(&a.name),
            a.value_reference,
            escape(&array_description(elems)),
            causality(v),
            variability(v),
            initial(v)
        );
        attrs.push_str(&unit_attributes(v.unit));
        if v.start.is_some() {
            let starts: Vec<String> = elems.iter().map(|e| real(e.start.unwrap_or(0.0))).collect();
            let _ = write!(attrs, r#" start="{}""#, starts.join(" "));
        }
        if let Some(n) = elems.iter().filter_map(|e| e.nominal).reduce(f64::min) {
            let _ = write!(attrs, r#" nominal="{}""#, real(n));
        }
        if let Slot::Derivative(s) = v.slot {
            let _ = write!(attrs, r#" derivative="{}""#, vr_of_slot(Slot::State(s)));
        }
        if a.dims.is_empty() {
            let _ = writeln!(w, "    <Float64 {attrs}/>");
        } else {
            let _ = writeln!(w, "    <Float64 {attrs}>");
            for d in &a.dims {
                let _ = writeln!(w, r#"      <Dimension start="{d}"/>"#);
            }
            let _ = writeln!(w, "    </Float64>");
        }
    }
    let _ = writeln!(w, "  </ModelVariables>");

    // One entry per array variable: its elements' dependencies, merged, as array references.
    let s = structure(model);
    let merged = |list: &[(Slot, Vec<Slot>)]| -> Vec<(u32, Vec<u32>)> {
        let mut out: Vec<(u32, Vec<u32>)> = Vec::new();
        for (u, deps) in list {
            let vr = vr_of_slot(*u);
            if out.last().is_none_or(|(last, _)| *last != vr) {
                out.push((vr, Vec::new()));
            }
            if let Some((_, d)) = out.last_mut() {
                d.extend(deps.iter().map(|&x| vr_of_slot(x)));
            }
        }
        for (_, d) in &mut out {
            d.sort_unstable();
            d.dedup();
        }
        out
    };
    let _ = writeln!(w, "  <ModelStructure>");
    for (tag, list) in
        [("Output", &s.outputs), ("ContinuousStateDerivative", &s.derivatives), ("InitialUnknown", &s.initial_unknowns)]
    {
        let mut entries = merged(list);
        entries.sort_by_key(|e| e.0);
        for (vr, deps) in entries {
            let list: Vec<String> = deps.iter().map(|d| d.to_string()).collect();
            let _ = writeln!(w, r#"    <{tag} valueReference="{vr}" dependencies="{}"/>"#, list.join(" "));
        }
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}

/// The description of an array: what its elements' descriptions have in common (they differ
/// only in the element index, e.g. "frame origin R, global axis 1/2/3").
pub(crate) fn array_description(elems: &[Variable]) -> String {
    let first = &elems[0].description;
    if elems.len() == 1 {
        return first.clone();
    }
    let mut prefix: &str = first;
    for e in &elems[1..] {
        let n = prefix
            .char_indices()
            .zip(e.description.chars())
            .take_while(|((_, a), b)| a == b)
            .last()
            .map_or(0, |((i, c), _)| i + c.len_utf8());
        prefix = &prefix[..n];
    }
    let trim = |s: &str| s.trim_end_matches(|c: char| c.is_whitespace() || ",_([".contains(c)).to_string();
    let common = trim(prefix);
    let common = common.strip_suffix(", row").map(trim).unwrap_or(common);
    match common.strip_suffix(" axis") {
        Some(head) => format!("{head} axes"),
        None => common,
    }
}
