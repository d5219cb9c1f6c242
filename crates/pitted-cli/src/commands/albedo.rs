//! `pitted albedo`: the directional albedo integrated from the exact BRDF beside the closed form.

use super::common::{incident, SurfaceArgs};
use anyhow::{bail, Result};
use pitted::brdf::directional_albedo_quadrature;
use pitted::format_number;
use pitted::{Brdf, BrdfValue, Direction, Exact};
use std::sync::atomic::{AtomicU64, Ordering};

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
    /// further); the work is bounded by 2·10⁷ BRDF evaluations (some 20 s).
    #[arg(long, default_value_t = 1e-9, allow_negative_numbers = true)]
    pub tolerance: f64,
    /// Print JSON (keys integrated, closed_form, difference).
    #[arg(long)]
    pub json: bool,
}

/// The most single-aperture BRDF evaluations one run may spend (some 20 s; an evaluation of an
/// aperture distribution counts once per aperture): near-grazing light on shallow pits can make a
/// tight tolerance cost an hour otherwise (the defaults use 10⁵ to 10⁷).
const MAX_EVALUATIONS: u64 = 20_000_000;

/// The exact model with an evaluation budget: once spent, every checked evaluation (the one the
/// quadrature makes) fails at once, which ends the (nested, adaptive) quadrature quickly.
struct Budgeted<B: Brdf> {
    model: B,
    /// Single-aperture evaluations per evaluation of the model.
    cost: u64,
    left: AtomicU64,
}

impl<B: Brdf> Brdf for Budgeted<B> {
    fn name(&self) -> &'static str {
        self.model.name()
    }
    fn eval(&self, incident: &Direction, exitant: &Direction) -> BrdfValue {
        self.model.eval(incident, exitant)
    }
    fn domain(&self, incident: &Direction, exitant: &Direction) -> Result<(), pitted::Error> {
        self.model.domain(incident, exitant)
    }
    fn checked_eval(
        &self,
        incident: &Direction,
        exitant: &Direction,
    ) -> Result<BrdfValue, pitted::Error> {
        // one thread evaluates: a plain load and store suffice
        let left = self.left.load(Ordering::Relaxed);
        if left == 0 {
            return Err(pitted::Error::invalid("albedo", "evaluation budget spent"));
        }
        self.left
            .store(left.saturating_sub(self.cost), Ordering::Relaxed);
        self.model.checked_eval(incident, exitant)
    }
}

/// Runs `pitted albedo`.
pub fn run(args: Args) -> Result<()> {
    pitted::brdf::check_albedo_tolerance(args.tolerance)?;
    let surface = args.surface.surface()?;
    let i = incident(args.theta_i, 0.0)?;
    let cost = if args.surface.aperture_range.is_some() {
        24
    } else if let Some(list) = &args.surface.apertures {
        super::common::parse_weighted(list)?.len() as u64
    } else {
        1
    };
    // With a glossy lobe there is no closed form: the integral of the glossy model only.
    let glossy = args.wall.is_glossy()?;
    let closed = (!glossy).then(|| surface.directional_albedo());
    let (integrated, spent) = if glossy {
        let model = Budgeted {
            // the patterned closure: the two-lobe word's cubature (~8 ms) times the 10⁴–10⁶
            // evaluations of the hemisphere would take hours (README, "Glossy pits")
            model: pitted::brdf::glossy::Glossy::new(args.wall.glossy_surface(surface)?)
                .with_tolerance(args.tolerance * 0.1)
                .with_closure(pitted::brdf::glossy::Closure::Patterned),
            cost,
            left: AtomicU64::new(MAX_EVALUATIONS),
        };
        let integrated = directional_albedo_quadrature(&model, &i, args.tolerance);
        (integrated, model.left.load(Ordering::Relaxed) == 0)
    } else {
        let model = Budgeted {
            model: Exact::new(surface),
            cost,
            left: AtomicU64::new(MAX_EVALUATIONS),
        };
        let integrated = directional_albedo_quadrature(&model, &i, args.tolerance);
        (integrated, model.left.load(Ordering::Relaxed) == 0)
    };
    if spent {
        bail!(
            "the quadrature did not reach --tolerance {} within {MAX_EVALUATIONS} BRDF \
             evaluations (grazing light on shallow pits converges slowly); give a larger \
             tolerance",
            format_number(args.tolerance)
        );
    }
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
