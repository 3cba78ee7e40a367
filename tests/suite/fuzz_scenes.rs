//! The scene parser under proptest: random text, RON-shaped text, and every shipped scene file
//! with random bytes deleted, inserted or replaced. Each must give `Ok` or located errors, never
//! a panic; a located error's line and column must lie inside the text.

use proptest::prelude::*;
use swish::scene::file;

fn shipped_scenes() -> Vec<String> {
    let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes");
    let mut sources: Vec<String> = std::fs::read_dir(folder)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().extension().is_some_and(|x| x == "ron"))
        .map(|e| std::fs::read_to_string(e.path()).unwrap())
        .collect();
    sources.sort();
    sources
}

/// Parses `source` and checks that every problem points inside it.
fn parse_never_panics(source: &str) -> Result<(), TestCaseError> {
    if let Err(problems) = file::parse(source, "fuzz") {
        prop_assert!(!problems.is_empty());
        let lines = source.split('\n').count();
        for p in problems {
            prop_assert!(
                p.line >= 1 && p.line <= lines + 1,
                "line {} of {lines}: {}",
                p.line,
                p.message
            );
            prop_assert!(p.column >= 1, "column {}", p.column);
            prop_assert!(!p.message.is_empty());
        }
    }
    Ok(())
}

/// One edit: delete, insert or replace a character at a position.
#[derive(Debug, Clone)]
enum Edit {
    Delete(usize),
    Insert(usize, char),
    Replace(usize, char),
}

fn apply(source: &str, edits: &[Edit]) -> String {
    let mut chars: Vec<char> = source.chars().collect();
    for edit in edits {
        let len = chars.len().max(1);
        match *edit {
            Edit::Delete(at) if !chars.is_empty() => {
                chars.remove(at % len);
            }
            Edit::Insert(at, c) => chars.insert(at % (chars.len() + 1), c),
            Edit::Replace(at, c) if !chars.is_empty() => chars[at % len] = c,
            _ => {}
        }
    }
    chars.into_iter().collect()
}

fn ron_char() -> impl Strategy<Value = char> {
    prop::sample::select(vec![
        '(', ')', '[', ']', '{', '}', ':', ',', '"', '\'', '-', '.', 'e', '0', '1', '9', ' ', '\n', '/', '*', 'a', 'N',
        'i', 'n', 'f',
    ])
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        any::<usize>().prop_map(Edit::Delete),
        (any::<usize>(), ron_char()).prop_map(|(at, c)| Edit::Insert(at, c)),
        (any::<usize>(), ron_char()).prop_map(|(at, c)| Edit::Replace(at, c)),
        (any::<usize>(), any::<char>()).prop_map(|(at, c)| Edit::Replace(at, c)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn random_text_gives_errors_not_panics(source in any::<String>()) {
        parse_never_panics(&source)?;
    }

    #[test]
    fn ron_shaped_text_gives_errors_not_panics(source in prop::collection::vec(ron_char(), 0..200).prop_map(|c| c.into_iter().collect::<String>())) {
        parse_never_panics(&format!("Scene({source})"))?;
    }

    #[test]
    fn mutated_scene_files_give_errors_not_panics(which in 0usize..16, edits in prop::collection::vec(edit(), 1..8)) {
        let sources = shipped_scenes();
        let source = &sources[which % sources.len()];
        parse_never_panics(&apply(source, &edits))?;
    }
}
