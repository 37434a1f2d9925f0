//! The flexible bodies' pictures of a model run, written by observers: a VTK series per
//! flexible body (`<body>.pvd` and `vtk/<body>_NNNN.vtu`: deformed shape, displacement,
//! temperature) and a temperature contour figure per heated body (`<body>_temperature.png`,
//! four panels).

use super::contour::{ContourPanel, Projection, temperature_contours};
use super::vtk::{self, CellBlock, Encoding, FieldValues, PointField, PvdEntry, UnstructuredGrid};
use crate::body::FlexibleBody;
use crate::model::{DriverInfo, DriverLaw, Flow, Model, Observer, RunReport};
use crate::solver::GeneralizedAlpha;
use std::f64::consts::{FRAC_PI_2, TAU};
use std::path::{Path, PathBuf};

/// Writes `frames` VTK frames of every flexible body, evenly over the run, and its PVD
/// index at the end (also after a failure: the frames written so far).
pub struct VtkSeries {
    dir: PathBuf,
    frames: usize,
    every: usize,
    /// Per flexible body: its PVD entries so far.
    entries: Vec<Vec<PvdEntry>>,
}

impl VtkSeries {
    /// `frames` frames into `dir` (which must exist; the VTU files go to `dir/vtk`).
    pub fn new(dir: &Path, frames: usize) -> Self {
        VtkSeries { dir: dir.to_path_buf(), frames: frames.max(1), every: usize::MAX, entries: Vec::new() }
    }
}

impl Observer for VtkSeries {
    fn on_start(&mut self, model: &Model, _: &[String], _: &[&str]) -> Result<(), String> {
        self.every = (model.settings.n_steps() / self.frames).max(1);
        self.entries = vec![Vec::new(); model.flexible.len()];
        if !model.flexible.is_empty() {
            let vtk = self.dir.join("vtk");
            std::fs::create_dir_all(&vtk).map_err(|e| format!("cannot create {}: {e}", vtk.display()))?;
            // Frames of an earlier run into the same folder would sit beside this run's PVD.
            let names: Vec<String> =
                model.flexible.iter().map(|(b, _)| format!("{}_", model.bodies[*b].name)).collect();
            for entry in std::fs::read_dir(&vtk).map_err(|e| format!("cannot list {}: {e}", vtk.display()))?.flatten() {
                let file = entry.file_name().to_string_lossy().into_owned();
                let stale = file.ends_with(".vtu")
                    && names.iter().any(|n| {
                        file.strip_prefix(n.as_str())
                            .is_some_and(|r| r[..r.len() - 4].chars().all(|c| c.is_ascii_digit()))
                    });
                if stale {
                    std::fs::remove_file(entry.path())
                        .map_err(|e| format!("cannot remove {}: {e}", entry.path().display()))?;
                }
            }
        }
        Ok(())
    }

    fn on_step(&mut self, model: &Model, solver: &GeneralizedAlpha, step: usize) -> Result<Flow, String> {
        if step % self.every != 0 {
            return Ok(Flow::Continue);
        }
        for (k, (b, body)) in model.flexible.iter().enumerate() {
            let name = &model.bodies[*b].name;
            let file = format!("{name}_{:04}.vtu", self.entries[k].len());
            let grid = frame(body, solver, *b);
            vtk::write_vtu(&self.dir.join("vtk").join(&file), &grid, Encoding::Base64).map_err(|e| e.to_string())?;
            self.entries[k].push(PvdEntry { time: solver.time(), file: format!("vtk/{file}") });
        }
        Ok(Flow::Continue)
    }

    fn on_finish(&mut self, model: &Model, _: &RunReport) -> Result<(), String> {
        for (k, (b, _)) in model.flexible.iter().enumerate() {
            if !self.entries[k].is_empty() {
                let path = self.dir.join(format!("{}.pvd", model.bodies[*b].name));
                vtk::write_pvd(&path, &self.entries[k]).map_err(|e| e.to_string())?;
            }
        }
        Ok(())
    }
}

/// One VTK frame of a flexible body: its deformed shape (global), its displacement from the
/// undeformed body at the current pose, and its temperature.
fn frame(body: &FlexibleBody, solver: &GeneralizedAlpha, b: usize) -> UnstructuredGrid {
    let c = solver.config(b);
    let points = body.nodal_positions(&c);
    let a = c.rot.to_rotation_matrix();
    let field = body.field();
    let displacement: Vec<[f64; 3]> = points
        .iter()
        .zip(&field.nodes)
        .map(|(p, x)| {
            let rigid = c.r + a * nalgebra::Vector3::from(*x);
            [p[0] - rigid.x, p[1] - rigid.y, p[2] - rigid.z]
        })
        .collect();
    let temperature = body.nodal_temperatures(c.p_t);
    UnstructuredGrid {
        points,
        cells: field.cells.iter().map(|(t, n)| CellBlock { vtk_type: *t, nodes: n.clone() }).collect(),
        point_data: vec![
            PointField { name: "displacement".into(), values: FieldValues::Vector(displacement) },
            PointField { name: "temperature".into(), values: FieldValues::Scalar(temperature) },
        ],
    }
}

/// One panel of a contour figure, taken during the run.
struct Snapshot {
    title: String,
    positions: Vec<[f64; 3]>,
    temperatures: Vec<f64>,
    /// The other bodies' marker polylines at that instant.
    lines: Vec<Vec<[f64; 3]>>,
}

/// Temperature contours of every heated flexible body at four instants: with a constant-speed
/// rotation driver, its angles 0, π/2, π, 3π/2 in the last full revolution of the run (the first, if
/// the run is shorter); otherwise a quarter, half, three quarters and the end of the run.
/// The other bodies are drawn as lines through their markers.
pub struct TemperatureContours {
    dir: PathBuf,
    /// (time, panel title) of each panel.
    times: Vec<(f64, String)>,
    /// Per heated flexible body (index into `model.flexible`): its panels.
    shots: Vec<(usize, Vec<Snapshot>)>,
    previous: f64,
    /// The plane shown (`None`: chosen from the panels, see [`view_plane`]).
    plane: Option<Projection>,
}

impl TemperatureContours {
    /// Figures into `dir` (which must exist), showing `plane` (or the plane normal to the
    /// axis along which the body spreads least over the panels).
    pub fn new(dir: &Path, plane: Option<Projection>) -> Self {
        TemperatureContours {
            dir: dir.to_path_buf(),
            times: Vec::new(),
            shots: Vec::new(),
            previous: f64::NEG_INFINITY,
            plane,
        }
    }
}

impl Observer for TemperatureContours {
    fn on_start(&mut self, model: &Model, _: &[String], _: &[&str]) -> Result<(), String> {
        let end = model.settings.end_time;
        self.times = match model.drivers.first() {
            Some(DriverInfo { translation: false, law: DriverLaw::Speed(w), .. }) if *w != 0.0 => {
                let w = w.abs();
                let revolutions = ((w * end - 1.5 * std::f64::consts::PI) / TAU).floor().max(0.0);
                let names = ["φ = 0", "φ = π/2", "φ = π", "φ = 3π/2"];
                (0..4)
                    .map(|k| ((revolutions * TAU + k as f64 * FRAC_PI_2) / w, names[k].to_string()))
                    .filter(|(t, _)| *t <= end)
                    .collect()
            }
            _ => (1..=4).map(|k| (end * k as f64 / 4.0, String::new())).collect(),
        };
        self.shots = model
            .flexible
            .iter()
            .enumerate()
            .filter(|(_, (_, body))| body.n_t() > 0)
            .map(|(k, _)| (k, Vec::new()))
            .collect();
        self.previous = f64::NEG_INFINITY;
        Ok(())
    }

    fn on_step(&mut self, model: &Model, solver: &GeneralizedAlpha, _: usize) -> Result<Flow, String> {
        let (t0, t1) = (self.previous, solver.time());
        self.previous = t1;
        // The panel whose time lies in (t0, t1] (t = 0 at the first call).
        let Some((_, label)) = self.times.iter().find(|(t, _)| *t > t0 && *t <= t1 + 1e-12 * t1.abs().max(1.0)) else {
            return Ok(Flow::Continue);
        };
        let title = if label.is_empty() { format!("t = {t1:.4} s") } else { format!("{label} (t = {t1:.4} s)") };
        let mech = solver.mechanism();
        // Every body as the polyline through its markers (a flexible body's: its interfaces).
        let lines: Vec<(usize, Vec<[f64; 3]>)> = (0..mech.n_bodies())
            .map(|b| {
                let c = solver.config(b);
                (b, (0..mech.body(b).n_markers()).map(|k| mech.body(b).marker(k, &c).position.into()).collect())
            })
            .collect();
        for (k, shots) in &mut self.shots {
            let (b, body) = &model.flexible[*k];
            let c = solver.config(*b);
            shots.push(Snapshot {
                title: title.clone(),
                positions: body.nodal_positions(&c),
                temperatures: body.nodal_temperatures(c.p_t),
                lines: lines.iter().filter(|(i, _)| i != b).map(|(_, l)| l.clone()).collect(),
            });
        }
        Ok(Flow::Continue)
    }

    fn on_finish(&mut self, model: &Model, _: &RunReport) -> Result<(), String> {
        for (k, shots) in &self.shots {
            if shots.is_empty() {
                continue;
            }
            let (b, body) = &model.flexible[*k];
            let name = &model.bodies[*b].name;
            let faces = &body.field().surface;
            let projection = self.plane.unwrap_or_else(|| view_plane(shots));
            let panels: Vec<ContourPanel> = shots
                .iter()
                .map(|s| ContourPanel {
                    title: s.title.clone(),
                    positions: &s.positions,
                    temperatures: &s.temperatures,
                    faces,
                    lines: s.lines.clone(),
                })
                .collect();
            let what = if model.drivers.is_empty() { "four instants" } else { "four driver angles" };
            temperature_contours(
                &self.dir.join(format!("{name}_temperature.png")),
                &format!("{}: {name} temperature at {what}", model.name),
                &panels,
                projection,
                None,
            )
            .map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

/// The coordinate plane to look at: the one normal to the global axis along which the
/// body's nodes spread least over the panels.
fn view_plane(shots: &[Snapshot]) -> Projection {
    let (lo, hi) = crate::fe::locate::bounding_box(shots.iter().flat_map(|s| &s.positions));
    let spread: Vec<f64> = (0..3).map(|i| hi[i] - lo[i]).collect();
    let least = (0..3).min_by(|a, b| spread[*a].total_cmp(&spread[*b])).unwrap_or(1);
    match least {
        0 => Projection::YZ,
        1 => Projection::XZ,
        _ => Projection::XY,
    }
}
