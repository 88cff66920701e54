//! Capytaine datasets saved as NetCDF, in both flavours found in the wild: NetCDF-4/HDF5 (the
//! default when netCDF4 is installed) and NetCDF-3 (written through scipy), read with the
//! pure-Rust `netcdf-reader` (no system library).
//!
//! Every dimension is found by name, never by position: `omega`, `influenced_dof`,
//! `radiating_dof`, `wave_direction` and `complex` (whose labels `re`, `im` say which index is
//! which; it may stand first). DOFs must be the six rigid-body ones, by name, in any order.
//! Capytaine's time convention is e^{−iωt}: complex values are conjugated into keel's. Rows at
//! ω = 0 and ω = ∞ become A(0) and A(∞) (their excitation is NaN in Capytaine's files and is
//! not read). Strings may be NC_STRING or char arrays.

use std::path::Path;

use nalgebra::{Complex, Matrix6, Vector3};
use netcdf_reader::NcFile;

use super::{DOF_NAMES, Excitation6, ExcitationTable, HydroDatabase};
use crate::error::{Error, Result};

/// Largest database file read, bytes.
pub const MAX_FILE_BYTES: u64 = 256 * 1024 * 1024;

/// A variable read as f64 with its dimension names.
struct Var {
    dims: Vec<String>,
    shape: Vec<usize>,
    data: Vec<f64>,
}

impl Var {
    /// The value at named indices (every dimension must be named).
    fn at(&self, idx: &[(&str, usize)]) -> f64 {
        let mut flat = 0;
        for (d, n) in self.dims.iter().zip(&self.shape) {
            let k = idx
                .iter()
                .find(|(name, _)| name == d)
                .map_or(0, |(_, k)| *k);
            flat = flat * n + k;
        }
        self.data[flat]
    }
}

struct Reader<'a> {
    f: NcFile,
    file: &'a str,
}

impl Reader<'_> {
    fn err(&self, what: &str, why: impl Into<String>) -> Error {
        Error::spec(self.file, what, why)
    }

    fn has(&self, name: &str) -> bool {
        self.f.variable(name).is_ok()
    }

    fn var(&self, name: &str, dims: &[&str]) -> Result<Var> {
        let v = self
            .f
            .variable(name)
            .map_err(|_| self.err(name, "missing variable"))?;
        let names: Vec<String> = v.dimensions().iter().map(|d| d.name.clone()).collect();
        let mut sorted_have = names.clone();
        sorted_have.sort();
        let mut sorted_want: Vec<String> = dims.iter().map(|d| d.to_string()).collect();
        sorted_want.sort();
        if sorted_have != sorted_want {
            return Err(self.err(
                name,
                format!("expected dimensions {dims:?} (in any order), found {names:?}"),
            ));
        }
        let arr = self
            .f
            .read_variable_as_f64(name)
            .map_err(|e| self.err(name, format!("cannot read: {e}")))?;
        let shape = arr.shape().to_vec();
        Ok(Var {
            dims: names,
            shape,
            data: arr.iter().copied().collect(),
        })
    }

    fn scalar(&self, name: &str) -> Result<f64> {
        let arr = self
            .f
            .read_variable_as_f64(name)
            .map_err(|_| self.err(name, "missing scalar"))?;
        arr.iter()
            .next()
            .copied()
            .ok_or_else(|| self.err(name, "empty"))
    }

    fn strings(&self, name: &str) -> Result<Vec<String>> {
        self.f
            .read_variable_as_strings(name)
            .map_err(|e| self.err(name, format!("cannot read labels: {e}")))
    }

    /// Every variable of the file must be readable whole: a NetCDF-3 file cut short keeps its
    /// header, and the variables stored last (which keel may not read) lose their data; a
    /// damaged file is refused rather than read in part.
    fn check_complete(&self) -> Result<()> {
        let vars = self
            .f
            .variables()
            .map_err(|e| self.err("file", format!("cannot list its variables: {e}")))?;
        for v in vars {
            use netcdf_reader::NcType;
            let read = match v.dtype {
                NcType::Char | NcType::String => {
                    self.f.read_variable_as_strings(&v.name).map(|_| ())
                }
                NcType::Byte
                | NcType::Short
                | NcType::Int
                | NcType::Float
                | NcType::Double
                | NcType::UByte
                | NcType::UShort
                | NcType::UInt
                | NcType::Int64
                | NcType::UInt64 => self.f.read_variable_as_f64(&v.name).map(|_| ()),
                // Types keel never reads (enums, compounds, …): their bytes, NetCDF-4 only.
                _ => match self.f.format() {
                    netcdf_reader::NcFormat::Nc4 | netcdf_reader::NcFormat::Nc4Classic => {
                        self.f.read_variable_raw_bytes(&v.name).map(|_| ())
                    }
                    _ => Ok(()),
                },
            };
            if let Err(e) = read {
                return Err(self.err(
                    &v.name,
                    format!(
                        "cannot be read whole: the file is truncated or damaged (an interrupted copy or download?), or holds data this reader does not decode: {e}"
                    ),
                ));
            }
        }
        Ok(())
    }

    fn dim_len(&self, name: &str) -> Result<usize> {
        self.f
            .dimension(name)
            .map(|d| d.size as usize)
            .map_err(|_| self.err(name, "missing dimension"))
    }
}

/// Reads a Capytaine dataset (either flavour).
pub fn read(path: &Path) -> Result<HydroDatabase> {
    let file = path.display().to_string();
    let meta = std::fs::metadata(path).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        source: e,
    })?;
    if !meta.is_file() || meta.len() > MAX_FILE_BYTES {
        return Err(Error::spec(
            &file,
            "file",
            format!("expected a regular file of at most {MAX_FILE_BYTES} bytes"),
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        source: e,
    })?;
    if let Some(why) = truncated_hdf5(&bytes) {
        return Err(Error::spec(&file, "file", why));
    }
    // A malformed HDF5 file must not take the process down with it.
    let opened = std::panic::catch_unwind(move || NcFile::from_vec(bytes));
    let f = match opened {
        Ok(Ok(f)) => f,
        Ok(Err(e)) => {
            return Err(Error::spec(
                &file,
                "file",
                format!("not a NetCDF file: {e}"),
            ));
        }
        Err(_) => return Err(Error::spec(&file, "file", "malformed NetCDF/HDF5 file")),
    };
    let r = Reader { f, file: &file };
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        r.check_complete()?;
        read_dataset(&r)
    }));
    match result {
        Ok(x) => x,
        Err(_) => Err(Error::spec(&file, "file", "malformed NetCDF/HDF5 file")),
    }
}

/// Why an HDF5 file is shorter than its superblock says (`None` for a complete file or one
/// that is not HDF5): the superblock records the end-of-file address, relative to where it
/// was found, and a file cut short (an interrupted copy or download) ends before it. Without
/// this check such a file's header may list no variables at all.
fn truncated_hdf5(bytes: &[u8]) -> Option<String> {
    let mut cursor = hdf5_reader::io::Cursor::new(bytes);
    let sb = hdf5_reader::superblock::Superblock::parse(&mut cursor).ok()?;
    // All ones: undefined (not written by netCDF-4, but allowed by the format).
    if sb.eof_address == u64::MAX {
        return None;
    }
    let want = sb.base_address.checked_add(sb.eof_address)?;
    let have = bytes.len() as u64;
    (have < want).then(|| {
        format!(
            "truncated: the file has {have} bytes, its HDF5 superblock says {want} (an interrupted copy or download?)"
        )
    })
}

/// Position of each keel DOF in a file's DOF labels.
fn dof_order(r: &Reader, name: &str) -> Result<[usize; 6]> {
    let labels = r.strings(name)?;
    if labels.len() != 6 {
        return Err(r.err(
            name,
            format!("expected the six rigid-body DOFs, found {labels:?}"),
        ));
    }
    let mut order = [0; 6];
    for (k, want) in DOF_NAMES.iter().enumerate() {
        order[k] = labels
            .iter()
            .position(|l| l.trim().eq_ignore_ascii_case(want))
            .ok_or_else(|| {
                r.err(
                    name,
                    format!("expected the six rigid-body DOFs (Surge … Yaw), found {labels:?}"),
                )
            })?;
    }
    Ok(order)
}

fn read_dataset(r: &Reader) -> Result<HydroDatabase> {
    let omega_all: Vec<f64> = r.var("omega", &["omega"])?.data;
    let n_w = r.dim_len("omega")?;
    if omega_all.len() != n_w {
        return Err(r.err("omega", "length differs from its dimension"));
    }
    let inf = dof_order(r, "influenced_dof")?;
    let rad = dof_order(r, "radiating_dof")?;
    let dims3 = ["omega", "influenced_dof", "radiating_dof"];
    let am = r.var("added_mass", &dims3)?;
    let bd = r.var("radiation_damping", &dims3)?;
    let matrix_at = |v: &Var, w: usize| -> Matrix6<f64> {
        Matrix6::from_fn(|i, j| {
            v.at(&[
                ("omega", w),
                ("influenced_dof", inf[i]),
                ("radiating_dof", rad[j]),
            ])
        })
    };
    let mut omega = Vec::new();
    let mut added_mass = Vec::new();
    let mut damping = Vec::new();
    let mut finite_rows = Vec::new();
    let (mut a0, mut ainf) = (None, None);
    for (k, w) in omega_all.iter().enumerate() {
        let twice = |name: &str| {
            r.err(
                &format!("omega[{k}]"),
                format!("a second {name} row (a database has at most one)"),
            )
        };
        if *w == 0.0 {
            if a0.replace(matrix_at(&am, k)).is_some() {
                return Err(twice("ω = 0"));
            }
        } else if w.is_infinite() && *w > 0.0 {
            if ainf.replace(matrix_at(&am, k)).is_some() {
                return Err(twice("ω = ∞"));
            }
        } else if w.is_finite() && *w > 0.0 {
            omega.push(*w);
            added_mass.push(matrix_at(&am, k));
            damping.push(matrix_at(&bd, k));
            finite_rows.push(k);
        } else {
            return Err(r.err(
                &format!("omega[{k}]"),
                format!("expected a frequency ≥ 0, found {w}"),
            ));
        }
    }
    let headings = if r.has("wave_direction") {
        r.var("wave_direction", &["wave_direction"])?.data
    } else {
        Vec::new()
    };
    let complex_index = |name: &str| -> Result<(usize, usize)> {
        let labels = r.strings("complex")?;
        let re = labels.iter().position(|l| l.trim() == "re");
        let im = labels.iter().position(|l| l.trim() == "im");
        match (re, im) {
            (Some(a), Some(b)) if labels.len() == 2 => Ok((a, b)),
            _ => Err(r.err(
                name,
                format!("expected the complex labels re and im, found {labels:?}"),
            )),
        }
    };
    let forces = |name: &str| -> Result<Option<Vec<Vec<Excitation6>>>> {
        if !r.has(name) {
            return Ok(None);
        }
        let v = r.var(
            name,
            &["complex", "omega", "wave_direction", "influenced_dof"],
        )?;
        let (re, im) = complex_index(name)?;
        let table = finite_rows
            .iter()
            .map(|&w| {
                (0..headings.len())
                    .map(|h| {
                        std::array::from_fn(|i| {
                            let at = |c: usize| {
                                v.at(&[
                                    ("complex", c),
                                    ("omega", w),
                                    ("wave_direction", h),
                                    ("influenced_dof", inf[i]),
                                ])
                            };
                            // Capytaine's e^{−iωt} → keel's e^{+iωt}: the conjugate.
                            Complex::new(at(re), -at(im))
                        })
                    })
                    .collect()
            })
            .collect();
        Ok(Some(table))
    };
    let total = forces("excitation_force")?;
    let froude_krylov = forces("Froude_Krylov_force")?;
    let diffraction = forces("diffraction_force")?;
    let total = match (total, &froude_krylov, &diffraction) {
        (Some(t), _, _) => Some(t),
        (None, Some(fk), Some(d)) => Some(
            fk.iter()
                .zip(d)
                .map(|(a, b)| {
                    a.iter()
                        .zip(b)
                        .map(|(x, y)| std::array::from_fn(|i| x[i] + y[i]))
                        .collect()
                })
                .collect(),
        ),
        _ => None,
    };
    let excitation = total.map(|total| ExcitationTable {
        total,
        froude_krylov,
        diffraction,
    });
    let square = |name: &str| -> Result<Option<Matrix6<f64>>> {
        if !r.has(name) {
            return Ok(None);
        }
        let v = r.var(name, &["influenced_dof", "radiating_dof"])?;
        Ok(Some(Matrix6::from_fn(|i, j| {
            v.at(&[("influenced_dof", inf[i]), ("radiating_dof", rad[j])])
        })))
    };
    let mut warnings = Vec::new();
    let reference_point = if r.has("rotation_center") {
        let v = r.var("rotation_center", &["space_coordinate"])?;
        if v.data.len() != 3 {
            return Err(r.err("rotation_center", "expected three coordinates"));
        }
        Vector3::new(v.data[0], v.data[1], v.data[2])
    } else {
        warnings.push(format!(
            "{}: no rotation_center: the coefficients are taken about the database's origin (0, 0, 0)",
            r.file
        ));
        Vector3::zeros()
    };
    let depth = if r.has("water_depth") {
        let h = r.scalar("water_depth")?;
        if h.is_infinite() {
            None
        } else if h.is_finite() && h > 0.0 {
            Some(h)
        } else {
            return Err(r.err(
                "water_depth",
                format!("expected a depth > 0 or inf, found {h}"),
            ));
        }
    } else {
        warnings.push(format!("{}: no water_depth: taken as deep water", r.file));
        None
    };
    // keel's radiation and excitation are at zero forward speed (Capytaine writes the speed as
    // a scalar coordinate; a sweep over speeds would add a dimension, refused above).
    if r.has("forward_speed") {
        let u = r.scalar("forward_speed")?;
        if u != 0.0 {
            return Err(r.err(
                "forward_speed",
                format!("expected 0 m/s (keel uses coefficients at zero forward speed), found {u}"),
            ));
        }
    }
    // A limit the solver could not evaluate (Capytaine writes A(0) as NaN in water of finite
    // depth) is not used, with a warning; the finite frequencies are checked as ever.
    let a0 = super::finite_limit(a0, "ω = 0", r.file, &mut warnings);
    let ainf = super::finite_limit(ainf, "ω = ∞", r.file, &mut warnings);
    Ok(HydroDatabase {
        source: r.file.to_string(),
        omega,
        added_mass,
        damping,
        added_mass_zero: a0,
        added_mass_infinite: ainf,
        headings: if excitation.is_some() {
            headings
        } else {
            Vec::new()
        },
        excitation,
        stiffness: square("hydrostatic_stiffness")?,
        inertia: square("inertia_matrix")?,
        rho: r.scalar("rho")?,
        g: r.scalar("g")?,
        depth,
        reference_point,
        warnings,
    })
}
