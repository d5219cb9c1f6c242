//! `pitted brdf`: one evaluation, or a CSV batch evaluated in parallel.

use super::common::{exitant, incident, usage, DirectionArgs, ModelArgs, SurfaceArgs};
use crate::output::{or_stdout, print_line, write_with};
use anyhow::{bail, Context, Result};
use pitted::{Brdf, BrdfValue};
use rayon::prelude::*;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `pitted brdf`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub surface: SurfaceArgs,
    #[command(flatten)]
    pub directions: DirectionArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub wall: super::wall_args::WallArgs,
    /// Print one JSON object (keys brdf, single, multiple, and stderr for stochastic methods);
    /// one evaluation only (a batch writes CSV).
    #[arg(long)]
    pub json: bool,
    /// Batch mode: CSV with header columns theta_i,phi_i,theta_o,phi_o (degrees); optional columns
    /// aperture,albedo,coverage,specular,roughness,ior override the options row by row; other
    /// columns pass through.
    #[arg(long, value_name = "FILE.csv")]
    pub input: Option<PathBuf>,
    /// Batch output file, `-` for stdout (the default). A regular file is written completely or
    /// not at all; stdout, a FIFO or a device is streamed.
    #[arg(long, short = 'o', value_name = "FILE.csv")]
    pub output: Option<PathBuf>,
}

/// Runs `pitted brdf`.
pub fn run(args: Args) -> Result<()> {
    if let Some(input) = &args.input {
        if args.json {
            return Err(usage(
                "--json applies to one evaluation; a batch (--input) writes CSV",
            ));
        }
        if args.directions.theta_i.is_some() || args.directions.theta_o.is_some() {
            return Err(usage(
                "--theta-i and --theta-o apply to one evaluation; a batch (--input) takes the \
                 directions from its columns",
            ));
        }
        args.wall.validate()?;
        return run_batch(&args, input);
    }
    if args.output.is_some() {
        return Err(usage(
            "--output applies to a batch: give --input FILE.csv (one evaluation prints on stdout)",
        ));
    }
    let surface = args.surface.surface()?;
    let model = match args.wall.model(&surface, &args.model)? {
        Some(m) => m,
        None => args.model.model(surface)?,
    };
    let (i, e) = args.directions.directions(None)?;
    let v = model.checked_eval(&i, &e)?;
    let stochastic = args.model.method.is_stochastic();
    if args.json {
        let mut obj = serde_json::json!({
            "brdf": v.total,
            "single": v.single,
            "multiple": v.multiple,
            "method": model.name(),
        });
        if stochastic {
            obj["stderr"] = serde_json::json!(v.stderr.unwrap_or(f64::NAN));
        }
        print_line(&obj.to_string())?;
    } else if stochastic {
        print_line(&format!(
            "{} ± {} sr⁻¹",
            v.total,
            v.stderr.unwrap_or(f64::NAN)
        ))?;
    } else {
        print_line(&v.total.to_string())?;
    }
    Ok(())
}

/// Column positions of the batch input.
struct Columns {
    theta_i: usize,
    phi_i: usize,
    theta_o: usize,
    phi_o: usize,
    aperture: Option<usize>,
    albedo: Option<usize>,
    coverage: Option<usize>,
    specular: Option<usize>,
    roughness: Option<usize>,
    ior: Option<usize>,
}

impl Columns {
    fn from_header(header: &csv::ByteRecord) -> Result<Columns> {
        let find = |name: &str| {
            header
                .iter()
                .position(|h| h.trim_ascii() == name.as_bytes())
        };
        let need = |name: &str| {
            find(name).with_context(|| {
                format!("input has no column '{name}' (needs theta_i,phi_i,theta_o,phi_o)")
            })
        };
        for added in ["brdf", "single", "multiple", "stderr"] {
            if find(added).is_some() {
                bail!("input already has a column '{added}', which the output adds");
            }
        }
        Ok(Columns {
            theta_i: need("theta_i")?,
            phi_i: need("phi_i")?,
            theta_o: need("theta_o")?,
            phi_o: need("phi_o")?,
            aperture: find("aperture"),
            albedo: find("albedo"),
            coverage: find("coverage"),
            specular: find("specular"),
            roughness: find("roughness"),
            ior: find("ior"),
        })
    }
    fn overrides(&self) -> bool {
        self.aperture.is_some()
            || self.albedo.is_some()
            || self.coverage.is_some()
            || self.specular.is_some()
            || self.roughness.is_some()
            || self.ior.is_some()
    }
}

fn parse_field(raw: &[u8], name: &str) -> Result<f64> {
    let text = std::str::from_utf8(raw).unwrap_or("").trim();
    text.parse::<f64>().map_err(|_| {
        anyhow::anyhow!(
            "column {name}: '{}' is not a number",
            String::from_utf8_lossy(raw)
        )
    })
}

/// A batch row where the BRDF diverges (both directions at the horizon, MATH.md §9) gets `inf`
/// in every value column instead of stopping the batch; a single evaluation there is an error.
fn batch_value(v: Result<BrdfValue, pitted::Error>) -> Result<BrdfValue> {
    match v {
        Err(pitted::Error::Diverges { .. }) => Ok(BrdfValue {
            total: f64::INFINITY,
            single: f64::INFINITY,
            multiple: f64::INFINITY,
            stderr: Some(f64::INFINITY),
        }),
        other => Ok(other?),
    }
}

/// Evaluates one row given an accessor for its fields by column index.
fn eval_fields<'a>(
    args: &Args,
    cols: &Columns,
    shared: Option<&dyn Brdf>,
    get: impl Fn(usize) -> &'a [u8],
) -> Result<BrdfValue> {
    let field = |col: usize, name: &str| parse_field(get(col), name);
    let i = incident(field(cols.theta_i, "theta_i")?, field(cols.phi_i, "phi_i")?)?;
    let e = exitant(field(cols.theta_o, "theta_o")?, field(cols.phi_o, "phi_o")?)?;
    if let Some(model) = shared {
        return batch_value(model.checked_eval(&i, &e));
    }
    let s = &args.surface;
    let aperture = cols
        .aperture
        .map(|c| field(c, "aperture"))
        .transpose()?
        .unwrap_or(s.aperture);
    let albedo = cols
        .albedo
        .map(|c| field(c, "albedo"))
        .transpose()?
        .unwrap_or(s.albedo);
    let coverage = cols
        .coverage
        .map(|c| field(c, "coverage"))
        .transpose()?
        .unwrap_or(s.coverage);
    let wall = super::wall_args::WallArgs {
        specular: wall_field(
            cols.specular,
            "specular",
            args.wall.specular,
            0.0,
            1.0,
            &field,
        )?,
        roughness: wall_field(
            cols.roughness,
            "roughness",
            args.wall.roughness,
            0.0,
            1.0,
            &field,
        )?,
        ior: wall_field(cols.ior, "ior", args.wall.ior, 1.0, 3.0, &field)?,
    };
    let model = batch_model(args, &wall, s.surface_with(aperture, albedo, coverage)?)?;
    batch_value(model.checked_eval(&i, &e))
}

/// A wall parameter of a row: its column (checked to lie in `[lo, hi]`, `(lo, hi]` for the index)
/// or the option's value.
fn wall_field(
    col: Option<usize>,
    name: &str,
    default: f64,
    lo: f64,
    hi: f64,
    field: &dyn Fn(usize, &str) -> Result<f64>,
) -> Result<f64> {
    let Some(c) = col else {
        return Ok(default);
    };
    let v = field(c, name)?;
    let open = name == "ior";
    let ok = v.is_finite() && v <= hi && if open { v > lo } else { v >= lo };
    if !ok {
        let range = if open {
            format!("({lo}, {hi}]")
        } else {
            format!("[{lo}, {hi}]")
        };
        bail!("column {name}: must be in {range}, got {v}");
    }
    Ok(v)
}

/// The model of a batch: the glossy one when the walls are glossy (s > 0), else --method's.
fn batch_model(
    args: &Args,
    wall: &super::wall_args::WallArgs,
    surface: pitted::Surface,
) -> Result<Box<dyn Brdf>> {
    Ok(match wall.model(&surface, &args.model)? {
        Some(m) => m,
        None => args.model.model(surface)?,
    })
}

/// What both batch paths (the csv crate's and the plain-CSV fast path) share: the input's name,
/// its columns, the model when no column overrides the options, and the one way a row is
/// evaluated, reported on error and extended with the output's columns.
struct Batch<'a> {
    args: &'a Args,
    name: String,
    cols: Columns,
    shared: Option<Box<dyn Brdf>>,
    stochastic: bool,
}

impl<'a> Batch<'a> {
    fn new(args: &'a Args, name: String, header: &csv::ByteRecord) -> Result<Batch<'a>> {
        let cols = Columns::from_header(header).with_context(|| name.clone())?;
        let shared = if cols.overrides() {
            None
        } else {
            Some(batch_model(args, &args.wall, args.surface.surface()?)?)
        };
        Ok(Batch {
            args,
            name,
            cols,
            shared,
            stochastic: args.model.method.is_stochastic(),
        })
    }

    /// The columns the output adds to the input's.
    fn added_columns(&self) -> &'static [&'static str] {
        if self.stochastic {
            &["brdf", "single", "multiple", "stderr"]
        } else {
            &["brdf", "single", "multiple"]
        }
    }

    /// The values of [`Batch::added_columns`] for one row.
    fn added_values(&self, v: &BrdfValue) -> impl Iterator<Item = f64> {
        let stderr = self.stochastic.then(|| v.stderr.unwrap_or(f64::NAN));
        [v.total, v.single, v.multiple].into_iter().chain(stderr)
    }

    /// The row at input line `line`, its fields by column index.
    fn eval<'f>(&self, line: u64, get: impl Fn(usize) -> &'f [u8]) -> Result<BrdfValue> {
        eval_fields(self.args, &self.cols, self.shared.as_deref(), get)
            .with_context(|| format!("{} line {line}", self.name))
    }

    /// The output lines of plain-CSV input lines (line number, text without its line end): each
    /// passed through byte for byte with the added values appended.
    fn plain_lines(&self, lines: &[(u64, &[u8])], n_fields: usize) -> Result<Vec<u8>> {
        let mut buf = Vec::with_capacity(lines.len() * 96);
        let mut fields: Vec<&[u8]> = Vec::with_capacity(n_fields);
        let mut numbers = ryu::Buffer::new();
        for &(line, text) in lines {
            if text.len() > MAX_LINE_BYTES {
                return Err(self.too_long(line));
            }
            fields.clear();
            fields.extend(text.split(|&b| b == b','));
            if fields.len() != n_fields {
                return Err(self.malformed(
                    line,
                    format!("expected {n_fields} fields, found {}", fields.len()),
                ));
            }
            let v = self.eval(line, |c| fields[c])?;
            buf.extend_from_slice(text);
            for x in self.added_values(&v) {
                buf.push(b',');
                buf.extend_from_slice(numbers.format(x).as_bytes());
            }
            buf.push(b'\n');
        }
        Ok(buf)
    }

    /// The error of a row that is not CSV.
    fn malformed(&self, line: u64, what: impl std::fmt::Display) -> anyhow::Error {
        anyhow::anyhow!("{} line {line}: malformed CSV row: {what}", self.name)
    }

    /// The error of a line over [`MAX_LINE_BYTES`].
    fn too_long(&self, line: u64) -> anyhow::Error {
        anyhow::anyhow!("{} {}", self.name, too_long(line))
    }
}

const CHUNK: usize = 1 << 16;

fn run_batch(args: &Args, input: &PathBuf) -> Result<()> {
    // the output location first, before the input is read (once more when it is written)
    crate::output::Destination::check(or_stdout(args.output.as_deref()))?;
    let name = input.display().to_string();
    let file = std::fs::File::open(input).with_context(|| format!("cannot open {name}"))?;
    let meta = file
        .metadata()
        .with_context(|| format!("cannot read {name}"))?;
    if meta.is_dir() {
        bail!("cannot read {name}: it is a directory");
    }
    // A regular file is read twice: once to find quotes (and check them, so that a bad file
    // writes nothing, even to stdout), then to evaluate. A pipe is read once, checked on the way.
    if meta.is_file() {
        if !file_contains_quote(input)? {
            return run_batch_plain(args, input);
        }
        let mut checked = CheckedInput::new(skip_bom(file)?);
        std::io::copy(&mut checked, &mut std::io::sink())
            .map_err(|e| anyhow::anyhow!("{name} {e}"))?;
    }
    let file = std::fs::File::open(input).with_context(|| format!("cannot open {name}"))?;
    let total_bytes = if meta.is_file() { meta.len() } else { 0 };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(false)
        .buffer_capacity(1 << 16)
        .from_reader(CheckedInput::new(skip_bom(file)?));
    let header = match reader.byte_headers() {
        Ok(h) => h.clone(),
        Err(e) => match e.kind() {
            csv::ErrorKind::Io(io) => bail!("{name} {io}"),
            _ => bail!("{name}: cannot read the header line: {e}"),
        },
    };
    let batch = Batch::new(args, name, &header)?;
    let progress = byte_progress(total_bytes);

    let mut process = |out: &mut dyn Write| -> Result<()> {
        let mut writer = csv::WriterBuilder::new()
            .buffer_capacity(1 << 20)
            .from_writer(out);
        let mut out_header = header.clone();
        for name in batch.added_columns() {
            out_header.push_field(name.as_bytes());
        }
        // The header goes out with the first chunk of rows that evaluated, so that a batch whose
        // first rows fail leaves nothing, on a stream too.
        let mut header_pending = true;
        let mut chunk: Vec<csv::ByteRecord> = Vec::with_capacity(CHUNK);
        let mut done = false;
        let mut numbers = ryu::Buffer::new();
        while !done {
            chunk.clear();
            while chunk.len() < CHUNK {
                let mut rec = csv::ByteRecord::new();
                match reader.read_byte_record(&mut rec) {
                    Ok(true) => chunk.push(rec),
                    Ok(false) => {
                        done = true;
                        break;
                    }
                    Err(e) => {
                        if let csv::ErrorKind::Io(io) = e.kind() {
                            bail!("{} {io}", batch.name);
                        }
                        let line = e.position().map(|p| p.line()).unwrap_or(0);
                        return Err(batch.malformed(line, e));
                    }
                }
            }
            let values: Vec<Result<BrdfValue>> = chunk
                .par_iter()
                .with_min_len(256)
                .map(|rec| {
                    let line = rec.position().map(|p| p.line()).unwrap_or(0);
                    batch.eval(line, |c| rec.get(c).unwrap_or(b""))
                })
                .collect();
            let values = values.into_iter().collect::<Result<Vec<BrdfValue>>>()?;
            if header_pending {
                writer.write_byte_record(&out_header)?;
                header_pending = false;
            }
            for (rec, v) in chunk.iter().zip(values) {
                let mut row = rec.clone();
                for x in batch.added_values(&v) {
                    row.push_field(numbers.format(x).as_bytes());
                }
                writer.write_byte_record(&row)?;
            }
            progress.set_position(reader.position().byte());
        }
        if header_pending {
            writer.write_byte_record(&out_header)?;
        }
        writer.flush()?;
        Ok(())
    };
    let result = write_with(or_stdout(args.output.as_deref()), |w| process(w));
    progress.finish_and_clear();
    result
}

/// The longest input line (record) accepted, in bytes: a longer one is an error, so that memory
/// stays bounded whatever the input.
pub const MAX_LINE_BYTES: usize = 1 << 20;

fn too_long(line: u64) -> String {
    format!("line {line}: longer than {MAX_LINE_BYTES} bytes (1 MiB), the longest line accepted")
}

/// The file without its UTF-8 byte order mark, if it has one.
fn skip_bom(mut file: std::fs::File) -> Result<impl std::io::Read> {
    use std::io::Read;
    let mut head = Vec::with_capacity(3);
    (&mut file)
        .take(3)
        .read_to_end(&mut head)
        .context("cannot read the input")?;
    if head == b"\xEF\xBB\xBF" {
        head.clear();
    }
    Ok(std::io::Cursor::new(head).chain(file))
}

/// Where a CSV reader is within a record (the quoting rules of the `csv` crate).
#[derive(Clone, Copy, PartialEq, Eq)]
enum CsvState {
    FieldStart,
    Unquoted,
    Quoted,
    QuoteInQuoted,
}

/// Passes CSV bytes through while following the quoting, and fails with the line number on a
/// record longer than [`MAX_LINE_BYTES`] or on a quote still open at the end of the input (which
/// the `csv` crate would take as a field running to the end of the file).
struct CheckedInput<R> {
    inner: R,
    state: CsvState,
    line: u64,
    record_start_line: u64,
    quote_line: u64,
    record_bytes: usize,
}

impl<R: std::io::Read> CheckedInput<R> {
    fn new(inner: R) -> Self {
        CheckedInput {
            inner,
            state: CsvState::FieldStart,
            line: 1,
            record_start_line: 1,
            quote_line: 1,
            record_bytes: 0,
        }
    }
}

impl<R: std::io::Read> std::io::Read for CheckedInput<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        let invalid = |m: String| std::io::Error::new(std::io::ErrorKind::InvalidData, m);
        if n == 0 {
            if matches!(self.state, CsvState::Quoted) {
                return Err(invalid(format!(
                    "line {}: unterminated quote (no closing '\"' before the end of the input)",
                    self.quote_line
                )));
            }
            return Ok(0);
        }
        for &b in &buf[..n] {
            use CsvState::*;
            self.state = match (self.state, b) {
                (Quoted, b'"') => QuoteInQuoted,
                (Quoted, _) => Quoted,
                (QuoteInQuoted, b'"') => Quoted,
                (FieldStart, b'"') => {
                    self.quote_line = self.line;
                    Quoted
                }
                (_, b',') => FieldStart,
                (_, b'\n') => FieldStart,
                _ => Unquoted,
            };
            self.record_bytes += 1;
            if b == b'\n' {
                self.line += 1;
                if self.state == FieldStart {
                    self.record_bytes = 0;
                    self.record_start_line = self.line;
                }
            }
            if self.record_bytes > MAX_LINE_BYTES {
                return Err(invalid(too_long(self.record_start_line)));
            }
        }
        Ok(n)
    }
}

/// Whether the file has a double quote anywhere (then the full CSV parser is needed).
fn file_contains_quote(path: &PathBuf) -> Result<bool> {
    use std::io::Read;
    let mut file =
        std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
    let mut buf = vec![0u8; 1 << 22];
    loop {
        let n = file
            .read(&mut buf)
            .with_context(|| format!("cannot read {}", path.display()))?;
        if n == 0 {
            return Ok(false);
        }
        if memchr::memchr(b'"', &buf[..n]).is_some() {
            return Ok(true);
        }
    }
}

/// Lines per parallel task in the plain-CSV path.
const LINES_PER_TASK: usize = 2048;

/// The batch for CSV without quoting (the usual numeric file): blocks of lines are split, parsed,
/// evaluated and formatted in parallel, and every input line is passed through byte for byte.
fn run_batch_plain(args: &Args, input: &PathBuf) -> Result<()> {
    use std::io::Read;
    let name = input.display().to_string();
    let mut file = std::fs::File::open(input).with_context(|| format!("cannot open {name}"))?;
    let total_bytes = file.metadata().map(|m| m.len()).unwrap_or(0);
    let progress = byte_progress(total_bytes);
    const BLOCK: usize = 8 << 20;
    let mut pending: Vec<u8> = Vec::with_capacity(BLOCK * 2);
    let mut block = vec![0u8; BLOCK];
    let mut eof = false;
    // header
    let header_end = loop {
        if let Some(p) = memchr::memchr(b'\n', &pending) {
            break p;
        }
        if pending.len() > MAX_LINE_BYTES {
            bail!("{name} {}", too_long(1));
        }
        if eof {
            if pending.is_empty() {
                bail!("{name}: cannot read the header line: the file is empty");
            }
            break pending.len();
        }
        let n = file
            .read(&mut block)
            .with_context(|| format!("cannot read {name}"))?;
        eof = n == 0;
        pending.extend_from_slice(&block[..n]);
    };
    if header_end > MAX_LINE_BYTES {
        bail!("{name} {}", too_long(1));
    }
    let bom = if pending.starts_with(b"\xEF\xBB\xBF") {
        3
    } else {
        0
    };
    let header_line = trim_cr(&pending[bom..header_end]).to_vec();
    let header = csv::ByteRecord::from(header_line.split(|&b| b == b',').collect::<Vec<&[u8]>>());
    let n_fields = header.len();
    let batch = Batch::new(args, name.clone(), &header)?;
    pending.drain(..(header_end + 1).min(pending.len()));
    let mut line_number: u64 = 2;

    let mut process = |out: &mut dyn Write| -> Result<()> {
        // The header goes out with the first block of rows that evaluated, so that a batch whose
        // first rows fail leaves nothing, on a stream too.
        let mut header_pending = true;
        let mut write_header = |out: &mut dyn Write| -> Result<()> {
            if std::mem::take(&mut header_pending) {
                out.write_all(&header_line)?;
                for name in batch.added_columns() {
                    out.write_all(b",")?;
                    out.write_all(name.as_bytes())?;
                }
                out.write_all(b"\n")?;
            }
            Ok(())
        };
        loop {
            if !eof {
                let n = file
                    .read(&mut block)
                    .with_context(|| format!("cannot read {name}"))?;
                eof = n == 0;
                pending.extend_from_slice(&block[..n]);
            }
            // complete lines only, unless the file has ended
            let usable = if eof {
                pending.len()
            } else {
                match memchr::memrchr(b'\n', &pending) {
                    Some(p) => p + 1,
                    None if pending.len() > MAX_LINE_BYTES => {
                        return Err(batch.too_long(line_number));
                    }
                    None => continue,
                }
            };
            if usable > 0 {
                let lines: Vec<(u64, &[u8])> = pending[..usable]
                    .split(|&b| b == b'\n')
                    .enumerate()
                    .map(|(k, l)| (line_number + k as u64, trim_cr(l)))
                    .filter(|(_, l)| !l.is_empty())
                    .collect();
                line_number += memchr::memchr_iter(b'\n', &pending[..usable]).count() as u64;
                let outputs: Vec<Result<Vec<u8>>> = lines
                    .par_chunks(LINES_PER_TASK)
                    .map(|task| batch.plain_lines(task, n_fields))
                    .collect();
                let outputs = outputs.into_iter().collect::<Result<Vec<Vec<u8>>>>()?;
                write_header(out)?;
                for o in outputs {
                    out.write_all(&o)?;
                }
                pending.drain(..usable);
            }
            progress.inc(usable as u64);
            if eof && pending.is_empty() {
                break;
            }
        }
        write_header(out)
    };
    let result = write_with(or_stdout(args.output.as_deref()), |w| process(w));
    progress.finish_and_clear();
    result
}

fn trim_cr(line: &[u8]) -> &[u8] {
    line.strip_suffix(b"\r").unwrap_or(line)
}

/// A progress bar over the input bytes, shown on stderr for inputs of 8 MB and more.
fn byte_progress(total_bytes: u64) -> indicatif::ProgressBar {
    let progress = indicatif::ProgressBar::new(total_bytes);
    progress.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {bytes}/{total_bytes} {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    if total_bytes < 8 << 20 {
        progress.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    progress
}
