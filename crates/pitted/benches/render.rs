//! Texture rendering throughput: `render/texture` renders a 512 × 512 texture of hemispherical pits
//! (random sequential adsorption, coverage 0.5, diameter 16 px, 4 jittered samples per pixel) seen
//! from 30° under a source at 45°, forward scattering, and reports radiance samples per second
//! (criterion's elements per second). `render/texton` does the same for a 256 × 256 texton with
//! 16 samples per pixel (sequential).

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use pitted::imaging::{
    texture_domain, Albedo, DiameterDistribution, Layout, LayoutKind, LayoutSpec, Projection,
    Scene, TextonRenderer, TextonSettings, TextureRenderer, TextureSettings,
};
use pitted::{ApertureDistribution, Direction};

fn bench(c: &mut Criterion) {
    let scene = Scene::new(
        Direction::new(45f64.to_radians(), 0.0).unwrap(),
        Direction::new(30f64.to_radians(), 180f64.to_radians()).unwrap(),
        Albedo::Grey(0.8),
    );
    let settings = TextureSettings {
        width: 512,
        height: 512,
        samples_per_pixel: 4,
        projection: Projection::View,
        jitter_seed: Some(1),
    };
    let (w, h) = texture_domain(512, 512, Projection::View, &scene.exitant).unwrap();
    let layout = Layout::generate(&LayoutSpec {
        kind: LayoutKind::RandomSequentialAdsorption,
        width: w,
        height: h,
        coverage: 0.5,
        diameters: DiameterDistribution::Fixed(16.0),
        apertures: ApertureDistribution::Single(90f64.to_radians()),
        seed: 1,
    })
    .unwrap();
    let renderer = TextureRenderer::new(&layout, &scene, &settings).unwrap();

    let mut g = c.benchmark_group("render");
    g.sample_size(20);
    g.throughput(Throughput::Elements(renderer.total_samples()));
    g.bench_function("texture", |b| {
        b.iter(|| black_box(renderer.render().unwrap().stats.radiance_sum[0]))
    });

    let texton =
        TextonRenderer::new(90f64.to_radians(), &scene, &TextonSettings::default()).unwrap();
    let s = TextonSettings::default();
    g.throughput(Throughput::Elements(
        (s.width * s.height) as u64 * s.samples_per_pixel as u64,
    ));
    g.bench_function("texton", |b| {
        b.iter(|| black_box(texton.render().mean_radiance()[0]))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
