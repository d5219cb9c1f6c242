use pitted::brdf::glossy::{flat_wall, glossy_pit_single, Wall};
use pitted::Direction;
fn main() {
    for &(ti, to, po, a) in &[
        (30.0, 30.0, 180.0, 0.2),
        (30.0, 40.0, 150.0, 0.2),
        (60.0, 20.0, 90.0, 0.5),
        (30.0, 30.0, 180.0, 0.01),
    ] {
        let i = Direction::new(f64::to_radians(ti), 0.0).unwrap();
        let e = Direction::new(f64::to_radians(to), f64::to_radians(po)).unwrap();
        let w = Wall::new(0.0, 1.0, a, 1.5).unwrap();
        let flat = flat_wall(&w, &i, &e);
        print!("{ti} {to} {po} α{a}: flat {flat:.6e} |");
        for psi in [1e-2, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 1e-7] {
            let p = glossy_pit_single(psi, &w, &i, &e, 1e-12);
            print!(" {:+.3e}", (p - flat) / flat / (psi * psi));
        }
        println!();
    }
}
