//! `pitted fit`: fit the pitted surface, its aperture mixture, Oren–Nayar and Lambert to
//! measured BRDFs: one CUReT sample, a user's CSV, the NIST PTFE file, or all of CUReT.
//!
//! Angles are reported in degrees (parameter names `aperture_deg`, `sigma_deg`); the library
//! works in radians.

use anyhow::{bail, Context, Result};
use pitted::fitting::{
    best_fit, fit, fit_many, is_angle_parameter, FitOptions, FitResult, ModelKind,
};
use pitted::measured::{curet, generic, nist, without_specular, Measurement};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The margin by which a more complex model must lower rel_rms to be called the best
/// (see [`pitted::fitting::best_fit`]): 1 %.
const BEST_MODEL_MARGIN: f64 = 0.01;

/// Which model(s) `--model` fits: one of the library's [`ModelKind`]s, or all of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelChoice {
    /// One model, named as [`ModelKind::name`] spells it.
    One(ModelKind),
    /// Every model, the glossy ones included (without --model: the four matte models).
    All,
}

impl ModelChoice {
    fn kinds(self) -> Vec<ModelKind> {
        match self {
            ModelChoice::One(kind) => vec![kind],
            ModelChoice::All => ModelKind::EVERY.to_vec(),
        }
    }
}

/// `--model`'s values: the library's models in [`ModelKind::EVERY`]'s order, then `all`.
impl clap::ValueEnum for ModelChoice {
    fn value_variants<'a>() -> &'a [Self] {
        const CHOICES: [ModelChoice; ModelKind::EVERY.len() + 1] = {
            let mut choices = [ModelChoice::All; ModelKind::EVERY.len() + 1];
            let mut k = 0;
            while k < ModelKind::EVERY.len() {
                choices[k] = ModelChoice::One(ModelKind::EVERY[k]);
                k += 1;
            }
            choices
        };
        &CHOICES
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let (name, help) = match *self {
            ModelChoice::One(kind) => (kind.name(), model_help(kind)),
            ModelChoice::All => (
                "all",
                "Every model, the glossy ones included (without --model: the four matte models)",
            ),
        };
        Some(clap::builder::PossibleValue::new(name).help(help))
    }
}

/// A model's line in `--model`'s help: what it is and the parameters it fits (angles in degrees
/// on the command line, hence not the library's rustdoc).
fn model_help(kind: ModelKind) -> &'static str {
    match kind {
        ModelKind::Pitted => "Pitted surface, one aperture: albedo, aperture, coverage",
        ModelKind::PittedMixture => "Pitted surface, non-negative mixture of apertures on a grid",
        ModelKind::OrenNayar => "Oren–Nayar full model: sigma, albedo",
        ModelKind::Lambert => "Lambert: albedo",
        ModelKind::PittedGlossy => {
            "Glossy pitted surface (MATH.md §8): albedo, aperture, coverage, specular, roughness \
             (η 1.5)"
        }
        ModelKind::OrenNayarGlossy => {
            "Physically bounded sum Oren–Nayar + s·F(η)·GGX: sigma, albedo, specular ≤ 1, \
             roughness, ior ≤ 3"
        }
        ModelKind::OrenNayarGgx => {
            "Unbounded sum Oren–Nayar + ks·F(1.5)·GGX: sigma, albedo, ks ≤ 100, roughness"
        }
    }
}

/// The models of `--model`, without it the four matte models (pitted, pitted-mixture,
/// oren-nayar, lambert).
fn chosen_models(choice: Option<ModelChoice>) -> Vec<ModelKind> {
    choice.map_or_else(|| ModelKind::ALL.to_vec(), ModelChoice::kinds)
}

/// Arguments of `pitted fit`.
#[derive(clap::Args, Debug)]
#[command(group(
    clap::ArgGroup::new("source")
        .required(true)
        .args(["sample", "all", "data", "nist"])
))]
pub struct Args {
    /// Folder with CUReT's abrdf.dat and table.txt [default: $PITTED_CURET_DIR, else
    /// ../shared/data/curet-brdf].
    #[arg(long, value_name = "DIR")]
    pub curet_dir: Option<PathBuf>,
    /// Fit one CUReT sample (1 to 61; 11 is the paper's rough plaster).
    #[arg(long, value_name = "N")]
    pub sample: Option<u32>,
    /// Fit every CUReT sample with every model: CSV with -o, Markdown table on stdout or
    /// --markdown.
    #[arg(long, conflicts_with_all = ["json", "residuals"])]
    pub all: bool,
    /// Fit a CSV of measurements: theta_i,phi_i,theta_o,phi_o,brdf[,weight] (degrees, sr⁻¹).
    #[arg(long, value_name = "FILE.csv")]
    pub data: Option<PathBuf>,
    /// Fit the NIST PTFE data file (its sign convention is converted).
    #[arg(long, value_name = "FILE.csv")]
    pub nist: Option<PathBuf>,
    /// With --nist: one wavelength in µm (e.g. 0.532) instead of the mean over wavelengths.
    #[arg(
        long,
        value_name = "UM",
        requires = "nist",
        allow_negative_numbers = true
    )]
    pub wavelength: Option<f64>,
    /// Model to fit [default: the four matte models pitted, pitted-mixture, oren-nayar, lambert;
    /// `all` adds pitted-glossy, oren-nayar-glossy and oren-nayar-ggx].
    #[arg(long, value_enum)]
    pub model: Option<ModelChoice>,
    /// Print JSON: one object per fit (keys model, fitted, params, stderr, rms, rel_rms, n, bic,
    /// at_bound, undetermined, converged); an array for several models, where a model with too
    /// few measurements is {model, fitted: false, reason, n, parameters}. Angles in degrees
    /// (aperture_deg, sigma_deg); a standard error is null where the data do not determine the
    /// parameter (then listed in undetermined) or the mixture's constraints fix it.
    #[arg(long)]
    pub json: bool,
    /// With --json: include the residuals (model − measured, sr⁻¹, in input order).
    #[arg(long, requires = "json")]
    pub residuals: bool,
    /// With --all: write the CSV table here (written completely or not at all).
    #[arg(long, short = 'o', value_name = "FILE.csv", requires = "all")]
    pub output: Option<PathBuf>,
    /// With --all: write the Markdown table here instead of stdout.
    #[arg(long, value_name = "FILE.md", requires = "all")]
    pub markdown: Option<PathBuf>,
    /// Ignore the measurements' weights (every measurement counts equally).
    #[arg(long)]
    pub no_weights: bool,
    /// Levenberg–Marquardt runs from the best distinct grid candidates.
    #[arg(long, default_value_t = 6)]
    pub starts: usize,
    /// Leave out measurements whose view lies within this angle (degrees) of the specular
    /// direction: compares the diffuse models on glossy samples without their highlights.
    #[arg(
        long,
        default_value_t = 0.0,
        value_name = "DEG",
        allow_negative_numbers = true
    )]
    pub exclude_specular: f64,
    /// Aperture step of the mixture's grid, degrees (grid: step, 2·step, …, 90).
    #[arg(
        long,
        default_value_t = 5.0,
        value_name = "DEG",
        allow_negative_numbers = true
    )]
    pub mixture_step: f64,
}

/// The CUReT folder: `--curet-dir`, else `$PITTED_CURET_DIR`, else `../shared/data/curet-brdf`.
pub fn curet_dir(explicit: Option<&Path>) -> PathBuf {
    if let Some(dir) = explicit {
        return dir.to_path_buf();
    }
    curet::default_dir()
}

fn options(args: &Args) -> Result<FitOptions> {
    let step = args.mixture_step;
    if !(step.is_finite() && step > 0.0 && step <= 90.0) {
        bail!("--mixture-step must be in (0, 90] degrees, got {step}");
    }
    let count = (90.0 / step + 1e-9).floor() as usize;
    if count > 180 {
        bail!("--mixture-step {step} gives more than 180 grid apertures; use at least 0.5");
    }
    let mut apertures: Vec<f64> = (1..=count)
        .map(|k| (step * k as f64).to_radians())
        .collect();
    let ends_at_90 = match apertures.last() {
        Some(&a) => (a.to_degrees() - 90.0).abs() <= 1e-9,
        None => false,
    };
    if !ends_at_90 {
        apertures.push(90f64.to_radians());
    }
    let cone = args.exclude_specular;
    if !(cone.is_finite() && (0.0..180.0).contains(&cone)) {
        bail!("--exclude-specular must be in [0, 180) degrees, got {cone}");
    }
    let options = FitOptions {
        use_weights: !args.no_weights,
        starts: args.starts,
        mixture_apertures: apertures,
        ..FitOptions::default()
    };
    options.validate()?;
    Ok(options)
}

/// Runs `pitted fit`.
pub fn run(args: Args) -> Result<()> {
    let options = options(&args)?;
    if args.all {
        return run_all(&args, &options);
    }
    let (mut label, data, missing) = load_one(&args)?;
    let data = exclude_specular(&args, data, &mut label)?;
    check_measurements(&data, &label)?;
    // a model needs more measurements (of positive weight) than it has parameters
    let used = data
        .iter()
        .filter(|m| !options.use_weights || m.weight > 0.0)
        .count();
    let kinds = chosen_models(args.model);
    let mut outcomes = Vec::with_capacity(kinds.len());
    for kind in kinds {
        let p = kind.parameter_count(&options);
        if used <= p {
            let reason = format!(
                "{kind} has {p} parameters and needs at least {} measurements with positive \
                 weight, got {used}",
                p + 1
            );
            if !matches!(args.model, None | Some(ModelChoice::All)) {
                bail!("{label}: {reason}");
            }
            outcomes.push(Outcome::NotFitted { kind, reason });
            continue;
        }
        let f = fit(&data, kind, &options).with_context(|| format!("fitting {kind}"))?;
        outcomes.push(Outcome::Fitted(f));
    }
    if !outcomes.iter().any(|o| matches!(o, Outcome::Fitted(_))) {
        bail!(
            "{label}: {used} measurements with positive weight are too few for any model \
             (Lambert, with 1 parameter, needs 2)"
        );
    }
    if args.json {
        let objects: Vec<serde_json::Value> = outcomes
            .iter()
            .map(|o| match o {
                Outcome::Fitted(f) => fit_json(f, args.residuals),
                Outcome::NotFitted { kind, reason } => serde_json::json!({
                    "model": kind.name(),
                    "fitted": false,
                    "reason": reason,
                    "n": used,
                    "parameters": kind.parameter_count(&options),
                }),
            })
            .collect();
        let value = if objects.len() == 1 {
            objects.into_iter().next().unwrap_or_default()
        } else {
            serde_json::Value::Array(objects)
        };
        println!("{value}");
    } else {
        print!("{}", text_report(&label, data.len(), missing, &outcomes));
    }
    Ok(())
}

/// A model's fit, or why it was not fitted.
enum Outcome {
    Fitted(FitResult),
    NotFitted { kind: ModelKind, reason: String },
}

/// The measurements must be BRDF values (finite, ≥ 0) and not all 0. The readers already refuse
/// negative values with the file's line; this names the measurement for any other source.
fn check_measurements(data: &[Measurement], label: &str) -> Result<()> {
    if let Some((k, m)) = data
        .iter()
        .enumerate()
        .find(|(_, m)| !(m.brdf.is_finite() && m.brdf >= 0.0))
    {
        bail!(
            "{label}: measurement {} has BRDF {}; a BRDF is finite and ≥ 0",
            k + 1,
            m.brdf
        );
    }
    if data.iter().all(|m| m.brdf == 0.0) {
        bail!("{label}: every measured BRDF is 0; there is nothing to fit");
    }
    Ok(())
}

/// The measurements outside the `--exclude-specular` cone (all of them when it is 0); notes the
/// cone in `label`.
fn exclude_specular(
    args: &Args,
    data: Vec<Measurement>,
    label: &mut String,
) -> Result<Vec<Measurement>> {
    if args.exclude_specular <= 0.0 {
        return Ok(data);
    }
    let kept = without_specular(&data, args.exclude_specular.to_radians());
    let _ = write!(
        label,
        ", {} within {}° of the specular direction left out",
        data.len() - kept.len(),
        args.exclude_specular
    );
    if kept.is_empty() {
        bail!(
            "--exclude-specular {} leaves no measurements",
            args.exclude_specular
        );
    }
    Ok(kept)
}

/// The data of a single fit with a label and the number of missing values.
fn load_one(args: &Args) -> Result<(String, Vec<Measurement>, usize)> {
    if let Some(number) = args.sample {
        let dir = curet_dir(args.curet_dir.as_deref());
        let db = curet::load(&dir)?;
        let data = db.sample(number)?;
        let missing = db.missing_count(number)?;
        return Ok((
            format!("CUReT sample {}", curet::sample_label(number)),
            data,
            missing,
        ));
    }
    if let Some(path) = &args.data {
        let data = generic::load(path)?;
        return Ok((path.display().to_string(), data, 0));
    }
    if let Some(path) = &args.nist {
        let file = nist::load(path)?;
        let (selection, what) = match args.wavelength {
            Some(um) => (nist::Wavelength::Single(um), format!("{um} µm")),
            None => (
                nist::Wavelength::Average,
                "mean over wavelengths".to_string(),
            ),
        };
        let data = file.measurements(selection)?;
        return Ok((format!("{} ({what})", path.display()), data, 0));
    }
    bail!("one of --sample, --all, --data or --nist is required")
}

/// A parameter's name and value (and standard error) as the CLI reports them: angles in degrees
/// with the suffix `_deg`.
fn display_parameter(name: &str, value: f64) -> (String, f64) {
    if is_angle_parameter(name) {
        (format!("{name}_deg"), value.to_degrees())
    } else {
        (name.to_string(), value)
    }
}

fn number_or_null(v: f64) -> serde_json::Value {
    serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, serde_json::Value::Number)
}

/// The JSON object of one fit.
fn fit_json(fit: &FitResult, residuals: bool) -> serde_json::Value {
    let mut params = serde_json::Map::new();
    let mut stderr = serde_json::Map::new();
    for ((name, value), (_, se)) in fit.params.iter().zip(&fit.stderr) {
        let (shown, v) = display_parameter(name, *value);
        let (_, s) = display_parameter(name, *se);
        params.insert(shown.clone(), number_or_null(v));
        stderr.insert(shown, number_or_null(s));
    }
    let at_bound: Vec<serde_json::Value> = fit
        .at_bound
        .iter()
        .map(|n| serde_json::Value::String(display_parameter(n, 0.0).0))
        .collect();
    let undetermined: Vec<serde_json::Value> = fit
        .stderr
        .iter()
        .filter(|(_, se)| se.is_infinite())
        .map(|(n, _)| serde_json::Value::String(display_parameter(n, 0.0).0))
        .collect();
    let mut object = serde_json::json!({
        "model": fit.model.name(),
        "params": params,
        "stderr": stderr,
        "rms": number_or_null(fit.rms),
        "rel_rms": number_or_null(fit.rel_rms),
        "n": fit.n,
        "bic": number_or_null(fit.bic),
        "at_bound": at_bound,
        "undetermined": undetermined,
        "converged": fit.converged,
        "fitted": true,
    });
    if residuals {
        object["residuals"] = fit.residuals.iter().map(|&r| number_or_null(r)).collect();
    }
    object
}

/// `value ± stderr` with units, skipping zero mixture weights.
fn parameter_text(fit: &FitResult) -> String {
    let mut parts = Vec::new();
    for ((name, value), (_, se)) in fit.params.iter().zip(&fit.stderr) {
        if name.starts_with("weight_") && *value == 0.0 {
            continue;
        }
        let (unit, v, s) = if is_angle_parameter(name) {
            ("°", value.to_degrees(), se.to_degrees())
        } else {
            ("", *value, *se)
        };
        let digits = if unit.is_empty() { 4 } else { 2 };
        let err = if s.is_infinite() {
            " (undetermined)".to_string()
        } else if s.is_nan() {
            // only the mixture's constrained parameters (the coverage at 1) have none
            " (fixed by the constraints)".to_string()
        } else {
            format!(" ± {}{unit}", stderr_text(s, digits))
        };
        parts.push(format!("{name} {v:.digits$}{unit}{err}"));
    }
    parts.join(", ")
}

/// A standard error with `digits` decimals, or with two significant digits where those
/// decimals would show nothing (never "0.0000" for an error that is not 0).
fn stderr_text(s: f64, digits: usize) -> String {
    if s == 0.0 {
        "0 (the model reproduces the data exactly)".to_string()
    } else if s < 0.5 * 10f64.powi(-(digits as i32)) {
        format!("{s:.1e}")
    } else {
        format!("{s:.digits$}")
    }
}

fn text_report(label: &str, n: usize, missing: usize, outcomes: &[Outcome]) -> String {
    let fits: Vec<FitResult> = outcomes
        .iter()
        .filter_map(|o| match o {
            Outcome::Fitted(f) => Some(f.clone()),
            Outcome::NotFitted { .. } => None,
        })
        .collect();
    let mut s = String::new();
    let _ = write!(s, "{label}: {n} measurements");
    if missing > 0 {
        let _ = write!(s, " ({missing} missing values skipped)");
    }
    s.push('\n');
    let _ = writeln!(
        s,
        "{:<15} {:>8} {:>12} {:>9}  parameters",
        "model", "rel_rms", "rms (sr⁻¹)", "BIC"
    );
    for o in outcomes {
        match o {
            Outcome::Fitted(f) => {
                let _ = writeln!(
                    s,
                    "{:<15} {:>8.4} {:>12.5} {:>9.1}  {}",
                    f.model.name(),
                    f.rel_rms,
                    f.rms,
                    f.bic,
                    parameter_text(f)
                );
            }
            Outcome::NotFitted { kind, reason } => {
                let _ = writeln!(s, "{:<15} not fitted: {reason}", kind.name());
            }
        }
    }
    if fits.len() > 1 {
        if let Some(best) = best_fit(&fits, BEST_MODEL_MARGIN) {
            let _ = writeln!(
                s,
                "best: {} (lowest rel_rms; a model with more parameters must improve it by more \
                 than 1 %)",
                best.model.name()
            );
        }
    }
    s
}

/// Fits every CUReT sample with every model; CSV and Markdown.
fn run_all(args: &Args, options: &FitOptions) -> Result<()> {
    // Both outputs are checked before minutes of fitting, and replaced together or not at all.
    let mut outputs = crate::output::Transaction::new();
    let csv_slot = args.output.as_deref().map(|p| outputs.add(p)).transpose()?;
    let markdown_slot = args
        .markdown
        .as_deref()
        .map(|p| outputs.add(p))
        .transpose()?;
    let dir = curet_dir(args.curet_dir.as_deref());
    let db = curet::load(&dir)?;
    let numbers = db.sample_numbers();
    let cone = args.exclude_specular.to_radians();
    let datasets: Vec<Vec<Measurement>> = numbers
        .iter()
        .map(|&n| {
            db.sample(n).map(|d| {
                if cone > 0.0 {
                    without_specular(&d, cone)
                } else {
                    d
                }
            })
        })
        .collect::<Result<_, _>>()?;
    let models = chosen_models(args.model);
    let results = fit_all_with_progress(&datasets, &models, options);
    let mut table: Vec<(u32, Vec<FitResult>)> = Vec::with_capacity(numbers.len());
    for (number, row) in numbers.iter().zip(results) {
        let fits = row
            .into_iter()
            .zip(models.iter().copied())
            .map(|(r, m)| r.with_context(|| format!("fitting {m} to CUReT sample {number}")))
            .collect::<Result<Vec<_>>>()?;
        table.push((*number, fits));
    }
    if let Some(slot) = csv_slot {
        outputs.write(slot, csv_table(&table, options).as_bytes())?;
    }
    let mut markdown = markdown_table(&table, &models);
    if args.exclude_specular > 0.0 {
        let _ = writeln!(
            markdown,
            "Measurements within {}° of the specular direction were left out.",
            args.exclude_specular
        );
    }
    match markdown_slot {
        Some(slot) => {
            outputs.write(slot, markdown.as_bytes())?;
            outputs.commit()
        }
        None => {
            outputs.commit()?;
            print!("{markdown}");
            Ok(())
        }
    }
}

/// `fit_many` with a progress bar on stderr (hidden when stderr is not a terminal); the glossy
/// pit's fits take seconds each, the others milliseconds.
fn fit_all_with_progress(
    datasets: &[Vec<Measurement>],
    models: &[ModelKind],
    options: &FitOptions,
) -> Vec<Vec<std::result::Result<FitResult, pitted::Error>>> {
    use rayon::prelude::*;
    if !models.contains(&ModelKind::PittedGlossy) {
        return fit_many(datasets, models, options);
    }
    let bar = indicatif::ProgressBar::new((datasets.len() * models.len()) as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "fitting [{elapsed_precise}] {wide_bar} {pos}/{len} fits ({eta} left)",
    ) {
        bar.set_style(style);
    }
    let jobs: Vec<(usize, usize)> = (0..datasets.len())
        .flat_map(|d| (0..models.len()).map(move |m| (d, m)))
        .collect();
    let flat: Vec<std::result::Result<FitResult, pitted::Error>> = jobs
        .par_iter()
        .map(|&(d, m)| {
            let r = fit(&datasets[d], models[m], options);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    let mut out: Vec<Vec<std::result::Result<FitResult, pitted::Error>>> = (0..datasets.len())
        .map(|_| Vec::with_capacity(models.len()))
        .collect();
    for ((d, _), r) in jobs.iter().zip(flat) {
        out[*d].push(r);
    }
    out
}

/// The fixed parameter columns of the CSV (display names), each followed by its `_stderr`.
const SCALAR_COLUMNS: [&str; 8] = [
    "albedo",
    "aperture_deg",
    "coverage",
    "sigma_deg",
    "specular",
    "roughness",
    "ior",
    "ks",
];

fn csv_number(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        v.to_string()
    }
}

/// A standard error's cell: `undetermined` where the data do not determine the parameter, empty
/// where the mixture's constraints fix it.
fn csv_stderr(s: f64) -> String {
    if s.is_infinite() {
        "undetermined".to_string()
    } else {
        csv_number(s)
    }
}

/// One row per sample and model: `sample,model,rms,rel_rms,n`, then albedo, aperture_deg,
/// coverage, sigma_deg with their `_stderr` columns, the mixture's `weight_<deg>` columns, and
/// `bic`. Cells of parameters a model does not have are empty; an undetermined standard error
/// is `undetermined`, one that does not exist (a parameter fixed by the mixture's constraints)
/// is empty.
fn csv_table(table: &[(u32, Vec<FitResult>)], options: &FitOptions) -> String {
    let weight_columns: Vec<String> = options
        .mixture_apertures
        .iter()
        .map(|a| pitted::fitting::mixture::weight_name(*a))
        .collect();
    let mut out = String::from("sample,model,rms,rel_rms,n");
    for c in SCALAR_COLUMNS {
        let _ = write!(out, ",{c},{c}_stderr");
    }
    for c in &weight_columns {
        let _ = write!(out, ",{c}");
    }
    out.push_str(",bic\n");
    for (number, fits) in table {
        for f in fits {
            let _ = write!(
                out,
                "{number},{},{},{},{}",
                f.model.name(),
                csv_number(f.rms),
                csv_number(f.rel_rms),
                f.n
            );
            let shown: Vec<(String, f64, f64)> = f
                .params
                .iter()
                .zip(&f.stderr)
                .map(|((n, v), (_, s))| {
                    let (name, v) = display_parameter(n, *v);
                    (name, v, display_parameter(n, *s).1)
                })
                .collect();
            for c in SCALAR_COLUMNS {
                match shown.iter().find(|p| p.0 == c) {
                    Some((_, v, s)) => {
                        let _ = write!(out, ",{},{}", csv_number(*v), csv_stderr(*s));
                    }
                    None => out.push_str(",,"),
                }
            }
            for c in &weight_columns {
                match shown.iter().find(|p| &p.0 == c) {
                    Some((_, v, _)) => {
                        let _ = write!(out, ",{}", csv_number(*v));
                    }
                    None => out.push(','),
                }
            }
            let _ = writeln!(out, ",{}", csv_number(f.bic));
        }
    }
    out
}

/// `| sample | pitted | pitted-mixture | oren-nayar | lambert | best |` with rel_rms, and a
/// count of wins per model below.
fn markdown_table(table: &[(u32, Vec<FitResult>)], models: &[ModelKind]) -> String {
    let models = models.to_vec();
    let mut out = String::from("| sample |");
    for m in &models {
        let _ = write!(out, " {m} |");
    }
    out.push_str(" best |\n|---|");
    for _ in &models {
        out.push_str("---:|");
    }
    out.push_str("---|\n");
    let mut wins = vec![0usize; models.len()];
    let (mut pitted_better, mut oren_nayar_better) = (0, 0);
    // glossy pit against the bounded sum, and against the matte pit: (better, worse)
    let (mut glossy_vs_sum, mut glossy_vs_matte) = ((0, 0), (0, 0));
    for (number, fits) in table {
        let _ = write!(out, "| {} |", curet::sample_label(*number));
        for &m in &models {
            match fits.iter().find(|f| f.model == m) {
                Some(f) => {
                    let _ = write!(out, " {:.4} |", f.rel_rms);
                }
                None => out.push_str(" |"),
            }
        }
        let best = best_fit(fits, BEST_MODEL_MARGIN);
        if let Some(b) = best {
            if let Some(k) = models.iter().position(|&m| m == b.model) {
                wins[k] += 1;
            }
        }
        let _ = writeln!(out, " {} |", best.map_or("", |b| b.model.name()));
        let get = |k: ModelKind| fits.iter().find(|f| f.model == k).map(|f| f.rel_rms);
        if let (Some(p), Some(o)) = (get(ModelKind::Pitted), get(ModelKind::OrenNayar)) {
            if p < o * (1.0 - BEST_MODEL_MARGIN) {
                pitted_better += 1;
            } else if o < p * (1.0 - BEST_MODEL_MARGIN) {
                oren_nayar_better += 1;
            }
        }
        if let Some(g) = get(ModelKind::PittedGlossy) {
            for (other, tally) in [
                (ModelKind::OrenNayarGlossy, &mut glossy_vs_sum),
                (ModelKind::Pitted, &mut glossy_vs_matte),
            ] {
                if let Some(o) = get(other) {
                    if g < o {
                        tally.0 += 1;
                    } else if o < g {
                        tally.1 += 1;
                    }
                }
            }
        }
    }
    let _ = write!(out, "\nBest model (lowest rel_rms; a model with more parameters must lower it by more than 1 %) over {} samples:", table.len());
    for (m, w) in models.iter().zip(&wins) {
        let _ = write!(out, " {m} {w},");
    }
    out.pop();
    let _ = writeln!(
        out,
        ".\nPitted against Oren–Nayar (by more than 1 % of rel_rms): pitted better on {pitted_better}, \
         Oren–Nayar better on {oren_nayar_better}, within 1 % on {}.",
        table.len() - pitted_better - oren_nayar_better
    );
    if models.contains(&ModelKind::PittedGlossy) {
        let _ = writeln!(
            out,
            "pitted-glossy against oren-nayar-glossy (lower rel_rms): better on {}, worse on {}; \
             against the matte pitted model: better on {}, worse on {}.",
            glossy_vs_sum.0, glossy_vs_sum.1, glossy_vs_matte.0, glossy_vs_matte.1
        );
    }
    out
}
