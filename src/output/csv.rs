//! CSV, written and read in one place: the per-frame logs `wheel.csv` and `stats.csv` (one
//! row per frame, each on disk as soon as it is appended, so a crash loses at most the row
//! being written), the studies' whole tables, and the reader of both.

use super::file::{io_error, write_atomic, OutputError};
use super::names::{STATS_LOG, WHEEL_LOG};
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::marker::PhantomData;
use std::path::{Path, PathBuf};

/// A row of one of the logs.
pub trait Row {
    /// The log's file name in the output folder.
    const FILE_NAME: &'static str;
    const HEADER: &'static str;
    /// The row's fields, in the header's order.
    fn fields(&self) -> Vec<String>;
}

/// The wheel's state at the end of a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelRow {
    pub time_s: f64,
    pub angle_rad: f64,
    pub omega_rad_s: f64,
    /// The torque that turned the wheel over the frame: the sum of the four below.
    pub torque_n_m: f64,
    pub torque_impact_n_m: f64,
    pub torque_pressure_n_m: f64,
    pub torque_friction_n_m: f64,
    pub torque_load_n_m: f64,
    /// Power delivered to the load, -torque_load omega.
    pub shaft_power_w: f64,
    /// The inflow's hydraulic power over the frame: rho Q (g H + v^2 / 2), Q from the
    /// particles emitted, H the outlet's height above the wheel's lowest point.
    pub inflow_power_w: f64,
}

impl Row for WheelRow {
    const FILE_NAME: &'static str = WHEEL_LOG;
    const HEADER: &'static str = "time_s,angle_rad,omega_rad_s,torque_n_m,torque_impact_n_m,\
        torque_pressure_n_m,torque_friction_n_m,torque_load_n_m,shaft_power_w,inflow_power_w";

    fn fields(&self) -> Vec<String> {
        [
            self.time_s,
            self.angle_rad,
            self.omega_rad_s,
            self.torque_n_m,
            self.torque_impact_n_m,
            self.torque_pressure_n_m,
            self.torque_friction_n_m,
            self.torque_load_n_m,
            self.shaft_power_w,
            self.inflow_power_w,
        ]
        .map(number)
        .to_vec()
    }
}

/// The simulation's health at the end of a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StatsRow {
    pub frame: u32,
    pub time_s: f64,
    /// Time steps since the start.
    pub steps: u32,
    /// The frame's time step.
    pub dt_s: f64,
    pub max_speed_m_s: f64,
    pub fluid_particles: u32,
    /// Mean of n_i / n0 over the fluid.
    pub mean_density_ratio: f64,
    /// Fluid particles that have left the domain and become inactive.
    pub escaped_particles: u32,
    pub max_density_ratio: f64,
    pub wheel_angle_rad: f64,
    /// Totals since the start: fluid particles the inflow emitted and the drain took.
    pub emitted_particles: u32,
    pub drained_particles: u32,
}

impl Row for StatsRow {
    const FILE_NAME: &'static str = STATS_LOG;
    const HEADER: &'static str = "frame,time_s,steps,dt_s,max_speed_m_s,fluid_particles,\
        mean_density_ratio,escaped_particles,max_density_ratio,wheel_angle_rad,\
        emitted_particles,drained_particles";

    fn fields(&self) -> Vec<String> {
        vec![
            self.frame.to_string(),
            number(self.time_s),
            self.steps.to_string(),
            number(self.dt_s),
            number(self.max_speed_m_s),
            self.fluid_particles.to_string(),
            number(self.mean_density_ratio),
            self.escaped_particles.to_string(),
            number(self.max_density_ratio),
            number(self.wheel_angle_rad),
            self.emitted_particles.to_string(),
            self.drained_particles.to_string(),
        ]
    }
}

/// A number that reads back to the same f64: plain decimals for everyday magnitudes,
/// exponent notation (`1.5e-9`) for tiny and huge ones.
pub fn number(value: f64) -> String {
    let magnitude = value.abs();
    if magnitude == 0.0 || !magnitude.is_finite() || (1e-4..1e15).contains(&magnitude) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

/// A text field, quoted when it holds a comma or a quote (RFC 4180).
pub fn text(value: &str) -> String {
    if value.contains([',', '"', '\n']) {
        format!("\"{}\"", value.replace('"', "\"\""))
    } else {
        value.to_string()
    }
}

/// Write a whole table at once: the header, then one line per row (the file is complete or
/// absent). Every CSV of a study goes through here or through [`CsvWriter`].
pub fn write_table(
    path: &Path,
    header: &str,
    rows: impl IntoIterator<Item = Vec<String>>,
) -> Result<(), OutputError> {
    let mut out = format!("{header}\n");
    for row in rows {
        out.push_str(&row.join(","));
        out.push('\n');
    }
    write_atomic(path, out.as_bytes())
}

/// A CSV file that grows by one complete row per write, so that a crash loses at most the
/// row being written.
#[derive(Debug)]
pub struct CsvWriter {
    path: PathBuf,
    file: File,
}

impl CsvWriter {
    /// Start `path` with just its header, replacing an older file.
    pub fn create(path: &Path, header: &str) -> Result<CsvWriter, OutputError> {
        write_atomic(path, format!("{header}\n").as_bytes())?;
        CsvWriter::append_to(path)
    }

    /// Continue the file of an interrupted run: keep the header and its first `rows` rows,
    /// drop the rest (rows the resumed run writes again).
    pub fn resume(path: &Path, rows: usize) -> Result<CsvWriter, OutputError> {
        let text = std::fs::read_to_string(path).map_err(io_error("read", path))?;
        let kept: Vec<&str> = text.lines().take(1 + rows).collect();
        write_atomic(path, format!("{}\n", kept.join("\n")).as_bytes())?;
        CsvWriter::append_to(path)
    }

    fn append_to(path: &Path) -> Result<CsvWriter, OutputError> {
        let file = OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(io_error("open", path))?;
        Ok(CsvWriter {
            path: path.to_path_buf(),
            file,
        })
    }

    /// Append one row with a single unbuffered write.
    pub fn append(&mut self, fields: &[String]) -> Result<(), OutputError> {
        let line = format!("{}\n", fields.join(","));
        self.file
            .write_all(line.as_bytes())
            .map_err(io_error("write", &self.path))
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// An open log that rows of type `R` are appended to.
#[derive(Debug)]
pub struct CsvLog<R> {
    writer: CsvWriter,
    row: PhantomData<R>,
}

pub type WheelLog = CsvLog<WheelRow>;
pub type StatsLog = CsvLog<StatsRow>;

impl<R: Row> CsvLog<R> {
    /// Start the log `dir/R::FILE_NAME` with just its header, replacing an older one.
    pub fn create(dir: &Path) -> Result<CsvLog<R>, OutputError> {
        let writer = CsvWriter::create(&dir.join(R::FILE_NAME), R::HEADER)?;
        Ok(CsvLog {
            writer,
            row: PhantomData,
        })
    }

    /// Continue the log of an interrupted run after its first `rows` rows.
    pub fn resume(dir: &Path, rows: usize) -> Result<CsvLog<R>, OutputError> {
        let writer = CsvWriter::resume(&dir.join(R::FILE_NAME), rows)?;
        Ok(CsvLog {
            writer,
            row: PhantomData,
        })
    }

    pub fn append(&mut self, row: &R) -> Result<(), OutputError> {
        self.writer.append(&row.fields())
    }

    pub fn path(&self) -> &Path {
        self.writer.path()
    }
}

/// Why a CSV file could not be read as a table.
#[derive(Debug, thiserror::Error)]
pub enum CsvError {
    #[error("cannot read {}: {error}", .path.display())]
    Read {
        path: PathBuf,
        error: std::io::Error,
    },
    #[error("{} is empty: it has no header line", .path.display())]
    Empty { path: PathBuf },
    #[error("{} has no column `{column}` (its header is: {header})", .path.display())]
    NoColumn {
        path: PathBuf,
        column: String,
        header: String,
    },
    #[error("{}, line {line}: {problem}", .path.display())]
    Field {
        path: PathBuf,
        line: usize,
        problem: String,
    },
}

/// A CSV file read back whole: every study that reads a CSV (its own, or a run's logs) goes
/// through here. Fields are split at commas outside double quotes.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvTable {
    path: PathBuf,
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

fn split_fields(line: &str) -> Vec<String> {
    let mut fields = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                chars.next();
                fields.last_mut().expect("one field").push('"');
            }
            '"' => quoted = !quoted,
            ',' if !quoted => fields.push(String::new()),
            _ => fields.last_mut().expect("one field").push(c),
        }
    }
    fields
}

impl CsvTable {
    pub fn read(path: &Path) -> Result<CsvTable, CsvError> {
        let text = std::fs::read_to_string(path).map_err(|error| CsvError::Read {
            path: path.to_path_buf(),
            error,
        })?;
        CsvTable::parse(path, &text)
    }

    /// The table in `text`, read as if from `path` (for messages).
    pub fn parse(path: &Path, text: &str) -> Result<CsvTable, CsvError> {
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header = split_fields(lines.next().ok_or_else(|| CsvError::Empty {
            path: path.to_path_buf(),
        })?);
        let rows: Vec<Vec<String>> = lines.map(split_fields).collect();
        for (k, row) in rows.iter().enumerate() {
            if row.len() != header.len() {
                return Err(CsvError::Field {
                    path: path.to_path_buf(),
                    line: k + 2,
                    problem: format!("{} fields under a header of {}", row.len(), header.len()),
                });
            }
        }
        Ok(CsvTable {
            path: path.to_path_buf(),
            header,
            rows,
        })
    }

    /// The index of a column by its header name.
    pub fn column(&self, name: &str) -> Result<usize, CsvError> {
        self.header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| CsvError::NoColumn {
                path: self.path.clone(),
                column: name.to_string(),
                header: self.header.join(","),
            })
    }

    /// A column's values as numbers.
    pub fn numbers(&self, name: &str) -> Result<Vec<f64>, CsvError> {
        let column = self.column(name)?;
        self.rows
            .iter()
            .enumerate()
            .map(|(k, row)| {
                row[column].trim().parse().map_err(|_| CsvError::Field {
                    path: self.path.clone(),
                    line: k + 2,
                    problem: format!("`{}` in column {name} is not a number", row[column]),
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::scratch::Scratch;
    use std::fs;

    fn lines(path: &Path) -> Vec<String> {
        fs::read_to_string(path)
            .unwrap()
            .lines()
            .map(str::to_owned)
            .collect()
    }

    fn parse(line: &str) -> Vec<f64> {
        line.split(',').map(|f| f.parse().unwrap()).collect()
    }

    #[test]
    fn wheel_log_rows_read_back_exactly() {
        let scratch = Scratch::new("wheel-csv");
        let mut log = WheelLog::create(scratch.path()).unwrap();
        assert_eq!(log.path(), scratch.path().join("wheel.csv"));
        assert_eq!(lines(log.path()), [WheelRow::HEADER]);
        let rows = [
            WheelRow {
                time_s: 1.0 / 60.0,
                angle_rad: -0.1,
                omega_rad_s: 2.5e-12,
                torque_n_m: 0.0,
                torque_impact_n_m: 0.0,
                torque_pressure_n_m: 0.0,
                torque_friction_n_m: 0.0,
                torque_load_n_m: 0.0,
                shaft_power_w: 0.0,
                inflow_power_w: 0.0,
            },
            WheelRow {
                time_s: 2.0 / 60.0,
                angle_rad: std::f64::consts::PI,
                omega_rad_s: -3.0e20,
                torque_n_m: 1.0e-5,
                torque_impact_n_m: 2.0e-5,
                torque_pressure_n_m: -1.0e-5,
                torque_friction_n_m: 0.0,
                torque_load_n_m: 0.0,
                shaft_power_w: 0.0,
                inflow_power_w: 1.5,
            },
        ];
        for (n, row) in rows.iter().enumerate() {
            log.append(row).unwrap();
            assert_eq!(lines(log.path()).len(), n + 2, "on disk at once");
        }
        let lines = lines(log.path());
        for (line, row) in lines[1..].iter().zip(&rows) {
            let v = parse(line);
            assert_eq!(
                v,
                [
                    row.time_s,
                    row.angle_rad,
                    row.omega_rad_s,
                    row.torque_n_m,
                    row.torque_impact_n_m,
                    row.torque_pressure_n_m,
                    row.torque_friction_n_m,
                    row.torque_load_n_m,
                    row.shaft_power_w,
                    row.inflow_power_w
                ]
            );
        }
        assert_eq!(
            lines[2],
            "0.03333333333333333,3.141592653589793,-3e20,1e-5,2e-5,-1e-5,0,0,0,1.5"
        );
    }

    #[test]
    fn stats_log_has_its_header_and_one_field_per_column() {
        let scratch = Scratch::new("stats-csv");
        fs::write(scratch.path().join("stats.csv"), "old run\n1,2\n").unwrap();
        let mut log = StatsLog::create(scratch.path()).unwrap();
        let row = StatsRow {
            frame: 12,
            time_s: 0.2,
            steps: 7,
            dt_s: 4.0e-4,
            max_speed_m_s: 1.25,
            fluid_particles: 40_000,
            mean_density_ratio: 0.98,
            escaped_particles: 3,
            max_density_ratio: 1.07,
            wheel_angle_rad: -0.5,
            emitted_particles: 960,
            drained_particles: 12,
        };
        log.append(&row).unwrap();
        let lines = lines(log.path());
        assert_eq!(lines.len(), 2, "the old log is replaced");
        let header: Vec<&str> = lines[0].split(',').collect();
        assert_eq!(header.len(), 12);
        assert_eq!(header[0], "frame");
        assert_eq!(header[9], "wheel_angle_rad");
        assert_eq!(header[11], "drained_particles");
        assert_eq!(
            parse(&lines[1]),
            [12.0, 0.2, 7.0, 4.0e-4, 1.25, 40_000.0, 0.98, 3.0, 1.07, -0.5, 960.0, 12.0]
        );
    }

    #[test]
    fn tables_read_back_by_column_with_quoted_text() {
        let scratch = Scratch::new("table");
        let path = scratch.path().join("t.csv");
        let rows = vec![
            vec![text("dam-break@a=1,b=2"), number(0.1), number(-2.5e-9)],
            vec![text("say \"hi\""), number(3.0), number(1e20)],
        ];
        write_table(&path, "case,x,y", rows).unwrap();
        let table = CsvTable::read(&path).unwrap();
        assert_eq!(table.header, ["case", "x", "y"]);
        assert_eq!(table.rows[0][0], "dam-break@a=1,b=2");
        assert_eq!(table.rows[1][0], "say \"hi\"");
        assert_eq!(table.numbers("x").unwrap(), [0.1, 3.0]);
        assert_eq!(table.numbers("y").unwrap(), [-2.5e-9, 1e20]);
        let missing = table.column("z").unwrap_err().to_string();
        assert!(
            missing.contains("no column `z`") && missing.contains("case,x,y"),
            "{missing}"
        );
        let bad = CsvTable::parse(&path, "a,b\n1,2\n3\n")
            .unwrap_err()
            .to_string();
        assert!(bad.contains("line 3") && bad.contains("1 fields"), "{bad}");
        let nan = CsvTable::parse(&path, "a\nx\n")
            .unwrap()
            .numbers("a")
            .unwrap_err();
        assert!(nan.to_string().contains("line 2"), "{nan}");
    }

    #[test]
    fn numbers_stay_short_and_exact() {
        for value in [
            0.0,
            -0.0,
            1.0,
            1e-4,
            9.99e-5,
            1e15,
            123.456,
            f64::MIN_POSITIVE,
        ] {
            let text = number(value);
            assert_eq!(text.parse::<f64>().unwrap(), value, "{text}");
            assert!(text.len() <= 24, "{text}");
        }
        assert_eq!(number(f64::NAN), "NaN");
        assert_eq!(number(f64::INFINITY), "inf");
    }
}
