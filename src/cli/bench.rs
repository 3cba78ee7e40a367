//! `swish bench`: step times of every integrator on the ECS path and on plain arrays, and
//! scaling with particles and balls (see `lab::bench`).

use clap::Args;

use super::input::CliError;
use crate::lab::bench;

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Print JSON instead of tables.
    #[arg(long)]
    pub json: bool,
    /// One short repeat of each measurement instead of the median of five (a smoke test).
    #[arg(long)]
    pub quick: bool,
}

pub fn run(args: &BenchArgs) -> Result<(), CliError> {
    let progress = super::progress::spinner();
    let report = bench::run(args.quick, |step| progress.set_message(step.to_owned()));
    progress.finish_and_clear();
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).map_err(|e| CliError::Runtime(e.to_string()))?
        );
        return Ok(());
    }
    println!(
        "swish bench: {}, {} thread, medians of {} runs",
        report.build,
        report.threads,
        if args.quick { 1 } else { 5 }
    );
    println!();
    let kernels: Vec<_> = report.spring_kernels.iter().map(|k| k.name()).collect();
    println!("spring kernels this CPU has: {}", kernels.join(", "));
    println!();
    print_methods(&report);
    print_levels(&report);
    print_threads(&report);
    print_implicit(&report);
    print_scalings(&report);
    print_idle(&report);
    print_references(&report);
    print_ecs_parts(&report);
    Ok(())
}

/// The main table: every integrator on every scene.
fn print_methods(report: &bench::BenchReport) {
    println!(
        "{:<18} {:<17} {:<9} {:>8} {:>9} {:>11} {:>9} {:>8} {:>10} {:>9} {:>10} {:>9} {:>9}",
        "scene",
        "integrator",
        "kernel",
        "dt (ms)",
        "ECS (us)",
        "plain (us)",
        "ECS/plain",
        "forces",
        "ns/spring",
        "portable",
        "x realtime",
        "app (us)",
        "app x rt"
    );
    let ns = |ns: Option<f64>| ns.map_or("-".to_owned(), |ns| format!("{ns:.1}"));
    for m in &report.methods {
        println!(
            "{:<18} {:<17} {:<9} {:>8.3} {:>9.1} {:>11.1} {:>9.3} {:>8.1} {:>10} {:>9} {:>10.1} {:>9.1} {:>9.1}",
            m.scene,
            m.integrator,
            m.kernel.name(),
            m.dt * 1e3,
            m.ecs_step_us,
            m.plain_step_us,
            m.ecs_over_plain,
            m.force_evaluations_per_step,
            ns(m.ns_per_spring_evaluation),
            ns(m.portable_ns_per_spring_evaluation),
            m.realtime_factor,
            m.app_step_us,
            m.app_realtime_factor
        );
    }
    println!(
        "(ECS: the physics pipeline of each fixed tick, components in, 16 steps, components and \
         transforms out; app: the whole app update around it; ns/spring: the plain step over its \
         springs and force evaluations, with the row's kernel and, beside it, the portable one)"
    );
}

/// Every CPU level on the plain arrays.
fn print_levels(report: &bench::BenchReport) {
    println!();
    println!(
        "RK4 on the plain arrays: the portable kernel on the springs as laid out, then every kernel on \
         the scheduled springs (the same results bit for bit):"
    );
    println!(
        "{:<18} {:>8} {:<9} {:<11} {:>8} {:>11} {:>10} {:>9} {:>10}",
        "scene", "dt (ms)", "kernel", "order", "springs", "plain (us)", "ns/spring", "speed-up", "same bits"
    );
    for k in &report.kernels {
        println!(
            "{:<18} {:>8.3} {:<9} {:<11} {:>8} {:>11.1} {:>10.2} {:>9.2} {:>10}",
            k.scene,
            k.dt * 1e3,
            k.kernel.name(),
            if k.scheduled { "scheduled" } else { "as laid out" },
            k.springs,
            k.step_us,
            k.ns_per_spring_evaluation,
            k.speedup,
            if k.same_bits { "yes" } else { "NO" }
        );
    }
}

/// One thread against two.
fn print_threads(report: &bench::BenchReport) {
    println!();
    println!(
        "RK4 at 1 ms, the spring loop on one thread and on two in turns, the median round of each (the same result bit for bit):"
    );
    println!(
        "{:<18} {:>14} {:>14} {:>9} {:>14} {:>14}",
        "scene", "1 thread (us)", "2 threads (us)", "speed-up", "1 x realtime", "2 x realtime"
    );
    for timing in &report.two_threads {
        let (one, two) = (&timing.one_thread, &timing.two_threads);
        println!(
            "{:<18} {:>14.1} {:>14.1} {:>9.2} {:>14.2} {:>14.2}",
            two.scene,
            one.ecs_step_us,
            two.ecs_step_us,
            one.ecs_step_us / two.ecs_step_us,
            one.realtime_factor,
            two.realtime_factor
        );
    }
}

/// Implicit Euler with each preconditioner and stop.
fn print_implicit(report: &bench::BenchReport) {
    println!();
    println!(
        "implicit Euler at 16 ms: the default solve (block-Jacobi, stopping at 1% of the step's error) \
         beside block-Jacobi and Jacobi stopping at 1e-8 of the right-hand side, error after 1 s against RK4:"
    );
    println!(
        "{:<18} {:>8} {:<14} {:<11} {:>10} {:>11} {:>10} {:>14}",
        "scene", "dt (ms)", "preconditioner", "stop", "step (us)", "CG / step", "error (m)", "reference (ms)"
    );
    for i in &report.implicit {
        println!(
            "{:<18} {:>8.3} {:<14} {:<11} {:>10.1} {:>11.1} {:>10.3e} {:>14.3}",
            i.scene,
            i.dt * 1e3,
            i.preconditioner,
            i.stop,
            i.step_us,
            i.iterations_per_step,
            i.error,
            i.reference_dt * 1e3
        );
    }
}

/// The cost against particles and balls.
fn print_scalings(report: &bench::BenchReport) {
    for (title, points) in [
        ("RK4 on sheets (particles)", &report.particle_scaling),
        ("balls on a floor", &report.ball_scaling),
    ] {
        println!();
        println!("{title}: {:>8} {:>12} {:>12}", "bodies", "step (us)", "ns / body");
        for p in points.iter() {
            println!(
                "{:>width$} {:>8} {:>12.1} {:>12.1}",
                "",
                p.bodies,
                p.step_us,
                p.ns_per_body,
                width = title.len() + 1
            );
        }
    }
}

/// The idle scene, awake and asleep.
fn print_idle(report: &bench::BenchReport) {
    let idle = &report.idle;
    println!();
    println!("idle scene ({}), RK4 at 1 ms:", idle.scene);
    println!(
        "  plain arrays: {:.2} us awake, {:.3} us asleep: {:.0}x less",
        idle.awake_step_us, idle.asleep_step_us, idle.plain_drop
    );
    println!(
        "  ECS step:     {:.2} us awake, {:.3} us asleep: {:.0}x less (inside PhysicsSystems::Step)",
        idle.step_set_awake_us, idle.step_set_asleep_us, idle.step_set_drop
    );
    println!(
        "  ECS app:      {:.2} us awake, {:.3} us asleep: {:.1}x less (the app's per-tick cost stays)",
        idle.ecs_awake_step_us, idle.ecs_asleep_step_us, idle.ecs_drop
    );
}

/// The textbook RK4, the machine's floor and the whole command.
fn print_references(report: &bench::BenchReport) {
    let naive = &report.naive;
    println!();
    println!(
        "RK4 at {} ms on the plain arrays against the textbook RK4 of the same net (one thread, in turns; \
         {} m apart at the end):",
        naive.dt * 1e3,
        naive.end_apart_m
    );
    println!(
        "  {:<18} textbook {:>8.1} us a step, swish {:>8.1} us: {:.2}x faster",
        naive.scene, naive.naive_step_us, naive.plain_step_us, naive.speedup
    );
    println!();
    println!(
        "the machine's floor, a chain's springs and dampers over contiguous columns and nothing else, against the goal net's RK4 step:"
    );
    for floor in &report.floor {
        let step = |value: Option<f64>, unit: &str| value.map_or("-".to_owned(), |v| format!("{v:.2}{unit}"));
        println!(
            "  {:<9} the loop {:>6.2} ns a spring; the step {:>8} a spring evaluation, {:>6} the loop",
            floor.kernel.name(),
            floor.loop_ns_per_spring,
            step(floor.step_ns_per_spring_evaluation, " ns"),
            step(floor.over_the_floor, "x")
        );
    }
    if let Some(whole) = &report.whole_command {
        println!();
        println!(
            "the whole command, {} simulated s, median of {} rounds in turns ({}):",
            whole.simulated_s,
            whole.rounds,
            if whole.same_bytes {
                "the same JSON byte for byte"
            } else {
                "NOT the same JSON"
            }
        );
        for c in whole.commands.iter().chain([&whole.naive]) {
            println!(
                "  {:<78} {:>6.2} s {:>7.1}x realtime",
                c.what, c.wall_s, c.realtime_factor
            );
        }
        println!(
            "  the last command against the textbook RK4: {:.2}x faster",
            whole.one_core_speedup
        );
    }
}

/// The ECS step timed apart.
fn print_ecs_parts(report: &bench::BenchReport) {
    for parts in &report.ecs_parts {
        println!();
        println!(
            "the ECS step timed apart ({}, {} at {:.3} ms), the same steps from the same state{}:",
            parts.scene,
            parts.integrator,
            parts.dt * 1e3,
            if parts.same_end_state {
                ""
            } else {
                " (NOT the same end state: the ways took different steps)"
            }
        );
        let rows = [
            ("plain arrays", parts.plain_us),
            ("+ the check after each step", parts.plain_checked_us),
            ("the step schedule alone", parts.schedule_us),
            ("the tick's steps", parts.steps_us),
            ("the whole pipeline", parts.pipeline_us),
        ];
        for (what, us) in rows {
            println!("  {what:<28} {us:>7.2} us  {:>5.3}x plain", us / parts.plain_us);
        }
    }
}
