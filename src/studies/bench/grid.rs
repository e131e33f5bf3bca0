//! What the accuracy benchmark runs: for each validation case, resolutions and variants of
//! the method's settings that trade run time for error (`reduced` for a CPU-only machine in
//! minutes, `full` for a real GPU).

use crate::scenario::Method;
use crate::studies::validation::{dam_break, set, wheel};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Case {
    DamBreak,
    Hydrostatic,
    Wheel,
}

impl Case {
    pub const ALL: [Case; 3] = [Case::DamBreak, Case::Hydrostatic, Case::Wheel];

    pub fn name(self) -> &'static str {
        match self {
            Case::DamBreak => "dam-break",
            Case::Hydrostatic => "hydrostatic",
            Case::Wheel => "wheel",
        }
    }

    /// The case of this `name`.
    pub fn named(name: &str) -> Option<Case> {
        Case::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The shipped scenario the case starts from.
    pub fn scenario(self) -> &'static str {
        match self {
            Case::DamBreak => "dam-break",
            Case::Hydrostatic => "hydrostatic",
            Case::Wheel => "cross-drop",
        }
    }

    /// The variant that is the shipped scenario's own method: the stabilized default for
    /// the dam break and the still tank, the seed's for the wheel, whose scenarios keep it.
    pub fn default_variant(self) -> Variant {
        let (scenario, _) =
            crate::scenario::load(self.scenario(), &[]).expect("shipped scenarios load (tested)");
        match scenario.physics.method {
            Method::Seed => SEED,
            Method::Stabilized => STABILIZED,
        }
    }

    /// What its error measures.
    pub fn error_measure(self) -> &'static str {
        match self {
            Case::DamBreak => "RMS relative error of the surge front Z(T) against the experiment",
            Case::Hydrostatic => "RMS of P - rho g (h - y) over depth bins, relative to rho g h",
            Case::Wheel => "RMS of omega(t) - omega_finest(t), relative to RMS omega_finest",
        }
    }
}

/// Settings beyond the resolution, as `--set` overrides of the shipped defaults.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Variant {
    pub name: &'static str,
    pub overrides: &'static [(&'static str, &'static str)],
}

impl Variant {
    pub fn overrides(&self) -> Vec<(String, String)> {
        self.overrides.iter().map(|&(k, v)| set(k, v)).collect()
    }
}

/// The seed's scheme.
pub const SEED: Variant = Variant {
    name: "seed",
    overrides: &[("physics.method", "seed")],
};

/// Issue 11's stabilized scheme, the default (the floor holding the water's weight where the
/// walls are fields and a wheel feels the pressure, `Scenario::default_wall_weight`).
pub const STABILIZED: Variant = Variant {
    name: "stabilized",
    overrides: &[("physics.method", "stabilized")],
};

/// The seed's scheme; one setting of it changed at a time (METHOD.md: re 2.1/3.1 l0, smooth
/// weight, c = 12 m/s, Courant numbers 0.2 flow and 0.5 acoustic) and one cheap
/// combination; issue 11's ingredients added to it one at a time; the stabilized scheme,
/// and that on the fcc lattice (with the walls as particles, as stop 22 measured it, there
/// also with the artificial viscosity reconstructed; and since stop 33 with the walls as
/// fields), the compressible gradient on either lattice (stop 34), and with the floor
/// holding the water's weight (since stop 40 the default only where a wheel feels the
/// pressure, as in the wheel's case, where this variant is the twin of `stabilized`).
pub const VARIANTS: [Variant; 19] = [
    SEED,
    Variant {
        name: "seed, re_density 2.1",
        overrides: &[("physics.method", "seed"), ("physics.re_density", "2.1")],
    },
    Variant {
        name: "seed, standard weight",
        overrides: &[
            ("physics.method", "seed"),
            ("physics.density_weight", "standard"),
        ],
    },
    Variant {
        name: "seed, acoustic 0.25",
        overrides: &[
            ("physics.method", "seed"),
            ("time.courant_acoustic", "0.25"),
        ],
    },
    Variant {
        name: "seed, acoustic 1.0",
        overrides: &[("physics.method", "seed"), ("time.courant_acoustic", "1.0")],
    },
    Variant {
        name: "seed, c 20",
        overrides: &[("physics.method", "seed"), ("physics.sound_speed", "20.0")],
    },
    Variant {
        name: "seed, c 8",
        overrides: &[("physics.method", "seed"), ("physics.sound_speed", "8.0")],
    },
    Variant {
        name: "seed, flow 0.1",
        overrides: &[("physics.method", "seed"), ("time.courant_flow", "0.1")],
    },
    Variant {
        name: "seed, 2.1/2.1 + acoustic 1.0",
        overrides: &[
            ("physics.method", "seed"),
            ("physics.re_density", "2.1"),
            ("time.courant_acoustic", "1.0"),
        ],
    },
    Variant {
        name: "seed + symmetric gradient",
        overrides: &[
            ("physics.method", "seed"),
            ("physics.gradient", "symmetric"),
        ],
    },
    Variant {
        name: "seed + artificial viscosity 0.2",
        overrides: &[
            ("physics.method", "seed"),
            ("physics.artificial_viscosity", "0.2"),
        ],
    },
    Variant {
        name: "seed + hydrostatic start",
        overrides: &[
            ("physics.method", "seed"),
            ("physics.hydrostatic_start", "true"),
        ],
    },
    STABILIZED,
    Variant {
        name: "stabilized, fcc",
        overrides: &[
            ("physics.method", "stabilized"),
            ("physics.packing", "fcc"),
            ("tank.boundary", "particles"),
        ],
    },
    Variant {
        name: "stabilized, fcc, walls as fields",
        overrides: &[("physics.method", "stabilized"), ("physics.packing", "fcc")],
    },
    Variant {
        name: "stabilized, compressible gradient",
        overrides: &[
            ("physics.method", "stabilized"),
            ("physics.gradient", "compressible"),
        ],
    },
    Variant {
        name: "stabilized, fcc, compressible",
        overrides: &[
            ("physics.method", "stabilized"),
            ("physics.packing", "fcc"),
            ("physics.gradient", "compressible"),
        ],
    },
    Variant {
        name: "stabilized, fcc, reconstructed",
        overrides: &[
            ("physics.method", "stabilized"),
            ("physics.packing", "fcc"),
            ("tank.boundary", "particles"),
            ("physics.viscosity_reconstruction", "true"),
        ],
    },
    Variant {
        name: "stabilized, floor weight",
        overrides: &[
            ("physics.method", "stabilized"),
            ("physics.wall_weight", "floor"),
        ],
    },
];

/// One run of the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub case: Case,
    /// l0 (m).
    pub spacing: f64,
    pub variant: Variant,
    /// 0 for the first run of these settings, 1.. for timing repeats.
    pub repeat: u32,
}

impl Point {
    /// Whether the run has its case's default settings.
    pub fn is_default(&self) -> bool {
        self.variant == self.case.default_variant()
    }
}

/// Dam-break resolutions as particles across the column (l0 = L / n; even n, see
/// `dam_break::run`).
fn columns(n: &[u32]) -> Vec<f64> {
    n.iter()
        .map(|&n| dam_break::COLUMN_WIDTH / n as f64)
        .collect()
}

/// Every variant at the resolutions before `all_variants_below`, the case's default alone at
/// the others (the wheel's error is measured against its finest run with the default). The
/// default at the coarsest resolution runs three times, for a median of the timing.
fn case_points(case: Case, spacings: &[f64], all_variants_below: usize) -> Vec<Point> {
    let default = case.default_variant();
    let mut points = Vec::new();
    for (k, &spacing) in spacings.iter().enumerate() {
        let variants: &[Variant] = if k < all_variants_below {
            &VARIANTS
        } else {
            &[default]
        };
        for &variant in variants {
            let repeats = if k == 0 && variant == default { 3 } else { 1 };
            points.extend((0..repeats).map(|repeat| Point {
                case,
                spacing,
                variant,
                repeat,
            }));
        }
    }
    points
}

/// The runs of the benchmark, coarsest first within each case, of `cases` only (every case
/// when empty).
pub fn grid(full: bool, cases: &[Case]) -> Vec<Point> {
    let mut points = whole_grid(full);
    points.retain(|p| cases.is_empty() || cases.contains(&p.case));
    points
}

fn whole_grid(full: bool) -> Vec<Point> {
    let wheel_full = wheel::SERIES;
    let hydrostatic_full = [0.04, 0.04 / 1.4, 0.02, 0.02 / 1.4, 0.01];
    if full {
        [
            case_points(Case::DamBreak, &columns(&[10, 14, 20, 28, 40]), 5),
            case_points(Case::Hydrostatic, &hydrostatic_full, 5),
            case_points(Case::Wheel, &wheel_full, 5),
        ]
        .concat()
    } else {
        [
            case_points(Case::DamBreak, &columns(&[10, 14, 20]), 2),
            case_points(Case::Hydrostatic, &hydrostatic_full[..3], 1),
            case_points(Case::Wheel, &wheel_full[..3], 2),
        ]
        .concat()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A case named alone runs exactly its points of the whole grid: the reduced grid's 41
    /// wheel runs (every variant at 20 and 13.3 mm, the seed's scheme, the wheel's default,
    /// three times at 20 mm and once at 10 mm, the reference).
    #[test]
    fn a_case_named_alone_runs_its_points_of_the_whole_grid() {
        let wheel = grid(false, &[Case::Wheel]);
        let whole: Vec<Point> = grid(false, &[])
            .into_iter()
            .filter(|p| p.case == Case::Wheel)
            .collect();
        assert_eq!(wheel, whole);
        assert_eq!(wheel.len(), 2 * VARIANTS.len() + 2 + 1);
        assert_eq!(Case::named("wheel"), Some(Case::Wheel));
        assert_eq!(Case::named("tank"), None);
        assert!(wheel.iter().all(|p| p.is_default() == (p.variant == SEED)));
        assert_eq!(Case::DamBreak.default_variant(), STABILIZED);
        assert_eq!(Case::Hydrostatic.default_variant(), STABILIZED);
    }
}
