//! Hostile model files (issue 12): the reader on mutated and arbitrary TOML text never panics
//! nor hangs, and every numeric field of every shipped model, set in turn to 0, −1, NaN, ±inf,
//! 1e300 and 1e-300, gives either a finite result of a cheap analysis or an error that names
//! that field's key, each case in bounded time.
//!
//! The mutation sweep ([`every_numeric_field_of_the_shipped_models_is_named_or_harmless`])
//! fails on any panic, any case over [`CASE_LIMIT`], and any case that gives a result that is
//! not finite or an error that does not name the key ("wrong blame"), except the cases listed
//! in [`PENDING`] (empty since the library's plausible ranges landed; a known gap goes there
//! with its reason until it is fixed). A listed case that passes fails the test too, so that
//! the list can only shrink.

use proptest::prelude::*;
use rotordyn::{Error, Modal, ModelFile};
use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, mpsc};
use std::time::{Duration, Instant};
use toml::Value;

/// The shipped models.
const MODELS: [&str; 4] = [
    "jeffcott_rotor.toml",
    "overhung_rotor.toml",
    "paper_rotor.toml",
    "simply_supported_shaft.toml",
];

/// The longest a case may take.
const CASE_LIMIT: Duration = Duration::from_secs(10);

/// The hostile values, as written in the case labels.
const VALUES: [&str; 7] = ["0", "-1", "nan", "inf", "-inf", "1e300", "1e-300"];

/// Cases `(model, key, value)` of the sweep known to fail with a wrong blame (an error that
/// does not name the key, or an accepted value whose analysis fails or is not finite).
#[rustfmt::skip]
const PENDING: &[(&str, &str, &str)] = &[
];

fn model_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("examples/models")
        .join(name)
}

fn model_text(name: &str) -> String {
    std::fs::read_to_string(model_path(name)).expect("a shipped model")
}

/// How a case ended, when it did not end well.
#[derive(Debug)]
enum Failure {
    /// A panic, with its message: always a bug.
    Panic(String),
    /// Longer than [`CASE_LIMIT`].
    Timeout,
    /// An error that does not name the key, or a result that is not finite.
    WrongBlame(String),
}

/// Runs `f` on a thread of its own, for at most `limit`: its value, its panic's message, or
/// `None` past the limit (the thread is then left to finish on its own).
fn bounded<T: Send + 'static>(
    limit: Duration,
    f: impl FnOnce() -> T + Send + 'static,
) -> Option<Result<T, String>> {
    let (send, receive) = mpsc::channel();
    std::thread::spawn(move || {
        let result = catch_unwind(AssertUnwindSafe(f)).map_err(|panic| {
            panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic".to_string())
        });
        let _ = send.send(result);
    });
    receive.recv_timeout(limit).ok()
}

// --- (a) mutated and arbitrary text ------------------------------------------------------------

/// A change to the text of a model.
#[derive(Debug, Clone)]
enum Mutation {
    /// Replace the byte at a place.
    Byte(prop::sample::Index, u8),
    /// Delete up to 16 bytes from a place.
    Delete(prop::sample::Index, usize),
    /// Insert a TOML token at a place.
    Insert(prop::sample::Index, &'static str),
    /// Replace a number of the text by a token.
    Number(prop::sample::Index, &'static str),
    /// Delete a line.
    DeleteLine(prop::sample::Index),
    /// Repeat a line.
    RepeatLine(prop::sample::Index),
    /// Swap two lines.
    SwapLines(prop::sample::Index, prop::sample::Index),
}

/// Tokens that TOML or the model files give meaning to.
const TOKENS: &[&str] = &[
    "=",
    "[",
    "]",
    "[[",
    "]]",
    "{",
    "}",
    ",",
    ".",
    "\"",
    "'",
    "\"\"\"",
    "\n",
    "#",
    " = ",
    "nan",
    "inf",
    "-inf",
    "1e300",
    "-1",
    "0",
    "1e-300",
    "99999999999999999999",
    "1.7976931348623157e308",
    "0x7fffffffffffffff",
    "true",
    "\"steel\"",
    "[]",
    "{}",
    "node",
    "position",
    "\n[[shaft]]\n",
    "\n[[disk]]\n",
    "\n[[linear_bearing]]\nnode = 0\n",
    "\n[[magnetic_bearing]]\n",
    "\n[magnetic_bearing.controller]\n",
    "\n[rayleigh_damping]\n",
    "\n[[constraint]]\nnode = 0\nkind = \"clamped\"\n",
    "elements = 100000\n",
    "frequencies = [0.0, 1.0]\n",
    "\u{e9}",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    let index = any::<prop::sample::Index>;
    let token = || prop::sample::select(TOKENS);
    prop_oneof![
        (index(), any::<u8>()).prop_map(|(i, b)| Mutation::Byte(i, b)),
        (index(), 1..16usize).prop_map(|(i, n)| Mutation::Delete(i, n)),
        (index(), token()).prop_map(|(i, t)| Mutation::Insert(i, t)),
        (index(), token()).prop_map(|(i, t)| Mutation::Number(i, t)),
        index().prop_map(Mutation::DeleteLine),
        index().prop_map(Mutation::RepeatLine),
        (index(), index()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
    ]
}

/// The spans of the numbers of `text` (runs of digits, signs, points and exponents).
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        if text[i].is_ascii_digit() {
            let start = i;
            while i < text.len() && (text[i].is_ascii_alphanumeric() || b"+-._".contains(&text[i]))
            {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

/// `text` changed by `mutation`.
fn mutate(text: &mut Vec<u8>, mutation: &Mutation) {
    let lines = |text: &[u8]| -> Vec<(usize, usize)> {
        let mut spans = Vec::new();
        let mut start = 0;
        for (i, &b) in text.iter().enumerate() {
            if b == b'\n' {
                spans.push((start, i + 1));
                start = i + 1;
            }
        }
        if start < text.len() {
            spans.push((start, text.len()));
        }
        spans
    };
    let place = |i: &prop::sample::Index, text: &[u8]| i.index(text.len() + 1);
    match mutation {
        Mutation::Byte(i, b) if !text.is_empty() => {
            let at = i.index(text.len());
            text[at] = *b;
        }
        Mutation::Delete(i, n) => {
            let at = place(i, text);
            let end = (at + n).min(text.len());
            text.drain(at..end);
        }
        Mutation::Insert(i, token) => {
            let at = place(i, text);
            text.splice(at..at, token.bytes());
        }
        Mutation::Number(i, token) => {
            let spans = numbers(text);
            if !spans.is_empty() {
                let (start, end) = spans[i.index(spans.len())];
                text.splice(start..end, token.bytes());
            }
        }
        Mutation::DeleteLine(i) => {
            let spans = lines(text);
            if !spans.is_empty() {
                let (start, end) = spans[i.index(spans.len())];
                text.drain(start..end);
            }
        }
        Mutation::RepeatLine(i) => {
            let spans = lines(text);
            if !spans.is_empty() {
                let (start, end) = spans[i.index(spans.len())];
                let line = text[start..end].to_vec();
                text.splice(end..end, line);
            }
        }
        Mutation::SwapLines(a, b) => {
            let spans = lines(text);
            if spans.len() >= 2 {
                let (a, b) = (a.index(spans.len()), b.index(spans.len()));
                let (a, b) = (spans[a.min(b)], spans[a.max(b)]);
                if a != b {
                    let mut out = text[..a.0].to_vec();
                    out.extend_from_slice(&text[b.0..b.1]);
                    out.extend_from_slice(&text[a.1..b.0]);
                    out.extend_from_slice(&text[a.0..a.1]);
                    out.extend_from_slice(&text[b.1..]);
                    *text = out;
                }
            }
        }
        Mutation::Byte(..) => {}
    }
}

/// Reads `text` as a model file and, if it is valid, its rotor and loads; `Err` describes a
/// read error that breaks the documented form (an error of the file that is not
/// `Error::ModelFile` with a place and a key path).
fn read(text: &str) -> Result<(), String> {
    match ModelFile::from_toml_str(text) {
        Ok(file) => {
            let rotor = file.build().map_err(|e| format!("valid, but {e}"))?;
            file.unbalance_load(&rotor)
                .and_then(|_| file.thermal_load(&rotor))
                .map(|_| ())
                .map_err(|e| format!("valid, but {e}"))
        }
        Err(Error::ModelFile {
            line,
            column,
            message,
        }) => {
            let lines = text.lines().count().max(1);
            if line == 0 || column == 0 || line > lines + 1 {
                return Err(format!(
                    "line {line}, column {column} of {lines}: {message}"
                ));
            }
            // `path: what`, the path naming a table, entry or key (`top level`, `shaft[2]`,
            // `"a b".c`).
            match message.split_once(": ") {
                Some((path, _)) if !path.is_empty() => Ok(()),
                _ => Err(format!("no key path: {message}")),
            }
        }
        Err(e) => Err(format!("not a model file error: {e}")),
    }
}

/// Reads `text` on a thread of its own, within [`CASE_LIMIT`].
fn read_bounded(text: String) -> Result<(), String> {
    let started = Instant::now();
    match bounded(CASE_LIMIT, move || read(&text)) {
        Some(Ok(result)) => result,
        Some(Err(panic)) => Err(format!("panicked: {panic}")),
        None => Err(format!("took more than {:?}", started.elapsed())),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 192, ..ProptestConfig::default() })]

    /// A shipped model with a few random changes: read without a panic or a hang, and every
    /// error names its place and key path.
    #[test]
    fn mutated_models_are_read_or_rejected(
        model in 0..MODELS.len(),
        mutations in prop::collection::vec(mutation(), 1..5),
    ) {
        let mut text = model_text(MODELS[model]).into_bytes();
        for m in &mutations {
            mutate(&mut text, m);
        }
        let text = String::from_utf8_lossy(&text).into_owned();
        let result = read_bounded(text.clone());
        prop_assert!(result.is_ok(), "{:?}\n{}", result, text);
    }

    /// Text made of TOML tokens, keys and numbers: read without a panic or a hang.
    #[test]
    fn token_soup_is_rejected_in_the_documented_form(
        tokens in prop::collection::vec(prop::sample::select(TOKENS), 0..40),
    ) {
        let text: String = tokens.concat();
        let result = read_bounded(text.clone());
        prop_assert!(result.is_ok(), "{:?}\n{}", result, text);
    }
}

// --- (b) every numeric field, hostile values ---------------------------------------------------

/// One step into a `toml::Value`.
#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

/// The path of a value as the reader names it: `shaft[2].length`.
fn path_name(path: &[Step]) -> String {
    let mut name = String::new();
    for step in path {
        match step {
            Step::Key(key) if name.is_empty() => name.push_str(key),
            Step::Key(key) => write!(name, ".{key}").unwrap(),
            Step::Index(i) => write!(name, "[{i}]").unwrap(),
        }
    }
    name
}

/// The paths of every number in `value`, and whether it is an integer.
fn numeric_fields(value: &Value, path: &mut Vec<Step>, out: &mut Vec<(Vec<Step>, bool)>) {
    match value {
        Value::Integer(_) => out.push((path.clone(), true)),
        Value::Float(_) => out.push((path.clone(), false)),
        Value::Table(table) => {
            for (key, v) in table {
                path.push(Step::Key(key.clone()));
                numeric_fields(v, path, out);
                path.pop();
            }
        }
        Value::Array(array) => {
            for (i, v) in array.iter().enumerate() {
                path.push(Step::Index(i));
                numeric_fields(v, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

/// The value at `path` of `root`.
fn at_path<'v>(root: &'v mut Value, path: &[Step]) -> &'v mut Value {
    path.iter().fold(root, |v, step| match step {
        Step::Key(key) => v.get_mut(key.as_str()).expect("the path exists"),
        Step::Index(i) => v.get_mut(*i).expect("the path exists"),
    })
}

/// The hostile value `label` for a field that holds an integer or a float.
fn hostile(label: &str, integer: bool) -> Value {
    match (label, integer) {
        ("0", true) => Value::Integer(0),
        ("-1", true) => Value::Integer(-1),
        (label, _) => Value::Float(label.parse().expect("a number")),
    }
}

/// Whether `message` names the key at `path` (trailing array indices dropped: the message of
/// `gravity[1]` names `gravity`).
fn names_key(message: &str, path: &[Step]) -> bool {
    let mut path = path.to_vec();
    while matches!(path.last(), Some(Step::Index(_))) {
        path.pop();
    }
    let key = path_name(&path);
    message.match_indices(&key).any(|(i, _)| {
        let next = message[i + key.len()..].chars().next();
        !next.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_')
    })
}

/// The cheap analysis of a valid file: its rotor, loads and damping, and one modal solve at
/// speed 0; `Err` says what failed or was not finite.
fn cheap_analysis(file: &ModelFile) -> Result<(), String> {
    let rotor = file.build().map_err(|e| e.to_string())?;
    file.unbalance_load(&rotor).map_err(|e| e.to_string())?;
    file.thermal_load(&rotor).map_err(|e| e.to_string())?;
    let damping = file.rayleigh_damping(&rotor).map_err(|e| e.to_string())?;
    if let Some((damping, _)) = damping
        && !(damping.eta.is_finite() && damping.beta.is_finite())
    {
        return Err(format!("rayleigh damping {damping:?}"));
    }
    let solution = Modal::new(&rotor)
        .speed(0.0)
        .modes(1)
        .solve()
        .map_err(|e| format!("modal analysis: {e}"))?;
    for (i, m) in solution.modes.iter().enumerate() {
        let values = [
            m.damped_frequency,
            m.natural_frequency,
            m.damping_ratio,
            m.whirl_ratio,
            m.residual,
        ];
        if !values.iter().all(|v| v.is_finite()) {
            return Err(format!(
                "modal analysis: mode {i} is not finite: {values:?}"
            ));
        }
    }
    if solution.stability.max_real_part.is_nan() || !solution.stability.residual.is_finite() {
        return Err(format!(
            "modal analysis: stability {:?}",
            solution.stability
        ));
    }
    Ok(())
}

/// One case: the file `text`, whose number at `path` is hostile.
fn case(text: String, path: Vec<Step>) -> Result<(), Failure> {
    let started = Instant::now();
    let run = move || match ModelFile::from_toml_str(&text) {
        Err(e) => {
            let message = e.to_string();
            if names_key(&message, &path) {
                Ok(())
            } else {
                Err(format!("the read error does not name the key: {message}"))
            }
        }
        Ok(file) => cheap_analysis(&file).map_err(|e| {
            if names_key(&e, &path) {
                String::new()
            } else {
                format!("read, then: {e}")
            }
        }),
    };
    match bounded(CASE_LIMIT, run) {
        Some(Ok(Ok(()))) => Ok(()),
        // An analysis error that names the key is a right blame.
        Some(Ok(Err(why))) if why.is_empty() => Ok(()),
        Some(Ok(Err(why))) => Err(Failure::WrongBlame(why)),
        Some(Err(panic)) => Err(Failure::Panic(panic)),
        None => {
            assert!(started.elapsed() >= CASE_LIMIT);
            Err(Failure::Timeout)
        }
    }
}

/// Threads that run the cases of the sweep.
const WORKERS: usize = 2;

#[test]
fn every_numeric_field_of_the_shipped_models_is_named_or_harmless() {
    let started = Instant::now();
    // Every case: (model, key, value, text).
    let mut cases = Vec::new();
    for model in MODELS {
        let root: Value = toml::from_str(&model_text(model)).expect("a shipped model parses");
        let mut fields = Vec::new();
        numeric_fields(&root, &mut Vec::new(), &mut fields);
        for (path, integer) in fields {
            for label in VALUES {
                let mut mutated = root.clone();
                *at_path(&mut mutated, &path) = hostile(label, integer);
                let text = toml::to_string(&mutated).expect("a table serializes");
                cases.push((model, path.clone(), label, text));
            }
        }
    }
    let next = AtomicUsize::new(0);
    let outcomes = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..WORKERS {
            scope.spawn(|| {
                while let Some((model, path, label, text)) =
                    cases.get(next.fetch_add(1, Ordering::Relaxed))
                {
                    let outcome = case(text.clone(), path.clone());
                    let key = path_name(path);
                    outcomes
                        .lock()
                        .expect("no worker panics")
                        .push((*model, key, *label, outcome));
                }
            });
        }
    });
    let mut outcomes = outcomes.into_inner().expect("no worker panicked");
    outcomes.sort_by(|a, b| (a.0, &a.1, a.2).cmp(&(b.0, &b.1, b.2)));
    let mut report = String::new();
    let mut failing = 0;
    for (model, key, label, outcome) in &outcomes {
        let case = format!("(\"{model}\", \"{key}\", \"{label}\")");
        let pending = PENDING.contains(&(*model, key.as_str(), *label));
        let line = match outcome {
            Ok(()) if pending => format!("PASSES   {case}: remove it from PENDING"),
            Ok(()) => continue,
            Err(Failure::Panic(p)) => format!("PANIC    {case}: {p}"),
            Err(_) if pending => continue,
            Err(Failure::Timeout) => format!("TIMEOUT  {case}: more than {CASE_LIMIT:?}"),
            Err(Failure::WrongBlame(why)) => format!("BLAME    {case}: {why}"),
        };
        failing += 1;
        writeln!(report, "{line}").unwrap();
    }
    eprintln!(
        "{} cases in {:.1?}: {failing} failing, {} pending in PENDING",
        outcomes.len(),
        started.elapsed(),
        PENDING.len()
    );
    assert!(
        failing == 0,
        "{failing} of {} cases:\n{report}",
        outcomes.len()
    );
}
