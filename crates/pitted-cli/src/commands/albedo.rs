//! `pitted albedo`: the directional albedo integrated from the exact BRDF beside the closed form.

use super::common::{incident, SurfaceArgs};
use anyhow::Result;
use pitted::brdf::directional_albedo_quadrature;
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
    /// Relative tolerance of the adaptive quadrature.
    #[arg(long, default_value_t = 1e-9)]
    pub tolerance: f64,
    /// Print JSON (keys integrated, closed_form, difference).
    #[arg(long)]
    pub json: bool,
}

/// Runs `pitted albedo`.
pub fn run(args: Args) -> Result<()> {
    if !(args.tolerance.is_finite() && args.tolerance > 0.0 && args.tolerance < 1.0) {
        anyhow::bail!("tolerance must be in (0, 1), got {}", args.tolerance);
    }
    let surface = args.surface.surface()?;
    let i = incident(args.theta_i, 0.0)?;
    if args.wall.is_glossy()? {
        // no closed form with a glossy lobe: the integral of the glossy model only
        let model = pitted::brdf::glossy::Glossy::new(args.wall.glossy_surface(surface)?)
            .with_tolerance(args.tolerance.max(1e-12) * 0.1);
        let integrated = directional_albedo_quadrature(&model, &i, args.tolerance)?;
        if args.json {
            println!(
                "{}",
                serde_json::json!({"integrated": integrated, "closed_form": null, "difference": null})
            );
        } else {
            println!("integrated  {integrated:.12}");
            println!("closed form none (glossy walls)");
        }
        return Ok(());
    }
    let closed = surface.directional_albedo();
    let model = Exact::new(surface);
    let integrated = directional_albedo_quadrature(&model, &i, args.tolerance)?;
    if args.json {
        println!(
            "{}",
            serde_json::json!({
                "integrated": integrated,
                "closed_form": closed,
                "difference": integrated - closed,
            })
        );
    } else {
        println!("integrated  {integrated:.12}");
        println!("closed form {closed:.12}");
        println!("difference  {:.3e}", integrated - closed);
    }
    Ok(())
}
