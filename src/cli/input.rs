//! What every command shares: its failure and exit code ([`CliError`]), the `--integrator`
//! parser, and the scene with `--set` and the integrator flags applied.

use std::process::ExitCode;

use crate::physics::Integrator;
use crate::scene::{self, SceneDescription};

/// A failure, with the exit code it maps to.
#[derive(Debug)]
pub enum CliError {
    /// Bad input: exit code 2.
    Input(String),
    /// A run-time failure: exit code 1.
    Runtime(String),
}

impl CliError {
    pub(super) fn exit_code(&self) -> ExitCode {
        match self {
            CliError::Input(_) => ExitCode::from(2),
            CliError::Runtime(_) => ExitCode::from(1),
        }
    }
}

/// `--integrator`: one of [`Integrator::ALL`] by name, so that `--help` lists them and clap
/// suggests the nearest to a typo.
pub fn integrator_value() -> impl clap::builder::TypedValueParser<Value = Integrator> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(Integrator::ALL.map(Integrator::name))
        .map(|name| name.parse::<Integrator>().expect("a listed integrator parses"))
}

/// Loads `--scene` and applies `--set` assignments and an optional integrator and dt.
pub fn prepare_scene(
    name: &str,
    settings: &[String],
    integrator: Option<Integrator>,
    dt: Option<f64>,
) -> Result<SceneDescription, CliError> {
    let mut scene = scene::load(name).map_err(|e| CliError::Input(e.to_string()))?;
    for assignment in settings {
        scene::apply_setting(&mut scene, assignment)
            .map_err(|e| CliError::Input(format!("--set {assignment}: {e}")))?;
    }
    if let Some(integrator) = integrator {
        scene.integrator = integrator;
    }
    if let Some(dt) = dt {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(CliError::Input(format!(
                "--dt must be a positive number of seconds, got {dt}"
            )));
        }
        scene.dt = dt;
    }
    Ok(scene)
}
