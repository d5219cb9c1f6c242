//! `pitted albedo`: the directional albedo integrated from the exact BRDF beside the closed form.

use super::common::{incident, SurfaceArgs};
use anyhow::Result;
use pitted::Exact;

/// Arguments of `pitted albedo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub surface: SurfaceArgs,
    #[command(flatten)]
    pub wall: super::wall_args::WallArgs,
    /// Source co-elevation θi, degrees, in [0, 90].
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub theta_i: f64,
    /// Relative tolerance of the adaptive quadrature, in [1e-12, 1) (double precision reaches no
    /// further; [1e-8, 1) with glossy walls) [default: 1e-9; 1e-5 with glossy walls, whose model
    /// is itself within ~1e-3 of path tracing]; the work is bounded by 2·10⁷ evaluations of the
    /// matte model (some 20 s) or 2·10⁵ of the glossy one (one to two minutes at the tightest
    /// tolerances; 2·10⁷ for mirror walls, whose evaluations are cheap).
    #[arg(long, allow_negative_numbers = true)]
    pub tolerance: Option<f64>,
    /// Print JSON (keys integrated, closed_form, difference).
    #[arg(long)]
    pub json: bool,
}

/// Runs `pitted albedo`.
pub fn run(args: Args) -> Result<()> {
    use pitted::brdf::glossy::GLOSSY_ALBEDO_TOLERANCE;
    // With a glossy lobe there is no closed form: the integral of the glossy model only.
    let glossy = args.wall.is_glossy()?;
    let default = if glossy {
        GLOSSY_ALBEDO_TOLERANCE
    } else {
        1e-9
    };
    let tolerance = args.tolerance.unwrap_or(default);
    pitted::brdf::check_albedo_tolerance(tolerance)?;
    let surface = args.surface.surface()?;
    let i = incident(args.theta_i, 0.0)?;
    // an aperture distribution's evaluation costs one evaluation per aperture
    let cost = if args.surface.aperture_range.is_some() {
        24
    } else if let Some(list) = &args.surface.apertures {
        super::common::parse_weighted(list)?.len() as u64
    } else {
        1
    };
    let closed = (!glossy).then(|| surface.directional_albedo());
    let integrated = if glossy {
        // the patterned closure: the two-lobe word's cubature (~8 ms) times the 10⁴–10⁶
        // evaluations of the hemisphere would take hours (README, "Glossy pits")
        let model = pitted::brdf::glossy::Glossy::new(args.wall.glossy_surface(surface)?)
            .with_tolerance(tolerance * 0.1)
            .with_closure(pitted::brdf::glossy::Closure::Patterned);
        model.directional_albedo(&i, tolerance, (model.albedo_evaluations() / cost).max(1))
    } else {
        pitted::brdf::directional_albedo_within(
            &Exact::new(surface),
            &i,
            tolerance,
            (pitted::brdf::ALBEDO_EVALUATIONS / cost).max(1),
        )
    };
    let integrated = integrated?;
    if args.json {
        let obj = serde_json::json!({
            "integrated": integrated,
            "closed_form": closed,
            "difference": closed.map(|c| integrated - c),
        });
        crate::output::print_line(&obj.to_string())?;
    } else if let Some(closed) = closed {
        crate::output::print_line(&format!(
            "integrated  {integrated:.12}\nclosed form {closed:.12}\ndifference  {:.3e}",
            integrated - closed
        ))?;
    } else {
        crate::output::print_line(&format!(
            "integrated  {integrated:.12}\nclosed form none (glossy walls)"
        ))?;
    }
    Ok(())
}
