//! The command-line contract, run against the real binary.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests fail loudly by design

use std::process::Command;

fn tursiops(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tursiops"))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = tursiops(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}: {out}"))
}

#[test]
fn head_offset_turn_is_settled_left_and_mirrors() {
    let left = json(&["simulate", "--pattern", "III", "--head-deg", "20", "--json"]);
    let right = json(&[
        "simulate",
        "--pattern",
        "III",
        "--head-deg",
        "-20",
        "--json",
    ]);
    assert_eq!(left["settled"], true);
    let (yl, yr) = (
        left["yaw_rate_rad_s"].as_f64().unwrap(),
        right["yaw_rate_rad_s"].as_f64().unwrap(),
    );
    let (rl, rr) = (
        left["radius_m"].as_f64().unwrap(),
        right["radius_m"].as_f64().unwrap(),
    );
    assert!(
        yl > 0.0 && yl.is_finite() && rl.is_finite() && rl > 0.0,
        "{left}"
    );
    assert!(((rl - rr) / rl).abs() < 1e-6, "radius {rl} vs {rr}");
    assert!(((yl + yr) / yl).abs() < 1e-6, "yaw rate {yl} vs {yr}");
    for key in [
        "pattern",
        "pectoral_frequency_hz",
        "head_offset_deg",
        "radius_bl",
        "speed_m_s",
        "transient_s",
        "kinetic_energy_start_j",
        "kinetic_energy_end_j",
    ] {
        assert!(left.get(key).is_some(), "missing {key}");
    }
}

#[test]
fn straight_swimming_does_not_turn() {
    let v = json(&["simulate", "--pattern", "straight", "--json"]);
    assert!(v["yaw_rate_rad_s"].as_f64().unwrap().abs() < 1e-9, "{v}");
    assert!(v["speed_m_s"].as_f64().unwrap() > 0.05);
    assert!(v["radius_m"].is_null());
}

#[test]
fn robot_summary_reports_the_papers_tables() {
    let v = json(&["robot", "--json"]);
    assert!((v["mass_kg"].as_f64().unwrap() - 15.020).abs() < 1e-9);
    let i = &v["inertia_kg_m2"];
    for (k, want) in [0.363, 3.238, 3.266].iter().enumerate() {
        assert!((i[k][k].as_f64().unwrap() - want).abs() < 1e-6);
    }
    let joints = v["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 7);
    let yaw = joints.iter().find(|j| j["name"] == "head_yaw").unwrap();
    assert!((yaw["upper_deg"].as_f64().unwrap() - 40.0).abs() < 1e-6);
    let areas: Vec<f64> = v["surfaces"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["area_m2"].as_f64().unwrap())
        .collect();
    assert_eq!(areas, vec![0.083, 0.020, 0.020]);
}

#[test]
fn csv_output_is_written_with_a_header() {
    let dir = std::env::temp_dir().join(format!("tursiops-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.csv");
    let (code, _, err) = tursiops(&[
        "simulate",
        "--pattern",
        "III",
        "--head-deg",
        "10",
        "--duration",
        "5",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert!(
        lines[0].starts_with("t_s,x_m,y_m,z_m,yaw_rad"),
        "{}",
        lines[0]
    );
    assert_eq!(lines.len(), 502, "5 s at 100 Hz plus t = 0 and the header");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_exits_2_with_one_line() {
    for args in [
        vec!["simulate", "--pattern", "III", "--head-deg", "60"],
        vec!["simulate", "--dt", "0"],
        vec!["simulate", "--dt", "abc"],
        vec!["simulate", "--duration", "-5"],
        vec!["simulate", "--pattern", "VII"],
        vec!["simulate", "--pattern", "I", "--freq", "0"],
        vec!["simulate", "--model", "no/such/model.toml"],
        vec!["robot", "--robot", "no/such/robot.hydro.toml"],
        vec![
            "calibrate",
            "--data",
            "x.toml",
            "--free",
            "a",
            "--method",
            "simplex",
        ],
        vec!["bench", "--repeat", "0"],
        vec![
            "simulate",
            "--pattern",
            "straight",
            "--dt",
            "0.5",
            "--duration",
            "20",
        ],
    ] {
        let (code, out, err) = tursiops(&args);
        assert_eq!(code, 2, "{args:?}: {out} {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("tursiops: error: "), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    let (_, _, err) = tursiops(&[
        "simulate",
        "--model",
        "none",
        "--initial-twist",
        "0,0,0,60,60,0",
        "--six-dof",
        "--dt",
        "0.1",
        "--duration",
        "10",
    ]);
    assert!(
        err.contains("diverged at t = ") && err.contains("try a shorter time step"),
        "{err}"
    );
    let (_, _, err) = tursiops(&["simulate", "--pattern", "III", "--head-deg", "60"]);
    assert!(err.contains("head_yaw") && err.contains("40.000"), "{err}");
}

/// `bench --defaults`: the standard case as `simulate` runs it, at the step the default
/// tolerance picks (coarser than 1 ms), stopped once settled, within the tolerance.
#[test]
fn bench_times_the_defaults() {
    let rows = json(&["bench", "--defaults", "--repeat", "1", "--json"]);
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 1, "{rows:?}");
    let r = &rows[0];
    assert_eq!(r["integrator"], "rk4");
    assert!(
        r["setting"].as_str().unwrap().contains("--tolerance 1e-4"),
        "{r}"
    );
    assert!(r["step_s"].as_f64().unwrap() > 1e-3, "{r}");
    assert!(r["duration_s"].as_f64().unwrap() < 300.0, "{r}");
    assert!(r["estimated_error"].as_f64().unwrap() <= 1e-4, "{r}");
    assert!(r["seconds"].as_f64().unwrap() > 0.0, "{r}");
}

#[test]
fn bench_reports_the_standard_case_per_integrator() {
    let rows = json(&["bench", "--integrator", "euler", "--repeat", "1", "--json"]);
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 1);
    let r = &rows[0];
    assert_eq!(r["integrator"], "euler");
    // 60 s at 1 ms.
    assert_eq!(r["steps"], 60_000);
    let (us, per_s) = (
        r["us_per_step"].as_f64().unwrap(),
        r["steps_per_second"].as_f64().unwrap(),
    );
    assert!(us > 0.0 && us.is_finite(), "{r}");
    assert!((us * 1e-6 * per_s - 1.0).abs() < 1e-9, "{r}");
}

#[test]
fn sweep_is_bitwise_identical_on_one_and_two_threads() {
    let args = |n: &'static str| {
        vec![
            "sweep",
            "--pattern",
            "III",
            "--head-deg",
            "10,20,30,40",
            "--duration",
            "30",
            "--threads",
            n,
            "--json",
        ]
    };
    let (c1, o1, e1) = tursiops(&args("1"));
    let (c2, o2, e2) = tursiops(&args("2"));
    assert_eq!((c1, c2), (0, 0), "{e1} {e2}");
    assert_eq!(o1, o2);
    let v: serde_json::Value = serde_json::from_str(&o1).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 4);
}

#[test]
fn every_pattern_sweep_settles_once_per_value() {
    // 300 s, the default, written out: Pattern II settles only after 120-140 s.
    for args in [
        vec![
            "sweep",
            "--pattern",
            "I",
            "--freq",
            "0.5,1,1.5,2",
            "--duration",
            "300",
            "--json",
        ],
        vec![
            "sweep",
            "--pattern",
            "II",
            "--freq",
            "0.5,1,1.5,2",
            "--duration",
            "300",
            "--json",
        ],
        vec![
            "sweep",
            "--pattern",
            "III",
            "--head-deg",
            "10,20,30,40",
            "--duration",
            "300",
            "--json",
        ],
        vec![
            "sweep",
            "--pattern",
            "IV",
            "--head-deg",
            "30",
            "--freq",
            "0.5,1,1.5,2",
            "--duration",
            "300",
            "--json",
        ],
    ] {
        let v = json(&args);
        let rows = v.as_array().unwrap();
        assert_eq!(rows.len(), 4, "{args:?}");
        for r in rows {
            assert_eq!(r["settled"], true, "{args:?}: {r}");
            assert!(r["yaw_rate_rad_s"].as_f64().unwrap() > 0.0, "{args:?}: {r}");
        }
    }
}

#[test]
fn analyze_of_a_simulated_csv_gives_the_simulated_numbers() {
    let dir = std::env::temp_dir().join(format!("tursiops-analyze-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.csv");
    let sim = json(&[
        "simulate",
        "--pattern",
        "IV",
        "--head-deg",
        "30",
        "--out",
        path.to_str().unwrap(),
        "--json",
    ]);
    let ana = json(&["analyze", "--trajectory", path.to_str().unwrap(), "--json"]);
    for key in [
        "yaw_rate_rad_s",
        "radius_m",
        "radius_bl",
        "speed_m_s",
        "settled",
        "transient_s",
    ] {
        assert_eq!(sim[key], ana[key], "{key}");
    }
    // A plot of it is an SVG.
    let svg = dir.join("run.svg");
    let (code, _, err) = tursiops(&[
        "plot",
        "--trajectory",
        path.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    // Writing over the input is refused.
    let (code, _, err) = tursiops(&[
        "plot",
        "--trajectory",
        path.to_str().unwrap(),
        "--svg",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("refusing to write over an input file"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_fish_robot_turns_by_caudal_offset() {
    let robot = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/fish.hydro.toml");
    let left = json(&[
        "simulate",
        "--robot",
        robot,
        "--caudal-freq",
        "2",
        "--caudal-amp-deg",
        "25",
        "--caudal-bias-deg",
        "-15",
        "--json",
    ]);
    let straight = json(&[
        "simulate",
        "--robot",
        robot,
        "--caudal-freq",
        "2",
        "--caudal-amp-deg",
        "25",
        "--json",
    ]);
    assert!(left["yaw_rate_rad_s"].as_f64().unwrap() > 0.01, "{left}");
    assert!(left["radius_m"].as_f64().unwrap().is_finite());
    assert!(
        straight["yaw_rate_rad_s"].as_f64().unwrap().abs() < 1e-4,
        "{straight}"
    );
}

#[test]
fn a_gait_file_sets_the_pattern() {
    let dir = std::env::temp_dir().join(format!("tursiops-gait-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let gait = dir.join("turn.toml");
    std::fs::write(&gait, "pattern = \"III\"\nhead_offset_deg = 20.0\n").unwrap();
    let from_file = json(&["simulate", "--gait", gait.to_str().unwrap(), "--json"]);
    let from_flags = json(&["simulate", "--pattern", "III", "--head-deg", "20", "--json"]);
    assert_eq!(from_file["yaw_rate_rad_s"], from_flags["yaw_rate_rad_s"]);
    std::fs::write(&gait, "pattern = \"III\"\nhead_offset = 20.0\n").unwrap();
    let (code, _, err) = tursiops(&["simulate", "--gait", gait.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("head_offset") && err.contains("turn.toml"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn compare_explains_each_theory_and_gives_no_radius_to_a_robot_that_does_not_swim() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../");
    let files = [
        "models/paper-quasi-steady",
        "tests/fixtures/models/resistive",
        "models/lighthill",
        "models/lighthill-slender",
        "models/unsteady-foil",
    ];
    let models: Vec<String> = files.iter().map(|n| format!("{root}{n}.toml")).collect();
    let v = json(&[
        "compare",
        "--models",
        &models.join(","),
        "--pattern",
        "III",
        "--head-deg",
        "30",
        "--json",
    ]);
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 5);
    let row = |name: &str| rows.iter().find(|r| r["model"] == name).unwrap();
    let speed = |name: &str| row(name)["speed_m_s"].as_f64().unwrap();
    for r in rows {
        // Every component's mean is three finite numbers.
        let components = r["components"].as_object().unwrap();
        assert!(!components.is_empty(), "{r}");
        for (name, c) in components {
            let c = c.as_array().unwrap();
            assert_eq!(c.len(), 3, "{name}");
            assert!(
                c.iter().all(|x| x.as_f64().unwrap().is_finite()),
                "{name}: {r}"
            );
        }
        assert!(r["validity"].is_array(), "{r}");
    }
    // The resistive fluke pivots about its leading edge: no mean thrust, no swimming, no
    // radius, and the note says why in numbers.
    let resistive = row("resistive");
    assert!(speed("resistive") < 1e-3, "{resistive}");
    assert!(
        resistive["radius_m"].is_null() && resistive["radius_bl"].is_null(),
        "{resistive}"
    );
    assert_eq!(resistive["swims"], false);
    let notes: Vec<&str> = resistive["validity"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    assert!(
        notes.iter().any(|n| n.contains("does not swim")),
        "{notes:?}"
    );
    assert!(
        notes
            .iter()
            .any(|n| n.contains("added-mass force") && n.contains("times its drag")),
        "{notes:?}"
    );
    // The quasi-steady caudal fin beats at a reduced frequency far above 0.05, and says so.
    let qs = row("paper-quasi-steady");
    let k = qs["flow"]["caudal"]["reduced_frequency"].as_f64().unwrap();
    assert!(k > 0.5, "{qs}");
    assert!(
        qs["validity"]
            .as_array()
            .unwrap()
            .iter()
            .any(|n| n.as_str().unwrap().contains(&format!("k = {k:.2}"))),
        "{qs}"
    );
    // Elongated-body theory on a fluke of aspect ratio 3.7 names it.
    // Thin-aerofoil theory is two-dimensional: the fluke's finite span is named.
    for name in ["lighthill", "lighthill-slender", "unsteady-foil"] {
        let r = row(name);
        assert!(
            r["validity"]
                .as_array()
                .unwrap()
                .iter()
                .any(|n| n.as_str().unwrap().contains("aspect ratio 3.70")),
            "{r}"
        );
        assert!(r["radius_m"].as_f64().unwrap() > 0.0, "{r}");
    }
    // On the one hull the two models share, the plate's added mass swims at thin-aerofoil
    // theory's order; slender-body theory's, 4.3 times the plate's, much faster.
    assert!(
        (speed("lighthill") / speed("unsteady-foil") - 1.0).abs() < 0.5,
        "{v}"
    );
    assert!(speed("lighthill-slender") > 1.5 * speed("lighthill"), "{v}");
}

#[test]
fn forces_reports_a_breakdown_that_adds_up() {
    let v = json(&[
        "forces",
        "--joints",
        "head_yaw=30,caudal=10",
        "--rates",
        "caudal=60",
        "--json",
    ]);
    let total: Vec<f64> = v["force_n"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let mut sum = [0.0; 3];
    for c in v["components"].as_array().unwrap() {
        for (k, s) in sum.iter_mut().enumerate() {
            *s += c["force_n"][k].as_f64().unwrap();
        }
    }
    for k in 0..3 {
        assert!((sum[k] - total[k]).abs() < 1e-9, "{v}");
    }
    let names: Vec<&str> = v["components"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["component"].as_str().unwrap())
        .collect();
    for want in [
        "caudal_lift",
        "caudal_drag",
        "caudal_reactive",
        "pectoral_left_lift",
        "head_drag",
        "body_drag",
        "moment_damping",
        "hydrostatics",
    ] {
        assert!(names.contains(&want), "{want} missing from {names:?}");
    }
    let (code, _, err) = tursiops(&["forces", "--joints", "head_yaw=50"]);
    assert_eq!(code, 2);
    assert!(err.contains("head_yaw") && err.contains("40.000"), "{err}");
}

#[test]
fn a_model_file_with_an_unknown_component_is_an_error_naming_it() {
    let dir = std::env::temp_dir().join(format!("tursiops-model-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let m = dir.join("bad.toml");
    std::fs::write(
        &m,
        "name = \"x\"\n[[component]]\ntype = \"vortex-lattice\"\n",
    )
    .unwrap();
    let (code, _, err) = tursiops(&["simulate", "--model", m.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("bad.toml") && err.contains("vortex-lattice"),
        "{err}"
    );
    std::fs::write(&m, "name = \"x\"\n[[component]]\ntype = \"resistive\"\nfin_normal_drag_coefficient = 1.0\nfin_tangential_drag_coefficient = 0.0\nbody_cross_flow_coefficient = 1.0\nbody_axial_friction_coefficient = 0.0\nstrip = 3\n").unwrap();
    let (code, _, err) = tursiops(&["simulate", "--model", m.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("strip"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn runs_are_bitwise_reproducible_and_outputs_atomic() {
    let dir = std::env::temp_dir().join(format!("tursiops-repro-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
    for p in [&a, &b] {
        let (code, _, err) = tursiops(&[
            "simulate",
            "--pattern",
            "IV",
            "--head-deg",
            "25",
            "--freq",
            "1.5",
            "--duration",
            "30",
            "--out",
            p.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
    }
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    // No temporary file is left behind.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A reader that closes its end (`tursiops ... | head -c0`) ends the command quietly with
/// status 0, as command-line tools do: no panic, nothing on stderr.
#[test]
fn a_closed_reader_ends_the_command_quietly() {
    use std::process::Stdio;
    for args in [
        &["simulate", "--duration", "5", "--json"][..],
        &[
            "sweep",
            "--pattern",
            "III",
            "--head-deg",
            "10,20",
            "--duration",
            "5",
        ][..],
        &["forces"][..],
        &["robot", "--json"][..],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_tursiops"))
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the binary runs");
        drop(child.stdout.take());
        let out = child.wait_with_output().expect("it ends");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("tursiops-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A sweep from a cases file streams one row per case in input order; a case that cannot
/// run gives a row with its settings and message, the others complete, and the status is 1.
#[test]
fn a_cases_file_sweep_reports_a_failing_case_in_its_row_and_runs_the_rest() {
    let dir = scratch("cases");
    let csv = dir.join("cases.csv");
    std::fs::write(
        &csv,
        "\u{feff}# three cases, the second beyond the posture joint's limit\npectoral_frequency_hz,pectoral_posture_deg\n0.5,90\n1.0,500\n1.5,90\n",
    )
    .unwrap();
    let (code, out, err) = tursiops(&[
        "sweep",
        "--pattern",
        "I",
        "--cases",
        csv.to_str().unwrap(),
        "--duration",
        "10",
        "--jsonl",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("1 of 3 cases failed"), "{err}");
    let rows: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(rows.len(), 3, "{out}");
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r["case"], i, "{r}");
    }
    assert!(
        rows[0]["yaw_rate_rad_s"].as_f64().unwrap() > 0.0,
        "{}",
        rows[0]
    );
    assert!(
        rows[2]["yaw_rate_rad_s"].as_f64().unwrap() > 0.0,
        "{}",
        rows[2]
    );
    assert_eq!(rows[1]["settings"]["pectoral_posture_deg"], 500.0);
    let msg = rows[1]["error"].as_str().unwrap();
    assert!(msg.contains("line 4") && msg.contains("limit"), "{msg}");
    assert_eq!(rows[1]["pectoral_frequency_hz"], 1.0);
    // The same sweep as one JSON array, and from a TOML cases file.
    let toml = dir.join("cases.toml");
    std::fs::write(
        &toml,
        "[[case]]\npectoral_frequency_hz = 0.5\n[[case]]\npectoral_frequency_hz = 1.0\npectoral_posture_deg = 500\n[[case]]\npectoral_frequency_hz = 1.5\n",
    )
    .unwrap();
    let (code, out, err) = tursiops(&[
        "sweep",
        "--pattern",
        "I",
        "--cases",
        toml.to_str().unwrap(),
        "--duration",
        "10",
        "--json",
    ]);
    assert_eq!(code, 1, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let arr = v.as_array().unwrap();
    assert_eq!(arr.len(), 3);
    assert_eq!(arr[0]["yaw_rate_rad_s"], rows[0]["yaw_rate_rad_s"]);
    assert!(
        arr[1]["error"].as_str().unwrap().contains("case 2"),
        "{}",
        arr[1]
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Sweeping a setting the pattern does not use says so.
#[test]
fn sweeping_a_setting_the_pattern_ignores_warns() {
    let (code, _, err) = tursiops(&[
        "sweep",
        "--pattern",
        "III",
        "--freq",
        "0.5,1",
        "--duration",
        "3",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("does not move the fins"), "{err}");
}

/// `--out` onto a link or a named pipe refuses before the run and leaves it as it was.
#[test]
fn output_onto_a_link_or_a_pipe_leaves_it_alone() {
    let dir = scratch("links");
    let target = dir.join("target.csv");
    std::fs::write(&target, "kept\n").unwrap();
    let link = dir.join("link.csv");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let fifo = dir.join("pipe.csv");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    for (path, kind) in [(&link, "symbolic link"), (&fifo, "named pipe")] {
        let (code, _, err) = tursiops(&[
            "simulate",
            "--duration",
            "2",
            "--out",
            path.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(kind), "{err}");
    }
    let meta = std::fs::symlink_metadata(&link).unwrap();
    assert!(meta.file_type().is_symlink());
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "kept\n");
    use std::os::unix::fs::FileTypeExt;
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Links and pipes planted where a temporary output would once have been named
/// (`.<target>.tmp<pid>`, predictable) catch nothing: the temporary is created
/// exclusively under an unpredictable name, and every other file stays as it was.
#[test]
fn planted_links_and_pipes_do_not_catch_the_temporary_output() {
    use std::os::unix::fs::FileTypeExt;
    let dir = scratch("planted");
    let precious = dir.join("precious.txt");
    std::fs::write(&precious, "kept\n").unwrap();
    for (plant, out) in [
        ("ln -s precious.txt .victim.csv.tmp$$", "victim.csv"),
        ("mkfifo .pipe.csv.tmp$$", "pipe.csv"),
    ] {
        let script = format!(
            "cd '{}' && {plant} && exec '{}' simulate --duration 3 --out {out}",
            dir.display(),
            env!("CARGO_BIN_EXE_tursiops")
        );
        let status = Command::new("sh")
            .args(["-c", &script])
            .stdout(std::process::Stdio::null())
            .status()
            .unwrap();
        assert!(status.success(), "{plant}");
        let written = std::fs::symlink_metadata(dir.join(out)).unwrap();
        assert!(written.file_type().is_file(), "{out} is not a regular file");
        assert!(
            std::fs::read_to_string(dir.join(out))
                .unwrap()
                .starts_with('#')
        );
    }
    assert_eq!(std::fs::read_to_string(&precious).unwrap(), "kept\n");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(Result::ok)
        .map(|e| {
            let name = e.file_name().to_string_lossy().to_string();
            let kind = e.file_type().unwrap();
            if name.starts_with(".victim") {
                assert!(kind.is_symlink());
            }
            if name.starts_with(".pipe") {
                assert!(kind.is_fifo());
            }
            name
        })
        .collect();
    names.sort();
    // The plants, the outputs and nothing else (no temporary left behind).
    assert_eq!(names.len(), 5, "{names:?}");
    assert!(
        !names.iter().any(|n| n.ends_with(".tursiops-partial")),
        "{names:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A read-only output is refused before the run unless `--force`, and a replaced file
/// keeps its mode.
#[test]
fn a_read_only_output_needs_force_and_a_replaced_file_keeps_its_mode() {
    use std::os::unix::fs::PermissionsExt;
    let dir = scratch("modes");
    let out = dir.join("run.csv");
    let path = out.to_str().unwrap();
    std::fs::write(&out, "old\n").unwrap();
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o444)).unwrap();
    let (code, _, err) = tursiops(&["simulate", "--duration", "3", "--out", path]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("read-only") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old\n");
    let (code, _, err) = tursiops(&["simulate", "--duration", "3", "--out", path, "--force"]);
    assert_eq!(code, 0, "{err}");
    let mode = |p: &std::path::Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode(&out), 0o444);
    assert!(std::fs::read_to_string(&out).unwrap().starts_with('#'));
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o640)).unwrap();
    let (code, _, err) = tursiops(&["simulate", "--duration", "3", "--out", path]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(mode(&out), 0o640);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// An output in a folder that cannot be written is refused before the run, not after it.
#[test]
fn an_unwritable_output_folder_is_refused_before_the_run() {
    use std::os::unix::fs::PermissionsExt;
    let dir = scratch("unwritable");
    let locked = dir.join("locked");
    std::fs::create_dir(&locked).unwrap();
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o555)).unwrap();
    // A user whom permissions do not bind (root) can write there anyway: nothing to test.
    let probe = locked.join("probe");
    if std::fs::write(&probe, "").is_ok() {
        std::fs::remove_file(&probe).unwrap();
    } else {
        let out = locked.join("fit.toml");
        let start = std::time::Instant::now();
        let (code, _, err) = tursiops(&[
            "simulate",
            "--duration",
            "3000",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("cannot write in folder"), "{err}");
        // Refused before 3000 s of swimming were simulated.
        assert!(start.elapsed().as_secs() < 5);
    }
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o755)).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A signal during the run or the write leaves neither the output nor a temporary file.
#[test]
fn a_terminated_run_leaves_no_temporary_file() {
    use std::process::Stdio;
    let dir = scratch("sigterm");
    let out = dir.join("run.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_tursiops"))
        .args([
            "simulate",
            "--integrator",
            "euler",
            "--duration",
            "600",
            "--out",
            out.to_str().unwrap(),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait for the temporary file (the run is over and the write has begun), or give up
    // and terminate during the run.
    let start = std::time::Instant::now();
    let temporary = || {
        std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(Result::ok)
            .any(|e| {
                e.file_name()
                    .to_string_lossy()
                    .ends_with(".tursiops-partial")
            })
    };
    while !temporary() && start.elapsed().as_secs() < 60 && child.try_wait().unwrap().is_none() {
        std::thread::sleep(std::time::Duration::from_micros(200));
    }
    let _ = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status();
    let status = child.wait().unwrap();
    let left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().to_string())
        .collect();
    if status.success() {
        // It finished before the signal: the output is whole.
        assert_eq!(left, vec!["run.csv".to_string()]);
    } else {
        assert!(left.is_empty(), "{left:?} after {status:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A trajectory saved by a spreadsheet program starts with a UTF-8 byte-order mark.
#[test]
fn analyze_reads_a_csv_that_starts_with_a_byte_order_mark() {
    let dir = scratch("bom");
    let csv = dir.join("bom.csv");
    let mut text = String::from("\u{feff}t_s,x_m,y_m\n");
    for i in 0..=40 {
        let t = f64::from(i) * 0.1;
        text.push_str(&format!("{t},{},0\n", 0.3 * t));
    }
    std::fs::write(&csv, text).unwrap();
    let v = json(&[
        "analyze",
        "--trajectory",
        csv.to_str().unwrap(),
        "--period",
        "1",
        "--json",
    ]);
    assert!((v["speed_m_s"].as_f64().unwrap() - 0.3).abs() < 1e-9, "{v}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A short work-precision run of the semi-implicit Euler's ladder on the standard case.
const EULER_WORK_PRECISION: [&str; 8] = [
    "bench",
    "--work-precision",
    "--integrators",
    "euler",
    "--duration",
    "4",
    "--repeat",
    "1",
];

#[test]
fn work_precision_draws_a_users_rows_beside_its_own_and_refuses_rows_of_another_case() {
    use tursiops::Simulation;
    use tursiops::work_precision::{WorkPrecision, standard_gait};
    // The command's case over `d` seconds.
    let case = |d: f64| {
        move || -> Result<Simulation, tursiops::Error> {
            Ok(Simulation::dolphin()?.gait(standard_gait()).duration_s(d))
        }
    };
    let rows = |d: f64, name: &str| -> String {
        let make = case(d);
        let wp = WorkPrecision::new(&make).unwrap();
        let rungs = wp
            .custom_ladder(name, &[0.02, 0.01], &mut |s| s.run())
            .unwrap();
        rungs.iter().map(|r| wp.json_line(r) + "\n").collect()
    };
    let dir = std::env::temp_dir().join(format!("tursiops-wp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (mine, other, clash) = (
        dir.join("mine.jsonl"),
        dir.join("other.jsonl"),
        dir.join("clash.jsonl"),
    );
    std::fs::write(&mine, rows(4.0, "my-rk4")).unwrap();
    std::fs::write(&other, rows(5.0, "my-rk4")).unwrap();
    std::fs::write(&clash, rows(4.0, "euler")).unwrap();
    let svg = dir.join("wp.svg");
    let with = |extra: &[&str]| -> Vec<String> {
        EULER_WORK_PRECISION
            .iter()
            .chain(extra)
            .map(|s| s.to_string())
            .collect()
    };
    let args = with(&[
        "--json",
        "--add-rows",
        mine.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    let v = json(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let names: Vec<&str> = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["integrator"].as_str().unwrap())
        .collect();
    assert_eq!(
        names.iter().filter(|n| **n == "my-rk4").count(),
        2,
        "{names:?}"
    );
    assert_eq!(
        names.iter().filter(|n| **n == "euler").count(),
        5,
        "{names:?}"
    );
    assert!(v["observed_order"]["my-rk4"].as_f64().is_some(), "{v}");
    assert!(std::fs::read_to_string(&svg).unwrap().contains("my-rk4"));
    for (file, words) in [(&other, "reference"), (&clash, "built-in")] {
        let args = with(&["--add-rows", file.to_str().unwrap()]);
        let (code, _, err) = tursiops(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains(file.to_str().unwrap()) && err.contains(words),
            "{err}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `bench --work-precision` on a case of the user's: the flags set the gait, the case
/// line names it, and swimming straight under Lighthill's slender-body model RK4 shows its
/// order (4.2 over 20 s; a looser bound here over 8 s).
#[test]
fn work_precision_runs_a_users_case_from_flags_and_a_gait_file() {
    let v = json(&[
        "bench",
        "--work-precision",
        "--integrators",
        "rk4",
        "--duration",
        "8",
        "--repeat",
        "1",
        "--model",
        &format!(
            "{}/../../models/lighthill-slender.toml",
            env!("CARGO_MANIFEST_DIR")
        ),
        "--pattern",
        "straight",
        "--json",
    ]);
    let case = v["case"].as_str().unwrap();
    assert!(
        case.contains("Pattern straight") && case.contains("head 0 deg"),
        "{case}"
    );
    let order = v["observed_order"]["rk4"].as_f64().unwrap();
    assert!((3.3..4.7).contains(&order), "{order}: {v}");
    // A gait file, and a flag over it.
    let dir = std::env::temp_dir().join(format!("tursiops-wp-case-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let gait = dir.join("gait.toml");
    std::fs::write(&gait, "pattern = \"III\"\nhead_offset_deg = 20.0\n").unwrap();
    let base: Vec<&str> = EULER_WORK_PRECISION
        .iter()
        .copied()
        .chain(["--json", "--gait", gait.to_str().unwrap()])
        .collect();
    let v = json(&base);
    let case = v["case"].as_str().unwrap();
    assert!(
        case.contains("Pattern III") && case.contains("head 20 deg"),
        "{case}"
    );
    let over: Vec<&str> = base.iter().copied().chain(["--head-deg", "-10"]).collect();
    let v = json(&over);
    assert!(v["case"].as_str().unwrap().contains("head -10 deg"), "{v}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The heading case: 90 deg settles within 3 deg with less than 20 deg of
/// overshoot, and -90 deg mirrors it.
#[test]
fn heading_control_settles_and_mirrors() {
    let left = json(&["simulate", "--heading-deg", "90", "--json"]);
    let right = json(&["simulate", "--heading-deg", "-90", "--json"]);
    let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k}: {v}"));
    assert!(f(&left, "heading_error_deg").abs() < 3.0, "{left}");
    assert!(f(&left, "overshoot_deg") < 20.0, "{left}");
    assert!(f(&left, "surge_m_s") > 0.0, "{left}");
    let (sl, sr) = (f(&left, "settling_time_s"), f(&right, "settling_time_s"));
    assert!((sl - sr).abs() <= 0.01 * sl, "{sl} against {sr}");
    let (ol, or) = (f(&left, "overshoot_deg"), f(&right, "overshoot_deg"));
    assert!((ol - or).abs() <= 0.01 * ol, "{ol} against {or}");
    assert_eq!(left["clipped_commands"], 0);
}

/// `track` swims the square course inside the paper's tank footprint, and its CSV is
/// one `analyze` and `plot --trajectory` read.
#[test]
fn track_reaches_the_square_course_and_writes_a_path_the_other_commands_read() {
    let dir = std::env::temp_dir().join(format!("tursiops-track-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("square.csv");
    let svg = dir.join("square.svg");
    let r = json(&[
        "track",
        "--waypoints",
        "2,0;2,2;0,2;0,0",
        "--json",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(r["waypoints_reached"], 4, "{r}");
    assert_eq!(r["waypoints_total"], 4);
    let time = r["time_s"].as_f64().unwrap();
    assert!(time > 0.0 && time < 300.0, "{r}");
    let extent = &r["extent_m"];
    assert!(
        extent[0].as_f64().unwrap() < 6.0 && extent[1].as_f64().unwrap() < 4.0,
        "{r}"
    );
    assert!(r["mean_speed_m_s"].as_f64().unwrap() > 0.05, "{r}");
    let a = json(&["analyze", "--trajectory", csv.to_str().unwrap(), "--json"]);
    assert!(a["speed_m_s"].as_f64().unwrap() > 0.05, "{a}");
    let (code, _, err) = tursiops(&[
        "plot",
        "--trajectory",
        csv.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        std::fs::read_to_string(&svg)
            .unwrap()
            .contains("a course of 4 waypoints")
    );
    // A course it cannot finish in time: exit status 1, the partial count.
    let (code, out, _) = tursiops(&["track", "--waypoints", "20,0", "--duration", "20", "--json"]);
    assert_eq!(code, 1);
    assert!(out.contains("\"waypoints_reached\": 0"), "{out}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--record` adds the attitude, every joint and the force breakdown to the CSV, which
/// `analyze` still reads; closed-loop control runs on the rapier multibody in the paper's
/// tank too.
#[test]
fn recorded_columns_reach_the_csv_and_control_runs_on_rapier_in_the_tank() {
    let dir = std::env::temp_dir().join(format!("tursiops-record-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("run.csv");
    let (code, _, err) = tursiops(&[
        "simulate",
        "--heading-deg",
        "45",
        "--duration",
        "4",
        "--record",
        "attitude,joints,forces",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for column in [
        "roll_rad",
        "q_rad_s",
        "head_yaw_rad",
        "pectoral_left_flap_rad_s",
    ] {
        assert!(header.contains(&column), "{column} in {header:?}");
    }
    assert!(header.iter().any(|c| c.ends_with("_n_n_m")), "{header:?}");
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(row.len(), header.len());
    let a = json(&["analyze", "--trajectory", csv.to_str().unwrap(), "--json"]);
    assert!(a["samples"].as_u64().unwrap() > 300, "{a}");
    let r = json(&[
        "simulate",
        "--heading-deg",
        "30",
        "--integrator",
        "rapier",
        "--tank",
        "paper",
        "--duration",
        "30",
        "--json",
    ]);
    assert!(r["heading_error_deg"].as_f64().unwrap().abs() < 10.0, "{r}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A `--cases` file one case over the limit is refused by a streaming count, before it is
/// read whole or any case is built (CSV rows and TOML `[[case]]` headers, spaced or not).
#[test]
fn a_cases_file_over_the_limit_is_refused_before_it_is_read() {
    let dir = scratch("many-cases");
    let csv = dir.join("many.csv");
    let toml = dir.join("many.toml");
    let n = 1_000_001; // one over the limit (MAX_CASES)
    std::fs::write(
        &csv,
        format!("# comment\nhead_offset_deg\n{}", "20\n".repeat(n)),
    )
    .unwrap();
    std::fs::write(&toml, "[[ case ]]\nhead_offset_deg = 20\n".repeat(n)).unwrap();
    for file in [&csv, &toml] {
        let (code, _, err) = tursiops(&[
            "sweep",
            "--pattern",
            "III",
            "--cases",
            file.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("more than 1000000 cases"), "{err}");
    }
    // At the limit the count lets the file through (its cases then run; one is enough to
    // show it).
    std::fs::write(&csv, "head_offset_deg\n20\n").unwrap();
    let (code, _, err) = tursiops(&[
        "sweep",
        "--pattern",
        "III",
        "--cases",
        csv.to_str().unwrap(),
        "--duration",
        "4",
    ]);
    assert_eq!(code, 0, "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// With no fluid forces every eigenvalue is zero: `stability` says neutral, not unstable.
#[test]
fn stability_without_forces_is_neutral() {
    let (code, out, err) = tursiops(&["stability", "--model", "none"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("neutral (the largest eigenvalue is zero"),
        "{out}"
    );
}

/// A head offset or fin frequency the pattern does not use is named in a one-line
/// warning; the run is the one without it.
#[test]
fn settings_the_pattern_does_not_use_are_named() {
    let (code, out, err) = tursiops(&["simulate", "--head-deg", "30", "--duration", "4"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: --head-deg 30: pattern straight holds the head straight"),
        "{err}"
    );
    let (_, plain, _) = tursiops(&["simulate", "--duration", "4"]);
    assert_eq!(out, plain);
    let (code, _, err) = tursiops(&[
        "simulate",
        "--pattern",
        "III",
        "--head-deg",
        "20",
        "--freq",
        "2",
        "--duration",
        "4",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: --freq 2: pattern III does not move the pectoral fins"),
        "{err}"
    );
    assert!(!err.contains("--head-deg"), "{err}");
}

/// The REMUS 100's turning circle from its files through the command line, at the default
/// step, and `robot` printing Fossen's mass, inertia and added mass.
#[test]
fn the_remus_turns_to_starboard_with_its_rudder_and_prints_fossens_masses() {
    let robot = "../../robots/remus100.urdf";
    let v = json(&[
        "simulate",
        "--robot",
        robot,
        "--hold",
        "rudder=10",
        "--six-dof",
        "--json",
    ]);
    assert_eq!(v["model"], "remus100-fossen");
    let yaw = v["yaw_rate_rad_s"].as_f64().unwrap();
    let radius = v["radius_m"].as_f64().unwrap();
    // Fossen's simulator: 0.1029 rad/s to starboard on 24.58 m (reference/remus100-fossen.toml).
    assert!((yaw + 0.1029).abs() < 0.002, "{v}");
    assert!((radius - 24.58).abs() < 0.5, "{v}");
    assert!(
        (v["speed_m_s"].as_f64().unwrap() - 2.528).abs() < 0.01,
        "{v}"
    );
    assert!(
        (v["time_to_90_deg_s"].as_f64().unwrap() - 17.05).abs() < 0.2,
        "{v}"
    );
    assert!(
        (v["tactical_diameter_m"].as_f64().unwrap() - 49.0).abs() < 0.5,
        "{v}"
    );
    // The propeller alone, no rudder: straight.
    let v = json(&[
        "simulate",
        "--robot",
        robot,
        "--six-dof",
        "--duration",
        "60",
        "--json",
    ]);
    assert!(
        v["radius_m"].is_null() || v["radius_m"].as_f64().unwrap() > 1e3,
        "{v}"
    );
    let (code, out, err) = tursiops(&["robot", "--robot", robot]);
    assert_eq!(code, 0, "{err}");
    for want in [
        "mass              31.029 kg",
        "Ixx 0.112  Iyy 4.028  Izz 4.028",
        "surge 0.839 sway 29.438 heave 29.438 kg; roll 0.034 pitch 3.426 yaw 3.426",
        "about [0.0000, 0.0000, 0.0200] m; Munk terms in pitch and yaw dropped",
        "propeller 0.140 m, 1525 rpm",
    ] {
        assert!(out.contains(want), "{want:?} not in\n{out}");
    }
}
