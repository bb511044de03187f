//! A fixed-step co-simulation master for the animalopter closed loop on rust-fmi (`fmi` 0.8):
//! the `Animalopter` plant and the `NidController`, both loaded from their `.fmu` files and
//! wired each output to the input of the same name (`docs/closed-loop.md`):
//!
//! plant.{V, alpha, theta, q, altitude} → controller inputs of the same names,
//! controller.{featherAmplitude, tailDeflection} → plant inputs of the same names.
//!
//! Coupling ([`Coupling`]):
//! - `Ordered` (default): at each communication point t the outputs are exchanged in the order
//!   of their direct feedthrough — plant outputs (none depend on its inputs) → controller
//!   inputs → controller outputs (they do depend on them) → plant inputs — then both FMUs step
//!   over [t, t + h] with their inputs held. The loop is the sampled-data loop of a digital
//!   controller with zero-order hold: no extrapolation, no added delay; the only coupling error
//!   is the hold over h.
//! - `Jacobi`: what generic masters do (fmpy's SSP simulator, FMU containers): each FMU is given
//!   the other's outputs from the previous communication point, steps, and its outputs are read
//!   after its step. In this loop that adds one step of delay, an O(h) difference to `Ordered`.
//!
//! `Jacobi` needs no value of the same instant from the other FMU, so the two FMUs can step at
//! the same time: [`Scenario::parallel`] runs the plant on a thread of its own
//! ([`fly_parallel`]), the same FMU calls per instance in the same order, so the same
//! trajectory bit for bit, in the wall time of the slower FMU per step (FMI 2.0 allows different
//! instances on different threads; each instance lives on one thread only).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::{Causality, ScalarVariableElement};
use fmi::traits::FmiImport;

/// The FMU directory: `$ANIMALOPTER_FMU_DIR`, else `<workspace>/target/fmu` (fmu-build's
/// default output).
pub fn fmu_dir() -> PathBuf {
    match std::env::var_os("ANIMALOPTER_FMU_DIR") {
        Some(dir) => PathBuf::from(dir),
        None => crate::target_dir().join("fmu"),
    }
}

/// rust-fmi passes the FMUs' log messages to the `log` facade (module `logger`, target: the
/// instance name; an fmi2Discard as `Trace`, fmi2Error and fmi2Fatal as `Error`). This writes the warnings,
/// discards and errors to stderr, `<instance>: <message>`, so that a program that flies the
/// FMUs says why a step failed. For programs (the examples): it installs the process's logger,
/// once (a later call, or another logger installed first, leaves that one in place).
pub fn log_fmu_messages() {
    struct Stderr;
    impl log::Log for Stderr {
        fn enabled(&self, m: &log::Metadata) -> bool {
            m.level() != log::Level::Info && m.level() != log::Level::Debug
        }
        fn log(&self, r: &log::Record) {
            // rust-fmi's own trace (module fmi::…) is not the FMUs'.
            if self.enabled(r.metadata()) && r.module_path() == Some("logger") {
                let what = match r.level() {
                    log::Level::Trace => "discard",
                    log::Level::Warn => "warning",
                    _ => "error",
                };
                eprintln!("{} ({what}): {}", r.target(), r.args());
            }
        }
        fn flush(&self) {}
    }
    static LOGGER: Stderr = Stderr;
    if log::set_logger(&LOGGER).is_ok() {
        log::set_max_level(log::LevelFilter::Trace);
    }
}

/// One imported FMU with its variables by name.
pub struct Fmu {
    pub import: Fmi2Import,
    vrs: HashMap<String, u32>,
    /// Names of the Integer and Enumeration variables (set as integers).
    integers: std::collections::HashSet<String>,
    starts: HashMap<String, f64>,
    /// Names of the Real outputs, in model-description order.
    pub real_outputs: Vec<String>,
}

impl Fmu {
    /// Imports `<dir>/<id>.fmu`.
    pub fn load(dir: &Path, id: &str) -> Result<Self, String> {
        let path = dir.join(format!("{id}.fmu"));
        if !path.is_file() {
            return Err(format!(
                "{} not found: build the FMUs with `cargo run --release -p fmu-build`",
                path.display()
            ));
        }
        let import: Fmi2Import = fmi::import::from_path(&path)
            .map_err(|e| format!("importing {}: {e:?}", path.display()))?;
        let md = import.model_description();
        let mut vrs = HashMap::new();
        let mut integers = std::collections::HashSet::new();
        let mut starts = HashMap::new();
        let mut real_outputs = Vec::new();
        for v in &md.model_variables.variables {
            vrs.insert(v.name.clone(), v.value_reference);
            if matches!(
                v.elem,
                ScalarVariableElement::Integer(_) | ScalarVariableElement::Enumeration
            ) {
                integers.insert(v.name.clone());
            }
            if let ScalarVariableElement::Real(r) = &v.elem {
                if let Some(s) = r.start {
                    starts.insert(v.name.clone(), s);
                }
                if v.causality == Causality::Output {
                    real_outputs.push(v.name.clone());
                }
            }
        }
        Ok(Fmu {
            import,
            vrs,
            integers,
            starts,
            real_outputs,
        })
    }

    /// Value reference of `name`.
    pub fn vr(&self, name: &str) -> u32 {
        *self
            .vrs
            .get(name)
            .unwrap_or_else(|| panic!("no variable {name}"))
    }

    /// Start value of the Real `name` in the model description.
    pub fn start(&self, name: &str) -> f64 {
        *self
            .starts
            .get(name)
            .unwrap_or_else(|| panic!("no Real start value for {name}"))
    }

    fn vrs(&self, names: &[&str]) -> Vec<u32> {
        names.iter().map(|n| self.vr(n)).collect()
    }
}

/// How the two FMUs exchange values (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coupling {
    Ordered,
    Jacobi,
}

/// The paper's closed-loop scenario (Section 8, Figs. 11-16): level flight from a perturbed
/// start, an airspeed step and an altitude step.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Simulated time (s).
    pub t_end: f64,
    /// Communication step (s).
    pub h: f64,
    /// Initial airspeed minus the plant's default `V0` (m/s).
    pub dv0: f64,
    /// Initial angle of attack (and pitch) minus the plant's defaults (rad).
    pub dalpha0: f64,
    /// Time (s) and size (m/s) of the step in V_ref, from the plant's default V0.
    pub v_step: (f64, f64),
    /// Time (s) and size (m) of the step in altitude_ref, from the plant's default altitude0.
    pub altitude_step: (f64, f64),
    pub coupling: Coupling,
    /// Parameters set on the plant before initialization (name, value).
    pub plant_params: Vec<(String, f64)>,
    /// Integer and Enumeration parameters set on the plant before initialization (name,
    /// value), e.g. `aeroModel` = `AeroModel::Panel.as_fmi()`, `panel.stepsPerCycle`.
    pub plant_integers: Vec<(String, i32)>,
    /// Parameters set on the controller before initialization (name, value).
    pub controller_params: Vec<(String, f64)>,
    /// The plant on a thread of its own (module docs); `Jacobi` only.
    pub parallel: bool,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            t_end: 25.0,
            h: 1e-3,
            dv0: -0.5,
            dalpha0: 2f64.to_radians(),
            v_step: (5.0, 0.5),
            altitude_step: (12.0, 2.0),
            coupling: Coupling::Ordered,
            plant_params: Vec::new(),
            plant_integers: Vec::new(),
            controller_params: Vec::new(),
            parallel: false,
        }
    }
}

/// The plant outputs the controller measures.
pub const MEASURED: [&str; 5] = ["V", "alpha", "theta", "q", "altitude"];
/// The controls.
pub const CONTROLS: [&str; 2] = ["featherAmplitude", "tailDeflection"];

/// A recorded run: one row per communication point.
pub struct Trajectory {
    pub columns: Vec<String>,
    /// The rows one after the other, `columns.len()` values each (one buffer: a closed loop
    /// records a row per communication step, and a `Vec` per row would cost an allocation
    /// each).
    values: Vec<f64>,
}

impl Trajectory {
    /// An empty trajectory of `columns` with room for `rows` rows.
    fn with_capacity(columns: Vec<String>, rows: usize) -> Self {
        let values = Vec::with_capacity(rows * columns.len());
        Self { columns, values }
    }

    /// Appends a row (as many values as columns).
    fn push_row(&mut self, row: impl IntoIterator<Item = f64>) {
        let before = self.values.len();
        self.values.extend(row);
        assert_eq!(self.values.len() - before, self.columns.len(), "row width");
    }

    /// The rows, in time order.
    pub fn rows(&self) -> std::slice::ChunksExact<'_, f64> {
        self.values.chunks_exact(self.columns.len())
    }

    /// Column `name`.
    pub fn col(&self, name: &str) -> Vec<f64> {
        let j = self
            .columns
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        self.rows().map(|r| r[j]).collect()
    }

    /// CSV with a header line, every number round-trip exact (shortest representation).
    pub fn write_csv(&self, path: &Path) -> Result<(), String> {
        let mut s = self.columns.join(",");
        s.push('\n');
        for r in self.rows() {
            let line: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
            s.push_str(&line.join(","));
            s.push('\n');
        }
        std::fs::write(path, s).map_err(|e| format!("{}: {e}", path.display()))
    }
}

fn ok<T, E: std::fmt::Debug>(r: Result<T, E>, what: &str) -> Result<T, String> {
    r.map_err(|e| format!("{what}: {e:?}"))
}

/// [`ok`] with the description built only on failure, so that the loop formats no message at
/// a communication step that succeeds.
fn ok_at<T, E: std::fmt::Debug>(r: Result<T, E>, what: &str, t: f64) -> Result<T, String> {
    r.map_err(|e| format!("{what} at t = {t}: {e:?}"))
}

/// Sets the parameters `params` (by name) on `inst`: Reals, or Integers and Enumerations
/// (whose values must then be whole numbers).
fn set_params(inst: &mut InstanceCS, fmu: &Fmu, params: &[(String, f64)]) -> Result<(), String> {
    for (name, value) in params {
        if fmu.integers.contains(name) {
            if value.fract() != 0.0 {
                return Err(format!("{name} is an Integer, not {value}"));
            }
            ok(inst.set_integer(&[fmu.vr(name)], &[*value as i32]), name)?;
        } else {
            ok(inst.set_real(&[fmu.vr(name)], &[*value]), name)?;
        }
    }
    Ok(())
}

/// Sets the Integers or Enumerations `params` (by name) on `inst`.
fn set_integers(inst: &mut InstanceCS, fmu: &Fmu, params: &[(String, i32)]) -> Result<(), String> {
    for (name, value) in params {
        ok(inst.set_integer(&[fmu.vr(name)], &[*value]), name)?;
    }
    Ok(())
}

/// The commands at time `t`.
pub fn references(sc: &Scenario, plant: &Fmu, t: f64) -> [f64; 2] {
    Commands::of(plant).at(sc, t)
}

/// The commands' base values, the plant's `V0` and `altitude0` start values, looked up once
/// (by name): the loops need the commands at every communication step.
#[derive(Clone, Copy, Debug)]
pub struct Commands {
    airspeed: f64,
    altitude: f64,
}

impl Commands {
    pub fn of(plant: &Fmu) -> Self {
        Self {
            airspeed: plant.start("V0"),
            altitude: plant.start("altitude0"),
        }
    }

    /// `V_ref`, `altitude_ref` at time `t`: the base values plus the scenario's steps once due.
    pub fn at(&self, sc: &Scenario, t: f64) -> [f64; 2] {
        let v = self.airspeed + if t >= sc.v_step.0 { sc.v_step.1 } else { 0.0 };
        let h = self.altitude
            + if t >= sc.altitude_step.0 {
                sc.altitude_step.1
            } else {
                0.0
            };
        [v, h]
    }
}

/// The plant's Real parameters of the scenario: the perturbed start, then `sc.plant_params`.
fn plant_parameters(sc: &Scenario, plant: &Fmu) -> Vec<(String, f64)> {
    let mut params = vec![
        ("V0".to_owned(), plant.start("V0") + sc.dv0),
        ("alpha0".to_owned(), plant.start("alpha0") + sc.dalpha0),
        ("theta0".to_owned(), plant.start("theta0") + sc.dalpha0),
    ];
    params.extend(sc.plant_params.iter().cloned());
    params
}

/// The plant alone from the scenario's start (its parameters as in [`fly`]) with the controls
/// `u` (featherAmplitude, tailDeflection) held: the open loop the controller is compared with.
/// Columns: `time` and [`MEASURED`].
pub fn open_loop(plant: &Fmu, sc: &Scenario, u: [f64; 2]) -> Result<Trajectory, String> {
    let mut p = ok(plant.import.instantiate_cs("plant", false, true), "plant")?;
    ok(p.setup_experiment(None, 0.0, Some(sc.t_end)), "setup")?;
    set_params(&mut p, plant, &plant_parameters(sc, plant))?;
    set_integers(&mut p, plant, &sc.plant_integers)?;
    ok(p.set_real(&plant.vrs(&CONTROLS), &u), "plant u")?;
    ok(p.enter_initialization_mode(), "init")?;
    ok(p.exit_initialization_mode(), "exit init")?;
    let y_vrs = plant.vrs(&MEASURED);
    let mut columns = vec!["time".to_owned()];
    columns.extend(MEASURED.map(String::from));
    let n = (sc.t_end / sc.h).round() as usize;
    let mut tr = Trajectory::with_capacity(columns, n + 1);
    let mut y = [0.0; 5];
    for k in 0..=n {
        let t = k as f64 * sc.h;
        ok(p.get_real(&y_vrs, &mut y), "plant y")?;
        tr.push_row(std::iter::once(t).chain(y));
        if k < n {
            ok_at(p.do_step(t, sc.h, true), "plant step", t)?;
        }
    }
    ok(p.terminate(), "terminate")?;
    Ok(tr)
}

/// Flies the scenario; `progress(t)` is called every 100 communication steps.
///
/// Columns: `time`, every Real output of the plant, the controls, `theta_ref`, `V_ref`,
/// `altitude_ref`. Row k holds the plant outputs at t_k and the controls the plant receives
/// over [t_k, t_k + h].
pub fn fly(
    plant: &Fmu,
    ctrl: &Fmu,
    sc: &Scenario,
    progress: &mut dyn FnMut(f64),
) -> Result<Trajectory, String> {
    if sc.parallel {
        return fly_parallel(plant, ctrl, sc, progress);
    }
    fly_in(plant, ctrl, None, sc, progress)
}

/// The plant's outputs the Atmosphere samples the wind along, and the wind it returns.
pub const TRACK: [&str; 4] = ["x", "y", "altitude", "V"];
/// The wind: the Atmosphere's outputs, the plant's inputs.
pub const WIND: [&str; 3] = ["wind.north", "wind.east", "wind.down"];

/// An Atmosphere FMU in the loop, with its parameters (by name; Integers and Enumerations as
/// whole numbers).
pub struct Air<'a> {
    pub fmu: &'a Fmu,
    pub params: Vec<(String, f64)>,
}

/// [`fly`] with the Atmosphere FMU `air` giving the plant its wind (serial coupling only).
/// The Atmosphere's outputs have no direct feedthrough, so either coupling reads its wind at
/// t_k from its state and gives it the plant's track at t_k (after the wind is set: the
/// airspeed is relative to that air) before the step. The trajectory has the wind as three
/// more columns.
pub fn fly_in_air(
    plant: &Fmu,
    ctrl: &Fmu,
    air: &Air,
    sc: &Scenario,
    progress: &mut dyn FnMut(f64),
) -> Result<Trajectory, String> {
    if sc.parallel {
        return Err("the Atmosphere is coupled by the serial master only (no --parallel)".into());
    }
    fly_in(plant, ctrl, Some(air), sc, progress)
}

/// The serial master of [`fly`] and [`fly_in_air`].
fn fly_in(
    plant: &Fmu,
    ctrl: &Fmu,
    air: Option<&Air>,
    sc: &Scenario,
    progress: &mut dyn FnMut(f64),
) -> Result<Trajectory, String> {
    let mut p = start_plant(plant, sc)?;
    let mut c = start_controller(ctrl, plant, sc)?;
    let mut a = match air {
        Some(air) => Some(AirLink::start(air, plant, sc)?),
        None => None,
    };
    let y_vrs = plant.vrs(&MEASURED);
    let u_in = plant.vrs(&CONTROLS);
    let cy_in = ctrl.vrs(&MEASURED);
    let cu_out = ctrl.vrs(&CONTROLLER_OUT);
    let ref_vrs = ctrl.vrs(&REFERENCES);
    let all_y = plant.vrs(&plant.real_output_names());

    // Initialization: the controller's measurements are the plant's initial outputs, and the
    // plant starts with the controller's first control.
    if let Some(a) = &mut a {
        ok(a.inst.enter_initialization_mode(), "atmosphere init")?;
    }
    ok(p.enter_initialization_mode(), "plant init")?;
    ok(c.enter_initialization_mode(), "controller init")?;
    // The Atmosphere's initial wind from the plant's initial track (its altitude sets the
    // turbulence's scales), into the plant, and the track relative to that wind back.
    if let Some(a) = &mut a {
        a.track_from(&mut p)?;
        a.couple(&mut p)?;
    }
    let mut y = [0.0; 5];
    ok(p.get_real(&y_vrs, &mut y), "plant y0")?;
    ok(c.set_real(&cy_in, &y), "controller y0")?;
    let mut u = [0.0; 3];
    ok(c.get_real(&cu_out, &mut u), "controller u0")?;
    ok(p.set_real(&u_in, &u[..2]), "plant u0")?;
    ok(p.exit_initialization_mode(), "plant exit init")?;
    ok(c.exit_initialization_mode(), "controller exit init")?;
    if let Some(a) = &mut a {
        ok(a.inst.exit_initialization_mode(), "atmosphere exit init")?;
    }

    let n = (sc.t_end / sc.h).round() as usize;
    let mut columns = trajectory_columns(plant);
    if a.is_some() {
        columns.extend(WIND.map(String::from));
    }
    let mut tr = Trajectory::with_capacity(columns, n + 1);
    let commands = Commands::of(plant);
    let mut all = vec![0.0; all_y.len()];
    let t0 = 0.0;
    let mut t = t0;
    // Jacobi: the values on the connections, from the previous communication point.
    ok(p.get_real(&y_vrs, &mut y), "plant y")?;
    ok(c.get_real(&cu_out, &mut u), "controller u")?;
    for k in 0..=n {
        let refs = commands.at(sc, t);
        ok(c.set_real(&ref_vrs, &refs), "refs")?;
        if let Some(a) = &mut a {
            a.couple(&mut p)?;
        }
        match sc.coupling {
            Coupling::Ordered => {
                ok(p.get_real(&y_vrs, &mut y), "plant y")?;
                ok(c.set_real(&cy_in, &y), "controller y")?;
                ok(c.get_real(&cu_out, &mut u), "controller u")?;
                ok(p.set_real(&u_in, &u[..2]), "plant u")?;
            }
            Coupling::Jacobi => {
                ok(p.set_real(&u_in, &u[..2]), "plant u")?;
                ok(c.set_real(&cy_in, &y), "controller y")?;
            }
        }
        ok(p.get_real(&all_y, &mut all), "plant outputs")?;
        // The controls the plant holds over this step.
        let held = if sc.coupling == Coupling::Ordered {
            [u[0], u[1]]
        } else {
            let mut held = [0.0; 2];
            ok(p.get_real(&u_in, &mut held), "plant u")?;
            held
        };
        let row = trajectory_row(t, &all, held, u[2], refs);
        match &a {
            Some(a) => tr.push_row(row.chain(a.wind)),
            None => tr.push_row(row),
        }
        if k == n {
            break;
        }
        ok_at(p.do_step(t, sc.h, true), "plant step", t)?;
        ok_at(c.do_step(t, sc.h, true), "controller step", t)?;
        if let Some(a) = &mut a {
            ok_at(a.inst.do_step(t, sc.h, true), "atmosphere step", t)?;
        }
        if sc.coupling == Coupling::Jacobi {
            ok(p.get_real(&y_vrs, &mut y), "plant y")?;
            ok(c.get_real(&cu_out, &mut u), "controller u")?;
        }
        // The time of step k + 1 as a product, not a running sum, so it does not drift.
        t = t0 + (k + 1) as f64 * sc.h;
        if (k + 1) % 100 == 0 {
            progress(t);
        }
    }
    ok(p.terminate(), "plant terminate")?;
    ok(c.terminate(), "controller terminate")?;
    if let Some(a) = &mut a {
        ok(a.inst.terminate(), "atmosphere terminate")?;
    }
    Ok(tr)
}

/// The Atmosphere's instance in [`fly_in_air`] and its connections to the plant.
struct AirLink {
    inst: InstanceCS,
    /// Value references: the Atmosphere's wind outputs and track inputs, the plant's.
    wind_out: Vec<u32>,
    track_in: Vec<u32>,
    wind_in: Vec<u32>,
    track_out: Vec<u32>,
    /// The wind last passed to the plant.
    wind: [f64; 3],
}

impl AirLink {
    /// The Atmosphere instantiated with its parameters, before initialization mode.
    fn start(air: &Air, plant: &Fmu, sc: &Scenario) -> Result<Self, String> {
        Ok(AirLink {
            inst: instantiate(air.fmu, "atmosphere", sc, &air.params)?,
            wind_out: air.fmu.vrs(&WIND),
            track_in: air.fmu.vrs(&TRACK),
            wind_in: plant.vrs(&WIND),
            track_out: plant.vrs(&TRACK),
            wind: [0.0; 3],
        })
    }

    /// The plant's track now into the Atmosphere (for its next step).
    fn track_from(&mut self, p: &mut InstanceCS) -> Result<(), String> {
        let mut track = [0.0; 4];
        ok(p.get_real(&self.track_out, &mut track), "plant track")?;
        ok(
            self.inst.set_real(&self.track_in, &track),
            "atmosphere track",
        )?;
        Ok(())
    }

    /// The wind now into the plant, then the plant's track (relative to that wind) back.
    fn couple(&mut self, p: &mut InstanceCS) -> Result<(), String> {
        ok(
            self.inst.get_real(&self.wind_out, &mut self.wind),
            "atmosphere wind",
        )?;
        ok(p.set_real(&self.wind_in, &self.wind), "plant wind")?;
        self.track_from(p)
    }
}

/// The controller outputs the master reads: the controls and the commanded pitch.
const CONTROLLER_OUT: [&str; 3] = ["featherAmplitude", "tailDeflection", "theta_ref"];
/// The commands.
const REFERENCES: [&str; 2] = ["V_ref", "altitude_ref"];

impl Fmu {
    fn real_output_names(&self) -> Vec<&str> {
        self.real_outputs.iter().map(String::as_str).collect()
    }
}

/// The columns of [`fly`]'s trajectory.
fn trajectory_columns(plant: &Fmu) -> Vec<String> {
    let mut columns = vec!["time".to_owned()];
    columns.extend(plant.real_outputs.iter().cloned());
    columns.extend(
        [
            "featherAmplitude",
            "tailDeflection",
            "theta_ref",
            "V_ref",
            "altitude_ref",
        ]
        .map(String::from),
    );
    columns
}

/// One row of [`fly`]'s trajectory, in the order of [`trajectory_columns`]: the time, every
/// Real output of the plant, the controls the plant holds over the step, theta_ref and the
/// commands.
fn trajectory_row<'a>(
    t: f64,
    outputs: &'a [f64],
    held: [f64; 2],
    theta_ref: f64,
    refs: [f64; 2],
) -> impl Iterator<Item = f64> + 'a {
    std::iter::once(t)
        .chain(outputs.iter().copied())
        .chain(held)
        .chain([theta_ref])
        .chain(refs)
}

/// The plant instantiated with the scenario's parameters, before initialization mode.
fn start_plant(plant: &Fmu, sc: &Scenario) -> Result<InstanceCS, String> {
    let mut p = instantiate(plant, "plant", sc, &plant_parameters(sc, plant))?;
    set_integers(&mut p, plant, &sc.plant_integers)?;
    Ok(p)
}

/// An instance `name` of `fmu` for the scenario's time span with the parameters `params`,
/// before initialization mode.
fn instantiate(
    fmu: &Fmu,
    name: &str,
    sc: &Scenario,
    params: &[(String, f64)],
) -> Result<InstanceCS, String> {
    let mut inst = ok(fmu.import.instantiate_cs(name, false, true), name)?;
    ok(
        inst.setup_experiment(None, 0.0, Some(sc.t_end)),
        &format!("{name} setup"),
    )?;
    set_params(&mut inst, fmu, params)?;
    Ok(inst)
}

/// The controller instantiated with the scenario's parameters and its commands at t = 0,
/// before initialization mode.
fn start_controller(ctrl: &Fmu, plant: &Fmu, sc: &Scenario) -> Result<InstanceCS, String> {
    let mut c = instantiate(ctrl, "controller", sc, &sc.controller_params)?;
    ok(
        c.set_real(&ctrl.vrs(&REFERENCES), &references(sc, plant, 0.0)),
        "refs",
    )?;
    Ok(c)
}

/// What the plant's thread hands back after each communication point of [`fly_parallel`].
struct PlantReport {
    /// Every Real output at t_k, after the controls of step k were set.
    all: Vec<f64>,
    /// The controls the plant holds over [t_k, t_k + h].
    held: [f64; 2],
    /// The measurements at t_k + h (after the step), for the controller's next step.
    y: [f64; 5],
}

/// Waits for the next message on `rx`: spinning for up to [`SPIN`] (a communication step of
/// either FMU takes microseconds, less than a thread's wake-up from a blocking wait), then
/// blocking (the other side initializing, or a machine with more runnable threads than
/// cores, where spinning would only keep the other thread from its core).
fn recv_spin<T>(rx: &std::sync::mpsc::Receiver<T>, what: &str) -> Result<T, String> {
    use std::sync::mpsc::TryRecvError;
    let start = std::time::Instant::now();
    loop {
        for _ in 0..64 {
            match rx.try_recv() {
                Ok(m) => return Ok(m),
                Err(TryRecvError::Disconnected) => {
                    return Err(format!("{what}: the other thread stopped"))
                }
                Err(TryRecvError::Empty) => std::hint::spin_loop(),
            }
        }
        if start.elapsed() > SPIN {
            return rx
                .recv()
                .map_err(|_| format!("{what}: the other thread stopped"));
        }
    }
}

/// How long [`recv_spin`] spins before it blocks.
const SPIN: std::time::Duration = std::time::Duration::from_micros(50);

/// [`fly`] with [`Scenario::parallel`]: `Jacobi`, the plant stepping on a scoped
/// thread of its own while the controller steps on the caller's. The plant's instance is created, used and
/// freed on its thread. The controller's model is built while the plant warms up: its
/// outputs are read once in initialization mode before it has the plant's first measurements
/// (a read the FMI standard allows; the controller caches the model, which depends only on
/// its parameters). Every other FMU call of each instance is the one the serial [`fly`] makes,
/// in the same order, so the trajectory is the same bit for bit.
pub fn fly_parallel(
    plant: &Fmu,
    ctrl: &Fmu,
    sc: &Scenario,
    progress: &mut dyn FnMut(f64),
) -> Result<Trajectory, String> {
    use std::sync::mpsc::channel;
    if sc.coupling == Coupling::Ordered {
        return Err(
            "the ordered coupling cannot step the FMUs in parallel: each step of the \
                    plant needs the controller's output of the same instant; use the Jacobi \
                    coupling"
                .into(),
        );
    }
    let n = (sc.t_end / sc.h).round() as usize;
    let h = sc.h;
    // Main → plant: the controls of each step and the buffer of the plant's outputs, handed
    // back and forth so that no step allocates on one thread what the other frees (None: stop).
    let (to_plant, plant_rx) = channel::<Option<([f64; 2], Vec<f64>)>>();
    let (plant_tx, from_plant) = channel::<Result<PlantReport, String>>();
    let (y0_tx, y0_rx) = channel::<Result<[f64; 5], String>>();
    std::thread::scope(|scope| {
        let worker = scope.spawn(move || -> Result<(), String> {
            let run = || -> Result<(), String> {
                let mut p = start_plant(plant, sc)?;
                let y_vrs = plant.vrs(&MEASURED);
                let u_in = plant.vrs(&CONTROLS);
                let all_y = plant.vrs(&plant.real_output_names());
                let mut y = [0.0; 5];
                ok(p.enter_initialization_mode(), "plant init")?;
                ok(p.get_real(&y_vrs, &mut y), "plant y0")?;
                y0_tx
                    .send(Ok(y))
                    .map_err(|_| "the controller's thread stopped")?;
                // The first controls, then the Jacobi loop's.
                let mut first = true;
                let mut k = 0usize;
                // A closed channel is a stop too: the controller's thread failed, and its error
                // is the one to report.
                while let Some((u, mut all)) = recv_spin(&plant_rx, "plant").ok().flatten() {
                    ok(p.set_real(&u_in, &u), "plant u")?;
                    if first {
                        first = false;
                        ok(p.exit_initialization_mode(), "plant exit init")?;
                        ok(p.get_real(&y_vrs, &mut y), "plant y")?;
                        plant_tx
                            .send(Ok(PlantReport { all, held: u, y }))
                            .map_err(|_| "the controller's thread stopped")?;
                        continue;
                    }
                    let t = k as f64 * h;
                    all.resize(all_y.len(), 0.0);
                    let mut report = PlantReport {
                        all,
                        held: [0.0; 2],
                        y,
                    };
                    ok(p.get_real(&all_y, &mut report.all), "plant outputs")?;
                    ok(p.get_real(&u_in, &mut report.held), "plant u")?;
                    if k < n {
                        ok_at(p.do_step(t, h, true), "plant step", t)?;
                        ok(p.get_real(&y_vrs, &mut report.y), "plant y")?;
                    }
                    y = report.y;
                    k += 1;
                    plant_tx
                        .send(Ok(report))
                        .map_err(|_| "the controller's thread stopped")?;
                }
                ok(p.terminate(), "plant terminate").map(|_| ())
            };
            let r = run();
            if let Err(e) = &r {
                // Wake the controller's thread whatever it waits for.
                let _ = y0_tx.send(Err(e.clone()));
                let _ = plant_tx.send(Err(e.clone()));
            }
            r
        });
        let mut control = || -> Result<Trajectory, String> {
            let mut c = start_controller(ctrl, plant, sc)?;
            let cy_in = ctrl.vrs(&MEASURED);
            let cu_out = ctrl.vrs(&CONTROLLER_OUT);
            let ref_vrs = ctrl.vrs(&REFERENCES);
            let mut u = [0.0; 3];
            ok(c.enter_initialization_mode(), "controller init")?;
            // Builds the model while the plant warms up (the doc comment).
            ok(c.get_real(&cu_out, &mut u), "controller u (model)")?;
            let mut y = recv_spin(&y0_rx, "controller")??;
            ok(c.set_real(&cy_in, &y), "controller y0")?;
            ok(c.get_real(&cu_out, &mut u), "controller u0")?;
            to_plant
                .send(Some(([u[0], u[1]], Vec::new())))
                .map_err(|_| "the plant's thread stopped")?;
            ok(c.exit_initialization_mode(), "controller exit init")?;
            let first = recv_spin(&from_plant, "controller")??;
            let mut buffer = first.all;
            y = first.y;
            ok(c.get_real(&cu_out, &mut u), "controller u")?;
            let mut tr = Trajectory::with_capacity(trajectory_columns(plant), n + 1);
            let commands = Commands::of(plant);
            for k in 0..=n {
                let t = k as f64 * h;
                let refs = commands.at(sc, t);
                ok(c.set_real(&ref_vrs, &refs), "refs")?;
                to_plant
                    .send(Some(([u[0], u[1]], std::mem::take(&mut buffer))))
                    .map_err(|_| "the plant's thread stopped")?;
                ok(c.set_real(&cy_in, &y), "controller y")?;
                let theta_ref = u[2];
                if k < n {
                    ok_at(c.do_step(t, h, true), "controller step", t)?;
                    ok(c.get_real(&cu_out, &mut u), "controller u")?;
                }
                let report = recv_spin(&from_plant, "controller")??;
                tr.push_row(trajectory_row(t, &report.all, report.held, theta_ref, refs));
                y = report.y;
                buffer = report.all;
                if (k + 1) % 100 == 0 && k < n {
                    progress((k + 1) as f64 * h);
                }
            }
            to_plant
                .send(None)
                .map_err(|_| "the plant's thread stopped")?;
            ok(c.terminate(), "controller terminate")?;
            Ok(tr)
        };
        let result = control();
        // On the controller's failure the plant's thread sees its channel close and stops.
        drop(to_plant);
        let plant_result = worker
            .join()
            .map_err(|_| "the plant's thread panicked".to_owned())?;
        match (result, plant_result) {
            (Ok(tr), Ok(())) => Ok(tr),
            // The plant's error is the cause when both failed.
            (_, Err(e)) => Err(e),
            (Err(e), Ok(())) => Err(e),
        }
    })
}

/// Runs the plant alone for `t_end` at step `h` with its start inputs and the parameters
/// `params` (the benchmark's baseline).
pub fn plant_alone(
    plant: &Fmu,
    params: &[(String, f64)],
    t_end: f64,
    h: f64,
) -> Result<(), String> {
    let mut p = ok(plant.import.instantiate_cs("plant", false, true), "plant")?;
    ok(p.setup_experiment(None, 0.0, Some(t_end)), "setup")?;
    set_params(&mut p, plant, params)?;
    ok(p.enter_initialization_mode(), "init")?;
    ok(p.exit_initialization_mode(), "exit init")?;
    let y_vrs = plant.vrs(&MEASURED);
    let mut y = [0.0; 5];
    let n = (t_end / h).round() as usize;
    for k in 0..n {
        ok(p.do_step(k as f64 * h, h, true), "step")?;
        ok(p.get_real(&y_vrs, &mut y), "get")?;
    }
    ok(p.terminate(), "terminate")?;
    Ok(())
}

/// Whether the plant FMU still is the placeholder without flight physics: stepped alone for a
/// tenth of a second from its defaults (free flight, gravity on), a real plant moves and
/// reports loads; the placeholder holds its state and reports zero loads.
pub fn plant_is_placeholder(plant: &Fmu) -> Result<bool, String> {
    let mut p = ok(plant.import.instantiate_cs("probe", false, true), "probe")?;
    ok(p.setup_experiment(None, 0.0, None), "setup")?;
    ok(p.enter_initialization_mode(), "init")?;
    ok(p.exit_initialization_mode(), "exit init")?;
    let names = ["V", "alpha", "theta", "altitude", "Fx", "Fz", "My"];
    let vrs = plant.vrs(&names);
    let mut before = [0.0; 7];
    ok(p.get_real(&vrs, &mut before), "get")?;
    let h = 1e-3;
    for k in 0..100 {
        ok(p.do_step(k as f64 * h, h, true), "step")?;
    }
    let mut after = [0.0; 7];
    ok(p.get_real(&vrs, &mut after), "get")?;
    let state_held = before[..4] == after[..4];
    let no_loads = after[4..].iter().all(|&x| x == 0.0);
    Ok(state_held && no_loads)
}
