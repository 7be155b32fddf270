//! MATLAB MAT-files, level 5 (docs/formats.md, "MATLAB files"): the variables of a file as
//! numeric arrays (any numeric class, read as `f64`) and cell arrays of them.
//!
//! The layout (MathWorks, "MAT-File Format", level 5): a 128-byte header (116 bytes of
//! text, 8 of subsystem offset, the version 0x0100 and the endian indicator `IM`), then one
//! data element per variable. A data element is a tag (type and byte count, 8 bytes; or 4
//! bytes with the data in the other 4, the "small data element") followed by its data padded
//! to 8 bytes. A variable is an `miMATRIX` element — array flags (class, complex, logical),
//! dimensions, name, then the real (and imaginary) part, or for a cell array one `miMATRIX`
//! per cell in column-major order — or an `miCOMPRESSED` element, a zlib stream that holds
//! one such `miMATRIX` (what MATLAB's `save` writes by default since v7; not padded).
//!
//! Decisions:
//! - Values keep MATLAB's column-major order ([`NumericArray::at`] reads row, column).
//!   Integer and single values are converted to `f64` (64-bit integers beyond 2^53 round).
//! - Complex arrays are refused (a glove recording has none); char, struct, object, sparse and
//!   function handle variables are listed as [`MatValue::Unsupported`] so a file holding
//!   them still opens, and only picking one is an error.
//! - A MAT v7.3 file (HDF5 behind the same header) and a level 4 file are refused with a
//!   message saying how to re-save the file (`save(f, '-v7')`).
//! - Limits: [`MAX_MAT_BYTES`] on the file, [`MAX_DECOMPRESSED_BYTES`] on everything its
//!   compressed variables expand to, [`MAX_CELL_DEPTH`] nested cells. Every element's size
//!   is checked against the bytes that remain, so a truncated or corrupted file is an error
//!   naming the variable and the byte offset, never a panic or a huge allocation.
//!
//! Decompression uses `miniz_oxide` (pure Rust, builds for wasm32).
use super::graspdb14::ParseError;

/// Largest MAT file accepted, bytes (256 MiB).
pub const MAX_MAT_BYTES: usize = 256 * 1024 * 1024;

/// Largest total size the compressed variables of one file may expand to, bytes (512 MiB).
pub const MAX_DECOMPRESSED_BYTES: usize = 512 * 1024 * 1024;

/// Deepest nesting of cell arrays read.
pub const MAX_CELL_DEPTH: usize = 8;

const MI_INT8: u32 = 1;
const MI_UINT8: u32 = 2;
const MI_INT16: u32 = 3;
const MI_UINT16: u32 = 4;
const MI_INT32: u32 = 5;
const MI_UINT32: u32 = 6;
const MI_SINGLE: u32 = 7;
const MI_DOUBLE: u32 = 9;
const MI_INT64: u32 = 12;
const MI_UINT64: u32 = 13;
const MI_MATRIX: u32 = 14;
const MI_COMPRESSED: u32 = 15;

const HDF5_SIGNATURE: &[u8; 8] = b"\x89HDF\r\n\x1a\n";

/// A numeric array: dimensions and values in column-major order.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericArray {
    /// MATLAB class: `double`, `single`, `int8` … `uint64`, `logical`.
    pub class: &'static str,
    /// Dimensions (at least two).
    pub dims: Vec<usize>,
    /// `dims.product()` values, column-major.
    pub data: Vec<f64>,
}

impl NumericArray {
    /// Number of rows (the first dimension).
    pub fn rows(&self) -> usize {
        self.dims.first().copied().unwrap_or(0)
    }

    /// Number of columns: the product of the dimensions after the first.
    pub fn cols(&self) -> usize {
        self.dims.iter().skip(1).product()
    }

    /// The value at row `r`, column `c` (column-major), if inside the array.
    pub fn at(&self, r: usize, c: usize) -> Option<f64> {
        if r >= self.rows() || c >= self.cols() {
            return None;
        }
        self.data.get(c * self.rows() + r).copied()
    }

    /// True for a vector (one row or one column, or empty).
    pub fn is_vector(&self) -> bool {
        self.dims.len() == 2 && (self.dims[0] <= 1 || self.dims[1] <= 1)
    }

    /// `rows×cols` as MATLAB shows it.
    pub fn shape(&self) -> String {
        dims_text(&self.dims)
    }
}

/// A cell array: dimensions and the cells in column-major order.
#[derive(Debug, Clone, PartialEq)]
pub struct CellArray {
    /// Dimensions (at least two).
    pub dims: Vec<usize>,
    /// `dims.product()` cells, column-major.
    pub cells: Vec<MatValue>,
}

impl CellArray {
    /// MATLAB's 1-based subscript of cell `k` (column-major), e.g. `{2,3}`.
    pub fn subscript(&self, k: usize) -> String {
        let mut rest = k;
        let mut parts = Vec::with_capacity(self.dims.len());
        for &d in &self.dims {
            let d = d.max(1);
            parts.push((rest % d + 1).to_string());
            rest /= d;
        }
        format!("{{{}}}", parts.join(","))
    }
}

/// The value of a variable.
#[derive(Debug, Clone, PartialEq)]
pub enum MatValue {
    /// A numeric (or logical) array.
    Numeric(NumericArray),
    /// A cell array.
    Cell(CellArray),
    /// A variable this reader does not read (char, struct, object, sparse, function handle):
    /// its class name and dimensions.
    Unsupported {
        /// MATLAB class name, e.g. `char`, `struct`.
        class: &'static str,
        /// Dimensions.
        dims: Vec<usize>,
    },
}

impl MatValue {
    /// `double 100×22`, `cell 7×5`, `char 1×12`: what the variable is, in MATLAB's words.
    pub fn describe(&self) -> String {
        match self {
            MatValue::Numeric(a) => format!("{} {}", a.class, a.shape()),
            MatValue::Cell(c) => format!("cell {}", dims_text(&c.dims)),
            MatValue::Unsupported { class, dims } => format!("{class} {}", dims_text(dims)),
        }
    }
}

/// One variable of a MAT file.
#[derive(Debug, Clone, PartialEq)]
pub struct MatVariable {
    /// Its name.
    pub name: String,
    /// Its value.
    pub value: MatValue,
}

/// The variables of a MAT file, in file order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MatFile {
    /// The variables.
    pub variables: Vec<MatVariable>,
}

impl MatFile {
    /// The variable called `name`, if any.
    pub fn get(&self, name: &str) -> Option<&MatValue> {
        self.variables.iter().find(|v| v.name == name).map(|v| &v.value)
    }
}

fn dims_text(dims: &[usize]) -> String {
    dims.iter().map(|d| d.to_string()).collect::<Vec<_>>().join("×")
}

/// True when `bytes` start like a MAT-file (level 5 or 7.3) or an HDF5 file.
pub fn looks_like_mat(bytes: &[u8]) -> bool {
    bytes.starts_with(b"MATLAB") || bytes.starts_with(HDF5_SIGNATURE)
}

/// The message for a MAT v7.3 (HDF5) file.
pub const V73_MESSAGE: &str = "a MAT v7.3 file (HDF5), which this reader does not read; re-save it as MAT v7 in MATLAB with \
     save(f, '-v7') (or load it and save(f, 'var1', 'var2', '-v7')), or in Octave with save -v7 f.mat";

/// Reads a MAT v5 file (module docs). `name` is the file name, used in errors:
/// `name: variable: problem`.
pub fn parse_mat(name: &str, bytes: &[u8]) -> Result<MatFile, ParseError> {
    let fail = |message: String| ParseError { file: name.to_string(), line: None, message };
    if bytes.len() > MAX_MAT_BYTES {
        return Err(fail(format!("file is {} bytes; the limit is {MAX_MAT_BYTES} bytes (256 MiB)", bytes.len())));
    }
    if bytes.starts_with(HDF5_SIGNATURE) || (bytes.len() >= 520 && &bytes[512..520] == HDF5_SIGNATURE) || bytes.starts_with(b"MATLAB 7.3") {
        return Err(fail(V73_MESSAGE.to_string()));
    }
    if !bytes.starts_with(b"MATLAB") {
        return Err(fail(
            "not a MAT v5 file (it does not start with the 'MATLAB' header; a level 4 MAT-file has none: re-save it with save(f, '-v7'))".into(),
        ));
    }
    if bytes.len() < 128 {
        return Err(fail(format!("truncated: {} bytes, shorter than the 128-byte MAT header", bytes.len())));
    }
    let big_endian = match &bytes[126..128] {
        b"IM" => false,
        b"MI" => true,
        other => return Err(fail(format!("bad endian indicator {:?} at byte 126 (expected 'IM' or 'MI')", String::from_utf8_lossy(other)))),
    };
    let mut reader = Reader { big_endian, inflated: 0 };
    let mut file = MatFile::default();
    let mut pos = 128usize;
    let mut index = 0usize;
    while pos < bytes.len() {
        index += 1;
        let what = format!("variable {index} (at byte {pos})");
        if bytes.len() - pos < 8 {
            return Err(fail(format!("truncated: {} stray bytes at the end where {what} would start", bytes.len() - pos)));
        }
        let tag = reader.tag(bytes, pos).map_err(|e| fail(format!("{what}: {e}")))?;
        let end = tag.start.checked_add(tag.len).filter(|&e| e <= bytes.len()).ok_or_else(|| {
            fail(format!("truncated: {what} claims {} bytes, only {} remain", tag.len, bytes.len().saturating_sub(tag.start)))
        })?;
        let data = &bytes[tag.start..end];
        let variable = match tag.typ {
            MI_COMPRESSED => {
                let inflated = reader.inflate(data).map_err(|e| fail(format!("{what}: {e}")))?;
                let inner = reader.tag(&inflated, 0).map_err(|e| fail(format!("{what}: compressed data: {e}")))?;
                if inner.typ != MI_MATRIX {
                    None
                } else {
                    let inner_end = inner.start.checked_add(inner.len).filter(|&e| e <= inflated.len()).ok_or_else(|| {
                        fail(format!("{what}: compressed data is truncated (its matrix claims {} bytes, {} present)", inner.len, inflated.len() - inner.start))
                    })?;
                    Some(reader.matrix(&inflated[inner.start..inner_end], 0, None).map_err(|e| fail(e.to_string()))?)
                }
            }
            MI_MATRIX => Some(reader.matrix(data, 0, None).map_err(|e| fail(e.to_string()))?),
            _ => None, // other top-level elements carry no variable
        };
        if let Some((var_name, value)) = variable {
            file.variables.push(MatVariable { name: var_name, value });
        }
        pos = if tag.typ == MI_COMPRESSED { end } else { end.saturating_add(pad8(tag.len)).min(bytes.len()) };
    }
    Ok(file)
}

fn pad8(n: usize) -> usize {
    (8 - n % 8) % 8
}

/// A data element's tag: type, byte count and where its data starts.
struct Tag {
    typ: u32,
    len: usize,
    start: usize,
    /// Bytes from the tag's start to the next element (tag, data and padding).
    total: usize,
}

/// A problem inside a variable: its path (`glove`, `X{2,3}`) and what is wrong.
struct VarError {
    path: String,
    message: String,
}

impl std::fmt::Display for VarError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.path.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

struct Reader {
    big_endian: bool,
    inflated: usize,
}

impl Reader {
    fn u32_at(&self, b: &[u8], pos: usize) -> Option<u32> {
        let s: [u8; 4] = b.get(pos..pos.checked_add(4)?)?.try_into().ok()?;
        Some(if self.big_endian { u32::from_be_bytes(s) } else { u32::from_le_bytes(s) })
    }

    fn tag(&self, b: &[u8], pos: usize) -> Result<Tag, String> {
        let word = self.u32_at(b, pos).ok_or("truncated: no room for a data element tag")?;
        if word >> 16 != 0 {
            // Small data element: type in the low half, byte count (≤ 4) in the high half.
            let len = (word >> 16) as usize;
            if len > 4 {
                return Err(format!("corrupt small data element (claims {len} bytes; at most 4 fit)"));
            }
            if b.len() < pos + 8 {
                return Err("truncated: small data element cut short".into());
            }
            return Ok(Tag { typ: word & 0xFFFF, len, start: pos + 4, total: 8 });
        }
        let len = self.u32_at(b, pos + 4).ok_or("truncated: data element tag cut short")? as usize;
        let padded = if word == MI_COMPRESSED { len } else { len.saturating_add(pad8(len)) };
        Ok(Tag { typ: word, len, start: pos + 8, total: 8usize.saturating_add(padded) })
    }

    fn inflate(&mut self, data: &[u8]) -> Result<Vec<u8>, String> {
        let room = MAX_DECOMPRESSED_BYTES.saturating_sub(self.inflated);
        let out = miniz_oxide::inflate::decompress_to_vec_zlib_with_limit(data, room).map_err(|e| match e.status {
            miniz_oxide::inflate::TINFLStatus::HasMoreOutput => {
                format!("compressed data expands beyond {MAX_DECOMPRESSED_BYTES} bytes (512 MiB, the limit)")
            }
            miniz_oxide::inflate::TINFLStatus::FailedCannotMakeProgress => "compressed data is truncated".to_string(),
            s => format!("compressed data is corrupt (zlib: {s:?})"),
        })?;
        self.inflated += out.len();
        Ok(out)
    }

    /// The sub-elements of a matrix, in order, each as (type, data).
    fn elements<'b>(&self, b: &'b [u8], path: &str) -> Result<Vec<(u32, &'b [u8])>, VarError> {
        let mut out = Vec::new();
        let mut pos = 0usize;
        while pos + 8 <= b.len() {
            let err = |message: String| VarError { path: path.to_string(), message };
            let tag = self.tag(b, pos).map_err(err)?;
            let end = tag.start.checked_add(tag.len).filter(|&e| e <= b.len()).ok_or_else(|| VarError {
                path: path.to_string(),
                message: format!("truncated: a data element claims {} bytes, {} remain", tag.len, b.len().saturating_sub(tag.start)),
            })?;
            out.push((tag.typ, &b[tag.start..end]));
            pos = pos.saturating_add(tag.total);
        }
        Ok(out)
    }

    fn int32s(&self, data: &[u8]) -> Vec<i64> {
        data.chunks_exact(4)
            .map(|c| {
                let s: [u8; 4] = c.try_into().unwrap_or([0; 4]);
                i64::from(if self.big_endian { i32::from_be_bytes(s) } else { i32::from_le_bytes(s) })
            })
            .collect()
    }

    /// Reads one `miMATRIX` element's data: (name, value). `path` names a cell inside a
    /// variable (`None` at the top level, where the name comes from the element).
    fn matrix(&mut self, b: &[u8], depth: usize, path: Option<&str>) -> Result<(String, MatValue), VarError> {
        if b.is_empty() {
            // An empty cell is written as an miMATRIX with no data.
            return Ok((String::new(), MatValue::Numeric(NumericArray { class: "double", dims: vec![0, 0], data: Vec::new() })));
        }
        let at = path.unwrap_or("a variable").to_string();
        let elements = self.elements(b, &at)?;
        let err = |path: &str, message: String| VarError { path: path.to_string(), message };
        let (Some(flags), Some(dims_el), Some(name_el)) = (elements.first(), elements.get(1), elements.get(2)) else {
            return Err(err(&at, "truncated: a matrix needs array flags, dimensions and a name".into()));
        };
        let name = String::from_utf8_lossy(name_el.1).trim_end_matches('\0').to_string();
        let path = path.map_or_else(|| if name.is_empty() { at.clone() } else { name.clone() }, str::to_string);
        if flags.0 != MI_UINT32 || flags.1.len() < 4 {
            return Err(err(&path, "corrupt array flags".into()));
        }
        let word = self.u32_at(flags.1, 0).unwrap_or(0);
        let class = word & 0xFF;
        let complex = word & 0x0800 != 0;
        let logical = word & 0x0200 != 0;
        if dims_el.0 != MI_INT32 || dims_el.1.len() < 8 {
            return Err(err(&path, "corrupt dimensions (expected at least two int32 values)".into()));
        }
        let raw_dims = self.int32s(dims_el.1);
        if raw_dims.iter().any(|&d| d < 0) {
            return Err(err(&path, format!("negative dimension in {raw_dims:?}")));
        }
        let dims: Vec<usize> = raw_dims.iter().map(|&d| d as usize).collect();
        let count = dims.iter().try_fold(1usize, |acc, &d| acc.checked_mul(d)).ok_or_else(|| err(&path, format!("dimensions {} overflow", dims_text(&dims))))?;
        let class_name = match class {
            1 => "cell",
            2 => "struct",
            3 => "object",
            4 => "char",
            5 => "sparse",
            6 => "double",
            7 => "single",
            8 => "int8",
            9 => "uint8",
            10 => "int16",
            11 => "uint16",
            12 => "int32",
            13 => "uint32",
            14 => "int64",
            15 => "uint64",
            16 => "function handle",
            17 => "opaque",
            _ => return Err(err(&path, format!("unknown array class {class}"))),
        };
        match class {
            1 => {
                if depth >= MAX_CELL_DEPTH {
                    return Err(err(&path, format!("cells nested deeper than {MAX_CELL_DEPTH} levels")));
                }
                let rest = &elements[3..];
                if rest.len() < count {
                    return Err(err(&path, format!("truncated: cell {} holds {} of its {count} cells", dims_text(&dims), rest.len())));
                }
                let shell = CellArray { dims: dims.clone(), cells: Vec::new() };
                let mut cells = Vec::with_capacity(count);
                for (k, (typ, data)) in rest.iter().take(count).enumerate() {
                    let sub = format!("{path}{}", shell.subscript(k));
                    if *typ != MI_MATRIX {
                        return Err(err(&sub, format!("a cell is a data element of type {typ}, not a matrix")));
                    }
                    cells.push(self.matrix(data, depth + 1, Some(&sub))?.1);
                }
                Ok((name, MatValue::Cell(CellArray { dims, cells })))
            }
            6..=15 => {
                if complex {
                    return Err(err(&path, format!("complex {class_name} values are not supported (a recording holds real values)")));
                }
                let Some(&(typ, data)) = elements.get(3) else {
                    return Err(err(&path, "truncated: the matrix has no values".into()));
                };
                let values = self.numbers(typ, data).map_err(|m| err(&path, m))?;
                if values.len() != count {
                    return Err(err(&path, format!("holds {} values for dimensions {} ({count} expected): truncated or corrupt", values.len(), dims_text(&dims))));
                }
                let class_name = if logical { "logical" } else { class_name };
                Ok((name, MatValue::Numeric(NumericArray { class: class_name, dims, data: values })))
            }
            _ => Ok((name, MatValue::Unsupported { class: class_name, dims })),
        }
    }

    fn numbers(&self, typ: u32, data: &[u8]) -> Result<Vec<f64>, String> {
        let be = self.big_endian;
        macro_rules! conv {
            ($t:ty, $n:expr) => {
                data.chunks_exact($n)
                    .map(|c| {
                        let s: [u8; $n] = c.try_into().unwrap_or([0; $n]);
                        (if be { <$t>::from_be_bytes(s) } else { <$t>::from_le_bytes(s) }) as f64
                    })
                    .collect()
            };
        }
        Ok(match typ {
            MI_INT8 => data.iter().map(|&v| f64::from(v as i8)).collect(),
            MI_UINT8 => data.iter().map(|&v| f64::from(v)).collect(),
            MI_INT16 => conv!(i16, 2),
            MI_UINT16 => conv!(u16, 2),
            MI_INT32 => conv!(i32, 4),
            MI_UINT32 => conv!(u32, 4),
            MI_SINGLE => conv!(f32, 4),
            MI_DOUBLE => conv!(f64, 8),
            MI_INT64 => conv!(i64, 8),
            MI_UINT64 => conv!(u64, 8),
            other => return Err(format!("values stored as data type {other}, which is not a number type")),
        })
    }
}

/// Writes `variables` (name, numeric array) as a MAT v5 file that MATLAB, Octave and
/// [`parse_mat`] read: doubles (logical and integer classes keep their class), each variable
/// zlib-compressed when `compress` (MATLAB's default since v7). For tests, fuzz seeds and
/// exporting recordings.
pub fn write_mat(variables: &[(&str, &NumericArray)], compress: bool) -> Vec<u8> {
    fn element(out: &mut Vec<u8>, typ: u32, data: &[u8]) {
        out.extend_from_slice(&typ.to_le_bytes());
        out.extend_from_slice(&(data.len() as u32).to_le_bytes());
        out.extend_from_slice(data);
        out.resize(out.len() + pad8(data.len()), 0);
    }
    let mut b = b"MATLAB 5.0 MAT-file, written by handseg".to_vec();
    b.resize(116, b' ');
    b.extend_from_slice(&[0; 8]);
    b.extend_from_slice(&0x0100u16.to_le_bytes());
    b.extend_from_slice(b"IM");
    for (name, a) in variables {
        let (class, logical) = match a.class {
            "single" => (7u32, false),
            "int8" => (8, false),
            "uint8" => (9, false),
            "int16" => (10, false),
            "uint16" => (11, false),
            "int32" => (12, false),
            "uint32" => (13, false),
            "int64" => (14, false),
            "uint64" => (15, false),
            "logical" => (9, true),
            _ => (6, false),
        };
        let mut m = Vec::new();
        let flags = class | if logical { 0x0200 } else { 0 };
        element(&mut m, MI_UINT32, &[flags.to_le_bytes(), [0; 4]].concat());
        let dims: Vec<u8> = a.dims.iter().flat_map(|&d| (d as i32).to_le_bytes()).collect();
        element(&mut m, MI_INT32, &dims);
        element(&mut m, MI_INT8, name.as_bytes());
        let values: Vec<u8> = a.data.iter().flat_map(|v| v.to_le_bytes()).collect();
        element(&mut m, MI_DOUBLE, &values);
        let mut whole = Vec::with_capacity(m.len() + 8);
        element(&mut whole, MI_MATRIX, &m);
        if compress {
            let z = miniz_oxide::deflate::compress_to_vec_zlib(&whole, 6);
            b.extend_from_slice(&MI_COMPRESSED.to_le_bytes());
            b.extend_from_slice(&(z.len() as u32).to_le_bytes());
            b.extend_from_slice(&z);
        } else {
            b.extend_from_slice(&whole);
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A little-endian MAT file with the given elements after the header.
    fn file(elements: &[u8]) -> Vec<u8> {
        let mut b = b"MATLAB 5.0 MAT-file, made by a test".to_vec();
        b.resize(116, b' ');
        b.extend_from_slice(&[0; 8]);
        b.extend_from_slice(&0x0100u16.to_le_bytes());
        b.extend_from_slice(b"IM");
        b.extend_from_slice(elements);
        b
    }

    fn element(typ: u32, data: &[u8]) -> Vec<u8> {
        let mut b = typ.to_le_bytes().to_vec();
        b.extend_from_slice(&(data.len() as u32).to_le_bytes());
        b.extend_from_slice(data);
        b.resize(b.len() + pad8(data.len()), 0);
        b
    }

    fn matrix(class: u32, dims: &[i32], name: &str, values: &[u8], value_type: u32) -> Vec<u8> {
        let mut m = element(MI_UINT32, &[class as u8, 0, 0, 0, 0, 0, 0, 0]);
        let d: Vec<u8> = dims.iter().flat_map(|v| v.to_le_bytes()).collect();
        m.extend(element(MI_INT32, &d));
        m.extend(element(MI_INT8, name.as_bytes()));
        m.extend(element(value_type, values));
        element(MI_MATRIX, &m)
    }

    #[test]
    fn a_double_matrix_reads_column_major() {
        let v: Vec<u8> = [1.0f64, 2.0, 3.0, 4.0, 5.0, 6.0].iter().flat_map(|x| x.to_le_bytes()).collect();
        let f = parse_mat("t.mat", &file(&matrix(6, &[2, 3], "x", &v, MI_DOUBLE))).unwrap();
        let MatValue::Numeric(a) = f.get("x").unwrap() else { panic!() };
        assert_eq!((a.rows(), a.cols()), (2, 3));
        assert_eq!(a.at(1, 0), Some(2.0));
        assert_eq!(a.at(0, 2), Some(5.0));
        assert_eq!(a.shape(), "2×3");
    }

    #[test]
    fn values_may_be_stored_in_a_smaller_type_and_compressed() {
        // MATLAB stores a double array of small integers as uint8, and compresses it.
        let m = matrix(6, &[3, 1], "labels", &[0, 7, 255], MI_UINT8);
        let z = miniz_oxide::deflate::compress_to_vec_zlib(&m, 6);
        let f = parse_mat("t.mat", &file(&element(MI_COMPRESSED, &z)[..8 + z.len()])).unwrap();
        let MatValue::Numeric(a) = f.get("labels").unwrap() else { panic!() };
        assert_eq!(a.data, vec![0.0, 7.0, 255.0]);
        assert_eq!(a.class, "double");
    }

    #[test]
    fn written_files_read_back() {
        let a = NumericArray { class: "double", dims: vec![3, 2], data: vec![1.0, -2.5, 3.0, 4.0, 5.0, f64::MAX] };
        let l = NumericArray { class: "uint8", dims: vec![3, 1], data: vec![0.0, 1.0, 12.0] };
        for compress in [false, true] {
            let f = parse_mat("w.mat", &write_mat(&[("a", &a), ("labels", &l)], compress)).unwrap();
            assert_eq!(f.get("a"), Some(&MatValue::Numeric(a.clone())));
            assert_eq!(f.get("labels"), Some(&MatValue::Numeric(l.clone())));
        }
    }

    #[test]
    fn bad_files_say_what_is_wrong() {
        let v: Vec<u8> = [1.0f64; 6].iter().flat_map(|x| x.to_le_bytes()).collect();
        let whole = file(&matrix(6, &[2, 3], "x", &v, MI_DOUBLE));
        for cut in [130, 150, 180, whole.len() - 9] {
            let e = parse_mat("t.mat", &whole[..cut]).unwrap_err().to_string();
            assert!(e.starts_with("t.mat: ") && e.contains("truncated"), "{cut}: {e}");
        }
        let e = parse_mat("t.mat", &file(&matrix(6, &[2, 4], "x", &v, MI_DOUBLE))).unwrap_err().to_string();
        assert!(e.contains("x: holds 6 values for dimensions 2×4"), "{e}");
        let e = parse_mat("t.mat", b"hello").unwrap_err().to_string();
        assert!(e.contains("not a MAT v5 file"), "{e}");
        let mut v73 = file(&[]);
        v73[..10].copy_from_slice(b"MATLAB 7.3");
        assert!(parse_mat("t.mat", &v73).unwrap_err().to_string().contains("save(f, '-v7')"));
        let z = miniz_oxide::deflate::compress_to_vec_zlib(&matrix(6, &[2, 3], "x", &v, MI_DOUBLE), 6);
        let e = parse_mat("t.mat", &file(&element(MI_COMPRESSED, &z[..z.len() / 2])[..8 + z.len() / 2])).unwrap_err().to_string();
        assert!(e.contains("compressed data is truncated"), "{e}");
    }
}
