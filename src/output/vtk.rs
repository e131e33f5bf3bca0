//! Particle snapshots for ParaView: one VTK XML UnstructuredGrid (`.vtu`, ASCII) per
//! exported frame, and the `particles.pvd` collection that orders them in time.

use super::file::{io_error, write_atomic, OutputError};
use super::names::{particles_file, PARTICLES_DIR, PVD_FILE};
use crate::particle::Kind;
use std::fmt::{Display, Write};
use std::fs;
use std::path::{Path, PathBuf};

/// All particles at one instant, indexed alike.
#[derive(Debug, Clone, Copy)]
pub struct Snapshot<'a> {
    /// Simulated time (s).
    pub time: f64,
    pub position: &'a [[f32; 3]],
    pub velocity: &'a [[f32; 3]],
    pub pressure: &'a [f32],
    /// n_i / n0.
    pub density_ratio: &'a [f32],
    /// [`Kind`] codes.
    pub kind: &'a [u32],
}

/// VTK's cell type of a single point.
const VTK_VERTEX: u8 = 1;

/// Write the snapshot's particles, less the inactive ones, as one vertex cell each.
/// Panics if the snapshot's arrays differ in length.
pub fn write_vtu(path: &Path, snapshot: &Snapshot) -> Result<(), OutputError> {
    write_atomic(path, vtu_text(snapshot).as_bytes())
}

fn vtu_text(s: &Snapshot) -> String {
    let n = s.position.len();
    for len in [
        s.velocity.len(),
        s.pressure.len(),
        s.density_ratio.len(),
        s.kind.len(),
    ] {
        assert_eq!(len, n, "snapshot arrays differ in length");
    }
    let active: Vec<usize> = (0..n)
        .filter(|&i| Kind::from_code(s.kind[i]) != Kind::Inactive)
        .collect();
    let count = active.len();

    let mut out = String::with_capacity(80 * count + 1024);
    out.push_str(
        "<?xml version=\"1.0\"?>\n\
         <VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
         header_type=\"UInt64\">\n<UnstructuredGrid>\n",
    );
    writeln!(
        out,
        "<FieldData>\n<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" \
         format=\"ascii\">\n{}\n</DataArray>\n</FieldData>",
        s.time
    )
    .unwrap();
    writeln!(
        out,
        "<Piece NumberOfPoints=\"{count}\" NumberOfCells=\"{count}\">"
    )
    .unwrap();
    out.push_str("<PointData Scalars=\"pressure\" Vectors=\"velocity\">\n");
    let flat = |field: &[[f32; 3]]| -> Vec<f32> { active.iter().flat_map(|&i| field[i]).collect() };
    data_array(&mut out, "Float32", "velocity", 3, flat(s.velocity), "");
    let pick = |field: &[f32]| -> Vec<f32> { active.iter().map(|&i| field[i]).collect() };
    data_array(&mut out, "Float32", "pressure", 1, pick(s.pressure), "");
    data_array(
        &mut out,
        "Float32",
        "density_ratio",
        1,
        pick(s.density_ratio),
        "",
    );
    let kinds = active.iter().map(|&i| s.kind[i] as i32);
    data_array(&mut out, "Int32", "kind", 1, kinds, "");
    out.push_str("</PointData>\n");
    data_array(
        &mut out,
        "Float32",
        "position",
        3,
        flat(s.position),
        "Points",
    );
    out.push_str("<Cells>\n");
    data_array(&mut out, "Int64", "connectivity", 1, 0..count as i64, "");
    data_array(&mut out, "Int64", "offsets", 1, 1..=count as i64, "");
    data_array(
        &mut out,
        "UInt8",
        "types",
        1,
        active.iter().map(|_| VTK_VERTEX),
        "",
    );
    out.push_str("</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    out
}

/// An ASCII `<DataArray>`, one tuple per line, inside `<wrapper>` unless that is empty.
fn data_array<T: Display>(
    out: &mut String,
    kind: &str,
    name: &str,
    components: usize,
    values: impl IntoIterator<Item = T>,
    wrapper: &str,
) {
    if !wrapper.is_empty() {
        writeln!(out, "<{wrapper}>").unwrap();
    }
    writeln!(
        out,
        "<DataArray type=\"{kind}\" Name=\"{name}\" NumberOfComponents=\"{components}\" \
         format=\"ascii\">"
    )
    .unwrap();
    for (i, value) in values.into_iter().enumerate() {
        let separator = if (i + 1) % components == 0 { '\n' } else { ' ' };
        write!(out, "{value}{separator}").unwrap();
    }
    out.push_str("</DataArray>\n");
    if !wrapper.is_empty() {
        writeln!(out, "</{wrapper}>").unwrap();
    }
}

/// The snapshots written so far, kept in `particles.pvd` after each one.
#[derive(Debug)]
pub struct PvdSeries {
    root: PathBuf,
    /// (time, file relative to `root`).
    datasets: Vec<(f64, String)>,
}

impl PvdSeries {
    /// Start a series in the output folder `root`, making `root/particles/`.
    pub fn create(root: &Path) -> Result<PvdSeries, OutputError> {
        let dir = root.join(PARTICLES_DIR);
        fs::create_dir_all(&dir).map_err(io_error("create", &dir))?;
        Ok(PvdSeries {
            root: root.to_path_buf(),
            datasets: Vec::new(),
        })
    }

    /// Continue the series of an interrupted run with the snapshots of the frames given as
    /// (frame, time) whose files are on disk.
    pub fn resume(
        root: &Path,
        frames: impl IntoIterator<Item = (u32, f64)>,
    ) -> Result<PvdSeries, OutputError> {
        let mut series = PvdSeries::create(root)?;
        for (frame, time) in frames {
            let file = particles_file(frame);
            if root.join(&file).is_file() {
                series.datasets.push((time, file));
            }
        }
        Ok(series)
    }

    /// Write frame `frame`'s snapshot as `particles/particles_NNNNN.vtu`, then rewrite
    /// `particles.pvd` to list it; returns the `.vtu`'s path.
    pub fn write(&mut self, frame: u32, snapshot: &Snapshot) -> Result<PathBuf, OutputError> {
        let file = particles_file(frame);
        let path = self.root.join(&file);
        write_vtu(&path, snapshot)?;
        self.datasets.push((snapshot.time, file));
        write_atomic(&self.root.join(PVD_FILE), self.pvd_text().as_bytes())?;
        Ok(path)
    }

    fn pvd_text(&self) -> String {
        let mut out = String::from(
            "<?xml version=\"1.0\"?>\n\
             <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n\
             <Collection>\n",
        );
        for (time, file) in &self.datasets {
            writeln!(
                out,
                "<DataSet timestep=\"{time}\" group=\"\" part=\"0\" file=\"{file}\"/>"
            )
            .unwrap();
        }
        out.push_str("</Collection>\n</VTKFile>\n");
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::scratch::Scratch;

    /// The whitespace-separated values of the `<DataArray>` named `name`.
    fn values<'t>(text: &'t str, name: &str) -> Vec<&'t str> {
        let start = text
            .find(&format!("Name=\"{name}\""))
            .unwrap_or_else(|| panic!("no array {name}"));
        let body = &text[start..];
        let body = &body[body.find('>').unwrap() + 1..body.find("</DataArray>").unwrap()];
        body.split_whitespace().collect()
    }

    /// Five particles, two of them inactive.
    fn write_sample(path: &Path) -> String {
        let position = [
            [0.0, 0.1, 0.2],
            [1.0, 1.1, 1.2],
            [9.0, 9.0, 9.0],
            [3.0, 3.1, 3.2],
            [9.0, 9.0, 9.0],
        ];
        let velocity = [
            [0.5, 0.0, -0.5],
            [0.0; 3],
            [7.0; 3],
            [1.5, 2.5, 3.5],
            [7.0; 3],
        ];
        let snapshot = Snapshot {
            time: 0.25,
            position: &position,
            velocity: &velocity,
            pressure: &[100.0, 200.0, -1.0, 300.0, -1.0],
            density_ratio: &[1.0, 0.5, -1.0, 1.25, -1.0],
            kind: &[0, 1, 3, 2, 3],
        };
        write_vtu(path, &snapshot).unwrap();
        fs::read_to_string(path).unwrap()
    }

    #[test]
    fn vtu_holds_the_active_particles_as_vertices() {
        let scratch = Scratch::new("vtu");
        let text = write_sample(&scratch.path().join("p.vtu"));
        assert!(text.starts_with("<?xml"));
        assert!(text.contains("<VTKFile type=\"UnstructuredGrid\""));
        assert!(text.contains("<Piece NumberOfPoints=\"3\" NumberOfCells=\"3\">"));
        assert_eq!(
            text.matches("<DataArray").count(),
            text.matches("</DataArray>").count()
        );
        for tag in ["PointData", "Points", "Cells", "Piece", "FieldData"] {
            assert_eq!(text.matches(&format!("<{tag}")).count(), 1, "{tag}");
            assert_eq!(text.matches(&format!("</{tag}>")).count(), 1, "{tag}");
        }
        assert_eq!(values(&text, "TimeValue"), ["0.25"]);
        assert_eq!(
            values(&text, "position"),
            ["0", "0.1", "0.2", "1", "1.1", "1.2", "3", "3.1", "3.2"]
        );
        assert_eq!(
            values(&text, "velocity"),
            ["0.5", "0", "-0.5", "0", "0", "0", "1.5", "2.5", "3.5"]
        );
        assert_eq!(values(&text, "pressure"), ["100", "200", "300"]);
        assert_eq!(values(&text, "density_ratio"), ["1", "0.5", "1.25"]);
        assert_eq!(values(&text, "kind"), ["0", "1", "2"]);
        assert_eq!(values(&text, "connectivity"), ["0", "1", "2"]);
        assert_eq!(values(&text, "offsets"), ["1", "2", "3"]);
        assert_eq!(values(&text, "types"), ["1", "1", "1"]);
        assert!(text.contains("Name=\"velocity\" NumberOfComponents=\"3\""));
        assert!(text.contains("type=\"Int32\" Name=\"kind\""));
    }

    #[test]
    fn empty_snapshot_is_an_empty_grid() {
        let scratch = Scratch::new("vtu-empty");
        let path = scratch.path().join("empty.vtu");
        let snapshot = Snapshot {
            time: 0.0,
            position: &[],
            velocity: &[],
            pressure: &[],
            density_ratio: &[],
            kind: &[],
        };
        write_vtu(&path, &snapshot).unwrap();
        let text = fs::read_to_string(path).unwrap();
        assert!(text.contains("NumberOfPoints=\"0\""));
        assert!(values(&text, "velocity").is_empty());
    }

    #[test]
    fn pvd_lists_every_snapshot_in_order() {
        let scratch = Scratch::new("pvd");
        let root = scratch.path();
        let mut series = PvdSeries::create(root).unwrap();
        let position = [[0.0f32; 3]];
        for (frame, time) in [(0, 0.0), (5, 0.5)] {
            let snapshot = Snapshot {
                time,
                position: &position,
                velocity: &position,
                pressure: &[0.0],
                density_ratio: &[1.0],
                kind: &[0],
            };
            let path = series.write(frame, &snapshot).unwrap();
            assert_eq!(
                path,
                root.join(format!("particles/particles_{frame:05}.vtu"))
            );
        }
        let pvd = fs::read_to_string(root.join("particles.pvd")).unwrap();
        assert!(pvd.contains("<VTKFile type=\"Collection\""));
        let datasets: Vec<&str> = pvd.lines().filter(|l| l.starts_with("<DataSet")).collect();
        assert_eq!(datasets.len(), 2);
        assert!(datasets[0].contains("timestep=\"0\""));
        assert!(datasets[0].contains("file=\"particles/particles_00000.vtu\""));
        assert!(datasets[1].contains("timestep=\"0.5\""));
        assert!(datasets[1].contains("file=\"particles/particles_00005.vtu\""));
        let mut files: Vec<String> = fs::read_dir(root.join("particles"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        files.sort();
        assert_eq!(files, ["particles_00000.vtu", "particles_00005.vtu"]);
    }

    #[test]
    #[should_panic(expected = "differ in length")]
    fn mismatched_arrays_are_a_bug() {
        let snapshot = Snapshot {
            time: 0.0,
            position: &[[0.0; 3]],
            velocity: &[],
            pressure: &[0.0],
            density_ratio: &[1.0],
            kind: &[0],
        };
        vtu_text(&snapshot);
    }
}
