//! WAMIT output: `.1` (added mass and damping), `.3` (excitation) with `.3fk` (Froude–Krylov)
//! and `.3sc` (scattering) when present, and `.hst` (hydrostatic stiffness).
//!
//! WAMIT's numbers are non-dimensional with the length ULEN = L: A_ij = Ā ρ L^k and
//! B_ij = B̄ ρ ω L^k with k = 3, 4 or 5 for 0, 1 or 2 rotational indices; X_i = X̄ ρ g L^m with
//! m = 2 for forces and 3 for moments (per metre of wave amplitude); C_ij = C̄ ρ g L^m with
//! m = 2 plus the number of rotational indices. The first column is the period (s): PER < 0
//! means ω = 0 and PER = 0 means ω = ∞. WAMIT's time convention is e^{+iωt}, keel's. Its files
//! hold neither ρ, g, L nor the reference point: [`WamitOptions`] gives them (Capytaine's
//! exporter uses L = 1 and its rotation centre).
//!
//! Index order of `.1`: WAMIT writes A_IJ, the force in mode I due to motion J, with J varying
//! fastest; Capytaine's exporter writes the radiating (motion) DOF in the first column and
//! varies it fastest. The reader takes the index that varies *slowest* within a period's block
//! as the influenced (force) DOF, which reads both correctly.

use std::path::{Path, PathBuf};

use nalgebra::{Complex, Matrix6, Vector3};

use super::{Excitation6, ExcitationTable, HydroDatabase};
use crate::error::{Error, Result, shown};

/// What WAMIT files do not say.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WamitOptions {
    /// Water density, kg/m³.
    pub rho: f64,
    /// Gravitational acceleration, m/s².
    pub g: f64,
    /// WAMIT's length scale ULEN, m.
    pub ulen: f64,
    /// Reference point of the coefficients in the database frame, m.
    pub reference_point: Vector3<f64>,
    /// Water depth, m (`None`: deep water).
    pub depth: Option<f64>,
}

impl Default for WamitOptions {
    fn default() -> Self {
        WamitOptions {
            rho: crate::units::RHO_SEA,
            g: crate::units::G,
            ulen: 1.0,
            reference_point: Vector3::zeros(),
            depth: None,
        }
    }
}

/// The extensions of a WAMIT set's files.
pub const EXTENSIONS: [&str; 5] = ["1", "3", "3fk", "3sc", "hst"];

/// The stem of a WAMIT set named by its `.1` file (or any of its files) or by its stem.
pub fn stem(path: &Path) -> PathBuf {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if EXTENSIONS.contains(&e) => path.with_extension(""),
        _ => path.to_path_buf(),
    }
}

fn with_ext(stem: &Path, ext: &str) -> PathBuf {
    let mut s = stem.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

/// Reads a WAMIT set with the default options (ρ = 1025 kg/m³, g = 9.81 m/s², L = 1 m,
/// reference point at the origin).
pub fn read(path: &Path) -> Result<HydroDatabase> {
    read_with(path, &WamitOptions::default())
}

/// Rows of numbers of a text file; errors name the file and the line. A file that does not
/// end with a line end (WAMIT's and Capytaine's writers end every line) may have been cut
/// inside its last number: that is said in `warnings`.
/// A row holds `min` to `max` numbers (more is two rows run together, or not this file's
/// format). Lines may end in CR LF, LF or CR alone (old Mac files), mixed in one file.
fn rows(
    path: &Path,
    (min, max): (usize, usize),
    warnings: &mut Vec<String>,
) -> Result<Vec<(usize, Vec<f64>)>> {
    rows_with(path, (min, max), warnings, |_| false)
}

/// [`rows`], where `nan_ok(row)` says whether a row may hold values that are not numbers (NaN;
/// never ±∞).
fn rows_with(
    path: &Path,
    (min, max): (usize, usize),
    warnings: &mut Vec<String>,
    nan_ok: impl Fn(&[f64]) -> bool,
) -> Result<Vec<(usize, Vec<f64>)>> {
    let text = crate::spec::read_text(path)?;
    let text = if text.contains('\r') {
        text.replace("\r\n", "\n").replace('\r', "\n")
    } else {
        text
    };
    let file = path.display().to_string();
    if !text.trim().is_empty() && !text.ends_with('\n') {
        warnings.push(format!(
            "{file}: does not end with a line end: was it cut short? (its last number may be incomplete)"
        ));
    }
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let vals: std::result::Result<Vec<f64>, _> =
            line.split_whitespace().map(fortran_number).collect();
        let vals = vals.map_err(|_| {
            Error::spec(
                &file,
                format!("line {}", n + 1),
                format!("expected numbers, found \"{}\"", excerpt(line)),
            )
        })?;
        let finite = vals.iter().all(|v| v.is_finite())
            || (vals.iter().all(|v| !v.is_infinite()) && nan_ok(&vals));
        if !(min..=max).contains(&vals.len()) || !finite {
            let count = if min == max {
                format!("{min}")
            } else {
                format!("{min} to {max}")
            };
            return Err(Error::spec(
                &file,
                format!("line {}", n + 1),
                format!(
                    "expected {count} finite numbers, found \"{}\"",
                    excerpt(line)
                ),
            ));
        }
        out.push((n + 1, vals));
    }
    Ok(out)
}

/// A number as Fortran writes it: with an E or a D exponent (`1.5D+02`, as WAMIT's double
/// precision output may have it), or with the sign of the exponent in the letter's place, as
/// Fortran writes an exponent of three digits that its E format's field cannot hold
/// (`0.123456-100`; by Fortran's rule any sign after a digit or the point starts an exponent,
/// so `14-2` is 0.14).
fn fortran_number(s: &str) -> std::result::Result<f64, std::num::ParseFloatError> {
    if s.contains(['D', 'd']) {
        return s.replace(['D', 'd'], "E").parse();
    }
    let b = s.as_bytes();
    // A sign after a digit or the decimal point starts an exponent without its letter.
    match (1..b.len())
        .find(|&i| matches!(b[i], b'+' | b'-') && (b[i - 1].is_ascii_digit() || b[i - 1] == b'.'))
    {
        Some(i) => format!("{}E{}", &s[..i], &s[i..]).parse(),
        None => s.parse(),
    }
}

/// A line as an error shows it: trimmed, control characters escaped (an ESC recoloured the
/// terminal, a CR overwrote the message) and at most 80 characters (a 60 MB line was copied
/// whole).
fn excerpt(line: &str) -> String {
    let t: String = line.trim().escape_debug().collect();
    match t.char_indices().nth(80) {
        Some((i, _)) => format!("{}…", &t[..i]),
        None => t,
    }
}

/// A DOF index 1–6 of a WAMIT line.
fn dof(file: &str, line: usize, v: f64) -> Result<usize> {
    if v.fract() == 0.0 && (1.0..=6.0).contains(&v) {
        Ok(v as usize - 1)
    } else {
        Err(Error::spec(
            file,
            format!("line {line}"),
            format!("expected a mode index from 1 to 6, found {}", shown(v)),
        ))
    }
}

/// One `.1` entry: (first index, second index, Ā, B̄ when at a finite period).
type Entry = (usize, usize, f64, Option<f64>);

/// Headings (rad) and the excitation table of one `.3`-type file.
type HeadingsAndTable = (Vec<f64>, Vec<Vec<Excitation6>>);

/// Checks that each `.3`-type row's modulus and phase (columns 4 and 5, the phase in degrees)
/// are the complex number of its real and imaginary parts (columns 6 and 7, which are read):
/// a file whose columns disagree has been damaged or edited. WAMIT and Capytaine print seven
/// significant digits and the phase to 0.001°; other writers print fewer. The tolerances hold
/// for four significant digits and a phase in whole degrees: the modulus may differ by 2e-3
/// of itself plus 1e-6 of the largest of its mode in the file (a zero printed as ±0), and the
/// phase by 0.6° where the modulus is above 1e-2 of that largest (the angle of smaller ones,
/// and of zeros, is ill-conditioned). A column damaged by more is refused.
fn check_polar(file: &str, rows: &[(usize, Vec<f64>)]) -> Result<()> {
    // Per mode (moments dwarf forces); the mode is checked later (`dof`), and any other index
    // shares one bound here.
    let slot = |r: &[f64]| (r[2] as usize).min(7);
    let mut largest_of = [0.0f64; 8];
    for (_, r) in rows {
        let k = slot(r);
        largest_of[k] = largest_of[k].max(r[3].abs());
    }
    for (n, r) in rows {
        let largest = largest_of[slot(r)];
        let (modulus, phase, re, im) = (r[3], r[4], r[5], r[6]);
        let m = re.hypot(im);
        let modulus_ok = modulus >= 0.0 && (m - modulus).abs() <= 2e-3 * modulus + 1e-6 * largest;
        let turn = (im.atan2(re).to_degrees() - phase).rem_euclid(360.0);
        let phase_ok = modulus <= 1e-2 * largest || turn.min(360.0 - turn) <= 0.6;
        if !(modulus_ok && phase_ok) {
            return Err(Error::spec(
                file,
                format!("line {n}"),
                format!(
                    "the modulus and phase ({}, {}°) are not the real and imaginary parts ({}, {}), which are |X| = {m:.6e} at {:.3}°: expected one complex number",
                    shown(modulus),
                    shown(phase),
                    shown(re),
                    shown(im),
                    im.atan2(re).to_degrees()
                ),
            ));
        }
    }
    Ok(())
}

fn rotational(i: usize) -> i32 {
    i32::from(i >= 3)
}

/// Reads a WAMIT set: `.1` is required; `.3`, `.3fk`, `.3sc`, `.hst` are read when present.
pub fn read_with(path: &Path, opts: &WamitOptions) -> Result<HydroDatabase> {
    let stem = stem(path);
    let p1 = with_ext(&stem, "1");
    let f1 = p1.display().to_string();
    let (rho, g, l) = (opts.rho, opts.g, opts.ulen);
    let mut warnings = Vec::new();
    // Blocks per period, in file order: (period, entries (first, second, Ā, B̄)).
    let mut blocks: Vec<(f64, Vec<Entry>)> = Vec::new();
    // A limit's added mass (PER −1 or 0, four numbers) may be NaN: a limit Capytaine could not
    // evaluate (ω = 0 in water of finite depth), dropped below with a warning.
    let limit_row = |r: &[f64]| {
        r.len() == 4 && (r[0] == -1.0 || r[0] == 0.0) && !r[0..3].iter().any(|v| v.is_nan())
    };
    for (n, r) in rows_with(&p1, (4, 5), &mut warnings, limit_row)? {
        let (i, j) = (dof(&f1, n, r[1])?, dof(&f1, n, r[2])?);
        let per = r[0];
        if per < 0.0 && per != -1.0 {
            return Err(Error::spec(
                &f1,
                format!("line {n}"),
                format!(
                    "expected PER = −1 (ω = 0), 0 (ω = ∞) or a period > 0, found {}",
                    shown(per)
                ),
            ));
        }
        if per > 0.0 && r.len() < 5 {
            return Err(Error::spec(
                &f1,
                format!("line {n}"),
                "expected PER I J A B at a finite period",
            ));
        }
        let b = (per > 0.0).then(|| r[4]);
        match blocks.last_mut() {
            Some((p, entries)) if *p == per => entries.push((i, j, r[3], b)),
            _ => {
                if blocks.iter().any(|(p, _)| *p == per) {
                    return Err(Error::spec(
                        &f1,
                        format!("line {n}"),
                        format!("period {per} appears in two separate blocks"),
                    ));
                }
                blocks.push((per, vec![(i, j, r[3], b)]));
            }
        }
    }
    // Which column is the influenced DOF: the one that varies slowest in the blocks.
    let mut changes = [0usize; 2];
    for (_, e) in &blocks {
        for w in e.windows(2) {
            changes[0] += usize::from(w[0].0 != w[1].0);
            changes[1] += usize::from(w[0].1 != w[1].1);
        }
    }
    let first_is_influenced = changes[0] <= changes[1];
    // Every (I, J) at most once per period, and every diagonal present in each block.
    for (per, e) in &blocks {
        let mut seen = [[false; 6]; 6];
        for &(p, q, _, _) in e {
            if seen[p][q] {
                return Err(Error::spec(
                    &f1,
                    "I J",
                    format!("modes {} {} appear twice at period {per}", p + 1, q + 1),
                ));
            }
            seen[p][q] = true;
        }
        let active = |k: usize| (0..6).any(|o| seen[k][o] || seen[o][k]);
        if let Some(k) = (0..6).find(|&k| active(k) && !seen[k][k]) {
            return Err(Error::spec(
                &f1,
                "I J",
                format!(
                    "mode {} has no diagonal entry {} {} at period {per}",
                    k + 1,
                    k + 1,
                    k + 1
                ),
            ));
        }
    }
    let scale = |i: usize, j: usize| l.powi(3 + rotational(i) + rotational(j));
    let mut a0 = None;
    let mut ainf = None;
    let mut finite: Vec<(f64, Matrix6<f64>, Matrix6<f64>)> = Vec::new();
    for (per, e) in &blocks {
        let mut a = Matrix6::zeros();
        let mut b = Matrix6::zeros();
        let omega = if *per > 0.0 {
            2.0 * std::f64::consts::PI / per
        } else {
            0.0
        };
        for &(p, q, abar, bbar) in e {
            let (i, j) = if first_is_influenced { (p, q) } else { (q, p) };
            a[(i, j)] = abar * rho * scale(i, j);
            if let Some(bb) = bbar {
                b[(i, j)] = bb * rho * omega * scale(i, j);
            }
        }
        if *per < 0.0 {
            a0 = Some(a);
        } else if *per == 0.0 {
            ainf = Some(a);
        } else {
            finite.push((omega, a, b));
        }
    }
    finite.sort_by(|x, y| x.0.total_cmp(&y.0));
    let omega: Vec<f64> = finite.iter().map(|f| f.0).collect();
    for w in omega.windows(2) {
        if w[1] <= w[0] {
            return Err(Error::spec(
                &f1,
                "PER",
                format!(
                    "the period {} s appears twice",
                    2.0 * std::f64::consts::PI / w[0]
                ),
            ));
        }
    }
    // Said of the .1 before its periods are looked for in the .3 (an empty .1 was blamed on
    // the .3's first period).
    if omega.len() < 2 {
        return Err(Error::spec(
            &f1,
            "PER",
            format!(
                "expected rows at two or more finite periods, found {}",
                omega.len()
            ),
        ));
    }
    // Excitation files.
    let mut read3 = |ext: &str| -> Result<Option<HeadingsAndTable>> {
        let p = with_ext(&stem, ext);
        if !p.exists() {
            return Ok(None);
        }
        let file = p.display().to_string();
        let mut heads: Vec<f64> = Vec::new();
        let mut entries = Vec::new();
        let rows3 = rows(&p, (7, 7), &mut warnings)?;
        if rows3.is_empty() {
            // (Like a .hst without entries; it was read as excitation without a heading.)
            return Err(Error::spec(&file, "file", "no excitation rows"));
        }
        check_polar(&file, &rows3)?;
        for (n, r) in rows3 {
            let i = dof(&file, n, r[2])?;
            // BETA is in degrees in WAMIT's files (said here, with the file's own line, rather
            // than later in radians as the database's).
            if r[1].abs() > 360.0 {
                return Err(Error::spec(
                    &file,
                    format!("line {n}"),
                    format!(
                        "expected a wave heading BETA within ±360°, found {}°",
                        shown(r[1])
                    ),
                ));
            }
            if r[0] <= 0.0 {
                return Err(Error::spec(
                    &file,
                    format!("line {n}"),
                    format!("expected a positive period, found {}", shown(r[0])),
                ));
            }
            let w = 2.0 * std::f64::consts::PI / r[0];
            let beta = r[1].to_radians();
            if !heads.iter().any(|h| (h - beta).abs() < 1e-9) {
                heads.push(beta);
            }
            let m = if i < 3 { 2 } else { 3 };
            let x = Complex::new(r[5], r[6]) * (rho * g * l.powi(m));
            entries.push((n, w, beta, i, x));
        }
        heads.sort_by(f64::total_cmp);
        let mut table = vec![vec![[Complex::new(0.0, 0.0); 6]; heads.len()]; omega.len()];
        let mut seen = vec![vec![[false; 6]; heads.len()]; omega.len()];
        for (n, w, beta, i, x) in entries {
            let iw = omega
                .iter()
                .position(|o| (o - w).abs() <= 1e-6 * o)
                .ok_or_else(|| {
                    Error::spec(
                        &file,
                        format!("line {n}"),
                        format!(
                            "period {} s is not a period of {}",
                            shown(2.0 * std::f64::consts::PI / w),
                            f1
                        ),
                    )
                })?;
            let ib = heads
                .iter()
                .position(|h| (h - beta).abs() < 1e-9)
                .expect("collected above");
            if seen[iw][ib][i] {
                return Err(Error::spec(
                    &file,
                    format!("line {n}"),
                    format!(
                        "mode {} at period {:.6} s, heading {}° is given twice",
                        i + 1,
                        2.0 * std::f64::consts::PI / omega[iw],
                        shown(heads[ib].to_degrees())
                    ),
                ));
            }
            table[iw][ib][i] = x;
            seen[iw][ib][i] = true;
        }
        for (iw, row) in seen.iter().enumerate() {
            for (ib, s) in row.iter().enumerate() {
                if s.iter().any(|v| !v) && s.iter().any(|v| *v) {
                    return Err(Error::spec(
                        &file,
                        "I",
                        format!(
                            "missing modes at period {:.6} s, heading {}°",
                            2.0 * std::f64::consts::PI / omega[iw],
                            shown(heads[ib].to_degrees())
                        ),
                    ));
                }
                if s.iter().all(|v| !v) {
                    return Err(Error::spec(
                        &file,
                        "PER",
                        format!(
                            "no excitation at period {:.6} s, heading {}°",
                            2.0 * std::f64::consts::PI / omega[iw],
                            shown(heads[ib].to_degrees())
                        ),
                    ));
                }
            }
        }
        Ok(Some((heads, table)))
    };
    let total = read3("3")?;
    let fk = read3("3fk")?;
    let sc = read3("3sc")?;
    let headings = total.as_ref().map(|t| t.0.clone()).unwrap_or_default();
    for (ext, t) in [("3fk", &fk), ("3sc", &sc)] {
        if let Some((h, _)) = t
            && (total.is_none() || *h != headings)
        {
            return Err(Error::spec(
                &with_ext(&stem, ext).display().to_string(),
                "BETA",
                "its headings differ from the .3 file's (or there is no .3 file)",
            ));
        }
    }
    let excitation = total.map(|(_, t)| ExcitationTable {
        total: t,
        froude_krylov: fk.map(|x| x.1),
        diffraction: sc.map(|x| x.1),
    });
    let ph = with_ext(&stem, "hst");
    let stiffness = if ph.exists() {
        let file = ph.display().to_string();
        let mut c = Matrix6::zeros();
        let entries = rows(&ph, (3, 3), &mut warnings)?;
        if entries.is_empty() {
            return Err(Error::spec(&file, "file", "no stiffness entries"));
        }
        let mut seen = [[false; 6]; 6];
        for (n, r) in entries {
            let (i, j) = (dof(&file, n, r[0])?, dof(&file, n, r[1])?);
            if seen[i][j] {
                return Err(Error::spec(
                    &file,
                    format!("line {n}"),
                    format!("entry {} {} is given twice", i + 1, j + 1),
                ));
            }
            seen[i][j] = true;
            c[(i, j)] = r[2] * rho * g * l.powi(2 + rotational(i) + rotational(j));
        }
        // Heave, roll and pitch restoring are what a floating body has; a file without one of
        // them is incomplete (cut short, say) rather than a body without restoring.
        if let Some(k) = [2, 3, 4].into_iter().find(|&k| !seen[k][k]) {
            return Err(Error::spec(
                &file,
                "I J",
                format!(
                    "no entry {} {} (the {} stiffness): a stiffness file gives heave, roll and pitch (write 0 for a zero one)",
                    k + 1,
                    k + 1,
                    super::DOF_NAMES[k]
                ),
            ));
        }
        Some(c)
    } else {
        None
    };
    let a0 = super::finite_limit(a0, "ω = 0", &f1, &mut warnings);
    let ainf = super::finite_limit(ainf, "ω = ∞", &f1, &mut warnings);
    Ok(HydroDatabase {
        source: f1,
        omega,
        added_mass: finite.iter().map(|f| f.1).collect(),
        damping: finite.iter().map(|f| f.2).collect(),
        added_mass_zero: a0,
        added_mass_infinite: ainf,
        headings,
        excitation,
        stiffness,
        inertia: None,
        rho,
        g,
        depth: opts.depth,
        reference_point: opts.reference_point,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::fortran_number;

    #[test]
    fn fortran_numbers_read_with_any_exponent_form() {
        // E and D exponents, and the three-digit exponent Fortran writes without its letter.
        for (text, value) in [
            ("1.5", 1.5),
            ("-2.5E+02", -250.0),
            ("1.5D+02", 150.0),
            ("1.5d-02", 0.015),
            ("0.123456-100", 0.123456e-100),
            ("-0.5+120", -0.5e120),
            ("7.-101", 7e-101),
            ("-1.0", -1.0),
            ("+3.25", 3.25),
        ] {
            assert_eq!(fortran_number(text), Ok(value), "{text}");
        }
        // Not numbers: still refused.
        for text in ["1.2.3", "-", "1-", "abc", "1e5e5", "--1"] {
            assert!(fortran_number(text).is_err(), "{text}");
        }
    }
}
