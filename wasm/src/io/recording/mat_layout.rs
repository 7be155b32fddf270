//! MATLAB layouts other than NinaPro's (docs/formats.md, "Other MATLAB layouts"): a
//! variable that is an n × k numeric matrix, or a cell array of them (one recording per
//! cell, as multi-subject exports keep them), with the times in a second variable of the
//! same shape (n × 1 per cell) or a given rate.
//!
//! What [`MatLayout`] leaves out is guessed when only one answer fits, else the error lists
//! the choices:
//! - the variable: the one numeric matrix or cell of matrices with 22 or more columns;
//! - the time variable: the one other variable shaped like it with one column per cell
//!   (n × 1 vectors of the same lengths); with none, a rate must be given;
//! - the cell: every non-empty cell, each its own trial named `<file>{row,col}`;
//! - the mapping: 23 columns are GraspDB14's order in radians; any other width needs one
//!   (source columns by 0-based number).
use super::{fail, map_frames, time_axis, Mapping, Recording, SourceFormat, Timing};
use crate::io::graspdb14::{ParseError, N_SENSORS};
use crate::io::mat::{CellArray, MatFile, MatValue, NumericArray};
use serde::{Deserialize, Serialize};

/// Which cells of a cell variable to open.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum CellPick {
    /// Every non-empty cell, each a trial.
    #[default]
    All,
    /// One cell, by its 0-based column-major index.
    Index(usize),
    /// One cell of a 2-D cell array, by its 0-based row and column.
    At(usize, usize),
}

/// The choices for a MATLAB layout (module docs); `None` = guess.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct MatLayout {
    /// The data variable.
    #[serde(default)]
    pub variable: Option<String>,
    /// The time variable (seconds).
    #[serde(default)]
    pub time_variable: Option<String>,
    /// The rate, Hz, when there is no time variable (it wins over one).
    #[serde(default)]
    pub rate_hz: Option<f64>,
    /// Which cells.
    #[serde(default)]
    pub cell: CellPick,
    /// Which column is which sensor.
    #[serde(default)]
    pub mapping: Option<Mapping>,
}

/// A candidate variable as a picker shows it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariableInfo {
    /// Its name.
    pub name: String,
    /// `double 100×23`, `cell 7×5`.
    pub describe: String,
    /// Could hold a recording (a matrix or cell of matrices with 2 or more columns).
    pub data: bool,
    /// Could hold times (a vector, or a cell of vectors).
    pub time: bool,
    /// Cells of a cell variable (0 for a matrix).
    pub cells: usize,
    /// Columns of the matrix (of the first non-empty cell).
    pub columns: usize,
}

fn matrices(v: &MatValue) -> Option<Vec<Option<&NumericArray>>> {
    match v {
        MatValue::Numeric(a) if a.dims.len() == 2 => Some(vec![Some(a)]),
        MatValue::Cell(c) => c
            .cells
            .iter()
            .map(|cell| match cell {
                MatValue::Numeric(a) if a.data.is_empty() => Some(None),
                MatValue::Numeric(a) if a.dims.len() == 2 => Some(Some(a)),
                _ => None,
            })
            .collect(),
        _ => None,
    }
}

/// The variables of `file` as a picker lists them.
pub fn variables(file: &MatFile) -> Vec<VariableInfo> {
    file.variables
        .iter()
        .map(|v| {
            let ms = matrices(&v.value);
            let first = ms.as_ref().and_then(|m| m.iter().flatten().next().copied());
            let columns = first.map_or(0, NumericArray::cols);
            let data = first.is_some_and(|a| a.cols() >= 2 && a.rows() >= 2);
            let time = ms.as_ref().is_some_and(|m| m.iter().flatten().all(|a| a.is_vector() && a.data.len() >= 2) && m.iter().flatten().next().is_some());
            let cells = if let MatValue::Cell(c) = &v.value { c.cells.len() } else { 0 };
            VariableInfo { name: v.name.clone(), describe: v.value.describe(), data, time, cells, columns }
        })
        .collect()
}

fn list(infos: &[&VariableInfo]) -> String {
    infos.iter().map(|v| format!("{} ({})", v.name, v.describe)).collect::<Vec<_>>().join(", ")
}

/// The recordings of a MATLAB file in `layout` (module docs), one per cell picked.
pub fn read_mat_layout(name: &str, file: &MatFile, layout: &MatLayout) -> Result<Vec<Recording>, ParseError> {
    let infos = variables(file);
    let var = match &layout.variable {
        Some(v) => infos.iter().find(|i| &i.name == v).ok_or_else(|| {
            fail(name, format!("{v}: no such variable; the file has {}", list(&infos.iter().collect::<Vec<_>>())))
        })?,
        None => {
            let wide: Vec<&VariableInfo> = infos.iter().filter(|i| i.data && i.columns >= 22).collect();
            match wide[..] {
                [one] => one,
                [] => {
                    return Err(fail(
                        name,
                        format!(
                            "no variable is an n × 23 (or n × 22) matrix or a cell of them: pick the variable and give a column mapping; the file has {}",
                            list(&infos.iter().collect::<Vec<_>>())
                        ),
                    ))
                }
                _ => return Err(fail(name, format!("several variables could be the recording: {}; pick one", list(&wide)))),
            }
        }
    };
    let value = file.get(&var.name).expect("listed variable");
    let data = matrices(value).filter(|_| var.data).ok_or_else(|| {
        fail(name, format!("{}: is {}; a recording is an n × k numeric matrix or a cell array of them", var.name, var.describe))
    })?;
    // The time source.
    let times: Option<(&str, Vec<Option<&NumericArray>>)> = if layout.rate_hz.is_some() {
        None
    } else {
        let pick = match &layout.time_variable {
            Some(t) => Some(infos.iter().find(|i| &i.name == t).ok_or_else(|| fail(name, format!("{t}: no such variable (the time variable)")))?),
            None => {
                let fits: Vec<&VariableInfo> = infos.iter().filter(|i| i.name != var.name && i.time && i.cells == var.cells && fits_lengths(file, &i.name, &data)).collect();
                match fits[..] {
                    [one] => Some(one),
                    [] => None,
                    _ => return Err(fail(name, format!("several variables could be the times of {}: {}; pick one or give the rate", var.name, list(&fits)))),
                }
            }
        };
        match pick {
            Some(t) => {
                let v = file.get(&t.name).expect("listed variable");
                let m = matrices(v).filter(|m| m.len() == data.len()).ok_or_else(|| {
                    fail(name, format!("{}: is {}; the times of {} ({}) must have its shape, one n × 1 vector per cell", t.name, t.describe, var.name, var.describe))
                })?;
                Some((t.name.as_str(), m))
            }
            None => return Err(fail(name, format!("no time variable fits {} ({}): pick the time variable or give the rate", var.name, var.describe))),
        }
    };
    let shell = match value {
        MatValue::Cell(c) => Some(CellArray { dims: c.dims.clone(), cells: Vec::new() }),
        _ => None,
    };
    let pick = match (layout.cell, &shell) {
        (CellPick::At(r, c), Some(s)) => {
            if s.dims.len() != 2 || r >= s.dims[0] || c >= s.dims[1] {
                return Err(fail(name, format!("{}: cell {{{},{}}} is outside its {} cells", var.name, r + 1, c + 1, var.describe)));
            }
            CellPick::Index(c * s.dims[0] + r)
        }
        (p, _) => p,
    };
    let picked: Vec<usize> = match (pick, &shell) {
        (CellPick::Index(k), Some(s)) => {
            if k >= data.len() {
                return Err(fail(name, format!("{}: cell {} is outside its {} cells", var.name, k + 1, data.len())));
            }
            if data[k].is_none() {
                return Err(fail(name, format!("{}{}: the cell is empty", var.name, s.subscript(k))));
            }
            vec![k]
        }
        _ => (0..data.len()).filter(|&k| data[k].is_some()).collect(),
    };
    let mut out = Vec::with_capacity(picked.len());
    for k in picked {
        let a = data[k].expect("picked cells are non-empty");
        let sub = shell.as_ref().map_or(String::new(), |s| s.subscript(k));
        let path = format!("{}{sub}", var.name);
        let trial_name = if shell.is_some() { format!("{name}{sub}") } else { name.to_string() };
        let (rows, cols) = (a.rows(), a.cols());
        let mapping = match &layout.mapping {
            Some(m) => m.clone(),
            None if cols == N_SENSORS => Mapping::identity(N_SENSORS),
            None => {
                return Err(fail(
                    name,
                    format!("{path}: is {} {}: a recording has 23 columns in GraspDB14's order; give a column mapping for its {cols} columns", a.class, a.shape()),
                ))
            }
        };
        let (values, units) = map_frames(
            rows,
            &|r, c| a.at(r, c).unwrap_or(f64::NAN),
            &|s| match s.parse::<usize>() {
                Ok(c) if c < cols => Ok((c, (c + 1).to_string())),
                _ => Err(format!("{path}: the column mapping names column '{s}'; the matrix has columns 0…{}", cols.saturating_sub(1))),
            },
            "column",
            &|r| format!("row {}", r + 1),
            &mapping,
        )
        .map_err(|m| fail(name, if m.starts_with(&path) { m } else { format!("{path}: {m}") }))?;
        let (timing, time_what) = match (&times, layout.rate_hz) {
            (_, Some(rate)) => (Timing::Rate(rate), "the rate".to_string()),
            (Some((t, m)), None) => {
                let tv = m[k].ok_or_else(|| fail(name, format!("{t}{sub}: the time cell is empty and {path} is not")))?;
                (Timing::Times(tv.data.clone()), format!("{t}{sub}"))
            }
            (None, None) => unreachable!("a time source or a rate was required above"),
        };
        let (time_s, clock_restarts) = time_axis(&timing, rows, &time_what).map_err(|m| fail(name, m))?;
        let detail = match &times {
            Some((t, _)) if layout.rate_hz.is_none() => format!("{path} ({} {}), times {t}{sub}", a.class, a.shape()),
            _ => format!("{path} ({} {}) at {} Hz", a.class, a.shape(), layout.rate_hz.unwrap_or(0.0)),
        };
        out.push(Recording { name: trial_name, format: SourceFormat::Mat, detail, values, units, time_s, clock_restarts, annotation: None });
    }
    if out.is_empty() {
        return Err(fail(name, format!("{}: every cell is empty", var.name)));
    }
    Ok(out)
}

/// True when variable `t` holds one vector per matrix of `data`, of the same lengths.
fn fits_lengths(file: &MatFile, t: &str, data: &[Option<&NumericArray>]) -> bool {
    let Some(m) = file.get(t).and_then(matrices) else { return false };
    m.len() == data.len()
        && m.iter().zip(data).all(|(tv, a)| match (tv, a) {
            (Some(tv), Some(a)) => tv.data.len() == a.rows(),
            (None, None) => true,
            _ => false,
        })
}
