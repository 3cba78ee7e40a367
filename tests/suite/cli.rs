//! The headless command line: the JSON contract of `swish simulate`, JSON Lines with `--every`,
//! `--set`, `swish stability`, and clear errors with exit code 2 for bad flags.

use std::process::{Command, Output};

use serde_json::Value;
use swish::physics::Integrator;

fn swish(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_swish"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn json(output: &Output) -> Value {
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    serde_json::from_slice(&output.stdout).expect("stdout is one JSON object")
}

/// A long job's JSON, and nothing on stderr: its progress is drawn only on a terminal, and the
/// tests' stderr is a pipe.
fn quiet_json(output: &Output) -> Value {
    let report = json(output);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.is_empty(),
        "stderr is a pipe, and a progress report went to it: {stderr}"
    );
    report
}

/// Fails when a long job writes its progress whatever stderr is (the chart's steps passed to
/// `eprintln!` instead of the spinner).
#[test]
fn the_long_jobs_say_nothing_on_stderr_when_it_is_not_a_terminal() {
    let shots = quiet_json(&swish(&["simulate", "--scene", "hoop", "--shots", "2"]));
    assert_eq!(shots["shots"], 2);
    let stability = quiet_json(&swish(&["stability", "--scene", "hoop", "--measure", "--json"]));
    assert!(
        stability["methods"][0]["measured_dt_max"].as_f64().is_some(),
        "{stability}"
    );
}

#[test]
fn simulate_prints_the_documented_json() {
    let state = json(&swish(&[
        "simulate",
        "--scene",
        "goal-net",
        "--integrator",
        "symplectic-euler",
        "--dt",
        "0.0005",
        "--steps",
        "20",
    ]));
    for key in [
        "scene",
        "integrator",
        "dt",
        "steps",
        "time",
        "stable",
        "implicit_capped_steps",
        "particles",
        "balls",
        "energy",
    ] {
        assert!(state.get(key).is_some(), "missing `{key}`");
    }
    assert_eq!(state["implicit_capped_steps"], 0, "symplectic Euler solves nothing");
    assert_eq!(state["scene"], "goal-net");
    assert_eq!(state["integrator"], "symplectic-euler");
    assert_eq!(state["dt"], 0.0005);
    assert_eq!(state["steps"], 20);
    assert!((state["time"].as_f64().unwrap() - 0.01).abs() < 1e-12);
    assert_eq!(state["stable"], true);
    let particles = state["particles"].as_array().unwrap();
    assert_eq!(particles.len(), 1357);
    assert!(particles.iter().any(|p| p["pinned"] == true) && particles.iter().any(|p| p["pinned"] == false));
    assert_eq!(particles[0]["pos"].as_array().unwrap().len(), 3);
    assert_eq!(particles[0]["vel"].as_array().unwrap().len(), 3);
    for key in ["kinetic", "gravity", "spring", "contact", "total"] {
        assert!(state["energy"][key].is_f64(), "energy.{key}");
    }
}

#[test]
fn time_is_rounded_to_whole_steps_and_settings_apply() {
    let state = json(&swish(&[
        "simulate",
        "--scene",
        "pendulum",
        "--time",
        "0.5",
        "--set",
        "gravity=0,0,0",
    ]));
    assert_eq!(state["steps"], 500);
    // The chain lies in the plane y = 2 and only its last bead moves (along z): without gravity
    // nothing leaves that plane, balls included.
    for body in state["particles"]
        .as_array()
        .unwrap()
        .iter()
        .chain(state["balls"].as_array().unwrap())
    {
        assert_eq!(body["pos"][1], 2.0, "{body}");
    }

    // mass= sets every particle (not the balls): the moving 2 kg bead at 1 m/s has 1 J, the
    // 0.62 kg ball at (1, 0, 2) m/s 1.55 J.
    let state = json(&swish(&[
        "simulate", "--scene", "pendulum", "--steps", "0", "--set", "mass=2",
    ]));
    let kinetic = state["energy"]["kinetic"].as_f64().unwrap();
    assert!((kinetic - 2.55).abs() < 1e-12, "kinetic energy {kinetic}");
}

#[test]
fn every_k_steps_gives_json_lines_and_a_final_line() {
    let output = swish(&["simulate", "--scene", "pendulum", "--steps", "25", "--every", "10"]);
    assert!(output.status.success());
    let steps: Vec<u64> = String::from_utf8_lossy(&output.stdout)
        .lines()
        .map(|line| {
            serde_json::from_str::<Value>(line).expect("each line is JSON")["steps"]
                .as_u64()
                .unwrap()
        })
        .collect();
    assert_eq!(steps, vec![0, 10, 20, 25]);
}

#[test]
fn out_writes_a_file() {
    let path = std::env::temp_dir().join(format!("swish-out-{}.json", std::process::id()));
    let output = swish(&[
        "simulate",
        "--scene",
        "pendulum",
        "--steps",
        "3",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(output.status.success() && output.stdout.is_empty());
    let state: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(state["steps"], 3);
}

#[test]
fn a_blown_up_run_says_so() {
    let state = json(&swish(&[
        "simulate",
        "--scene",
        "goal-net",
        "--integrator",
        "explicit-euler",
        "--dt",
        "0.004",
        "--steps",
        "400",
    ]));
    assert_eq!(state["stable"], false);
    assert!(
        state["steps"].as_u64().unwrap() < 400,
        "stepping stops where it blew up"
    );
}

#[test]
fn stability_reports_every_method_in_json() {
    let report = json(&swish(&["stability", "--scene", "goal-net", "--json"]));
    let methods = report["methods"].as_array().unwrap();
    assert_eq!(methods.len(), Integrator::ALL.len());
    for m in methods {
        let dt = &m["predicted_dt_max"];
        if m["integrator"] == "implicit-euler" || m["integrator"] == "xpbd" {
            assert!(dt.is_null(), "implicit Euler and XPBD are unbounded: {m}");
        } else {
            assert!(dt.as_f64().unwrap() > 1e-4, "{m}");
        }
    }
}

#[test]
fn bad_flags_get_exit_code_2_and_a_message_that_names_them() {
    let cases: [(&[&str], &str); 8] = [
        (
            &[
                "simulate",
                "--scene",
                "goal-net",
                "--steps",
                "1",
                "--integrator",
                "euler",
            ],
            "--integrator",
        ),
        (
            &["simulate", "--scene", "goal-net", "--steps", "1", "--dt", "-1"],
            "--dt",
        ),
        (
            &["simulate", "--scene", "goal-net", "--steps", "1", "--set", "ks=-5"],
            "ks",
        ),
        (
            &["simulate", "--scene", "goal-net", "--steps", "1", "--set", "colour=red"],
            "colour",
        ),
        (
            &["simulate", "--scene", "goal-net", "--steps", "1", "--every", "0"],
            "--every",
        ),
        (
            &["simulate", "--scene", "goal-net", "--steps", "1", "--substeps", "0"],
            "--substeps",
        ),
        (&["simulate", "--scene", "nowhere", "--steps", "1"], "nowhere"),
        (&["simulate", "--scene", "goal-net"], "--steps"),
    ];
    for (args, named) in cases {
        let output = swish(args);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(named) && !stderr.contains("panicked"),
            "{args:?}: {stderr}"
        );
    }
    // A closed set is listed in `--help`, and a typo gets the nearest name.
    let help = String::from_utf8_lossy(&swish(&["simulate", "--help"]).stdout).into_owned();
    for listed in ["explicit-euler", "implicit-euler", "top-of-the-key", "corner-three"] {
        assert!(help.contains(listed), "`simulate --help` lists {listed}: {help}");
    }
    let typo = swish(&["simulate", "--scene", "goal-net", "--steps", "1", "--integrator", "rk5"]);
    let stderr = String::from_utf8_lossy(&typo.stderr);
    assert!(stderr.contains("'rk4'"), "rk5 is answered with rk4: {stderr}");
}

#[test]
fn simulate_shots_reports_the_tally_and_rejects_bad_spots_and_noise() {
    let report = json(&swish(&[
        "simulate",
        "--scene",
        "hoop",
        "--shots",
        "4",
        "--noise",
        "0,0",
        "--from",
        "corner-three",
    ]));
    for key in ["made", "swishes", "rim_hits", "backboard_hits", "misses", "points"] {
        assert!(report[key].is_u64(), "missing `{key}`: {report}");
    }
    assert_eq!(
        (report["made"].as_u64(), report["points"].as_u64()),
        (Some(4), Some(12)),
        "{report}"
    );
    for (args, named) in [(["--from", "halfway"], "--from"), (["--noise", "1"], "--noise")] {
        let output = swish(&[&["simulate", "--scene", "hoop", "--shots", "1"][..], &args[..]].concat());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(named), "{stderr}");
    }
}

/// `--cpu LEVEL` throws with that CPU level's scatter: the same shots as `--noise` with its
/// numbers (fails if the flag is ignored: the default noise makes other shots); an unknown level,
/// one given with `--noise` or without `--shots` is an error that names it.
#[test]
fn simulate_shots_throw_as_the_cpu_at_a_level() {
    let shots = |extra: &[&str]| {
        json(&swish(
            &[&["simulate", "--scene", "hoop", "--shots", "12"][..], extra].concat(),
        ))
    };
    let rookie = shots(&["--cpu", "rookie"]);
    let noise = swish::game::cpu::CpuLevel::Rookie.noise();
    let same = shots(&[
        "--noise",
        &format!("{},{},{}", noise.angle_degrees, noise.side_degrees, noise.speed_percent),
    ]);
    assert_eq!(rookie, same, "the rookie's noise");
    assert_ne!(rookie["made"], shots(&[])["made"], "not the default shooter's");
    for (args, named) in [
        (&["--shots", "1", "--cpu", "pro"][..], "--cpu"),
        (&["--shots", "1", "--cpu", "rookie", "--noise", "1,1"][..], "--noise"),
        (&["--steps", "1", "--cpu", "rookie"][..], "--cpu"),
    ] {
        let output = swish(&[&["simulate", "--scene", "hoop"][..], args].concat());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_ne!(output.status.code(), Some(0), "{args:?}: {stderr}");
        assert!(stderr.contains(named), "{args:?}: {stderr}");
    }
}

/// `--spin`, `--angle`, `--aim-offset` and `--side-angle` set the headless shooter's release: a 52 degree free
/// throw without spin aimed 5 cm past the rim's centre still goes in with no scatter (the speed
/// solved in the hoop's air), and one aimed 18 cm short of it hits the front of the rim;
/// `--side-angle` turns it off the line (4 degrees misses) and a side error alone (`--noise
/// 0,3,0`) scatters makes into misses. Each out of range is an error that names it, and none is
/// taken without `--shots`. Fails with the side angle or the side error ignored.
#[test]
fn simulate_shots_take_the_spin_the_launch_angle_the_aim_offset_and_the_side_angle() {
    let shots = |extra: &[&str]| {
        let base = [
            "simulate", "--scene", "hoop", "--shots", "2", "--noise", "0,0", "--angle", "52",
        ];
        json(&swish(&[&base[..], extra].concat()))
    };
    let made = shots(&["--spin", "0", "--aim-offset", "0.05"]);
    assert_eq!(made["made"].as_u64(), Some(2), "{made}");
    let front = shots(&["--aim-offset", "-0.18"]);
    assert_eq!(front["rim_hits"].as_u64(), Some(2), "{front}");
    // Turned 4 degrees aside (30 cm at the rim) the throw misses the ring; a side error alone
    // (the launch angle and the speed held) scatters a make into misses.
    let aside = shots(&["--side-angle", "-4"]);
    assert_eq!(aside["made"].as_u64(), Some(0), "{aside}");
    let side_error = json(&swish(&[
        "simulate", "--scene", "hoop", "--shots", "8", "--noise", "0,3,0", "--angle", "52",
    ]));
    let made = side_error["made"].as_u64().unwrap();
    assert!((1..8).contains(&made), "{side_error}");
    for (args, named) in [
        (["--spin", "20"], "--spin"),
        (["--angle", "5"], "--angle"),
        (["--aim-offset", "0.5"], "--aim-offset"),
        (["--side-angle", "12"], "--side-angle must be from -10 to 10 degrees"),
        (["--noise", "1,-1,1"], "--noise"),
        (["--noise", "1,1,1,1"], "--noise"),
    ] {
        let output = swish(&[&["simulate", "--scene", "hoop", "--shots", "1"][..], &args[..]].concat());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(named), "{stderr}");
    }
    let without_shots = swish(&["simulate", "--scene", "hoop", "--steps", "1", "--spin", "2"]);
    assert_eq!(without_shots.status.code(), Some(2));
}

/// `--speed` with `--angle` throws as given, nothing solved: the speed the shooter solves for a
/// 52 degree free throw (which the report names), given back as `--speed`, goes in as the solved
/// throw does, and 0.4 m/s less falls short at the front of the rim. `--speed` out of the power
/// meter's span, without `--angle`, or with `--aim-offset` (which only a solved throw uses) is an
/// error that names what is wrong.
///
/// Fails with `--speed` ignored (the short throw is solved and goes in).
#[test]
fn simulate_shots_with_a_speed_throw_it_as_given() {
    let shots = |extra: &[&str]| {
        let base = [
            "simulate", "--scene", "hoop", "--shots", "2", "--noise", "0,0", "--angle", "52",
        ];
        json(&swish(&[&base[..], extra].concat()))
    };
    let solved = shots(&[]);
    let speed = solved["launch_speed"].as_f64().expect("the solved throw's speed");
    assert!(
        (solved["launch_angle_degrees"].as_f64().unwrap() - 52.0).abs() < 1e-9,
        "{solved}"
    );
    assert!((6.0..8.0).contains(&speed), "{solved}");
    let given = shots(&["--speed", &speed.to_string()]);
    assert_eq!(given["made"].as_u64(), Some(2), "{given}");
    assert!(
        (given["launch_speed"].as_f64().unwrap() - speed).abs() < 1e-9,
        "{given}"
    );
    let short = shots(&["--speed", &(speed - 0.4).to_string()]);
    assert_eq!(short["made"].as_u64(), Some(0), "{short}");
    assert!(
        (short["launch_speed"].as_f64().unwrap() - (speed - 0.4)).abs() < 1e-9,
        "{short}"
    );
    for (args, named) in [
        (
            &["--angle", "52", "--speed", "30"][..],
            "--speed must be from 5 to 12 m/s",
        ),
        (&["--speed", "7"][..], "--speed needs --angle"),
        (
            &["--angle", "52", "--speed", "7", "--aim-offset", "0.05"][..],
            "--aim-offset",
        ),
        (&["--angle", "52", "--speed", "NaN"][..], "--speed"),
    ] {
        let output = swish(&[&["simulate", "--scene", "hoop", "--shots", "1"][..], args].concat());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(named), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    let without_shots = swish(&[
        "simulate", "--scene", "hoop", "--steps", "1", "--angle", "52", "--speed", "7",
    ]);
    assert_eq!(without_shots.status.code(), Some(2));
}

/// Any throw of the success region thrown again by `simulate --shots --angle --speed
/// --side-angle --release-height --spin --noise 0,0` is called the same: made or not, and a
/// swish a swish; the region's side scan turned some throws aside, and some of them missed.
///
/// Fails with `--release-height` or `--side-angle` ignored (the game's 2.2 m instead of the
/// study's 2.13 m; every turned throw thrown straight).
#[test]
fn a_throw_of_the_success_region_is_thrown_again_by_simulate() {
    let out = std::env::temp_dir().join(format!("swish-region-{}", std::process::id()));
    let report = quiet_json(&swish(&[
        "chart",
        "--quick",
        "--only",
        "success-region",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]));
    let region = &report["success_region"];
    let height = region["config"]["release_height"].as_f64().unwrap();
    let throws = region["throws"].as_array().unwrap();
    let made = throws.iter().filter(|t| t["outcome"] != "miss").count();
    assert!(made > 0 && made < throws.len(), "both makes and misses: {throws:?}");
    let aside: Vec<_> = throws
        .iter()
        .filter(|t| t["side_degrees"].as_f64() != Some(0.0))
        .collect();
    assert!(
        aside.iter().any(|t| t["outcome"] == "miss") && aside.iter().any(|t| t["outcome"] != "miss"),
        "turned throws both in and out: {aside:?}"
    );
    for t in throws {
        let arg = |key: &str| t[key].as_f64().unwrap().to_string();
        let again = json(&swish(&[
            "simulate",
            "--scene",
            "hoop",
            "--shots",
            "1",
            "--noise",
            "0,0",
            "--angle",
            &arg("angle_degrees"),
            "--speed",
            &arg("speed"),
            "--side-angle",
            &arg("side_degrees"),
            "--spin",
            &arg("spin"),
            "--release-height",
            &height.to_string(),
        ]));
        let outcome = t["outcome"].as_str().unwrap();
        assert_eq!(
            again["made"].as_u64(),
            Some(u64::from(outcome != "miss")),
            "{t}: {again}"
        );
        assert_eq!(
            again["swishes"].as_u64(),
            Some(u64::from(outcome == "swish")),
            "{t}: {again}"
        );
    }
    let bad = swish(&["simulate", "--scene", "hoop", "--shots", "1", "--release-height", "9"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--release-height must be from 1.5 to 3 m"));
}

#[test]
fn play_without_a_display_says_what_to_do_instead_and_exits_1() {
    let output = Command::new(env!("CARGO_BIN_EXE_swish"))
        .arg("play")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("no display") && stderr.contains("swish simulate"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    // With no subcommand too: the game is the default.
    let output = Command::new(env!("CARGO_BIN_EXE_swish"))
        .env_remove("DISPLAY")
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
}

/// A bad scene or flag is bad input (exit 2, named) on any machine, with a display or without.
///
/// Fails when `play::run` looks for the display before it checks its options (exit 1, "no
/// display").
#[test]
fn play_with_a_bad_scene_or_too_few_frames_says_which_and_exits_2_even_without_a_display() {
    for (args, named) in [
        (&["play", "--scene", "no-such-court"][..], "no-such-court"),
        (&["play", "--screenshot", "x.png", "--frames", "3"][..], "--frames"),
    ] {
        let output = Command::new(env!("CARGO_BIN_EXE_swish"))
            .args(args)
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(named), "{args:?}: {stderr}");
    }
}

#[test]
fn bench_reports_every_scene_and_the_scaling_as_json() {
    let report = quiet_json(&swish(&["bench", "--quick", "--json"]));
    let methods = report["methods"].as_array().unwrap();
    for scene in [
        "hoop, 1 ball",
        "hoop, 10 balls",
        "hoop-fine, 1 ball",
        "goal-net",
        "sheet 100x100",
    ] {
        let rows: Vec<_> = methods.iter().filter(|m| m["scene"] == scene).collect();
        assert_eq!(rows.len(), Integrator::ALL.len(), "{scene}: one row per integrator");
        for m in rows {
            for key in ["ecs_step_us", "plain_step_us", "ecs_over_plain", "realtime_factor"] {
                assert!(
                    m[key].as_f64().is_some_and(|v| v.is_finite() && v > 0.0),
                    "{scene} {}: {key} = {}",
                    m["integrator"],
                    m[key]
                );
            }
        }
    }
    let balls: Vec<u64> = report["ball_scaling"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["bodies"].as_u64().unwrap())
        .collect();
    assert_eq!(balls, vec![1, 10, 100, 1000]);
    assert_eq!(report["particle_scaling"].as_array().unwrap().len(), 3);
}

#[test]
fn bench_shows_the_idle_scene_dropping_by_sleeping_and_the_ecs_step_timed_apart() {
    let report = json(&swish(&["bench", "--quick", "--json"]));
    let idle = &report["idle"];
    assert_eq!(idle["all_asleep"], true, "{idle}");
    let drop = idle["plain_drop"].as_f64().unwrap();
    // At least 10x, measured on the same state side by side in one run.
    assert!(drop >= 10.0, "an idle step is only {drop}x cheaper asleep: {idle}");
    let step = idle["step_set_drop"].as_f64().unwrap();
    assert!(step >= 10.0, "the ECS step is only {step}x cheaper asleep: {idle}");
    // The whole app's tick is not compared here: asleep it still pays the schedule's fixed cost,
    // so it drops by only about 2x, and a 4-tick quick sample beside other tests is noise at that
    // size (a loaded machine can even read it below 1x). `swish bench` reports it; here it only has
    // to be measured.
    for key in ["ecs_awake_step_us", "ecs_asleep_step_us"] {
        let us = idle[key].as_f64().unwrap();
        assert!(us.is_finite() && us > 0.0, "{key}: {idle}");
    }
    // The ECS step timed apart: the hoop's explicit and symplectic Euler, each way the same steps
    // from the same state, and the tick's steps inside its pipeline.
    let parts = report["ecs_parts"].as_array().unwrap();
    let methods: Vec<&str> = parts.iter().map(|p| p["integrator"].as_str().unwrap()).collect();
    assert_eq!(methods, ["explicit-euler", "symplectic-euler"]);
    for p in parts {
        assert_eq!(p["same_end_state"], true, "{p}");
        assert_eq!(p["scene"], report["methods"][0]["scene"], "{p}");
        for key in ["plain_us", "plain_checked_us", "schedule_us", "steps_us", "pipeline_us"] {
            let us = p[key].as_f64().unwrap();
            assert!(us.is_finite() && us > 0.0, "{key}: {p}");
        }
        let (steps, pipeline) = (p["steps_us"].as_f64().unwrap(), p["pipeline_us"].as_f64().unwrap());
        assert!(
            steps < pipeline,
            "the tick's steps take longer than its whole pipeline: {p}"
        );
    }
}

#[test]
fn chart_writes_every_chart_as_svg_png_and_csv_and_measures_the_orders() {
    let out = std::env::temp_dir().join(format!("swish-charts-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let output = swish(&["chart", "--quick", "--json", "--out", out.to_str().unwrap()]);
    let report = quiet_json(&output);
    for stem in [
        "work-precision-goal-net-cost",
        "work-precision-goal-net-evaluations",
        "work-precision-hoop-cost",
        "work-precision-hoop-evaluations",
        "stability-map-kd50",
        "stability-map-kd0",
        "net-resolution",
        "free-throw-angle",
        "free-throw-aim",
        "success-region-0-rev-per-s",
        "success-region-3-rev-per-s",
        "success-region-width",
    ] {
        for extension in ["svg", "png"] {
            let path = out.join(format!("{stem}.{extension}"));
            assert!(
                std::fs::metadata(&path).is_ok_and(|m| m.len() > 1000),
                "{} missing",
                path.display()
            );
        }
    }
    for csv in [
        "work-precision-goal-net",
        "work-precision-hoop",
        "stability-map",
        "net-resolution",
        "free-throw",
        "success-region",
    ] {
        let text = std::fs::read_to_string(out.join(format!("{csv}.csv"))).unwrap();
        assert!(text.lines().count() > 5, "{csv}.csv has no rows");
    }
    // The goal net has no contacts: each method shows its order, against a converged reference.
    let goal_net = &report["work_precision"][0];
    assert_eq!(goal_net["system"], "goal-net");
    assert!(goal_net["reference_change"].as_f64().unwrap() < 1e-12);
    let slope = |method: &str| {
        goal_net["slopes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|s| s[0] == method)
            .and_then(|s| s[1].as_f64())
            .unwrap_or_else(|| panic!("no slope for {method}"))
    };
    for (method, low, high) in [
        ("explicit-euler", 0.8, 1.2),
        ("symplectic-euler", 0.8, 1.2),
        ("verlet", 1.8, 2.2),
        ("rk4", 3.5, 5.0),
        ("implicit-euler", 0.8, 1.2),
    ] {
        let s = slope(method);
        assert!(s > low && s < high, "{method}: order {s}");
    }
    // The stability map, with the seed's dampers and with none: where a method has a bound, the
    // measured edge is within 10% of it; explicit Euler without damping has none at any ks.
    let points = report["stability"]["points"].as_array().unwrap();
    for damping in [50.0, 0.0] {
        let at = |p: &&Value| p["damping"] == damping;
        assert_eq!(
            points.iter().filter(at).count(),
            3 * 4,
            "kd {damping}: 3 stiffnesses x 4 methods"
        );
        for point in points.iter().filter(at) {
            let predicted = point["predicted"].as_f64().unwrap();
            if point["integrator"] == "explicit-euler" && damping == 0.0 {
                assert_eq!(
                    predicted, 0.0,
                    "explicit Euler is unstable at any dt without damping: {point}"
                );
                continue;
            }
            let measured = point["measured"].as_f64().unwrap();
            assert!(
                predicted > 0.0 && (measured / predicted - 1.0).abs() < 0.1,
                "{} at ks {}, kd {damping}: measured {measured}, predicted {predicted}",
                point["integrator"],
                point["stiffness"]
            );
        }
    }
    let large_steps = report["stability"]["large_steps"].as_array().unwrap();
    for method in ["implicit-euler", "xpbd"] {
        let runs: Vec<_> = large_steps.iter().filter(|r| r["integrator"] == method).collect();
        assert!(!runs.is_empty(), "{method} is run at the large step");
        for r in runs {
            assert!(
                r["bounded"] == true && r["error"].as_f64().is_some_and(f64::is_finite),
                "{r}"
            );
        }
    }
    let bad = swish(&["chart", "--quick", "--only", "everything"]);
    assert_eq!(bad.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(
        stderr.contains("--only") && stderr.contains("work-precision, stability, resolution"),
        "the closed set is listed: {stderr}"
    );
    let bad = swish(&["chart", "--quick", "--only", "resolution", "--meshes", "12x8,6x4"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("`6x4` is not finer than 12x8"));
}

/// `simulate --shots --chart FILE` draws the shot chart: an SVG naming the makes and misses
/// counted as the report has them, a PNG that is one; a file that is neither is an error that
/// names `--chart`, before any shot.
///
/// Fails with the chart's counts not the report's, or the extension unchecked.
#[test]
fn simulate_shots_draw_the_shot_chart() {
    let dir = std::env::temp_dir().join(format!("swish-shot-chart-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (svg, png) = (dir.join("chart.svg"), dir.join("chart.png"));
    let shots = |chart: &std::path::Path| {
        json(&swish(&[
            "simulate",
            "--scene",
            "hoop",
            "--shots",
            "6",
            "--noise",
            "2,4",
            "--chart",
            chart.to_str().unwrap(),
        ]))
    };
    let report = shots(&svg);
    let (made, misses) = (report["made"].as_u64().unwrap(), report["misses"].as_u64().unwrap());
    let drawn = std::fs::read_to_string(&svg).unwrap();
    assert!(drawn.contains(&format!("made ({made})")), "{report}");
    assert!(drawn.contains(&format!("missed ({misses})")), "{report}");
    shots(&png);
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
    let bad = swish(&["simulate", "--scene", "hoop", "--shots", "1", "--chart", "chart.jpg"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--chart"));
    std::fs::remove_dir_all(&dir).ok();
}
