//! `pitted export` end to end: the MERL file decoded by an independent reader written here (after
//! the reference reader's half/difference map and index functions) and compared with
//! `pitted brdf`; the CSV grid; the errors.

mod common;
use common::{check_errors, pitted, words};
use std::f64::consts::PI;
use std::path::Path;

type V = [f64; 3];

fn sph(theta: f64, phi: f64) -> V {
    [
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    ]
}

/// Rodrigues' rotation of `v` about the unit `axis` by `angle`.
fn rotate(v: V, axis: V, angle: f64) -> V {
    let (s, c) = angle.sin_cos();
    let d = v[0] * axis[0] + v[1] * axis[1] + v[2] * axis[2];
    let x = [
        axis[1] * v[2] - axis[2] * v[1],
        axis[2] * v[0] - axis[0] * v[2],
        axis[0] * v[1] - axis[1] * v[0],
    ];
    [0, 1, 2].map(|k| v[k] * c + x[k] * s + axis[k] * d * (1.0 - c))
}

const Y: V = [0.0, 1.0, 0.0];
const Z: V = [0.0, 0.0, 1.0];

/// The reader's `std_coords_to_half_diff_coords`: (θ_half, θ_diff, φ_diff).
fn half_diff(i: V, e: V) -> (f64, f64, f64) {
    let h = [0, 1, 2].map(|k| i[k] + e[k]);
    let n = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
    let h = h.map(|x| x / n);
    let theta_h = h[2].clamp(-1.0, 1.0).acos();
    let phi_h = h[1].atan2(h[0]);
    let d = rotate(rotate(i, Z, -phi_h), Y, -theta_h);
    (theta_h, d[2].clamp(-1.0, 1.0).acos(), d[1].atan2(d[0]))
}

/// The reader's index of a cell.
fn merl_index(theta_h: f64, theta_d: f64, phi_d: f64) -> (usize, usize, usize) {
    let ih = if theta_h <= 0.0 {
        0
    } else {
        ((theta_h / (PI / 2.0) * 90.0 * 90.0).sqrt() as usize).min(89)
    };
    let id = ((theta_d / (PI / 2.0) * 90.0) as usize).min(89);
    let phi_d = if phi_d < 0.0 { phi_d + PI } else { phi_d };
    let ip = ((phi_d / PI * 180.0) as usize).min(179);
    (ih, id, ip)
}

struct Merl {
    data: Vec<f64>,
}

impl Merl {
    fn read(path: &Path) -> Merl {
        let bytes = std::fs::read(path).unwrap();
        let dims: Vec<i32> = (0..3)
            .map(|k| i32::from_le_bytes(bytes[4 * k..4 * k + 4].try_into().unwrap()))
            .collect();
        assert_eq!(dims, [90, 90, 180]);
        let n = 90 * 90 * 180;
        assert_eq!(bytes.len(), 12 + 3 * n * 8);
        let data = bytes[12..]
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        Merl { data }
    }
    /// The reader's `lookup_brdf_val` for one cell: (red, green, blue), sr⁻¹.
    fn cell(&self, (ih, id, ip): (usize, usize, usize)) -> [f64; 3] {
        let n = 90 * 90 * 180;
        let ind = ip + id * 180 + ih * 180 * 90;
        let scales = [1.0 / 1500.0, 1.15 / 1500.0, 1.66 / 1500.0];
        [0, 1, 2].map(|c| self.data[ind + c * n] * scales[c])
    }
}

/// The BRDF column of `pitted brdf --input` for rows (θi, φi, θo, φo) in degrees.
fn cli_brdf(rows: &[[f64; 4]], extra: &[&str], dir: &Path) -> Vec<f64> {
    let input = dir.join("in.csv");
    let mut text = String::from("theta_i,phi_i,theta_o,phi_o\n");
    for r in rows {
        text += &format!("{},{},{},{}\n", r[0], r[1], r[2], r[3]);
    }
    std::fs::write(&input, text).unwrap();
    let out = pitted()
        .args(["brdf", "--input"])
        .arg(&input)
        .args(extra)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let mut reader = csv::Reader::from_reader(out.as_slice());
    let col = reader
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == "brdf")
        .unwrap();
    reader
        .records()
        .map(|r| r.unwrap()[col].parse().unwrap())
        .collect()
}

/// θ, φ in degrees of a unit vector; one below the horizon is moved to it (the documented
/// convention of the export).
fn angles(v: V) -> (f64, f64) {
    let theta = v[0].hypot(v[1]).atan2(v[2]).min(PI / 2.0);
    (theta.to_degrees(), v[1].atan2(v[0]).to_degrees())
}

#[test]
fn merl_file_decodes_to_the_brdf() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("pitted.binary");
    pitted()
        .args(words("export --format merl -o"))
        .arg(&file)
        .args(words("--aperture 60 --coverage 0.7"))
        .args(["--albedo-rgb", "0.8,0.5,0.2"])
        .assert()
        .success();
    let merl = Merl::read(&file);

    // Random direction pairs, looked up as the reader does; each cell must hold the BRDF at the
    // angles that cell stands for: θ_half = (ih/90)²·90°, θ_diff = id°, φ_diff = ip°.
    let mut state = 0x2545F4914F6CDD1Du64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut rows = Vec::new();
    let mut stored = Vec::new();
    while rows.len() < 60 {
        let i = sph(uniform() * 1.48, uniform() * 2.0 * PI);
        let e = sph(uniform() * 1.48, uniform() * 2.0 * PI);
        let (th, td, pd) = half_diff(i, e);
        let cell = merl_index(th, td, pd);
        let (ih, id, ip) = cell;
        let th_n = (ih as f64 / 90.0).powi(2) * PI / 2.0;
        let d = sph((id as f64).to_radians(), (ip as f64).to_radians());
        let i_n = rotate(d, Y, th_n);
        let e_n = rotate(rotate(d, Z, PI), Y, th_n);
        // the cell's own directions map back to it
        assert_eq!(merl_index_of(i_n, e_n), cell);
        if i_n[2] < 0.02 || e_n[2] < 0.02 {
            continue;
        }
        let (ti, pi) = angles(i_n);
        let (to, po) = angles(e_n);
        rows.push([ti, pi, to, po]);
        stored.push(merl.cell(cell));
    }
    // A cell with a direction below the horizon holds the BRDF with it moved to the horizon.
    let th_n = (89.0f64 / 90.0).powi(2) * PI / 2.0;
    let d = sph(60f64.to_radians(), 0.0);
    let (i_n, e_n) = (rotate(d, Y, th_n), rotate(rotate(d, Z, PI), Y, th_n));
    assert!(i_n[2] < 0.0 || e_n[2] < 0.0);
    let (ti, pi) = angles(i_n);
    let (to, po) = angles(e_n);
    rows.push([ti, pi, to, po]);
    stored.push(merl.cell((89, 60, 0)));

    for (c, rho) in ["0.8", "0.5", "0.2"].iter().enumerate() {
        let args = ["--aperture", "60", "--coverage", "0.7", "--albedo", rho];
        let expected = cli_brdf(&rows, &args, dir.path());
        for (k, f) in expected.iter().enumerate() {
            let got = stored[k][c];
            assert!(
                (got - f).abs() <= 1e-9 * f,
                "channel {c}, row {:?}: {got} vs {f}",
                rows[k]
            );
        }
    }
}

fn merl_index_of(i: V, e: V) -> (usize, usize, usize) {
    // nudge into the cell: the nominal angles are the cell's lower corner
    let (th, td, pd) = half_diff(i, e);
    merl_index(th * (1.0 + 1e-9) + 1e-12, td + 1e-9, pd + 1e-9)
}

#[test]
fn csv_grid_matches_the_brdf_command() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("grid.csv");
    pitted()
        .args(words("export --format csv -o"))
        .arg(&file)
        .args(words("--apertures 30:1,90:2 --albedo-rgb 0.9,0.5,0.1"))
        .args(words("--theta-i-step 30 --theta-o-step 40 --dphi-step 90"))
        .assert()
        .success();
    let text = std::fs::read_to_string(&file).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "theta_i,phi_i,theta_o,phi_o,red,green,blue"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4 * 3 * 3);
    let dirs: Vec<[f64; 4]> = rows.iter().map(|r| [r[0], r[1], r[2], r[3]]).collect();
    assert!(dirs
        .iter()
        .any(|d| d[0] == 90.0 && d[2] == 80.0 && d[3] == 180.0));
    for (c, rho) in ["0.9", "0.5", "0.1"].iter().enumerate() {
        let expected = cli_brdf(
            &dirs,
            &["--apertures", "30:1,90:2", "--albedo", rho],
            dir.path(),
        );
        for (r, f) in rows.iter().zip(expected) {
            assert!((r[4 + c] - f).abs() <= 1e-12 * f, "{r:?}: {f}");
        }
    }
}

#[test]
fn bad_options_fail_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.binary");
    let out = out.to_str().unwrap();
    check_errors(
        &[("out", out), ("dir", dir.path().to_str().unwrap())],
        &[
            (
                "export --format merl -o {out} --albedo-rgb 0.5,0.5",
                1,
                "--albedo-rgb",
            ),
            (
                "export --format merl -o {out} --albedo-rgb 0.5,NaN,0.5",
                1,
                "--albedo-rgb",
            ),
            (
                "export --format merl -o {out} --albedo-rgb 0.5,1.5,0.5",
                1,
                "--albedo-rgb",
            ),
            (
                "export --format merl -o {out} --albedo-rgb 0.5,x,0.5",
                1,
                "--albedo-rgb",
            ),
            (
                "export --format merl -o {out} --aperture inf",
                1,
                "aperture",
            ),
            (
                "export --format merl -o {out} --coverage -0.1",
                1,
                "coverage",
            ),
            (
                "export --format merl -o {out} --aperture-range 10:100",
                1,
                "aperture",
            ),
            (
                "export --format csv -o {out} --theta-i-step 0",
                1,
                "--theta-i-step",
            ),
            (
                "export --format csv -o {out} --dphi-step NaN",
                1,
                "--dphi-step",
            ),
            (
                "export --format csv -o {out} --theta-o-step 0.001",
                1,
                "rows",
            ),
            // usage errors
            (
                "export --format merl -o {out} --albedo 0.5 --albedo-rgb 0.5,0.5,0.5",
                2,
                "cannot be used with",
            ),
            ("export -o {out}", 2, "not provided: --format"),
            // never over a directory
            ("export --format merl -o {dir}", 1, "directory"),
        ],
    );
    // nothing written on failure
    assert!(!Path::new(out).exists());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
