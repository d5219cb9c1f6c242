//! Fitting and measured data: parameter recovery from synthetic data, the CUReT rough-plaster
//! fit, the PTFE control, and malformed files.
//!
//! Data are read from `../shared/data/` relative to the workspace (never copied into the
//! project); `PITTED_CURET_DIR` and `PITTED_NIST_FILE` override the locations.

mod common;
use common::data::{curet_dir, nist_file};
use pitted::fitting::{best_fit, fit, fit_many, FitOptions, FitResult, ModelKind};
use pitted::measured::{curet, generic, nist, Measurement};
use pitted::relative_azimuth;
use pitted::{ApertureDistribution, Brdf, Direction, Exact, OrenNayar, Surface};
use rand::{Rng, SeedableRng};
use std::path::{Path, PathBuf};

fn load_curet() -> Option<curet::CuretDatabase> {
    let dir = curet_dir()?;
    Some(curet::load(&dir).unwrap_or_else(|e| {
        panic!(
            "CUReT data not readable at {} (set {}): {e}",
            dir.display(),
            curet::DIR_ENV
        )
    }))
}

/// A deterministic geometry set independent of any data file: θi, θo ∈ {0°, 15°, …, 75°},
/// Δφ ∈ {0°, 45°, 90°, 135°, 180°} (180 geometries), source azimuth 20°.
fn grid_geometries() -> Vec<(Direction, Direction)> {
    let mut g = Vec::new();
    for ti in 0..6 {
        for to in 0..6 {
            for dp in 0..5 {
                let phi_i = 20f64.to_radians();
                let i = Direction::new((15.0 * ti as f64).to_radians(), phi_i).unwrap();
                let e = Direction::new(
                    (15.0 * to as f64).to_radians(),
                    phi_i + (45.0 * dp as f64).to_radians(),
                )
                .unwrap();
                g.push((i, e));
            }
        }
    }
    g
}

/// Standard normal deviate by Box–Muller.
fn gaussian(rng: &mut rand_pcg::Pcg64) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// Measurements of `truth` at `geometries` with Gaussian noise of standard deviation `noise`
/// (sr⁻¹), weight 1.
fn synthetic(
    truth: &dyn Brdf,
    geometries: &[(Direction, Direction)],
    noise: f64,
    seed: u64,
) -> Vec<Measurement> {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    geometries
        .iter()
        .map(|(i, e)| {
            let f = truth.eval(i, e).total;
            Measurement::new(*i, *e, f + noise * gaussian(&mut rng), 1.0).unwrap()
        })
        .collect()
}

fn assert_within_3_stderr(result: &FitResult, truth: &[(&str, f64)]) {
    for &(name, value) in truth {
        let got = result.param(name).unwrap();
        let se = result.stderr_of(name).unwrap();
        assert!(se.is_finite() && se > 0.0, "{name}: stderr {se}");
        assert!(
            (got - value).abs() <= 3.0 * se,
            "{}: {name} = {got} ± {se}, truth {value}",
            result.model
        );
    }
}

#[test]
fn pitted_parameters_are_recovered_within_three_standard_errors() {
    let g = grid_geometries();
    let (rho, psi, cov) = (0.75, 55f64.to_radians(), 0.7);
    let truth = Exact::new(Surface::new(rho, cov, ApertureDistribution::Single(psi)).unwrap());
    let noise = 0.004;
    // Several seeds: each within 3 standard errors, and the reported standard errors describe
    // the actual scatter of the estimates (ratio of empirical to reported within [0.6, 1.6]).
    let mut estimates = Vec::new();
    let mut reported = Vec::new();
    for seed in 0..12 {
        let data = synthetic(&truth, &g, noise, 100 + seed);
        let r = fit(&data, ModelKind::Pitted, &FitOptions::default()).unwrap();
        assert!(r.converged);
        assert_within_3_stderr(&r, &[("albedo", rho), ("aperture", psi), ("coverage", cov)]);
        // the residual RMS estimates the noise
        assert!((r.rms / noise - 1.0).abs() < 0.2, "rms {}", r.rms);
        estimates.push([
            r.param("albedo").unwrap(),
            r.param("aperture").unwrap(),
            r.param("coverage").unwrap(),
        ]);
        reported.push([
            r.stderr_of("albedo").unwrap(),
            r.stderr_of("aperture").unwrap(),
            r.stderr_of("coverage").unwrap(),
        ]);
    }
    for k in 0..3 {
        let n = estimates.len() as f64;
        let mean = estimates.iter().map(|e| e[k]).sum::<f64>() / n;
        let sd = (estimates.iter().map(|e| (e[k] - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let se = reported.iter().map(|s| s[k]).sum::<f64>() / n;
        assert!(
            (0.6..1.6).contains(&(sd / se)),
            "parameter {k}: empirical sd {sd} vs reported stderr {se}"
        );
    }
}

#[test]
fn oren_nayar_and_lambert_parameters_are_recovered() {
    let g = grid_geometries();
    let (sigma, rho) = (25f64.to_radians(), 0.6);
    let truth = OrenNayar::full(rho, sigma).unwrap();
    let data = synthetic(&truth, &g, 0.003, 7);
    let r = fit(&data, ModelKind::OrenNayar, &FitOptions::default()).unwrap();
    assert_within_3_stderr(&r, &[("sigma", sigma), ("albedo", rho)]);

    // Lambert: the estimate is π·mean and its standard error π·s/√n, by hand.
    let truth = pitted::Lambert::new(0.45).unwrap();
    let data = synthetic(&truth, &g, 0.01, 8);
    let r = fit(&data, ModelKind::Lambert, &FitOptions::default()).unwrap();
    assert_within_3_stderr(&r, &[("albedo", 0.45)]);
    let n = data.len() as f64;
    let mean = data.iter().map(|m| m.brdf).sum::<f64>() / n;
    let s2 = data.iter().map(|m| (m.brdf - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let rho_hat = std::f64::consts::PI * mean;
    assert!((r.param("albedo").unwrap() - rho_hat).abs() < 1e-9);
    let se = std::f64::consts::PI * (s2 / n).sqrt();
    assert!((r.stderr_of("albedo").unwrap() / se - 1.0).abs() < 1e-6);
}

#[test]
fn weights_are_honoured_and_zero_weights_ignored() {
    // Noise grows with θo; weights 1/σ²; three wild outliers with weight 0. The data go
    // through the generic CSV reader (a file in a temporary folder).
    let g = grid_geometries();
    let (rho, psi, cov) = (0.6, 70f64.to_radians(), 0.5);
    let truth = Exact::new(Surface::new(rho, cov, ApertureDistribution::Single(psi)).unwrap());
    let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
    let mut csv = String::from("theta_i,phi_i,theta_o,phi_o,brdf,weight\n");
    for (k, (i, e)) in g.iter().enumerate() {
        let sd = 0.002 + 0.01 * e.theta().sin();
        let mut f = truth.eval(i, e).total + sd * gaussian(&mut rng);
        let mut w = 1.0 / (sd * sd);
        if k % 60 == 5 {
            f += 5.0;
            w = 0.0;
        }
        csv += &format!(
            "{},{},{},{},{},{}\n",
            i.theta().to_degrees(),
            i.phi().to_degrees(),
            e.theta().to_degrees(),
            e.phi().to_degrees(),
            f,
            w
        );
    }
    let dir = TempDir::new("weights");
    let path = dir.write("data.csv", &csv);
    let data = generic::load(&path).unwrap();
    assert_eq!(data.len(), g.len());
    let r = fit(&data, ModelKind::Pitted, &FitOptions::default()).unwrap();
    assert_eq!(r.n, g.len() - 3);
    assert_eq!(r.residuals.len(), g.len());
    assert_within_3_stderr(&r, &[("albedo", rho), ("aperture", psi), ("coverage", cov)]);
    // Ignoring the weights lets the outliers in: a much worse fit of the truth.
    let unweighted = fit(
        &data,
        ModelKind::Pitted,
        &FitOptions {
            use_weights: false,
            ..FitOptions::default()
        },
    )
    .unwrap();
    assert_eq!(unweighted.n, g.len());
    assert!(unweighted.rms > 10.0 * r.rms);
}

#[test]
fn mixture_recovers_a_known_mixture() {
    let g = grid_geometries();
    let rho = 0.8;
    let coverage = 0.6;
    // Orifice-area fractions of the plane: 0.18 at 30°, 0.42 at 70° (grid nodes).
    let surface = Surface::new(
        rho,
        coverage,
        ApertureDistribution::Weighted(vec![(30f64.to_radians(), 0.3), (70f64.to_radians(), 0.7)]),
    )
    .unwrap();
    let truth = Exact::new(surface);
    let noise = 0.002;
    let data = synthetic(&truth, &g, noise, 21);
    let r = fit(&data, ModelKind::PittedMixture, &FitOptions::default()).unwrap();
    assert_within_3_stderr(&r, &[("albedo", rho), ("coverage", coverage)]);
    let weights: f64 = r
        .params
        .iter()
        .filter(|(n, _)| n.starts_with("weight_"))
        .map(|p| p.1)
        .sum();
    assert!((weights - r.param("coverage").unwrap()).abs() < 1e-12);
    assert!(r.params.iter().all(|p| p.1 >= 0.0));
    // the fitted model reproduces the truth to within the noise
    let fitted = r.model().unwrap();
    let worst = g
        .iter()
        .map(|(i, e)| (fitted.eval(i, e).total - truth.eval(i, e).total).abs())
        .fold(0.0, f64::max);
    assert!(worst < 2.0 * noise, "worst deviation {worst}");
    assert!((r.rms / noise - 1.0).abs() < 0.2);

    // Fully covered with deep pits: the sum constraint is active.
    let truth = Exact::new(Surface::single(0.7, 80f64.to_radians()).unwrap());
    let data = synthetic(&truth, &g, 0.002, 22);
    let r = fit(&data, ModelKind::PittedMixture, &FitOptions::default()).unwrap();
    let c = r.param("coverage").unwrap();
    assert!(c <= 1.0 && c > 0.97, "coverage {c}");
    assert_within_3_stderr(&r, &[("albedo", 0.7)]);
}

#[test]
fn fitted_models_evaluate_to_the_fitted_predictions() {
    // FitResult::model() goes through the library's BRDF evaluators, independently of the
    // fitters' fast formulas: residual + measured must equal its value at every geometry.
    let g = grid_geometries();
    let truth = Exact::new(
        Surface::new(0.7, 0.8, ApertureDistribution::Single(40f64.to_radians())).unwrap(),
    );
    let data = synthetic(&truth, &g, 0.003, 5);
    for kind in ModelKind::ALL {
        let r = fit(&data, kind, &FitOptions::default()).unwrap();
        let predicted = r.predict(&data).unwrap();
        for (j, m) in data.iter().enumerate() {
            let expect = m.brdf + r.residuals[j];
            assert!(
                (predicted[j] - expect).abs() < 1e-10,
                "{kind}: {} vs {expect}",
                predicted[j]
            );
        }
        assert_eq!(
            r.model().unwrap().name(),
            match kind {
                ModelKind::Pitted | ModelKind::PittedMixture => "exact",
                ModelKind::OrenNayar => "oren-nayar",
                ModelKind::Lambert => "lambert",
                ModelKind::PittedGlossy => "glossy",
                ModelKind::OrenNayarGlossy | ModelKind::OrenNayarGgx => "oren-nayar-glossy",
            }
        );
    }
}

#[test]
fn curet_database_is_read_completely() {
    let Some(db) = load_curet() else { return };
    assert_eq!(db.sample_numbers(), (1..=61).collect::<Vec<u32>>());
    assert_eq!(db.geometries().len(), 205);
    // Independent count of the missing (negative) values straight from the text.
    let text = std::fs::read_to_string(curet_dir().unwrap().join("abrdf.dat")).unwrap();
    let mut total_missing = 0;
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let fields: Vec<&str> = line.split_whitespace().collect();
        let number: u32 = fields[0].parse().unwrap();
        let negative = fields[1..].iter().filter(|f| f.starts_with('-')).count();
        assert_eq!(db.missing_count(number).unwrap(), negative);
        assert_eq!(db.sample(number).unwrap().len(), 205 - negative);
        total_missing += negative;
    }
    assert!(total_missing > 0, "the database has some missing values");
    assert_eq!(curet::sample_name(11), Some("rough plaster"));
    // geometry 2 of table.txt: view (56.25°, 0), source (78.75°, 0): same side, Δφ = 0
    let (i, e) = db.geometries()[1];
    assert!((i.theta().to_degrees() - 78.75).abs() < 1e-4);
    assert!((e.theta().to_degrees() - 56.25).abs() < 1e-4);
    assert!(relative_azimuth(&i, &e).abs() < 1e-9);
}

#[test]
fn curet_rough_plaster_pitted_beats_lambert_and_oren_nayar() {
    let Some(db) = load_curet() else { return };
    let data = db.sample(curet::ROUGH_PLASTER).unwrap();
    assert_eq!(data.len(), 205);
    let options = FitOptions::default();
    let fits: Vec<FitResult> = ModelKind::ALL
        .iter()
        .map(|&k| fit(&data, k, &options).unwrap())
        .collect();
    for r in &fits {
        let params: Vec<String> = r
            .params
            .iter()
            .zip(&r.stderr)
            .filter(|(p, _)| p.1 != 0.0)
            .map(|((n, v), (_, s))| {
                if pitted::fitting::is_angle_parameter(n) {
                    format!("{n} = {:.2}° ± {:.2}°", v.to_degrees(), s.to_degrees())
                } else {
                    format!("{n} = {v:.4} ± {s:.4}")
                }
            })
            .collect();
        println!(
            "sample 11 {:<15} rel_rms {:.4} rms {:.4} sr⁻¹ n {} BIC {:.1}: {}",
            r.model.name(),
            r.rel_rms,
            r.rms,
            r.n,
            r.bic,
            params.join(", ")
        );
        assert!(r.converged);
    }
    let by = |k: ModelKind| fits.iter().find(|f| f.model == k).unwrap();
    let (pitted, mixture, oren_nayar, lambert) = (
        by(ModelKind::Pitted),
        by(ModelKind::PittedMixture),
        by(ModelKind::OrenNayar),
        by(ModelKind::Lambert),
    );
    // The pitted surface fits far better than Lambert ...
    assert!(pitted.rel_rms < 0.5 * lambert.rel_rms);
    // ... and better than Oren–Nayar (found: 6.0 % against 9.5 %), by more than the 1 % margin
    // that best_fit uses, also after charging for its extra parameter (BIC).
    assert!(pitted.rel_rms < 0.8 * oren_nayar.rel_rms);
    assert!(pitted.bic < oren_nayar.bic - 10.0);
    assert_eq!(best_fit(&fits, 0.01).unwrap().model, ModelKind::Pitted);
    // The mixture contains the single-aperture fits on its grid: it is at least as good as the
    // best grid aperture, and not much better than the continuous single aperture.
    assert!(mixture.rel_rms <= pitted.rel_rms * 1.01);
    // A partly covered, fairly grey surface with moderately deep pits, not a flat plane.
    let psi = pitted.param("aperture").unwrap().to_degrees();
    let cov = pitted.param("coverage").unwrap();
    let rho = pitted.param("albedo").unwrap();
    assert!((30.0..85.0).contains(&psi), "aperture {psi}°");
    assert!((0.3..0.95).contains(&cov), "coverage {cov}");
    assert!((0.5..0.9).contains(&rho), "albedo {rho}");
    assert!(pitted.at_bound.is_empty());
}

#[test]
fn multistart_finds_the_same_optimum_from_many_more_starts() {
    // Samples 28 and 36 (without its specular cone) have a flat-surface basin next to a
    // few-deep-pits optimum, which four starts on a coarser coverage grid missed.
    let Some(db) = load_curet() else { return };
    let cases: Vec<(u32, f64)> = vec![
        (10, 0.0),
        (11, 0.0),
        (28, 0.0),
        (30, 0.0),
        (36, 20.0),
        (50, 0.0),
    ];
    for (sample, cone_deg) in cases {
        let data =
            pitted::measured::without_specular(&db.sample(sample).unwrap(), cone_deg.to_radians());
        for kind in [ModelKind::Pitted, ModelKind::OrenNayar] {
            let default = fit(&data, kind, &FitOptions::default()).unwrap();
            let many = fit(
                &data,
                kind,
                &FitOptions {
                    starts: 40,
                    ..FitOptions::default()
                },
            )
            .unwrap();
            assert!(
                default.rms <= many.rms * (1.0 + 1e-6),
                "sample {sample} {kind}: {} vs {} with 40 starts",
                default.rms,
                many.rms
            );
        }
    }
}

#[test]
fn fit_many_agrees_with_fit() {
    let Some(db) = load_curet() else { return };
    let datasets: Vec<Vec<Measurement>> =
        [4, 11, 61].iter().map(|&s| db.sample(s).unwrap()).collect();
    let all = fit_many(&datasets, &ModelKind::ALL, &FitOptions::default());
    assert_eq!(all.len(), 3);
    for (d, row) in all.iter().enumerate() {
        for (m, r) in row.iter().enumerate() {
            let single = fit(&datasets[d], ModelKind::ALL[m], &FitOptions::default()).unwrap();
            // Debug text compares NaN standard errors as equal, and every bit of the numbers
            assert_eq!(format!("{:?}", r.as_ref().unwrap()), format!("{single:?}"));
        }
    }
    // sample 61 has 40 missing values (12 of them written -0.000): 165 used
    assert_eq!(all[2][0].as_ref().unwrap().n, 165);
}

#[test]
fn ptfe_control_is_close_to_lambert() {
    let Some(path) = nist_file() else { return };
    let nist = nist::load(&path).unwrap_or_else(|e| {
        panic!(
            "NIST data not readable at {} (set {}): {e}",
            path.display(),
            nist::FILE_ENV
        )
    });
    assert_eq!(nist.wavelengths(), vec![0.351, 0.532, 0.633, 1.064]);
    let data = nist.measurements(nist::Wavelength::Average).unwrap();
    assert_eq!(data.len(), 1824);
    // Sign convention on the real data: at θi = 75° the BRDF peaks on the specular side
    // (Δφ = 180° in the library's convention), as NIST's README and SOURCE.txt say.
    let peak = data
        .iter()
        .filter(|m| (m.incident.theta().to_degrees() - 75.0).abs() < 1e-6)
        .max_by(|a, b| a.brdf.total_cmp(&b.brdf))
        .unwrap();
    assert!(relative_azimuth(&peak.incident, &peak.exitant) > 150f64.to_radians());

    let options = FitOptions::default();
    let pitted = fit(&data, ModelKind::Pitted, &options).unwrap();
    let lambert = fit(&data, ModelKind::Lambert, &options).unwrap();
    let oren_nayar = fit(&data, ModelKind::OrenNayar, &options).unwrap();
    println!(
        "PTFE pitted: {:?} rel_rms {:.4}; Lambert albedo {:.4} rel_rms {:.4}; Oren–Nayar sigma {:.2}° rel_rms {:.4}",
        pitted.params,
        pitted.rel_rms,
        lambert.param("albedo").unwrap(),
        lambert.rel_rms,
        oren_nayar.param("sigma").unwrap().to_degrees(),
        oren_nayar.rel_rms
    );
    // Criterion for "little roughness": the fitted pitted BRDF stays within 2 % of the
    // Lambertian ρ/π of its own albedo at every measured geometry, and improves the rel_rms over
    // Lambert by less than 1 % of its value. Rough plaster fails both by far (checked below).
    let deviation = |r: &FitResult, data: &[Measurement]| {
        let flat = r.param("albedo").unwrap() / std::f64::consts::PI;
        r.predict(data)
            .unwrap()
            .iter()
            .map(|f| (f - flat).abs() / flat)
            .fold(0.0, f64::max)
    };
    let ptfe_deviation = deviation(&pitted, &data);
    assert!(
        ptfe_deviation < 0.02,
        "PTFE pitted deviates {ptfe_deviation} from Lambert"
    );
    assert!(lambert.rel_rms - pitted.rel_rms < 0.01 * lambert.rel_rms);
    assert!(oren_nayar.param("sigma").unwrap() < 5f64.to_radians());
    let Some(db) = load_curet() else { return };
    let plaster = db.sample(11).unwrap();
    let plaster_fit = fit(&plaster, ModelKind::Pitted, &options).unwrap();
    assert!(deviation(&plaster_fit, &plaster) > 0.2);
}

/// A uniquely named temporary folder, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> TempDir {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let path = std::env::temp_dir().join(format!(
            "pitted-fitting-{tag}-{}-{}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&path).unwrap();
        TempDir(path)
    }
    fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }
    fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn error_of<T: std::fmt::Debug>(r: Result<T, pitted::Error>) -> String {
    r.unwrap_err().to_string()
}

#[test]
fn malformed_curet_files_name_line_and_column() {
    let dir = TempDir::new("curet");
    let table = "1 0.5 0.0 0.3 0.0\r\n2 0.5 0.0 0.7 1.0\r\n3 0.2 3.1 1.0 -1.0\r\n";
    dir.write("table.txt", table);
    // sample 2's second value is not a number
    dir.write("abrdf.dat", "1 0.1 0.2 0.3\n2 0.1 0.2x 0.3\n");
    let e = error_of(curet::load(dir.path()));
    assert!(e.contains("abrdf.dat line 2, column 7:"), "{e}");
    assert!(e.contains("0.2x"), "{e}");
    // a row one value short: the column where the missing value would start
    dir.write("abrdf.dat", "1 0.1 0.2 0.3\n2 0.1 0.2\n");
    let e = error_of(curet::load(dir.path()));
    assert!(
        e.contains("line 2, column 10:") && e.contains("found 3"),
        "{e}"
    );
    // a negative value is missing data, not an error
    dir.write("abrdf.dat", "1 0.1 -0.2 0.3\n");
    let db = curet::load(dir.path()).unwrap();
    assert_eq!(db.sample(1).unwrap().len(), 2);
    assert_eq!(db.missing_count(1).unwrap(), 1);
    // table.txt: an angle beyond 90° (in radians) on line 3, column 9
    dir.write(
        "table.txt",
        "1 0.5 0 0.3 0\n2 0.5 0 0.7 1\n3 0.2 3 1.9 -1\n",
    );
    let e = error_of(curet::load(dir.path()));
    assert!(
        e.contains("table.txt line 3, column 9:") && e.contains("θi"),
        "{e}"
    );
    // a missing file is named
    let e = error_of(curet::load(dir.path().join("nowhere")));
    assert!(e.contains("nowhere") && e.contains("cannot be read"), "{e}");
}

#[test]
fn malformed_generic_and_nist_files_name_line_and_column() {
    let dir = TempDir::new("generic");
    let p = dir.write(
        "d.csv",
        "theta_i,phi_i,theta_o,phi_o,brdf\n30,0,20,0,0.2\n30,0,20,zero,0.2\n",
    );
    let e = error_of(generic::load(&p));
    assert!(
        e.contains("d.csv line 3, column 9:") && e.contains("phi_o"),
        "{e}"
    );
    let p = dir.write(
        "d.csv",
        "# header-less\n30,0,20,0,0.2,1\n30,0,-20,0,0.2,1\n",
    );
    let e = error_of(generic::load(&p));
    assert!(
        e.contains("line 3, column 6:") && e.contains("theta_o"),
        "{e}"
    );
    let p = dir.write("d.csv", "30,0,20,0,0.2,1,7\n");
    let e = error_of(generic::load(&p));
    assert!(e.contains("line 1, column 17:"), "{e}");

    let header = "lambda,thetai,phi,thetar,phir,f_r11\n";
    let p = dir.write(
        "n.csv",
        &format!("{header}0.532,-15,0,30,180,0.31\n0.532,-15,0,30,180,\n"),
    );
    let e = error_of(nist::load(&p));
    assert!(
        e.contains("n.csv line 3, column 20:") && e.contains("f_r11"),
        "{e}"
    );
    let p = dir.write("n.csv", &format!("{header}0.532,-95,0,30,180,0.31\n"));
    let e = error_of(nist::load(&p));
    assert!(
        e.contains("line 2, column 7:") && e.contains("thetai"),
        "{e}"
    );
}

#[test]
fn options_and_empty_data_are_rejected() {
    let g = grid_geometries();
    let truth = pitted::Lambert::new(0.5).unwrap();
    let data = synthetic(&truth, &g, 0.0, 1);
    let bad = [
        FitOptions {
            starts: 0,
            ..FitOptions::default()
        },
        FitOptions {
            max_iterations: 0,
            ..FitOptions::default()
        },
        FitOptions {
            mixture_apertures: vec![],
            ..FitOptions::default()
        },
        FitOptions {
            mixture_apertures: vec![0.5, 0.4],
            ..FitOptions::default()
        },
        FitOptions {
            mixture_apertures: vec![2.0],
            ..FitOptions::default()
        },
    ];
    for o in &bad {
        assert!(fit(&data, ModelKind::Pitted, o).is_err());
    }
    let e = error_of(fit(&[], ModelKind::Lambert, &FitOptions::default()));
    assert!(e.contains("positive weight"), "{e}");
    let zero: Vec<Measurement> = data
        .iter()
        .map(|m| Measurement { weight: 0.0, ..*m })
        .collect();
    assert!(fit(&zero, ModelKind::Pitted, &FitOptions::default()).is_err());
    assert!("oren-nayar".parse::<ModelKind>().unwrap() == ModelKind::OrenNayar);
    assert!("gauss".parse::<ModelKind>().is_err());
}

/// Issue 11: what is not a BRDF, and models with as many parameters as measurements, are
/// refused; the readers take a byte-order mark and refuse an open quote.
#[test]
fn hostile_data_are_refused() {
    let d = |t: f64| Direction::new(t, 0.0).unwrap();
    let rows: Vec<Measurement> = (0..5)
        .map(|k| Measurement::new(d(0.1 * k as f64), d(0.2), 0.1 + 0.01 * k as f64, 1.0).unwrap())
        .collect();
    let o = FitOptions::default();
    let mut negative = rows.clone();
    negative[2].brdf = -0.5;
    let e = fit(&negative, ModelKind::Lambert, &o)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("measurement") && e.contains("3") && e.contains("≥ 0"),
        "{e}"
    );
    let zeros: Vec<Measurement> = rows
        .iter()
        .map(|m| Measurement { brdf: 0.0, ..*m })
        .collect();
    let e = fit(&zeros, ModelKind::Lambert, &o).unwrap_err().to_string();
    assert!(e.contains("all 0"), "{e}");
    // 5 measurements: enough for 1, 2 or 3 parameters, not for the 20 of the mixture
    for kind in [ModelKind::Lambert, ModelKind::OrenNayar, ModelKind::Pitted] {
        assert!(fit(&rows, kind, &o).is_ok(), "{kind}");
        assert!(
            fit(&rows[..kind.parameter_count(&o)], kind, &o).is_err(),
            "{kind}"
        );
    }
    assert_eq!(ModelKind::PittedMixture.parameter_count(&o), 20);
    let e = fit(&rows, ModelKind::PittedMixture, &o)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("20 parameters") && e.contains("at least 21"),
        "{e}"
    );

    let bom = b"\xEF\xBB\xBFtheta_i,phi_i,theta_o,phi_o,brdf\n10,0,20,0,0.3\n";
    assert_eq!(generic::from_reader("b.csv", &bom[..]).unwrap().len(), 1);
    let e = generic::from_reader("q.csv", &b"10,0,20,0,0.3,\"2\n10,0,20,0,0.3\n"[..])
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("q.csv line 1, column 15:") && e.contains("unterminated quote"),
        "{e}"
    );
    let e = nist::from_reader(
        "n.csv",
        &b"lambda,thetai,phi,thetar,phir,f_r11\n0.5,-30,0,30,0,-1\n"[..],
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("line 2, column 16") && e.contains("f_r11 must be ≥ 0"),
        "{e}"
    );
    let db = curet::from_readers(
        "a",
        &b"\xEF\xBB\xBF1 0.1\n"[..],
        "t",
        &b"1 0.5 0 0.3 0\n"[..],
    )
    .unwrap();
    assert_eq!(db.sample_numbers(), vec![1]);
}
