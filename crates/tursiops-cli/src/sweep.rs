//! `tursiops sweep`: many cases on a pool of workers, each result written as soon as it
//! and every case before it are known. Trajectories are dropped once their metrics are
//! computed, so memory does not grow with the number of cases; a case that fails gives a
//! row with its message and the others go on.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use serde::Serialize;
use tursiops::gait::{GaitParams, GaitSpec};

use crate::args::SweepArgs;
use crate::case::{Case, Lists, case};
use crate::output::RunRecord;

/// The most worker threads a command starts.
pub const MAX_THREADS: usize = 256;

/// The most cases one `--cases` file may hold (each is a few hundred bytes in memory).
pub const MAX_CASES: usize = 1_000_000;

/// The worker count for `--threads`: all cores by default, never more than the cases.
pub fn worker_count(threads: Option<usize>, cases: usize) -> anyhow::Result<usize> {
    let n = match threads {
        Some(0) => bail!("--threads 0: must be at least 1"),
        Some(n) if n > MAX_THREADS => bail!("--threads {n}: at most {MAX_THREADS}"),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    Ok(n.min(cases).max(1))
}

/// Runs `work(i)` for `i` in `0..n` on `threads` workers and hands each result to `emit`
/// in index order, as soon as it and all before it are done. Workers take the next
/// index when they finish one, so results arrive nearly in order and few wait. A
/// progress bar goes to stderr when `progress` is set and stderr is a terminal. An error
/// from `emit` (a closed pipe) stops the workers after their current case.
pub fn stream<T, W, E>(
    n: usize,
    threads: usize,
    progress: bool,
    work: W,
    mut emit: E,
) -> anyhow::Result<()>
where
    T: Send,
    W: Fn(usize) -> T + Sync,
    E: FnMut(usize, T) -> anyhow::Result<()>,
{
    let bar = if progress && std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(n as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} cases {msg}",
        ) {
            bar.set_style(style);
        }
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    let result = tursiops::sweep::ordered(n, threads, work, |i, r| {
        bar.inc(1);
        bar.suspend(|| emit(i, r))
    });
    bar.finish_and_clear();
    result
}

/// Runs `cases` and collects their records in order; the first failure is the error.
pub fn run_all(
    cases: &[Case],
    threads: Option<usize>,
    progress: bool,
) -> anyhow::Result<Vec<RunRecord>> {
    let threads = worker_count(threads, cases.len())?;
    let mut out = Vec::with_capacity(cases.len());
    stream(
        cases.len(),
        threads,
        progress,
        |i| cases[i].run().map(|r| cases[i].record(&r)),
        |_, r| {
            out.push(r?);
            Ok(())
        },
    )?;
    Ok(out)
}

/// Which setting a list sweep varies.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Swept {
    Frequency,
    HeadOffset,
}

impl Swept {
    pub fn key(self) -> &'static str {
        match self {
            Swept::Frequency => "pectoral_frequency_hz",
            Swept::HeadOffset => "head_offset_deg",
        }
    }
}

/// The cases of a list sweep: one of `--freq` and `--head-deg` may have several values.
pub fn list_cases(base: &Case, lists: &Lists) -> anyhow::Result<(Vec<Case>, Swept)> {
    match (lists.freq_hz.len() > 1, lists.head_deg.len() > 1) {
        (true, true) => {
            bail!("sweep one parameter at a time: --freq and --head-deg both have several values")
        }
        (true, false) => Ok((
            lists
                .freq_hz
                .iter()
                .map(|&f| base.with(f, lists.head_deg[0]))
                .collect(),
            Swept::Frequency,
        )),
        (false, true) => Ok((
            lists
                .head_deg
                .iter()
                .map(|&h| base.with(lists.freq_hz[0], h))
                .collect(),
            Swept::HeadOffset,
        )),
        (false, false) => Ok((
            vec![base.with(lists.freq_hz[0], lists.head_deg[0])],
            Swept::Frequency,
        )),
    }
}

/// One case of a `--cases` file: its settings as written, and the gait they give.
pub struct FileCase {
    /// Line in the file (CSV) or position of the `[[case]]` table (TOML), from 1.
    pub label: String,
    pub settings: toml::Table,
    pub params: GaitParams,
}

/// Reads a `--cases` file: CSV with a header of gait-file keys (`pectoral_frequency_hz`,
/// `head_offset_deg`, `pectoral_posture_deg`, `pattern`, ...) and one case per row, or
/// TOML with one `[[case]]` table per case holding the same keys. Each case's keys
/// replace those of `base`; the file is parsed whole before anything runs.
pub fn read_cases(path: &Path, base: GaitParams) -> anyhow::Result<Vec<FileCase>> {
    count_cases(path)?;
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    parse_cases(&text, path, base)
}

/// Refuses a `--cases` file of more than [`MAX_CASES`] cases while streaming through it
/// line by line, before the file is held in memory or any case is built: data rows of a
/// CSV file (after the header, blank and `#` lines aside), `[[case]]` headers of a TOML
/// file.
fn count_cases(path: &Path) -> anyhow::Result<()> {
    use std::io::BufRead;
    let file =
        std::fs::File::open(path).with_context(|| format!("{}: cannot read", path.display()))?;
    let csv = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    let mut reader = std::io::BufReader::new(file);
    let mut line = Vec::new();
    let (mut lines, mut cases) = (0usize, 0usize);
    loop {
        line.clear();
        let n = reader
            .read_until(b'\n', &mut line)
            .with_context(|| format!("{}: cannot read", path.display()))?;
        if n == 0 {
            break;
        }
        let text = line.trim_ascii();
        let counts = if csv {
            !text.is_empty() && !text.starts_with(b"#") && {
                lines += 1;
                lines > 1
            }
        } else {
            // `[[case]]`, `[[ case ]]`, ...
            let mut header = text.iter().filter(|b| !b.is_ascii_whitespace());
            b"[[case]]".iter().all(|c| header.next() == Some(c))
        };
        if counts {
            cases += 1;
            if cases > MAX_CASES {
                bail!("{}: more than {MAX_CASES} cases", path.display());
            }
        }
    }
    Ok(())
}

/// Parses a `--cases` file's text; the extension of `path` gives the format, and `path`
/// labels errors.
pub fn parse_cases(text: &str, path: &Path, base: GaitParams) -> anyhow::Result<Vec<FileCase>> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let tables: Vec<(String, toml::Table)> = match ext.as_deref() {
        Some("csv") => csv_tables(text, path)?,
        Some("toml") => toml_tables(text, path)?,
        _ => bail!(
            "{}: a cases file is .csv (a header of gait keys, one case per row) or .toml ([[case]] tables)",
            path.display()
        ),
    };
    if tables.is_empty() {
        bail!("{}: no cases", path.display());
    }
    tables
        .into_iter()
        .map(|(label, settings)| {
            let at = PathBuf::from(format!("{}: {label}", path.display()));
            let params = GaitSpec::from_table(&settings, &at, base)?.params;
            Ok(FileCase {
                label,
                settings,
                params,
            })
        })
        .collect()
}

fn csv_tables(text: &str, path: &Path) -> anyhow::Result<Vec<(String, toml::Table)>> {
    let mut header: Option<Vec<String>> = None;
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let Some(keys) = &header else {
            if let Some(k) = cells.iter().find(|k| k.is_empty()) {
                bail!(
                    "{}: line {}: empty column name {k:?} in the header",
                    path.display(),
                    n + 1
                );
            }
            for (i, k) in cells.iter().enumerate() {
                if let Some(j) = cells[..i].iter().position(|c| c == k) {
                    bail!(
                        "{}: line {}: columns {} and {} are both `{k}`; keep one",
                        path.display(),
                        n + 1,
                        j + 1,
                        i + 1
                    );
                }
            }
            header = Some(cells.iter().map(|c| c.to_string()).collect());
            continue;
        };
        if cells.len() != keys.len() {
            bail!(
                "{}: line {}: {} values for {} columns",
                path.display(),
                n + 1,
                cells.len(),
                keys.len()
            );
        }
        if out.len() >= MAX_CASES {
            bail!("{}: more than {MAX_CASES} cases", path.display());
        }
        let mut table = toml::Table::new();
        for (key, cell) in keys.iter().zip(&cells) {
            let value = if matches!(key.as_str(), "pattern" | "direction") {
                toml::Value::String((*cell).to_string())
            } else {
                match cell.parse::<f64>() {
                    Ok(v) => toml::Value::Float(v),
                    Err(_) => bail!(
                        "{}: line {}: `{key}` = {cell:?}: not a number",
                        path.display(),
                        n + 1
                    ),
                }
            };
            table.insert(key.clone(), value);
        }
        out.push((format!("line {}", n + 1), table));
    }
    if header.is_none() {
        bail!("{}: empty file (no header line)", path.display());
    }
    Ok(out)
}

fn toml_tables(text: &str, path: &Path) -> anyhow::Result<Vec<(String, toml::Table)>> {
    let mut doc: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        anyhow::anyhow!(
            "{}: {}",
            path.display(),
            tursiops::robot::toml_message(Some(text), &e)
        )
    })?;
    if let Some(k) = doc.keys().find(|k| *k != "case") {
        bail!(
            "{}: unknown key `{k}`; a cases file holds only [[case]] tables",
            path.display()
        );
    }
    let Some(cases) = doc.remove("case") else {
        return Ok(Vec::new());
    };
    let toml::Value::Array(cases) = cases else {
        bail!("{}: `case` must be [[case]] tables", path.display());
    };
    if cases.len() > MAX_CASES {
        bail!("{}: more than {MAX_CASES} cases", path.display());
    }
    cases
        .into_iter()
        .enumerate()
        .map(|(i, v)| match v {
            toml::Value::Table(t) => Ok((format!("case {}", i + 1), t)),
            _ => bail!("{}: case {}: not a table", path.display(), i + 1),
        })
        .collect()
}

/// A case that did not run to its metrics: its settings and the reason, one line.
/// The row of a case that failed: the library's.
pub type FailedCase = tursiops::spec::FailedRun;

#[derive(Debug, Serialize)]
#[serde(untagged)]
enum Outcome {
    Done(Box<RunRecord>),
    Failed(FailedCase),
}

/// One row of a sweep's output.
#[derive(Debug, Serialize)]
struct Row<'a> {
    /// Position in the sweep, from 0.
    case: usize,
    /// The `--cases` file's settings for this case, as written.
    #[serde(skip_serializing_if = "Option::is_none")]
    settings: Option<&'a toml::Table>,
    #[serde(flatten)]
    outcome: Outcome,
}

fn failed(c: &Case, e: &anyhow::Error) -> FailedCase {
    failure_row(c, &format!("{e:#}").replace('\n', " "))
}

/// The row of a case that failed with `message`: its settings and the message.
pub fn failure_row(c: &Case, message: &str) -> FailedCase {
    c.failure(&c.gait.params, message)
}

/// How rows are written.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Format {
    Table,
    Json,
    JsonLines,
}

pub fn sweep(a: SweepArgs) -> anyhow::Result<ExitCode> {
    let format = match (a.json, a.jsonl) {
        (true, true) => bail!("--json and --jsonl: choose one"),
        (true, false) => Format::Json,
        (false, true) => Format::JsonLines,
        (false, false) => Format::Table,
    };
    let (base, lists) = case(&a.gait)?;
    // The cases, built lazily by the workers from these.
    let (n, file_cases, list, swept_label) = match &a.cases {
        Some(path) => {
            if lists.freq_hz.len() > 1 || lists.head_deg.len() > 1 {
                bail!(
                    "--cases and a comma list of --freq or --head-deg: give the cases in one place"
                );
            }
            let start = base.with(lists.freq_hz[0], lists.head_deg[0]);
            let cases = read_cases(path, start.gait.params)?;
            let keys: Vec<String> = cases
                .iter()
                .flat_map(|c| c.settings.keys().cloned())
                .collect::<std::collections::BTreeSet<_>>()
                .into_iter()
                .collect();
            (
                cases.len(),
                Some((start, cases)),
                Vec::new(),
                keys.join(", "),
            )
        }
        None => {
            let (cases, swept) = list_cases(&base, &lists)?;
            let ignored = match swept {
                Swept::Frequency if !base.gait.params.pattern.uses_fins() => Some("the fins"),
                Swept::HeadOffset if !base.gait.params.pattern.uses_head() => Some("the head"),
                _ => None,
            };
            if let (Some(what), true) = (ignored, cases.len() > 1) {
                eprintln!(
                    "tursiops: warning: pattern {} does not move {what}: every case of this sweep of {} is the same",
                    base.gait.params.pattern,
                    swept.key()
                );
            }
            (cases.len(), None, cases, swept.key().to_string())
        }
    };
    let threads = worker_count(a.threads, n)?;
    let make = |i: usize| -> Case {
        match &file_cases {
            Some((start, cases)) => {
                let mut c = start.clone();
                c.gait.params = cases[i].params;
                c
            }
            None => list[i].clone(),
        }
    };
    let work = |i: usize| -> (Case, Result<RunRecord, anyhow::Error>) {
        let c = make(i);
        // List cases were all checked by `case()` before the sweep; a file's are checked
        // here, so that a bad row gives an error row and not the end of the sweep.
        let checked = match &file_cases {
            Some(_) => c.check(),
            None => Ok(()),
        };
        let r = checked.and_then(|()| c.run()).map(|r| c.record(&r));
        (c, r)
    };
    let mut stdout = std::io::BufWriter::new(std::io::stdout().lock());
    let mut failures = 0usize;
    match format {
        Format::Table => {
            writeln!(
                stdout,
                "pattern {} ({}), model {}, swept {swept_label}",
                base.gait.params.pattern,
                format!("{:?}", base.gait.params.direction).to_lowercase(),
                base.model.name
            )?;
            writeln!(
                stdout,
                "{:>6} {:>8} {:>9} {:>12} {:>10} {:>8} {:>9} {:>8} {:>12}",
                "case",
                "freq_Hz",
                "head_deg",
                "yaw_rad_s",
                "radius_m",
                "radius_BL",
                "speed_m_s",
                "settled",
                "transient_s"
            )?;
            stdout.flush()?;
        }
        Format::Json => write!(stdout, "[")?,
        Format::JsonLines => {}
    }
    stream(
        n,
        threads,
        format == Format::Table,
        work,
        |i, (c, r): (Case, Result<RunRecord, anyhow::Error>)| {
            let label = file_cases
                .as_ref()
                .map(|(_, cases)| cases[i].label.as_str());
            let outcome = match r {
                Ok(rec) => Outcome::Done(Box::new(rec)),
                Err(e) => {
                    failures += 1;
                    let mut f = failed(&c, &e);
                    if let Some(l) = label {
                        f.error = format!("{l}: {}", f.error);
                    }
                    Outcome::Failed(f)
                }
            };
            let row = Row {
                case: i,
                settings: file_cases.as_ref().map(|(_, cases)| &cases[i].settings),
                outcome,
            };
            match format {
                Format::Table => write_table_row(&mut stdout, &row)?,
                Format::Json => {
                    let text = serde_json::to_string_pretty(&row)?;
                    write!(stdout, "{}\n  ", if i == 0 { "" } else { "," })?;
                    stdout.write_all(text.replace('\n', "\n  ").as_bytes())?;
                }
                Format::JsonLines => {
                    serde_json::to_writer(&mut stdout, &row)?;
                    writeln!(stdout)?;
                }
            }
            stdout.flush()?;
            Ok(())
        },
    )?;
    if format == Format::Json {
        writeln!(stdout, "\n]")?;
    }
    stdout.flush()?;
    if failures > 0 {
        eprintln!("tursiops: error: {failures} of {n} cases failed (their rows carry the message)");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

fn write_table_row(out: &mut impl Write, row: &Row<'_>) -> std::io::Result<()> {
    match &row.outcome {
        Outcome::Done(r) => writeln!(
            out,
            "{:>6} {:>8.3} {:>9.2} {:>12.5} {:>10.4} {:>8.3} {:>9.4} {:>8} {:>12.1}",
            row.case,
            r.pectoral_frequency_hz,
            r.head_offset_deg,
            r.yaw_rate_rad_s,
            r.radius_m.unwrap_or(f64::INFINITY),
            r.radius_bl.unwrap_or(f64::INFINITY),
            r.speed_m_s,
            if r.settled { "yes" } else { "NO" },
            r.transient_s
        ),
        Outcome::Failed(f) => writeln!(
            out,
            "{:>6} {:>8.3} {:>9.2} error: {}",
            row.case, f.pectoral_frequency_hz, f.head_offset_deg, f.error
        ),
    }
}
