//! The grid of a sweep: `--vary KEY=V1,V2,...` axes, their runs in a fixed order (the last
//! axis changes fastest), and `--shard K/N`, the runs one task of a scheduler takes.

use anyhow::bail;

/// One axis of the grid: a dotted scenario key and its values, as `--set` takes them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Vary {
    pub key: String,
    pub values: Vec<String>,
}

/// Split at the commas outside brackets and quotes, so a value may be a TOML array
/// (`inflow.velocity=[0,-0.6,0],[0,-0.8,0]`).
fn split_values(text: &str) -> Vec<String> {
    let (mut values, mut current) = (Vec::new(), String::new());
    let (mut depth, mut quoted) = (0i32, false);
    for c in text.chars() {
        match c {
            '"' => quoted = !quoted,
            '[' | '{' if !quoted => depth += 1,
            ']' | '}' if !quoted => depth -= 1,
            ',' if !quoted && depth == 0 => {
                values.push(std::mem::take(&mut current).trim().to_string());
                continue;
            }
            _ => {}
        }
        current.push(c);
    }
    values.push(current.trim().to_string());
    values
}

/// `KEY=V1,V2,...` as an axis.
pub fn parse_vary(text: &str) -> Result<Vary, String> {
    let (key, values) = text.split_once('=').ok_or_else(|| {
        format!("`{text}` is not KEY=V1,V2,..., e.g. wheel.load_torque=0,0.25,0.5")
    })?;
    let values = split_values(values);
    if key.trim().is_empty() || values.iter().any(String::is_empty) {
        return Err(format!(
            "`{text}`: a key and one value or more, none empty, e.g. wheel.load_torque=0,0.25"
        ));
    }
    Ok(Vary {
        key: key.trim().to_string(),
        values,
    })
}

/// The grid's runs: every combination of the axes' values.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Grid {
    pub axes: Vec<Vary>,
}

impl Grid {
    /// The axes, each key once.
    pub fn new(axes: Vec<Vary>) -> anyhow::Result<Grid> {
        for (k, axis) in axes.iter().enumerate() {
            if axes[..k].iter().any(|a| a.key == axis.key) {
                bail!(
                    "--vary {} is given twice: list all its values in one --vary",
                    axis.key
                );
            }
        }
        Ok(Grid { axes })
    }

    /// How many runs: the product of the axes' lengths (one run without axes).
    pub fn len(&self) -> u32 {
        self.axes.iter().map(|a| a.values.len() as u32).product()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Run `index`'s overrides, one per axis; the last axis changes fastest.
    pub fn overrides(&self, index: u32) -> Vec<(String, String)> {
        let mut rest = index as usize;
        let mut picked: Vec<(String, String)> = self
            .axes
            .iter()
            .rev()
            .map(|axis| {
                let value = axis.values[rest % axis.values.len()].clone();
                rest /= axis.values.len();
                (axis.key.clone(), value)
            })
            .collect();
        picked.reverse();
        picked
    }
}

/// `--shard K/N`: task K of N takes the runs whose index is K mod N.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: u32,
    pub count: u32,
}

impl Shard {
    /// Every run in one task.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    pub fn has(&self, run: u32) -> bool {
        run % self.count == self.index
    }

    /// The runs of `runs` this shard takes, in order.
    pub fn runs(&self, runs: u32) -> impl Iterator<Item = u32> + '_ {
        (0..runs).filter(move |&r| self.has(r))
    }
}

/// `K/N` with 0 <= K < N, as Slurm's `$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT` gives it.
pub fn parse_shard(text: &str) -> Result<Shard, String> {
    let parsed = text.split_once('/').and_then(|(k, n)| {
        Some(Shard {
            index: k.trim().parse().ok()?,
            count: n.trim().parse().ok()?,
        })
    });
    match parsed {
        Some(shard) if shard.index < shard.count => Ok(shard),
        _ => Err(format!(
            "`{text}` is not K/N with 0 <= K < N, e.g. --shard 0/4 (a job array's task id and count)"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid_of(varies: &[&str]) -> anyhow::Result<Grid> {
        let axes: Result<Vec<Vary>, String> = varies.iter().map(|v| parse_vary(v)).collect();
        Grid::new(axes.map_err(anyhow::Error::msg)?)
    }

    #[test]
    fn shards_cover_every_run_exactly_once() {
        for runs in [0, 1, 2, 7, 12, 13] {
            for count in 1..=5 {
                let mut taken = vec![0u32; runs as usize];
                for index in 0..count {
                    for run in (Shard { index, count }).runs(runs) {
                        taken[run as usize] += 1;
                    }
                }
                assert!(
                    taken.iter().all(|&t| t == 1),
                    "{runs} runs over {count} shards: {taken:?}"
                );
            }
        }
    }

    #[test]
    fn the_grid_lists_every_combination_once_the_last_axis_fastest() {
        let grid = grid_of(&[
            "wheel.load_torque=0,0.25,0.5",
            "inflow.velocity=[0,-0.6,0],[0, -0.8, 0]",
        ])
        .unwrap();
        assert_eq!(grid.len(), 6);
        assert_eq!(grid.axes[1].values, ["[0,-0.6,0]", "[0, -0.8, 0]"]);
        let all: Vec<Vec<(String, String)>> = (0..6).map(|r| grid.overrides(r)).collect();
        let pair = |a: &str, b: &str| {
            vec![
                ("wheel.load_torque".to_string(), a.to_string()),
                ("inflow.velocity".to_string(), b.to_string()),
            ]
        };
        assert_eq!(all[0], pair("0", "[0,-0.6,0]"));
        assert_eq!(all[1], pair("0", "[0, -0.8, 0]"));
        assert_eq!(all[5], pair("0.5", "[0, -0.8, 0]"));
        for (k, a) in all.iter().enumerate() {
            assert!(!all[..k].contains(a), "run {k} repeats");
        }
    }

    #[test]
    fn bad_axes_and_shards_are_refused_with_the_form_they_take() {
        for bad in ["wheel.load_torque", "=1,2", "wheel.load_torque=1,,2"] {
            assert!(parse_vary(bad).unwrap_err().contains("e.g."), "{bad}");
        }
        assert!(grid_of(&["a=1", "a=2"]).is_err());
        for bad in ["4/4", "1", "-1/2", "a/b", "0/0"] {
            assert!(parse_shard(bad).unwrap_err().contains("K/N"), "{bad}");
        }
        assert_eq!(parse_shard("3/4"), Ok(Shard { index: 3, count: 4 }));
    }
}
