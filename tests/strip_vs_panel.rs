//! The strip theory against vortex lattices: the rectangular wing's steady lift slope against
//! two steady vortex-lattice solutions (reference data), and the flapping pair's cycle-mean lift
//! and first harmonic against the project's unsteady panel method and PteraSoftware's
//! free-wake history (`tests/reference/ptera/`).
//!
//! `cargo test --release --test strip_vs_panel -- --nocapture` prints every comparison.

use animalopter::aero::lifting_line::rectangular_lift_slope;
use animalopter::aero::panel::{PanelConfig, PanelSolver};
use animalopter::aero::polar::SectionModel;
use animalopter::aero::strip::{first_harmonic, StripModel, StripParams, StripTheory, WindTunnel};
use animalopter::aero::BodyMotion;
use animalopter::kinematics::WingKinematics;
use animalopter_test_kit::reference::Table;

/// The paper's wind-tunnel case as PteraSoftware ran it (`tests/reference/README.md`): 5 Hz,
/// ±20° flapping, 10° incidence about the leading edge, no feathering motion, body fixed with
/// the stream along body x; `span` per wing (the paper's 0.2 m, chord 0.08 m) and the root
/// offset `gap` of each wing's pivot from the plane of symmetry (the paper's 1 mm).
fn tunnel_case(span: f64, gap: f64) -> WingKinematics<f64> {
    WingKinematics {
        feather_mean: 10f64.to_radians(),
        feather_amplitude: 0.0,
        feather_axis: 0.0,
        span,
        root_offset: gap,
        ..WingKinematics::paper()
    }
}

/// Cycle mean and complex first harmonic (c₁: CL ≈ mean + Re(c₁e^{iωt})) of CL.
#[derive(Clone, Copy, Debug)]
struct CycleStats {
    mean: f64,
    h1: (f64, f64),
}

impl CycleStats {
    fn of(t: &[f64], cl: &[f64], omega: f64) -> Self {
        let (mean, h1) = first_harmonic(t, cl, omega);
        Self { mean, h1 }
    }

    fn amplitude(&self) -> f64 {
        self.h1.0.hypot(self.h1.1)
    }

    /// Phase of the first harmonic (deg): 180° is in phase with the plunge velocity, against
    /// which a quasi-steady lift acts (flapping δ = δ0 sin ωt, the wing's upwash ∝ −cos ωt).
    fn phase_deg(&self) -> f64 {
        self.h1.1.atan2(self.h1.0).to_degrees()
    }

    /// The first harmonic's part in phase with the plunge velocity: −Re c₁.
    fn plunge_part(&self) -> f64 {
        -self.h1.0
    }

    /// The first harmonic's part in phase with the flap angle δ itself: Im c₁ (CL ≈ mean +
    /// Re c₁ cos ωt − Im c₁ sin ωt, so a positive part lifts less with the wings up).
    fn flap_angle_part(&self) -> f64 {
        self.h1.1
    }
}

/// The inviscid strip theory `model` (Clark Y mean line, the rest of `StripParams::new`), the
/// last of 8 cycles at 400 RK4 steps per cycle: the lag states have long forgotten their start.
fn strip_model(kin: &WingKinematics<f64>, v: f64, model: StripModel) -> CycleStats {
    let mut p = StripParams::new(&kin.wing(), SectionModel::clark_y().unwrap());
    p.viscous = false;
    p.model = model;
    let wt = WindTunnel {
        theory: StripTheory::new(p).unwrap(),
        kin: *kin,
        v0: v,
        alpha0: 0.0,
    };
    let r = wt.run(8, 400);
    let n = 400;
    let from = r.t.len() - 1 - n;
    let cl: Vec<f64> = r.coefficients[from..from + n]
        .iter()
        .map(|c| c.cl)
        .collect();
    CycleStats::of(&r.t[from..from + n], &cl, kin.omega())
}

/// The rectangular model, the one compared here.
fn strip(kin: &WingKinematics<f64>, v: f64) -> CycleStats {
    strip_model(kin, v, StripModel::Rectangular)
}

/// The panel method on PteraSoftware's lattice (4 chordwise panels, 12 spanwise per 0.2 m of
/// span) and time step (a wake row per chordwise panel), the Clark Y mean line, the 4th cycle
/// from an impulsive start. Wake convected with the stream, kept 2 cycles (at least 13 spans
/// behind the wing at 8 m/s: its oldest rows induce nothing measurable), mirrored. The free
/// wake changes the cycle means by less than 1.5 % here (PteraSoftware's free and prescribed
/// histories, `tests/panel_method.rs`) and costs far more.
fn panel(kin: &WingKinematics<f64>, v: f64) -> CycleStats {
    let mut cfg = PanelConfig::reference();
    cfg.spanwise = (12.0 * kin.span / 0.2).round() as usize;
    cfg.steps_per_cycle = (kin.period() * v * cfg.chordwise as f64 / kin.chord).round() as usize;
    cfg.free_wake = false;
    cfg.wake_cycles = 2;
    let n = cfg.steps_per_cycle;
    let body = BodyMotion::wind_tunnel(v, 0.0);
    let mut s = PanelSolver::new(cfg, *kin, 0.0);
    let (mut t, mut cl) = (vec![], vec![]);
    for _ in 0..4 * n {
        let l = s.step(&body);
        t.push(l.time);
        cl.push(s.coefficients(&l.total(), &body).cl);
    }
    CycleStats::of(&t[3 * n..], &cl[3 * n..], kin.omega())
}

fn print(what: &str, strip: CycleStats, panel: CycleStats) {
    println!(
        "{what}: CL mean {:.4} vs {:.4} ({:+.1} %); first harmonic {:.4} vs {:.4} ({:+.1} %), \
         phase {:.1} vs {:.1} deg; plunge-velocity part {:.4} vs {:.4} ({:+.1} %), flap-angle \
         part {:.4} vs {:.4}",
        strip.mean,
        panel.mean,
        100.0 * (strip.mean / panel.mean - 1.0),
        strip.amplitude(),
        panel.amplitude(),
        100.0 * (strip.amplitude() / panel.amplitude() - 1.0),
        strip.phase_deg(),
        panel.phase_deg(),
        strip.plunge_part(),
        panel.plunge_part(),
        100.0 * (strip.plunge_part() / panel.plunge_part() - 1.0),
        strip.flap_angle_part(),
        panel.flap_angle_part(),
    );
}

/// Asserts the agreement: mean CL within 5 %, the first harmonic's part in phase with the
/// plunge velocity within 10 %. Why these suffice and are not loose: the two methods share
/// nothing but the geometry and the mean line; what separates them is the strip theory's
/// approximations (no spanwise flow, the steady loading's spanwise shape on the unsteady part,
/// a lag fitted to elliptic wings), each worth a few percent. The finite-span model that this
/// agreement rests on was not fitted to it: it is Weissinger's lifting line of the rectangular
/// wing (checked on its own against steady lattices below) and DeLaurier's finite-span lag.
/// Why not the whole first harmonic: the panel method's has a second part, in phase with the
/// flap angle, that comes from the root gap (`first_harmonic_agrees_where_the_root_gap_stays_open`),
/// which the strip theory does not model.
fn assert_agree(what: &str, strip: CycleStats, panel: CycleStats) {
    print(what, strip, panel);
    let dm = strip.mean / panel.mean - 1.0;
    let dp = strip.plunge_part() / panel.plunge_part() - 1.0;
    assert!(
        dm.abs() < 0.05,
        "{what}: mean CL off by {:.1} %",
        100.0 * dm
    );
    assert!(
        dp.abs() < 0.10,
        "{what}: plunge part off by {:.1} %",
        100.0 * dp
    );
}

#[test]
fn flapping_pair_agrees_with_the_panel_method_at_the_papers_speeds() {
    let kin = tunnel_case(0.2, 0.001);
    for v in [8.0, 12.0, 14.0, 16.0] {
        let p = panel(&kin, v);
        assert_agree(&format!("V {v:4.1} m/s"), strip(&kin, v), p);
        // The classical model (elliptic wing, the plant's default) lifts 13 % more.
        let classical = strip_model(&kin, v, StripModel::Classical);
        let d = classical.mean / p.mean - 1.0;
        println!(
            "   classical model: CL mean {:.4} ({:+.1} %)",
            classical.mean,
            100.0 * d
        );
        assert!(d > 0.10, "classical {d}");
    }
}

#[test]
fn agreement_holds_for_a_wing_of_one_and_a_half_times_the_span() {
    // Aspect ratio 7.5 instead of 5: the strip theory's factor follows from the planform and
    // is not tuned to the paper's wing.
    let kin = tunnel_case(0.3, 0.001);
    for v in [8.0, 16.0] {
        assert_agree(
            &format!("span 0.3 m, V {v:4.1} m/s"),
            strip(&kin, v),
            panel(&kin, v),
        );
    }
}

#[test]
fn flapping_pair_agrees_with_pterasoftware_at_8_m_s() {
    // PteraSoftware 5.1.0's free-wake history of the same case, whole wake, its last cycle.
    let h = Table::read("ptera/hist_V8_pitch0_inc10_clarky_free_c4s12.csv");
    let (t, cl) = (h.column("t_s"), h.column("CL"));
    let kin = tunnel_case(0.2, 0.001);
    let n = (kin.period() / (t[1] - t[0])).round() as usize;
    let from = t.len() - 1 - n;
    let reference = CycleStats::of(&t[from..from + n], &cl[from..from + n], kin.omega());
    assert_agree("PteraSoftware, V 8 m/s", strip(&kin, 8.0), reference);
}

#[test]
fn first_harmonic_agrees_where_the_root_gap_stays_open() {
    // With the 1 mm root offset, the root chord's trailing edge (14 mm below the flapping axis
    // at 10° incidence about the leading edge) swings 4.8 mm towards the plane of symmetry and
    // away from it over a stroke: the gap between the wing roots closes (the roots
    // interpenetrate) with the wings down and opens to 12 mm with them up, and a panel
    // method's lift depends strongly on that gap (PteraSoftware's steady lattice: 10 % less
    // lift with a 1 mm offset than with none, `tests/reference/ptera/steady_ref.csv`). That
    // puts a part in phase with the flap angle into the panel method's first harmonic,
    // 25-50 % of its amplitude. With a 20 mm offset the gap never closes and that part all
    // but vanishes; then the whole first harmonic, amplitude and phase, agrees with the strip
    // theory's (which has no gap: it models the pair as one wing, and its harmonic is in phase
    // with the plunge velocity). The means differ there (a 40 mm gap costs the pair a sixth of
    // its lift) and are not compared.
    let reference_gap = panel(&tunnel_case(0.2, 0.001), 16.0);
    assert!(reference_gap.flap_angle_part() > 0.25 * reference_gap.amplitude());
    for v in [8.0, 16.0] {
        let kin = tunnel_case(0.2, 0.02);
        let (s, p) = (strip(&kin, v), panel(&kin, v));
        print(&format!("root offset 20 mm, V {v:4.1} m/s"), s, p);
        assert!(p.flap_angle_part().abs() < 0.05 * p.amplitude());
        let diff = (s.h1.0 - p.h1.0).hypot(s.h1.1 - p.h1.1) / p.amplitude();
        println!(
            "   |c1 strip - c1 panel| / |c1 panel| = {:.1} %",
            100.0 * diff
        );
        assert!(diff < 0.10);
    }
}

#[test]
fn rectangular_lift_slope_matches_steady_vortex_lattices() {
    // The strip theory's finite-span model rests on Weissinger's lift slope of the flat
    // rectangular wing (aspect ratio 5: the pair without its root gap). Two steady
    // vortex-lattice solutions of that wing on their finest lattices: SHARPy's UVLM (10 × 32
    // panels, 5°) and PteraSoftware's ring VLM (NACA 0012 mean line, i.e. flat, 10 × 30, 5°,
    // no root gap). Both still fall by 1-2 % from one lattice to the next finer one
    // (4 × 12 → 6 × 16 → 10 × 30 or 32), towards the single-line value: tolerance 3 %.
    let weissinger = rectangular_lift_slope(5.0);
    let sharpy = Table::read("sharpy/sharpy_static_results.csv");
    let ptera = Table::read("ptera/steady_ref.csv");
    let five = 5f64.to_radians();
    let mut lattices = vec![];
    for r in &sharpy.rows {
        if sharpy.value(r, "M") == 10.0 && sharpy.value(r, "alpha_deg") == 5.0 {
            lattices.push(("SHARPy UVLM 10 x 32", sharpy.value(r, "CL") / five));
        }
    }
    for r in &ptera.rows {
        if ptera.value(r, "root_gap_m") == 0.0
            && ptera.text(r, "airfoil") == "naca0012"
            && ptera.value(r, "n_chord") == 10.0
            && ptera.value(r, "incidence_deg") == 5.0
        {
            lattices.push(("PteraSoftware VLM 10 x 30", ptera.value(r, "CL") / five));
        }
    }
    assert_eq!(lattices.len(), 2, "both reference rows present");
    for (name, slope) in lattices {
        let d = weissinger / slope - 1.0;
        println!(
            "lift slope: Weissinger {weissinger:.4} /rad, {name} {slope:.4} ({:+.1} %)",
            100.0 * d
        );
        assert!(d.abs() < 0.03);
    }
}
