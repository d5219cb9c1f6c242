//! `pitted::format_number`: at most 10 significant digits in messages (issue 11).

use pitted::format_number;

#[test]
fn rounding_noise_from_degree_conversions_disappears() {
    assert_eq!(format_number(60f64.to_radians().to_degrees()), "60");
    assert_eq!(format_number(59.99999999999999), "60");
    assert_eq!(format_number(29.999999999999996), "30");
    assert_eq!(format_number(0.1 + 0.2), "0.3");
    assert_eq!(format_number(-170.5), "-170.5");
    assert_eq!(format_number(1.2345678901234), "1.23456789");
    assert_eq!(format_number(0.0), "0");
    assert_eq!(format_number(f64::NAN), "NaN");
    assert_eq!(format_number(f64::NEG_INFINITY), "-inf");
    assert_eq!(format_number(1e-300), "1e-300");
    assert_eq!(format_number(1e20), "1e20");
    assert_eq!(format_number(1048577.0), "1048577");
}

#[test]
fn at_most_ten_significant_digits_and_within_half_a_unit_of_the_tenth() {
    // a deterministic spread of magnitudes and mantissas
    let mut x = 0.7234_f64;
    for k in 0..2000 {
        x = (x * 9301.0 + 49297.0) % 233280.0 / 233280.0;
        let value = (x - 0.5) * 10f64.powi(k % 40 - 20);
        let text = format_number(value);
        let mantissa = text.split(['e', 'E']).next().unwrap();
        let digits: String = mantissa
            .chars()
            .filter(char::is_ascii_digit)
            .collect::<String>()
            .trim_matches('0') // leading zeros, and trailing ones standing for rounded places
            .to_string();
        assert!(digits.len() <= 10, "{value} → {text}");
        let back: f64 = text.parse().unwrap();
        assert!(
            ((back - value) / value).abs() <= 5.000001e-10,
            "{value} → {text}"
        );
    }
}

#[test]
fn library_errors_use_it() {
    let e = pitted::Surface::new(
        1.0 + 1e-15 + 0.1,
        1.0,
        pitted::ApertureDistribution::Single(1.0),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("got 1.1") && !e.contains("1.1000000"), "{e}");
    let e = pitted::Surface::new(
        1.0,
        1.0,
        pitted::ApertureDistribution::uniform(60f64.to_radians(), 30f64.to_radians()),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("got 60° > 30°"), "{e}");
}
