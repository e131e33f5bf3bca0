//! A shipped scenario at a coarser particle spacing, for runs that must fit CPU time.

use crate::scenario::{self, Scenario};

/// Load `name` with its spacing multiplied by `coarsening` and the wheel's blade width and lip
/// (given in particles) divided by it, so that the wheel keeps its size; then `overrides`.
pub fn load(
    name: &str,
    coarsening: f64,
    overrides: &[(String, String)],
) -> anyhow::Result<Scenario> {
    let (base, _) = scenario::load(name, &[])?;
    let mut all = vec![(
        "particles.spacing".to_string(),
        (base.particles.spacing * coarsening).to_string(),
    )];
    if let Some(wheel) = &base.wheel {
        let width = (wheel.blade_width as f64 / coarsening).round().max(1.0);
        all.push(("wheel.blade_width".into(), width.to_string()));
        let lip = (wheel.lip as f64 / coarsening).round();
        all.push(("wheel.lip".into(), lip.to_string()));
    }
    all.extend_from_slice(overrides);
    Ok(scenario::load(name, &all)?.0)
}
