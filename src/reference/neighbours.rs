//! Uniform-grid neighbour search, rebuilt by each pass from the current positions.

use crate::particle::Kind;
use glam::DVec3;

/// The active particles binned into cubic cells of side `cell_size`. A query of radius up to
/// `cell_size` visits at most the 3 x 3 x 3 cells around the query point.
pub(super) struct Grid {
    origin: DVec3,
    cell_size: f64,
    dims: [i64; 3],
    /// The particles of cell c are `members[cell_start[c]..cell_start[c + 1]]`, by index.
    cell_start: Vec<usize>,
    members: Vec<usize>,
}

impl Grid {
    pub(super) fn new(position: &[DVec3], kind: &[Kind], cell_size: f64) -> Grid {
        let active: Vec<usize> = (0..position.len())
            .filter(|&i| kind[i] != Kind::Inactive)
            .collect();
        let (lo, hi) = active
            .iter()
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &i| {
                (lo.min(position[i]), hi.max(position[i]))
            });
        let mut grid = Grid {
            origin: lo,
            cell_size,
            dims: [0; 3],
            cell_start: vec![0],
            members: Vec::new(),
        };
        if active.is_empty() {
            return grid;
        }
        grid.dims = grid.cell_of(hi).map(|c| c + 1);
        let cell_count = grid.dims.iter().product::<i64>() as usize;

        // Counting sort by cell; ascending index within a cell keeps the order deterministic.
        let cell: Vec<usize> = active
            .iter()
            .map(|&i| grid.linear(grid.cell_of(position[i])))
            .collect();
        let mut start = vec![0; cell_count + 1];
        for &c in &cell {
            start[c + 1] += 1;
        }
        for c in 0..cell_count {
            start[c + 1] += start[c];
        }
        let mut next = start.clone();
        let mut members = vec![0; active.len()];
        for (&i, &c) in active.iter().zip(&cell) {
            members[next[c]] = i;
            next[c] += 1;
        }
        grid.cell_start = start;
        grid.members = members;
        grid
    }

    /// Calls `f(j, r_j - r_i, |r_j - r_i|)` for every active j != i with |r_j - r_i| < radius,
    /// cell by cell (z, then y, then x ascending) and by index within a cell.
    pub(super) fn for_each_neighbour(
        &self,
        position: &[DVec3],
        i: usize,
        radius: f64,
        mut f: impl FnMut(usize, DVec3, f64),
    ) {
        assert!(
            radius <= self.cell_size,
            "search radius exceeds the cell size"
        );
        let p = position[i];
        let lo = self.cell_of(p - DVec3::splat(radius));
        let hi = self.cell_of(p + DVec3::splat(radius));
        let range = |a: usize| lo[a].max(0)..=hi[a].min(self.dims[a] - 1);
        for z in range(2) {
            for y in range(1) {
                for x in range(0) {
                    let c = self.linear([x, y, z]);
                    for &j in &self.members[self.cell_start[c]..self.cell_start[c + 1]] {
                        let offset = position[j] - p;
                        let distance = offset.length();
                        if j != i && distance < radius {
                            f(j, offset, distance);
                        }
                    }
                }
            }
        }
    }

    fn cell_of(&self, p: DVec3) -> [i64; 3] {
        let c = ((p - self.origin) / self.cell_size).floor();
        [c.x as i64, c.y as i64, c.z as i64]
    }

    fn linear(&self, [x, y, z]: [i64; 3]) -> usize {
        ((z * self.dims[1] + y) * self.dims[0] + x) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::tests::Random;

    #[test]
    fn grid_finds_exactly_the_brute_force_neighbours() {
        let mut random = Random::new(7);
        let cell_size = 0.031;
        let count = 1500;
        let position: Vec<DVec3> = (0..count)
            .map(|_| DVec3::new(random.next(), random.next(), 0.5 * random.next()) * 0.2)
            .collect();
        let kind: Vec<Kind> = (0..count)
            .map(|i| match i % 7 {
                0 => Kind::Inactive,
                1 => Kind::Wall,
                2 => Kind::Wheel,
                _ => Kind::Fluid,
            })
            .collect();
        let grid = Grid::new(&position, &kind, cell_size);
        for radius in [cell_size, 0.021, 0.009] {
            for i in 0..count {
                let mut found = Vec::new();
                grid.for_each_neighbour(&position, i, radius, |j, offset, distance| {
                    assert_eq!(offset, position[j] - position[i]);
                    assert_eq!(distance, offset.length());
                    found.push(j);
                });
                found.sort_unstable();
                let brute: Vec<usize> = (0..count)
                    .filter(|&j| {
                        j != i
                            && kind[j] != Kind::Inactive
                            && (position[j] - position[i]).length() < radius
                    })
                    .collect();
                assert_eq!(found, brute, "particle {i}, radius {radius}");
            }
        }
    }

    #[test]
    fn grid_without_active_particles_finds_nothing() {
        let position = vec![DVec3::ZERO, DVec3::X];
        let kind = vec![Kind::Inactive; 2];
        let grid = Grid::new(&position, &kind, 1.0);
        grid.for_each_neighbour(&position, 0, 1.0, |j, _, _| panic!("found {j}"));
    }
}
