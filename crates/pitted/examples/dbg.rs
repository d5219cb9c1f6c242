use pitted::spherical_caps::*;
use pitted::Vec3;
use std::f64::consts::PI;
fn brute(caps: &[Cap], n: usize) -> (f64, f64) {
    let mut area = 0.0;
    let mut xy = 0.0;
    let dth = PI / n as f64;
    let dph = 2.0 * PI / (2 * n) as f64;
    for it in 0..n {
        let th = (it as f64 + 0.5) * dth;
        for ip in 0..2 * n {
            let ph = (ip as f64 + 0.5) * dph;
            let m = Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
            if caps.iter().all(|c| c.contains(m)) {
                area += th.sin() * dth * dph;
                xy += m.x * m.z * th.sin() * dth * dph;
            }
        }
    }
    (area, xy)
}
fn main() {
    let h = PI / 2.0;
    let i = Vec3::new(0.5, 0.0, 0.75f64.sqrt());
    let e = Vec3::new(20f64.to_radians().sin(), 0.0, 20f64.to_radians().cos());
    let si = Vec3::Z - i * (2.0 * i.z);
    let se = Vec3::Z - e * (2.0 * e.z);
    for caps in [
        vec![Cap::new(Vec3::Z, h), Cap::new(si, h)],
        vec![Cap::new(Vec3::Z, h), Cap::new(se, h)],
        vec![Cap::new(Vec3::Z, h), Cap::new(si, h), Cap::new(se, h)],
        vec![Cap::new(Vec3::Z, 1.2), Cap::new(si, 1.2), Cap::new(se, 1.2)],
    ] {
        let m = intersection_moments(&caps);
        println!(
            "area {} xz {} brute {:?}",
            m.area,
            m.second[0][2],
            brute(&caps, 2000)
        );
    }
}
