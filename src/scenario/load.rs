//! Reading a scenario: the TOML file, `--set` overrides, and checks whose errors name the
//! file, the line and the fix.

use super::shipped::{shipped, Shipped, SHIPPED};
use super::{
    Drain, Inflow, Packing, Particles, Physics, Render, Scenario, Surface, Tank, Time, Video,
    WallWeight, WaterBlock, WheelSpec,
};
use std::fmt;
use std::path::{Path, PathBuf};

/// Where a scenario's text came from, kept for error messages and key lookups.
#[derive(Debug, Clone)]
pub struct Source {
    pub path: PathBuf,
    pub text: String,
    /// `--set KEY=VALUE` overrides, in order.
    pub overrides: Vec<(String, String)>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    pub file: String,
    pub line: Option<usize>,
    /// Dotted key the error is about, where there is one.
    pub key: Option<String>,
    pub message: String,
    pub fix: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ", line {line}")?;
        }
        if let Some(key) = &self.key {
            write!(f, " ({key})")?;
        }
        write!(f, ": {}", self.message)?;
        if !self.fix.is_empty() {
            write!(f, ". Fix: {}", self.fix)?;
        }
        Ok(())
    }
}

impl std::error::Error for ScenarioError {}

/// Where `--scenario NAME_OR_PATH` points: a file, or a scenario compiled into the binary.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Location {
    File(PathBuf),
    Shipped(&'static Shipped),
}

impl Location {
    /// The path messages name: the file, or `scenarios/NAME.toml` the shipped one came from.
    pub fn path(&self) -> PathBuf {
        match self {
            Location::File(path) => path.clone(),
            Location::Shipped(s) => Path::new("scenarios").join(format!("{}.toml", s.name)),
        }
    }
}

/// Resolve `--scenario NAME_OR_PATH`: a path if it names a file or looks like one (an
/// extension or a folder), else a shipped scenario's name; a path wins over a name.
pub fn resolve(name_or_path: &str) -> Result<Location, ScenarioError> {
    let direct = PathBuf::from(name_or_path);
    if direct.is_file() || direct.extension().is_some() || direct.components().count() > 1 {
        return Ok(Location::File(direct));
    }
    shipped(name_or_path)
        .map(Location::Shipped)
        .ok_or_else(|| ScenarioError {
            file: format!("--scenario {name_or_path}"),
            line: None,
            key: None,
            message: "no such scenario".into(),
            fix: format!(
                "name a .toml file, or a shipped scenario: {} (`render scenarios` lists them)",
                shipped_names().join(", ")
            ),
        })
}

/// The path `--scenario NAME_OR_PATH` reads from or names (for output folder names).
pub fn resolve_path(name_or_path: &str) -> PathBuf {
    resolve(name_or_path).map_or_else(|_| PathBuf::from(name_or_path), |l| l.path())
}

/// Read, override and check a scenario.
pub fn load(
    name_or_path: &str,
    overrides: &[(String, String)],
) -> Result<(Scenario, Source), ScenarioError> {
    let (path, text) = match resolve(name_or_path)? {
        Location::Shipped(s) => (Location::Shipped(s).path(), s.text.to_string()),
        Location::File(path) => {
            let text = read_file(&path)?;
            (path, text)
        }
    };
    let source = Source {
        path,
        text,
        overrides: overrides.to_vec(),
    };
    let scenario = parse(&source)?;
    Ok((scenario, source))
}

/// The text of a scenario file.
fn read_file(path: &Path) -> Result<String, ScenarioError> {
    let plain = |message: String, fix: String| ScenarioError {
        file: path.display().to_string(),
        line: None,
        key: None,
        message,
        fix,
    };
    if path.is_dir() {
        return Err(plain(
            "is a directory, not a scenario file".into(),
            "name a .toml file, or a shipped scenario (`render scenarios`)".into(),
        ));
    }
    std::fs::read_to_string(path).map_err(|e| {
        let fix = format!(
            "check the path; shipped scenarios are {}",
            shipped_names().join(", ")
        );
        plain(format!("cannot read the scenario file: {e}"), fix)
    })
}

/// The names of the shipped scenarios (compiled in), sorted.
pub fn shipped_names() -> Vec<String> {
    SHIPPED.iter().map(|s| s.name.to_string()).collect()
}

/// Parse, apply overrides and validate the text of a source.
pub fn parse(source: &Source) -> Result<Scenario, ScenarioError> {
    let file = source.path.display().to_string();
    if source.text.trim().is_empty() {
        return Err(ScenarioError {
            file,
            line: None,
            key: None,
            message: "the file is empty".into(),
            fix: "start from one of the shipped scenarios in scenarios/".into(),
        });
    }
    let mut table: toml::Table = toml::from_str(&source.text).map_err(|e| {
        let line = e.span().map(|s| line_of_offset(&source.text, s.start));
        ScenarioError {
            file: file.clone(),
            line,
            key: None,
            message: format!("not valid TOML: {}", e.message()),
            fix: "correct the syntax at that line".into(),
        }
    })?;
    for (key, value) in &source.overrides {
        apply_override(&mut table, key, value).map_err(|message| ScenarioError {
            file: format!("--set {key}={value}"),
            line: None,
            key: Some(key.clone()),
            message,
            fix: "use a dotted key of the scenario file, e.g. --set particles.spacing=0.015".into(),
        })?;
    }
    expand_method(&mut table);
    let wall_weight_named = table
        .get("physics")
        .and_then(toml::Value::as_table)
        .is_some_and(|physics| physics.contains_key("wall_weight"));
    if let Some(key) = first_non_finite(&table, "") {
        return Err(key_error(
            source,
            key,
            "a value is NaN or infinite".into(),
            "give a finite number".into(),
        ));
    }
    let mut scenario: Scenario = serde_path_to_error::deserialize(toml::Value::Table(table))
        .map_err(|e| {
            let key = e.path().to_string().replace('[', ".").replace(']', "");
            let message = e.inner().message().to_string();
            key_error(
                source,
                key,
                message,
                "see the scenario format in README.md".into(),
            )
        })?;
    if !wall_weight_named {
        scenario.physics.wall_weight = scenario.default_wall_weight();
    }
    validate(&scenario).map_err(|(key, message, fix)| key_error(source, key, message, fix))?;
    Ok(scenario)
}

/// `physics.method = "seed"`: the preset's options where `[physics]` does not give them.
/// Any other value is left for the deserializer to accept ("stabilized", the defaults) or
/// refuse.
fn expand_method(table: &mut toml::Table) {
    let Some(toml::Value::Table(physics)) = table.get_mut("physics") else {
        return;
    };
    if physics.get("method").and_then(toml::Value::as_str) != Some("seed") {
        return;
    }
    for (key, value) in super::SEED {
        if !physics.contains_key(key) {
            let parsed = toml::from_str::<toml::Table>(&format!("v = {value}"))
                .expect("the preset's values are TOML")
                .remove("v")
                .expect("parsed under v");
            physics.insert(key.to_string(), parsed);
        }
    }
}

/// An error about a dotted key: from the last `--set` of the key or a table above it, else
/// at the key's line in the file.
fn key_error(source: &Source, key: String, message: String, fix: String) -> ScenarioError {
    let from_override = source
        .overrides
        .iter()
        .rev()
        .find(|(k, _)| key == *k || key.starts_with(&format!("{k}.")));
    match from_override {
        Some((k, v)) => ScenarioError {
            file: format!("--set {k}={v}"),
            line: None,
            key: Some(key),
            message,
            fix,
        },
        None => {
            // An override elsewhere in the same table may be the cause: say so.
            let table = key.split('.').next().unwrap_or_default();
            let nearby: Vec<String> = source
                .overrides
                .iter()
                .filter(|(k, _)| k.split('.').next() == Some(table))
                .map(|(k, v)| format!("--set {k}={v}"))
                .collect();
            let message = if nearby.is_empty() {
                message
            } else {
                format!("{message} (with {})", nearby.join(", "))
            };
            ScenarioError {
                file: source.path.display().to_string(),
                line: locate_key(&source.text, &key),
                key: Some(key),
                message,
                fix,
            }
        }
    }
}

fn line_of_offset(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// Set a dotted key (`wheel.radius`, `water.0.min`, `inflow.velocity.1`) to a TOML value; a
/// value that does not parse as TOML is taken as a string.
fn apply_override(table: &mut toml::Table, key: &str, value: &str) -> Result<(), String> {
    let parsed: toml::Value = toml::from_str::<toml::Table>(&format!("v = {value}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(value.to_string()));
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(format!("`{key}` is not a dotted key"));
    }
    let (last, path) = parts.split_last().expect("split gives at least one part");
    let mut node = table;
    let mut depth = 0;
    while depth < path.len() {
        let here = parts[..=depth].join(".");
        let entry = node
            .entry(path[depth].to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        node = match entry {
            toml::Value::Table(t) => t,
            // An entry of an array of tables by its index: `water.0.min`.
            toml::Value::Array(items) => {
                let count = items.len();
                let is_last = depth + 1 == path.len();
                let index = path.get(depth + 1).unwrap_or(last).parse::<usize>().ok();
                match index.and_then(|i| items.get_mut(i)) {
                    // An element of an array of values: `inflow.velocity.1`.
                    Some(item) if is_last && !item.is_table() => {
                        *item = parsed;
                        return Ok(());
                    }
                    Some(toml::Value::Table(t)) if !is_last => {
                        depth += 1;
                        t
                    }
                    _ => {
                        return Err(format!(
                            "`{here}` is a list: name one of its {} entries by index, \
                             e.g. `{here}.0.KEY` (a table) or `{here}.0` (a value)",
                            count
                        ))
                    }
                }
            }
            _ => return Err(format!("`{here}` is a value, not a table")),
        };
        depth += 1;
    }
    node.insert(last.to_string(), parsed);
    Ok(())
}

/// The first float in the table that is NaN or infinite, as a dotted key.
fn first_non_finite(table: &toml::Table, prefix: &str) -> Option<String> {
    fn visit(value: &toml::Value, key: String) -> Option<String> {
        match value {
            toml::Value::Float(f) if !f.is_finite() => Some(key),
            toml::Value::Table(t) => first_non_finite(t, &key),
            toml::Value::Array(items) => items
                .iter()
                .enumerate()
                .find_map(|(i, v)| visit(v, format!("{key}.{i}"))),
            _ => None,
        }
    }
    table.iter().find_map(|(k, v)| {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        visit(v, key)
    })
}

/// The line (1-based) on which a dotted key is set; else the line of the closest enclosing
/// table header. Array-of-table entries are numbered: `water.1.min`.
pub fn locate_key(text: &str, key: &str) -> Option<usize> {
    let wanted: Vec<&str> = key.split('.').collect();
    let mut header: Vec<String> = Vec::new();
    let mut array_counts: std::collections::HashMap<String, usize> = Default::default();
    let mut best: Option<(usize, usize)> = None; // (matched depth, line)
    for (number, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        let full: Vec<String> =
            if let Some(name) = line.strip_prefix("[[").and_then(|l| l.strip_suffix("]]")) {
                let name = name.trim().to_string();
                let count = array_counts.entry(name.clone()).or_insert(0);
                header = name.split('.').map(|s| s.trim().to_string()).collect();
                header.push(count.to_string());
                *count += 1;
                header.clone()
            } else if let Some(name) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
                header = name.split('.').map(|s| s.trim().to_string()).collect();
                header.clone()
            } else if let Some((k, _)) = line.split_once('=') {
                let mut full = header.clone();
                full.extend(k.split('.').map(|s| s.trim().trim_matches('"').to_string()));
                full
            } else {
                continue;
            };
        let depth = full
            .iter()
            .zip(&wanted)
            .take_while(|(a, b)| a.as_str() == **b)
            .count();
        if depth == full.len() && best.is_none_or(|(d, _)| depth > d) {
            best = Some((depth, number + 1));
        }
        if depth == wanted.len() && depth == full.len() {
            return Some(number + 1);
        }
    }
    best.map(|(_, line)| line)
}

type Invalid = (String, String, String);

fn check(ok: bool, key: impl Into<String>, message: String, fix: &str) -> Result<(), Invalid> {
    if ok {
        Ok(())
    } else {
        Err((key.into(), message, fix.to_string()))
    }
}

/// Slack (m) for water and a wheel that touch the tank's walls.
const TOLERANCE: f64 = 1e-9;

/// Range checks that serde cannot express, table by table in the file's order.
fn validate(s: &Scenario) -> Result<(), Invalid> {
    let l0 = s.particles.spacing;
    check_particles(&s.particles)?;
    check_tank(&s.tank, l0)?;
    check_not_empty(s)?;
    check_water(&s.water, s.tank.size)?;
    if let Some(w) = &s.wheel {
        check_wheel(w, l0, s.tank.size)?;
    }
    if let Some(f) = &s.inflow {
        check_inflow(f, l0, s.physics.packing, s.time.frame_interval, s.tank.size)?;
    }
    if let Some(d) = &s.drain {
        check_drain(d)?;
    }
    check_physics(&s.physics)?;
    check_wall_weight(s)?;
    check_time(&s.time)?;
    check_render(&s.render)?;
    check_video(&s.video)
}

/// `[particles]`: the spacing l0.
fn check_particles(p: &Particles) -> Result<(), Invalid> {
    let l0 = p.spacing;
    check(
        l0 > 0.0,
        "particles.spacing",
        format!("the particle spacing must be positive, got {l0}"),
        "give the spacing in metres, e.g. 0.02",
    )
}

/// `[tank]`: at least 4 spacings along every axis, few enough sites for a device, the walls.
fn check_tank(tank: &Tank, l0: f64) -> Result<(), Invalid> {
    for (i, &size) in tank.size.iter().enumerate() {
        check(
            size >= 4.0 * l0,
            "tank.size",
            format!("the tank's inner size {size} m along axis {i} is under 4 particle spacings"),
            "make the tank at least 4 spacings wide along every axis",
        )?;
    }
    let cells: f64 = tank.size.iter().map(|x| x / l0).product();
    check(
        cells <= 5.0e8,
        "tank.size",
        format!("the tank holds {cells:.3e} particle sites, more than any device can hold"),
        "use a larger particles.spacing or a smaller tank",
    )?;
    check(
        (1..=8).contains(&tank.wall_layers),
        "tank.wall_layers",
        format!("wall_layers must be 1 to 8, got {}", tank.wall_layers),
        "use 3 (a full neighbourhood at re = 3.1 l0)",
    )?;
    if let Some(h) = tank.headroom {
        check(
            h >= 0.0,
            "tank.headroom",
            format!("headroom must not be negative, got {h}"),
            "give the free height above the rim in metres",
        )?;
    }
    Ok(())
}

/// Across the tables: the floor holds the weight alone only where it can
/// (`Scenario::floor_weight_refusal`).
fn check_wall_weight(s: &Scenario) -> Result<(), Invalid> {
    if s.physics.wall_weight == WallWeight::Shared {
        return Ok(());
    }
    match s.floor_weight_refusal() {
        None => Ok(()),
        Some((message, fix)) => Err(("physics.wall_weight".into(), message.into(), fix.into())),
    }
}

/// Across the tables: something to simulate, water, an inflow or a wheel.
fn check_not_empty(s: &Scenario) -> Result<(), Invalid> {
    check(
        !s.water.is_empty() || s.wheel.is_some() || s.inflow.is_some(),
        "water",
        "the scenario has no water, no inflow and no wheel".into(),
        "add a [[water]] block or an [inflow]",
    )
}

/// `[[water]]`: each block a box inside the tank.
fn check_water(water: &[WaterBlock], tank_size: [f64; 3]) -> Result<(), Invalid> {
    for (i, block) in water.iter().enumerate() {
        for a in 0..3 {
            check(
                block.min[a] < block.max[a],
                format!("water.{i}.max"),
                format!(
                    "a water block's min {:?} is not below its max {:?}",
                    block.min, block.max
                ),
                "give min < max along every axis",
            )?;
            let bound = if block.min[a] < -TOLERANCE {
                "min"
            } else {
                "max"
            };
            check(
                block.min[a] >= -TOLERANCE && block.max[a] <= tank_size[a] + TOLERANCE,
                format!("water.{i}.{bound}"),
                format!(
                    "a water block [{:?}, {:?}] overlaps the walls of the tank [0, {:?}]",
                    block.min, block.max, tank_size
                ),
                "keep water blocks inside the tank's inner size",
            )?;
        }
    }
    Ok(())
}

/// `[wheel]`: its blades, torques and density, and the whole wheel inside the tank.
fn check_wheel(w: &WheelSpec, l0: f64, tank_size: [f64; 3]) -> Result<(), Invalid> {
    check(
        w.radius >= 2.0 * l0,
        "wheel.radius",
        format!(
            "the wheel's radius must be at least 2 spacings, got {}",
            w.radius
        ),
        "give the blade tip radius in metres",
    )?;
    check(
        (1..=64).contains(&w.blades),
        "wheel.blades",
        format!("blades must be 1 to 64, got {}", w.blades),
        "use 4 as in the seed",
    )?;
    check(
        w.blade_width >= 1 && w.blade_thickness >= 1 && w.blade_thickness <= 8,
        "wheel.blade_width",
        "blade width must be at least 1 particle and thickness 1 to 8".into(),
        "give them in particles",
    )?;
    check(
        (w.lip.unsigned_abs() as f64) * l0 <= w.radius,
        "wheel.lip",
        format!(
            "a lip of {} particles is longer than the blade's radius",
            w.lip
        ),
        "give the lip in particles, a fraction of the radius",
    )?;
    for (key, value) in [
        ("wheel.friction_torque", w.friction_torque),
        ("wheel.load_torque", w.load_torque),
        ("wheel.load_coefficient", w.load_coefficient),
    ] {
        check(
            value >= 0.0,
            key,
            format!("{key} must not be negative, got {value}"),
            "give the magnitude; it always opposes the rotation",
        )?;
    }
    check(
        w.density > 0.0,
        "wheel.density",
        format!("the wheel's density must be positive, got {}", w.density),
        "give it in kg/m^3",
    )?;
    let axis = w.axis().index();
    // A wheel that turns sweeps its whole circle; a fixed one occupies its particles' cubes.
    let particles = w.fixed.then(|| super::generate::wheel_particles(w, l0));
    for a in 0..3 {
        let (below, above) = match &particles {
            Some(rest) if a != axis => rest.iter().fold((0.0f64, 0.0f64), |(lo, hi), r| {
                (lo.max(0.5 * l0 - r[a]), hi.max(r[a] + 0.5 * l0))
            }),
            _ if a == axis => (
                0.5 * w.blade_width as f64 * l0,
                0.5 * w.blade_width as f64 * l0,
            ),
            _ => (w.reach(l0), w.reach(l0)),
        };
        check(
            w.centre[a] - below >= -TOLERANCE && w.centre[a] + above <= tank_size[a] + TOLERANCE,
            "wheel.centre",
            format!(
                "the wheel (centre {:?}, radius {}, width {} particles) reaches outside the tank [0, {:?}] along {}",
                w.centre, w.radius, w.blade_width, tank_size, ["x", "y", "z"][a]
            ),
            "move the centre or make the wheel smaller",
        )?;
    }
    Ok(())
}

/// `[inflow]`: a speed the emission keeps up with, an outlet of whole spacings inside the
/// tank, its start and pool.
fn check_inflow(
    f: &Inflow,
    l0: f64,
    packing: Packing,
    frame_interval: f64,
    tank_size: [f64; 3],
) -> Result<(), Invalid> {
    let speed = f.velocity.iter().map(|v| v * v).sum::<f64>().sqrt();
    // Layers leave every layer spacing / speed; a submission holds at most EMISSION_SLOTS
    // of them.
    let layer = 2.0 * packing.half_layer() * l0;
    let most = 100.0f64.min(200.0 * layer / frame_interval);
    check(
        speed > 0.0 && speed <= most,
        "inflow.velocity",
        format!("the inflow's speed must be above 0 and at most {most:.3} m/s, got {speed}"),
        "give the emitted water's velocity in m/s, e.g. [0.0, -1.0, 0.0]",
    )?;
    check(
        f.size.iter().all(|&x| x >= l0),
        "inflow.size",
        format!("the outlet {:?} m is under one spacing across", f.size),
        "give the outlet's width and depth in metres, at least particles.spacing each",
    )?;
    let inside = (0..3).all(|a| f.centre[a] >= 0.0 && f.centre[a] <= tank_size[a]);
    check(
        inside,
        "inflow.centre",
        format!(
            "the outlet's centre {:?} is outside the tank [0, {:?}]",
            f.centre, tank_size
        ),
        "put the outlet inside the tank (it may be above the water)",
    )?;
    check(
        f.start >= 0.0,
        "inflow.start",
        format!("the inflow's start must not be negative, got {}", f.start),
        "give the time the flow starts, in seconds",
    )?;
    if let Some(pool) = f.pool {
        check(
            pool >= 1,
            "inflow.pool",
            "the inflow's pool holds no particles".into(),
            "leave pool out for 4 s of flow, or give a number of particles",
        )?;
    }
    Ok(())
}

/// `[drain]`: a box.
fn check_drain(d: &Drain) -> Result<(), Invalid> {
    check(
        (0..3).all(|a| d.min[a] < d.max[a]),
        "drain.max",
        format!(
            "the drain's min {:?} is not below its max {:?}",
            d.min, d.max
        ),
        "give min < max along every axis",
    )
}

/// `[physics]`: rho0, c, nu, the radii re of eqs. 2-3 (in l0) and the collision.
fn check_physics(p: &Physics) -> Result<(), Invalid> {
    check(
        p.density > 0.0,
        "physics.density",
        format!("density must be positive, got {}", p.density),
        "use 1000 for water",
    )?;
    check(
        p.sound_speed > 0.0,
        "physics.sound_speed",
        format!("sound_speed must be positive, got {}", p.sound_speed),
        "use 12 as in the seed",
    )?;
    check(
        p.viscosity >= 0.0,
        "physics.viscosity",
        format!("viscosity must not be negative, got {}", p.viscosity),
        "use 0 (seed) or 1e-6 for water",
    )?;
    check(
        p.re_gradient > 1.0 && p.re_gradient <= 5.0,
        "physics.re_gradient",
        format!(
            "re_gradient must be in (1, 5] spacings, got {}",
            p.re_gradient
        ),
        "use 2.1 as in the seed",
    )?;
    check(
        p.re_density > 1.0 && p.re_density <= 5.0,
        "physics.re_density",
        format!(
            "re_density must be in (1, 5] spacings, got {}",
            p.re_density
        ),
        "use 3.1 as in the seed",
    )?;
    check(
        p.collision_distance > 0.0 && p.collision_distance <= 1.0,
        "physics.collision_distance",
        format!(
            "collision_distance must be in (0, 1] spacings, got {}",
            p.collision_distance
        ),
        "use 0.9",
    )?;
    check(
        (0.0..=1.0).contains(&p.restitution),
        "physics.restitution",
        format!("restitution must be in [0, 1], got {}", p.restitution),
        "use 0.2",
    )?;
    check(
        (0.0..=0.05).contains(&p.shifting),
        "physics.shifting",
        format!(
            "shifting must be 0 to 0.05 (a step moves a particle by about shifting l0), got {}",
            p.shifting
        ),
        "use 0.01, or 0 for none",
    )?;
    check(
        (0.0..=1.0).contains(&p.artificial_viscosity),
        "physics.artificial_viscosity",
        format!(
            "artificial_viscosity must be 0 to 1 (Monaghan's alpha), got {}",
            p.artificial_viscosity
        ),
        "use 0.02, or 0 for none",
    )?;
    check(
        !p.viscosity_reconstruction || p.artificial_viscosity > 0.0,
        "physics.viscosity_reconstruction",
        "viscosity_reconstruction shapes the artificial viscosity, which is off \
         (artificial_viscosity = 0)"
            .into(),
        "set physics.artificial_viscosity (e.g. 0.2, the default, which method = \"seed\" \
         turns off), or drop viscosity_reconstruction",
    )
}

/// `[time]`: frames, the frame interval and the two Courant numbers.
fn check_time(t: &Time) -> Result<(), Invalid> {
    check(
        t.frames >= 1,
        "time.frames",
        "frames must be at least 1".into(),
        "ask for one frame or more",
    )?;
    check(
        t.frame_interval > 0.0 && t.frame_interval <= 1.0,
        "time.frame_interval",
        format!(
            "frame_interval must be in (0, 1] s, got {}",
            t.frame_interval
        ),
        "use 1/60",
    )?;
    check(
        t.courant_flow > 0.0 && t.courant_flow <= 1.0,
        "time.courant_flow",
        format!("courant_flow must be in (0, 1], got {}", t.courant_flow),
        "use 0.2",
    )?;
    check(
        // The smallest stable limit measured is 1.33 (docs/STABILITY.md): above 1.2 a run
        // can blow up.
        t.courant_acoustic > 0.0 && t.courant_acoustic <= 1.2,
        "time.courant_acoustic",
        format!(
            "courant_acoustic must be in (0, 1.2], got {}: the still tank is unstable from 1.33",
            t.courant_acoustic
        ),
        "use 0.5",
    )
}

/// `[render]`: image size, camera, sprites and colours.
fn check_render(r: &Render) -> Result<(), Invalid> {
    check(
        (16..=8192).contains(&r.width) && (16..=8192).contains(&r.height),
        "render.width",
        format!(
            "the image size {}x{} must be 16 to 8192 pixels each way",
            r.width, r.height
        ),
        "use 1280x720",
    )?;
    check(
        r.camera.fov_deg > 1.0 && r.camera.fov_deg < 170.0,
        "render.camera.fov_deg",
        format!(
            "fov_deg must be between 1 and 170, got {}",
            r.camera.fov_deg
        ),
        "use 35",
    )?;
    check(
        r.camera.orbit_deg_per_s.abs() <= 3600.0,
        "render.camera.orbit_deg_per_s",
        format!(
            "orbit_deg_per_s must be -3600 to 3600 degrees per simulated second, got {}",
            r.camera.orbit_deg_per_s
        ),
        "use 10 for a turn in 36 s, or 0 for a still camera",
    )?;
    check(
        r.particle_radius > 0.0 && r.particle_radius <= 4.0,
        "render.particle_radius",
        format!(
            "particle_radius must be in (0, 4] spacings, got {}",
            r.particle_radius
        ),
        "use 0.6",
    )?;
    check(
        r.speed_scale > 0.0,
        "render.speed_scale",
        format!("speed_scale must be positive, got {}", r.speed_scale),
        "use 2",
    )?;
    for c in [r.background, r.water_colour, r.wheel_colour, r.wall_colour] {
        check(
            c.iter().all(|x| (0.0..=1.0).contains(x)),
            "render",
            format!("colour {c:?} has a channel outside 0..1"),
            "give sRGB channels between 0 and 1",
        )?;
    }
    check_surface(&r.surface)
}

/// `[render.surface]`: the filter's size and range, the water's optics.
fn check_surface(s: &Surface) -> Result<(), Invalid> {
    check(
        s.particle_radius > 0.0 && s.particle_radius <= 4.0,
        "render.surface.particle_radius",
        format!(
            "particle_radius must be in (0, 4] spacings, got {}",
            s.particle_radius
        ),
        "use 1",
    )?;
    check(
        s.smoothing_radius >= 0.0 && s.smoothing_radius <= 8.0,
        "render.surface.smoothing_radius",
        format!(
            "smoothing_radius must be 0 to 8 particle radii, got {}",
            s.smoothing_radius
        ),
        "use 2",
    )?;
    check(
        s.depth_range > 0.0 && s.depth_range <= 20.0,
        "render.surface.depth_range",
        format!(
            "depth_range must be in (0, 20] particle radii, got {}",
            s.depth_range
        ),
        "use 2",
    )?;
    check(
        s.absorption.iter().all(|a| (0.0..=1000.0).contains(a)),
        "render.surface.absorption",
        format!(
            "absorption {:?} must be 0 to 1000 per metre in each channel",
            s.absorption
        ),
        "use [30, 10, 4]",
    )?;
    check(
        (0.0..=10.0).contains(&s.refraction),
        "render.surface.refraction",
        format!("refraction must be 0 to 10, got {}", s.refraction),
        "use 0.6",
    )?;
    check(
        s.white_water_speed >= 0.0,
        "render.surface.white_water_speed",
        format!(
            "white_water_speed must be 0 (none) or a speed in m/s, got {}",
            s.white_water_speed
        ),
        "use 2.5",
    )
}

/// `[video]`: frame rate and x264's crf.
fn check_video(v: &Video) -> Result<(), Invalid> {
    check(
        (1..=240).contains(&v.fps),
        "video.fps",
        format!("fps must be 1 to 240, got {}", v.fps),
        "use 30",
    )?;
    check(
        v.crf <= 51,
        "video.crf",
        format!("crf must be 0 to 51, got {}", v.crf),
        "use 20",
    )
}
