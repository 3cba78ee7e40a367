//! Reading a RON scene: the file, serde's parse (`schema.rs`), the checks (`check.rs`), and the
//! errors that name the file, line, column and field of every problem found.
//!
//! ```ron
//! Scene(
//!     gravity: (0.0, -9.8, 0.0),      // m/s^2; the default
//!     dt: 0.001,                      // s; default 1 ms
//!     integrator: "rk4",              // explicit-euler | symplectic-euler | verlet | rk4 | implicit-euler
//!     nets: [GoalNet(counts: (10, 20, 35)), Sheet(origin: (0.0, 3.0, 0.0))],
//!     particles: [(position: (0.0, 2.0, 0.0), mass: 0.2, pinned: true, name: "top"), (position: (0.0, 1.0, 0.0), mass: 0.2)],
//!     springs: [(a: 0, b: 1, stiffness: 2500.0, damping: 50.0)],   // a, b index `particles`
//!     balls: [(position: (1.0, 3.0, 0.0), velocity: (0.0, 0.0, 0.0), radius: 0.12, mass: 0.6)],
//!     // optional per ball: angular_velocity: (0.0, 0.0, -18.85) (rad/s), inertia: 0.006 (kg m^2)
//! )
//! ```

use std::fmt;
use std::path::Path;

use super::description::SceneDescription;
use super::locate::{Checker, SceneProblem};
use super::schema::SceneFile;

/// Why a scene could not be loaded: a missing file, or every problem found in it.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    pub file: String,
    pub problems: Vec<SceneProblem>,
    /// Set when there is no such scene or file at all.
    pub not_found: Option<String>,
}

impl SceneError {
    /// No built-in scene and no file named `name`: the message lists the `built_in` names and
    /// the scene `files` there are.
    pub(super) fn not_found(built_in: &[&str], files: Vec<String>, name: &str) -> Self {
        let message = format!(
            "no built-in scene and no file named `{name}` (built in: {}; in assets/scenes: {})",
            built_in.join(", "),
            if files.is_empty() {
                "none".to_owned()
            } else {
                files.join(", ")
            }
        );
        Self {
            file: name.to_owned(),
            problems: Vec::new(),
            not_found: Some(message),
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(message) = &self.not_found {
            return write!(f, "{message}");
        }
        for (i, p) in self.problems.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            let field = if p.field.is_empty() {
                String::new()
            } else {
                format!(" {}:", p.field)
            };
            write!(f, "{}:{}:{}:{} {}", self.file, p.line, p.column, field, p.message)?;
        }
        Ok(())
    }
}

impl std::error::Error for SceneError {}

/// Reads and validates the scene file at `path`.
pub fn load_file(path: &Path) -> Result<SceneDescription, SceneError> {
    let file = path.display().to_string();
    let source = std::fs::read_to_string(path).map_err(|e| SceneError {
        file: file.clone(),
        problems: vec![SceneProblem {
            line: 1,
            column: 1,
            field: String::new(),
            message: format!("cannot read the file: {e}"),
        }],
        not_found: None,
    })?;
    let default_name = path
        .file_stem()
        .map_or_else(|| file.clone(), |s| s.to_string_lossy().into_owned());
    parse(&source, &default_name).map_err(|problems| SceneError {
        file,
        problems,
        not_found: None,
    })
}

/// Parses and validates a RON scene; `default_name` names it when the file does not.
pub fn parse(source: &str, default_name: &str) -> Result<SceneDescription, Vec<SceneProblem>> {
    let scene_file = deserialize(source).map_err(|p| vec![p])?;
    let mut checker = Checker::new(source);
    let scene = checker.build(scene_file, default_name);
    if checker.problems.is_empty() {
        Ok(scene)
    } else {
        Err(checker.problems)
    }
}

fn deserialize(source: &str) -> Result<SceneFile, SceneProblem> {
    let spanned = |e: ron::error::SpannedError, field: String| SceneProblem {
        line: e.span.start.line,
        column: e.span.start.col,
        field,
        message: e.code.to_string(),
    };
    // `rest_length: 0.5` as well as `Some(0.5)`, and `GoalNet(counts: ...)` for `GoalNet((counts: ...))`.
    let options = ron::Options::default().with_default_extension(
        ron::extensions::Extensions::IMPLICIT_SOME | ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES,
    );
    let mut deserializer =
        ron::Deserializer::from_str_with_options(source, &options).map_err(|e| spanned(e, String::new()))?;
    match serde_path_to_error::deserialize::<_, SceneFile>(&mut deserializer) {
        Ok(scene) => match deserializer.end() {
            Ok(()) => Ok(scene),
            Err(code) => Err(spanned(deserializer.span_error(code), String::new())),
        },
        Err(e) => {
            let path = e.path().to_string();
            let field = if path == "." { String::new() } else { path };
            Err(spanned(deserializer.span_error(e.into_inner()), field))
        }
    }
}
