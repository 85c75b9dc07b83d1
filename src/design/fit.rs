//! Fitting design parameters to measured θ–V points.
//!
//! Data: points (V kV, θ deg, optional σ deg), read from CSV by
//! [`parse_csv`]. Any subset of the numeric parameter keys is fitted by
//! weighted least squares, Σ ((θ_model(V_i) − θ_i)/σ_i)², with θ_model
//! from [`Model::solve`] (a cold solve at each V, the same solve as
//! `dea solve`).
//!
//! **Why our own Levenberg–Marquardt on nalgebra, not the
//! `levenberg-marquardt` crate.** The algorithm is a few dozen lines
//! (below); what this problem needs around it is not in the crate: every
//! trial point must be checked against the parameter schema (ranges from
//! [`ParamSpec`], exclusive minima) and against the model (a trial design
//! whose branch folds before a measured V has no θ there, so the step is
//! rejected, not evaluated), and the errors must name a data line or a
//! parameter. The crate's `LeastSquaresProblem` has no way to refuse a
//! trial point other than returning no residuals, which ends its run. It
//! would also be one more dependency for the wasm bundle; nalgebra is
//! already in the tree.
//!
//! **Scaling.** Parameter j is moved as p_j = p_j⁰ + s_j x_j with
//! s_j = |p_j⁰| (or, for a zero start, a hundredth of the key's slider
//! range), so the Jacobian columns are ∂θ/∂ln p: all of order θ, whatever
//! the units (c3 ~ 4e-6 MPa beside eps_r ~ 3). Marquardt's diagonal
//! damping (λ·diag JᵀWJ) makes the steps scale-invariant anyway.
//!
//! **Jacobian by central differences.** ∂θ/∂x_j ≈ (θ(x + h e_j) −
//! θ(x − h e_j)) / 2h with h = 1e-4 (relative to s_j). θ is solved to a
//! relative residual of 1e-12 (the default tolerance), so the difference
//! carries a noise of ~1e-12/h = 1e-8 relative and a truncation error of
//! ~h² = 1e-8 relative: h ≈ (solver tolerance)^(1/3) balances the two.
//! That is adequate because the Jacobian only steers the steps and sets
//! the covariance: the fixed point of the iteration is Jᵀ W r = 0, and an
//! error of 1e-8 in J moves it by 1e-8 · r, nothing when the data are
//! exact (r = 0 there); a standard error known to 8 digits is more than
//! enough. A step that would leave the key's valid range is taken on the
//! other side (one-sided, h = 2e-4 at first order, still ≤ 1e-4 relative
//! error) instead.
//!
//! **Covariance.** cov = s² (JᵀWJ)⁻¹ with s² = χ²/(n − k), the residual
//! variance (with σ given, s² ≈ 1 when the σ are right); standard errors
//! are its diagonal's roots, in the parameter's units.
//!
//! **Identifiability.** A parameter that θ does not depend on (e.g. `mu`
//! under `model=yeoh`, `E_b` without the `breakdown` effect) or a set of
//! parameters that only enter θ together (`c10` and `c01` under
//! `mooney_rivlin`: I2 = I1 here, so only c10 + c01 counts; every modulus
//! and `eps_r` together: θ depends on ε_r V²/modulus) makes JᵀWJ singular.
//! It is checked at the start and at the end on the correlation form
//! D^-½ JᵀWJ D^-½ (unit diagonal): a zero diagonal names the parameter,
//! and a smallest eigenvalue below 1e-10 (the Jacobian's own ~1e-8
//! precision, squared, is ~1e-16; 1e-10 is a standard-error inflation of
//! 10⁵) names the parameters with the largest weight in its eigenvector.
//!
//! **In pieces.** [`Fitter`] runs the iteration one bounded piece per
//! [`Fitter::step`]: a block of [`FIT_BLOCK`] solves of one θ vector (the
//! start's, one side of one Jacobian column, or the trial point's), plus
//! the k × k algebra that vector completes. [`fit`] is the same pieces run
//! to the end, so the page (which yields between pieces) and `dea fit`
//! give the same bits (tests/steppers.rs).

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use crate::analysis::equilibrium::Solution;
use crate::model::energy::Model;
use crate::model::params::{clip_echo as clip, fmt_num, spec, ParamSpec, Params};
use crate::model::scene::Scene;
use crate::numerics::lm::{self, Damping};
use crate::numerics::solver;

/// One measured point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Line number in the file (1-based), for errors.
    pub line: usize,
    pub v_kv: f64,
    pub theta_deg: f64,
    /// Standard deviation of θ, deg (None: unit weights).
    pub sigma_deg: Option<f64>,
}

/// Why a fit could not run: names a data line or a parameter key.
#[derive(Clone, Debug, PartialEq)]
pub struct FitError {
    /// The parameter at fault (`c1`), or `data` / `fit` for the input.
    pub key: String,
    /// The data line at fault (1-based), if any.
    pub line: Option<usize>,
    pub message: String,
}

impl FitError {
    fn line(line: usize, message: String) -> Self {
        FitError {
            key: "data".into(),
            line: Some(line),
            message: format!("line {line}: {message}"),
        }
    }

    fn key(key: &str, message: String) -> Self {
        FitError {
            key: key.into(),
            line: None,
            message,
        }
    }
}

impl std::fmt::Display for FitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for FitError {}

/// Parsed data: the points and the header columns that were ignored.
#[derive(Clone, Debug, PartialEq)]
pub struct Data {
    pub points: Vec<Point>,
    pub ignored_columns: Vec<String>,
}

/// Reads CSV with a header naming `V_kV` and `theta_deg` (and optionally
/// `sigma_deg`), in any order; other columns (a `dea sweep` export's) are
/// ignored and listed. Blank lines and lines starting with `#` (the app's
/// `# design: <link>`) are skipped. Errors name the line: a non-numeric
/// cell, V < 0, a non-finite θ, σ ≤ 0, a wrong number of cells.
///
/// The text is read with the `csv` crate, as spreadsheets write it: a
/// leading byte-order mark is dropped, cells may be quoted (`"5","41.3"`,
/// a quoted cell may hold the separator), and the separator is `,`, `;`
/// (Excel where the decimal mark is a comma) or a tab, whichever makes
/// the header line name `V_kV` and `theta_deg`.
pub fn parse_csv(text: &str) -> Result<Data, FitError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let header = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .find(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((header_line, header_text)) = header else {
        return Err(FitError::key(
            "data",
            "no header V_kV,theta_deg[,sigma_deg] and no data".into(),
        ));
    };
    let names = ["V_kV", "theta_deg", "sigma_deg"];
    let cells_of = |line: &str, sep: u8| -> Vec<String> {
        reader(line.as_bytes(), sep)
            .records()
            .next()
            .and_then(Result::ok)
            .map(|r| r.iter().map(str::to_string).collect())
            .unwrap_or_default()
    };
    let names_both = |cells: &[String]| names[..2].iter().all(|n| cells.iter().any(|c| c == n));
    let Some(sep) = [b',', b';', b'\t']
        .into_iter()
        .find(|&sep| names_both(&cells_of(header_text, sep)))
    else {
        return Err(FitError::line(
            header_line,
            format!(
                "expected the header V_kV,theta_deg[,sigma_deg] (cells separated by `,`, `;` or a tab), found `{}`",
                clip(header_text)
            ),
        ));
    };
    // Line numbers from byte offsets (the reader's own line count skips
    // blank lines): the line a record starts on, 1-based.
    let starts: Vec<usize> = std::iter::once(0)
        .chain(text.match_indices('\n').map(|(i, _)| i + 1))
        .collect();
    let lines: Vec<&str> = text.lines().collect();
    // A record's position can be the end of the one before it: the blank
    // and comment lines the reader skipped are passed over.
    let line_at = |byte: u64| {
        let mut n = starts.partition_point(|&s| s as u64 <= byte);
        while n < lines.len() && {
            let l = lines[n - 1].trim();
            l.is_empty() || l.starts_with('#')
        } {
            n += 1;
        }
        n
    };
    let mut cols: Option<(usize, usize, Option<usize>, usize)> = None;
    let mut ignored = Vec::new();
    let mut points = Vec::new();
    for rec in reader(text.as_bytes(), sep).records() {
        let rec = rec.map_err(|e| {
            let line = e.position().map_or(header_line, |p| line_at(p.byte()));
            FitError::line(line, format!("not readable as CSV: {e}"))
        })?;
        let line = rec.position().map_or(header_line, |p| line_at(p.byte()));
        // A line of spaces is blank; `#` after leading spaces a comment.
        let first = rec.get(0).unwrap_or("");
        if (rec.len() == 1 && first.is_empty()) || first.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = rec.iter().collect();
        let Some((iv, it, is, n)) = cols else {
            let find = |name: &str| cells.iter().position(|c| *c == name);
            // The separator was chosen so that the header names both.
            let (Some(iv), Some(it)) = (find("V_kV"), find("theta_deg")) else {
                return Err(FitError::line(
                    line,
                    format!(
                        "expected the header V_kV,theta_deg[,sigma_deg], found `{}`",
                        clip(header_text)
                    ),
                ));
            };
            let is = find("sigma_deg");
            ignored = cells
                .iter()
                .filter(|c| !names.contains(c))
                .map(|c| c.to_string())
                .collect();
            cols = Some((iv, it, is, cells.len()));
            continue;
        };
        if cells.len() != n {
            return Err(FitError::line(
                line,
                format!("{} cells, the header has {n}", cells.len()),
            ));
        }
        let num = |j: usize, name: &str| -> Result<f64, FitError> {
            let c = cells[j];
            c.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    // "41,3" from a spreadsheet whose decimal mark is a comma.
                    let hint = if c.replacen(',', ".", 1).parse::<f64>().is_ok() {
                        ": use a point for decimals"
                    } else {
                        ""
                    };
                    FitError::line(
                        line,
                        format!("{name} = `{}` is not a number{hint}", clip(c)),
                    )
                })
        };
        let v_kv = num(iv, "V_kV")?;
        if v_kv < 0.0 {
            return Err(FitError::line(
                line,
                format!("V_kV = {} is negative", fmt_num(v_kv)),
            ));
        }
        let theta_deg = num(it, "theta_deg")?;
        let sigma_deg = match is {
            Some(j) => {
                let s = num(j, "sigma_deg")?;
                if s <= 0.0 {
                    return Err(FitError::line(
                        line,
                        format!("sigma_deg = {} must be > 0", fmt_num(s)),
                    ));
                }
                Some(s)
            }
            None => None,
        };
        points.push(Point {
            line,
            v_kv,
            theta_deg,
            sigma_deg,
        });
    }
    Ok(Data {
        points,
        ignored_columns: ignored,
    })
}

/// A CSV reader over `bytes` with separator `sep`: no header row (the
/// caller finds it, after any comment lines), `#` lines skipped, cells
/// trimmed, rows of any length (the caller names a wrong count).
fn reader(bytes: &[u8], sep: u8) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new()
        .has_headers(false)
        .delimiter(sep)
        .comment(Some(b'#'))
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(bytes)
}

/// Iteration limits of the fit.
#[derive(Clone, Copy, Debug)]
pub struct FitOptions {
    /// Most Jacobian evaluations (accepted steps).
    pub max_iter: u32,
    /// Stop when no parameter moves by more than this, relative to its
    /// scale s_j, in an accepted step.
    pub x_tol: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            max_iter: 100,
            x_tol: 1e-10,
        }
    }
}

/// How the iteration ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FitStatus {
    /// The step fell below `x_tol`, or no step lowers χ² any more.
    Ok,
    /// `max_iter` accepted steps without converging (values are the last).
    MaxIterations,
}

impl FitStatus {
    pub fn key(self) -> &'static str {
        match self {
            FitStatus::Ok => "ok",
            FitStatus::MaxIterations => "max_iterations",
        }
    }
}

/// A finished fit. Vectors are in the order of the keys asked for.
#[derive(Clone, Debug)]
pub struct Fit {
    pub status: FitStatus,
    pub keys: Vec<&'static str>,
    /// Fitted values, in the parameter's units.
    pub values: Vec<f64>,
    /// Standard errors, same units (NaN with no degrees of freedom).
    pub std_error: Vec<f64>,
    /// The covariance, row-major k × k, in the parameters' units.
    pub covariance: Vec<f64>,
    /// The start design with the fitted values set.
    pub params: Params,
    /// √(mean (θ_model − θ_i)²), deg (unweighted).
    pub residual_rms_deg: f64,
    /// θ_model − θ_i at each point, deg.
    pub residuals_deg: Vec<f64>,
    /// Σ w r², the weighted sum minimised.
    pub chi2: f64,
    /// n − k.
    pub dof: usize,
    /// Accepted steps (Jacobian evaluations after the first).
    pub iterations: u32,
    /// Model solves, all told.
    pub solves: u64,
}

/// The working problem: start design, keys, scales, data.
#[derive(Clone, Debug)]
struct Problem {
    start: Params,
    scene: Scene,
    specs: Vec<&'static ParamSpec>,
    x0: Vec<f64>,
    scale: Vec<f64>,
    data: Vec<Point>,
    opts: solver::Options,
    solves: u64,
}

/// Solves per [`Fitter::step`]: one block of the residual vector θ_model(V_i).
/// A cold solve costs a few µs (native and wasm alike: 29 799 solves of the
/// 301-point, three-key fit take ~70 ms native), so a block is ~0.1 ms,
/// far inside a page's 4 ms slice even on a loaded machine.
pub const FIT_BLOCK: usize = 32;

/// θ_model(V_i) of one design at every point, computed [`FIT_BLOCK`]
/// solves at a time, stopping at the first point without an equilibrium.
#[derive(Clone, Debug)]
struct Thetas {
    /// None: the design is invalid (no solve is made).
    model: Option<Model>,
    out: Vec<f64>,
    /// The first point without an equilibrium (0 for an invalid design).
    failed: Option<usize>,
}

impl Thetas {
    fn new(p: Option<Params>, scene: Scene, n: usize) -> Thetas {
        let model = p.and_then(|p| p.model(scene).ok());
        Thetas {
            failed: model.is_none().then_some(0),
            model,
            out: Vec::with_capacity(n),
        }
    }

    /// Up to [`FIT_BLOCK`] solves; true when finished.
    fn step(&mut self, pb: &mut Problem) -> bool {
        let Some(m) = self.model.filter(|_| self.failed.is_none()) else {
            return true;
        };
        let end = (self.out.len() + FIT_BLOCK).min(pb.data.len());
        while self.out.len() < end {
            let i = self.out.len();
            pb.solves += 1;
            match m.solve(pb.data[i].v_kv, &pb.opts) {
                Solution::Ok(s) => self.out.push(s.theta_deg),
                Solution::NoEquilibrium { .. } => {
                    self.failed = Some(i);
                    return true;
                }
            }
        }
        self.out.len() == pb.data.len()
    }

    fn result(self) -> Result<Vec<f64>, usize> {
        match self.failed {
            Some(i) => Err(i),
            None => Ok(self.out),
        }
    }
}

impl Problem {
    /// The design at scaled offsets `x`, or the first key out of range.
    fn params(&self, x: &[f64]) -> Result<Params, &'static str> {
        let mut p = self.start;
        for (j, sp) in self.specs.iter().enumerate() {
            let v = self.x0[j] + self.scale[j] * x[j];
            p.set(sp.key, v).map_err(|_| sp.key)?;
        }
        Ok(p)
    }

    /// θ at `x` with x_j moved by `d` (a Jacobian column's side).
    fn side(&self, x: &[f64], j: usize, d: f64) -> Thetas {
        let mut xs = x.to_vec();
        xs[j] += d;
        Thetas::new(self.params(&xs).ok(), self.scene, self.data.len())
    }

    fn weights(&self) -> DVector<f64> {
        DVector::from_iterator(
            self.data.len(),
            self.data
                .iter()
                .map(|p| p.sigma_deg.map_or(1.0, |s| 1.0 / (s * s))),
        )
    }

    /// Column j of the Jacobian ∂θ_i/∂x_j (deg per unit of x) from θ at
    /// x ± H e_j (`plus`, `minus`; None where there is none): central
    /// differences, one-sided where one side has no θ.
    fn column(
        &self,
        x: &[f64],
        theta: &[f64],
        j: usize,
        plus: Option<Vec<f64>>,
        minus: Option<Vec<f64>>,
    ) -> Result<Vec<f64>, FitError> {
        Ok(match (plus, minus) {
            (Some(a), Some(b)) => a.iter().zip(&b).map(|(a, b)| (a - b) / (2.0 * H)).collect(),
            (Some(a), None) => a.iter().zip(theta).map(|(a, t)| (a - t) / H).collect(),
            (None, Some(b)) => theta.iter().zip(&b).map(|(t, b)| (t - b) / H).collect(),
            (None, None) => {
                return Err(FitError::key(
                    self.specs[j].key,
                    format!(
                        "{}: θ cannot be evaluated on either side of {} (the branch ends \
                         before a measured V, or the range ends)",
                        self.specs[j].key,
                        self.x0[j] + self.scale[j] * x[j]
                    ),
                ))
            }
        })
    }

    /// Fails naming the parameters if JᵀWJ is singular or nearly so.
    fn identifiable(&self, a: &DMatrix<f64>) -> Result<(), FitError> {
        let k = a.nrows();
        let diag: Vec<f64> = (0..k).map(|j| a[(j, j)]).collect();
        let top = diag.iter().cloned().fold(0.0, f64::max);
        for (j, d) in diag.iter().enumerate() {
            // θ does not move with this parameter (to the Jacobian's precision).
            if !(*d > 1e-20 * top) {
                let key = self.specs[j].key;
                return Err(FitError::key(
                    key,
                    format!(
                        "{key} cannot be fitted: θ does not depend on it in this design \
                         (model, scene or effects)"
                    ),
                ));
            }
        }
        if k < 2 {
            return Ok(());
        }
        let corr = DMatrix::from_fn(k, k, |r, c| a[(r, c)] / (diag[r] * diag[c]).sqrt());
        let eig = SymmetricEigen::new(corr);
        let (imin, &lmin) = eig
            .eigenvalues
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .expect("k ≥ 2");
        if lmin < 1e-10 {
            let v = eig.eigenvectors.column(imin);
            let big = v.iter().cloned().map(f64::abs).fold(0.0, f64::max);
            let keys: Vec<&str> = (0..k)
                .filter(|&j| v[j].abs() >= 0.1 * big)
                .map(|j| self.specs[j].key)
                .collect();
            return Err(FitError::key(
                keys[0],
                format!(
                    "{} cannot be fitted together: θ depends only on a combination of them \
                     (JᵀJ is singular: smallest eigenvalue {lmin:.1e} of its correlation form)",
                    keys.join(", ")
                ),
            ));
        }
        Ok(())
    }
}

/// The Jacobian's difference step in x (see the module doc).
const H: f64 = 1e-4;

/// What the Fitter is computing.
#[derive(Clone, Debug)]
enum Phase {
    /// θ of the start design.
    Start(Thetas),
    /// Column `j` of the Jacobian at x: θ at x + H e_j (`plus` None), then
    /// at x − H e_j. `then`: the step just accepted (None: the first
    /// Jacobian, at the start).
    Jacobian {
        j: usize,
        plus: Option<Option<Vec<f64>>>,
        at: Thetas,
        jac: DMatrix<f64>,
        then: Option<f64>,
    },
    /// θ at the trial point x + δ.
    Trial {
        delta: DVector<f64>,
        xt: Vec<f64>,
        at: Thetas,
    },
    Done,
}

/// Where a running fit is, for a progress display.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitProgress {
    /// Accepted steps so far.
    pub iterations: u32,
    pub solves: u64,
    /// Σ w r² at the current point (NaN before the start's θ).
    pub chi2: f64,
}

/// A Levenberg–Marquardt fit one bounded piece at a time
/// ([`Fitter::step`]: at most [`FIT_BLOCK`] solves and the k × k algebra
/// of the step they finish), so a page can yield between pieces. [`fit`]
/// is this run to the end: the same operations in the same order, so the
/// results are the same bits.
#[derive(Clone, Debug)]
pub struct Fitter {
    pb: Problem,
    fo: FitOptions,
    meas: DVector<f64>,
    w: DVector<f64>,
    x: Vec<f64>,
    theta: Vec<f64>,
    chi2: f64,
    /// JᵀWJ and JᵀW r at x.
    a: DMatrix<f64>,
    g: DVector<f64>,
    damping: Damping,
    iterations: u32,
    phase: Phase,
    result: Option<Result<Fit, FitError>>,
}

impl Fitter {
    /// Checks the inputs and sets up the fit of `keys` of `start` (in
    /// `scene`) to `data`; nothing is solved yet.
    ///
    /// Errors: an unknown or non-numeric key, a key listed twice, fewer
    /// points than keys, an invalid start design. (A measured V past the
    /// start's fold and an unidentifiable parameter are found while
    /// stepping: the result is then that error.)
    pub fn new(
        start: &Params,
        scene: Scene,
        keys: &[&str],
        data: &[Point],
        opts: &solver::Options,
        fo: &FitOptions,
    ) -> Result<Fitter, FitError> {
        if keys.is_empty() {
            return Err(FitError::key("fit", "no parameter to fit".into()));
        }
        let mut specs = Vec::new();
        for (i, &key) in keys.iter().enumerate() {
            let sp = spec(key).ok_or_else(|| {
                FitError::key(
                    key,
                    format!("{key} is not a numeric parameter (see `dea params`)"),
                )
            })?;
            if key == "V" {
                return Err(FitError::key(
                    key,
                    "V is the load each point is measured at, not a design parameter".into(),
                ));
            }
            if keys[..i].contains(&key) {
                return Err(FitError::key(key, format!("{key} is listed twice")));
            }
            if !start.uses(sp) {
                let (c, _) = sp.when.expect("unused means conditional");
                return Err(FitError::key(
                    key,
                    format!(
                        "{key} cannot be fitted: it is not used with {c}={} (θ does not depend on it)",
                        start.choice(c).unwrap_or("?")
                    ),
                ));
            }
            specs.push(sp);
        }
        let (n, k) = (data.len(), specs.len());
        if n < k {
            let points = if n == 1 { "point" } else { "points" };
            return Err(FitError::key(
                "data",
                format!(
                    "{n} {points} for {k} parameters: need at least as many points as parameters"
                ),
            ));
        }
        start
            .validate()
            .map_err(|e| FitError::key(&e.key, format!("start design: {e}")))?;
        let x0: Vec<f64> = specs.iter().map(|s| s.value(start)).collect();
        let scale: Vec<f64> = specs
            .iter()
            .zip(&x0)
            .map(|(s, &v)| {
                if v != 0.0 {
                    v.abs()
                } else {
                    (s.slider_max - s.slider_min) * 0.01
                }
            })
            .collect();
        let pb = Problem {
            start: *start,
            scene,
            specs,
            x0,
            scale,
            data: data.to_vec(),
            opts: *opts,
            solves: 0,
        };
        let meas = DVector::from_iterator(n, data.iter().map(|p| p.theta_deg));
        let w = pb.weights();
        let first = Thetas::new(Some(*start), scene, n);
        Ok(Fitter {
            pb,
            fo: *fo,
            meas,
            w,
            x: vec![0.0; k],
            theta: Vec::new(),
            chi2: f64::NAN,
            a: DMatrix::zeros(k, k),
            g: DVector::zeros(k),
            damping: Damping::new(1e-3),
            iterations: 0,
            phase: Phase::Start(first),
            result: None,
        })
    }

    fn chi2_of(&self, th: &[f64]) -> f64 {
        let (w, meas) = (&self.w, &self.meas);
        (0..th.len())
            .map(|i| w[i] * (th[i] - meas[i]).powi(2))
            .sum()
    }

    /// JᵀWJ and JᵀW r.
    fn normal(&self, jac: &DMatrix<f64>) -> (DMatrix<f64>, DVector<f64>) {
        let n = self.meas.len();
        let (th, meas) = (&self.theta, &self.meas);
        let r = DVector::from_iterator(n, (0..n).map(|i| th[i] - meas[i]));
        lm::normal(jac, &self.w, &r)
    }

    /// The Jacobian at x, from column 0.
    fn jacobian(&self, then: Option<f64>) -> Phase {
        let (n, k) = (self.meas.len(), self.x.len());
        Phase::Jacobian {
            j: 0,
            plus: None,
            at: self.pb.side(&self.x, 0, H),
            jac: DMatrix::zeros(n, k),
            then,
        }
    }

    /// The head of the LM loop: the next trial point, or the end.
    fn next_trial(&mut self) -> Phase {
        if self.iterations >= self.fo.max_iter {
            return self.finish(FitStatus::MaxIterations);
        }
        if self.chi2 == 0.0 {
            return self.finish(FitStatus::Ok);
        }
        // (A + λ diag A) δ = −g, diag A > 0 (checked at the start);
        // None: no λ up to the cap gives a step.
        let Some(delta) = self.damping.step(&self.a, &self.g) else {
            return self.finish(FitStatus::Ok);
        };
        let xt: Vec<f64> = (0..self.x.len()).map(|j| self.x[j] + delta[j]).collect();
        let at = Thetas::new(self.pb.params(&xt).ok(), self.pb.scene, self.meas.len());
        Phase::Trial { delta, xt, at }
    }

    /// The trial's θ (None: no θ there): accept the step or raise λ.
    fn judge(&mut self, delta: DVector<f64>, xt: Vec<f64>, trial: Option<Vec<f64>>) -> Phase {
        let accepted = match trial {
            Some(th) => {
                let c = self.chi2_of(&th);
                // Predicted decrease δᵀ(λ D δ − g) > 0.
                let pred = self.damping.predicted(&self.a, &self.g, &delta);
                let rho = (self.chi2 - c) / pred;
                if c <= self.chi2 && rho > 0.0 {
                    Some((th, c, rho))
                } else {
                    None
                }
            }
            None => None,
        };
        match accepted {
            Some((th, c, rho)) => {
                self.iterations += 1;
                self.x = xt;
                self.theta = th;
                self.chi2 = c;
                self.damping.accept(rho);
                let step = delta.iter().cloned().map(f64::abs).fold(0.0, f64::max);
                self.jacobian(Some(step))
            }
            None => {
                // Past the cap no step lowers χ² any more: at the noise
                // floor of θ.
                if self.damping.reject() {
                    return self.finish(FitStatus::Ok);
                }
                self.next_trial()
            }
        }
    }

    /// A finished Jacobian: the normal equations, then the identifiability
    /// check (at the start) or the step test (after a step).
    fn jacobian_done(&mut self, jac: DMatrix<f64>, then: Option<f64>) -> Phase {
        (self.a, self.g) = self.normal(&jac);
        match then {
            None => {
                if let Err(e) = self.pb.identifiable(&self.a) {
                    return self.fail(e);
                }
            }
            Some(step) => {
                if step <= self.fo.x_tol {
                    return self.finish(FitStatus::Ok);
                }
            }
        }
        self.next_trial()
    }

    fn fail(&mut self, e: FitError) -> Phase {
        self.result = Some(Err(e));
        Phase::Done
    }

    /// The end: the identifiability check at the optimum, the covariance.
    fn finish(&mut self, status: FitStatus) -> Phase {
        if let Err(e) = self.pb.identifiable(&self.a) {
            return self.fail(e);
        }
        let pb = &self.pb;
        let (n, k) = (self.meas.len(), self.x.len());
        let (chi2, a, theta, meas) = (self.chi2, &self.a, &self.theta, &self.meas);
        let dof = n - k;
        let params = pb.params(&self.x).expect("accepted points are valid");
        let values: Vec<f64> = pb.specs.iter().map(|s| s.value(&params)).collect();
        let s2 = if dof > 0 { chi2 / dof as f64 } else { f64::NAN };
        let inv = a
            .clone()
            .try_inverse()
            .unwrap_or_else(|| DMatrix::from_element(k, k, f64::NAN));
        let mut covariance = vec![0.0; k * k];
        for r in 0..k {
            for c in 0..k {
                covariance[r * k + c] = s2 * inv[(r, c)] * pb.scale[r] * pb.scale[c];
            }
        }
        let std_error = (0..k).map(|j| covariance[j * k + j].sqrt()).collect();
        let residuals_deg: Vec<f64> = (0..n).map(|i| theta[i] - meas[i]).collect();
        let residual_rms_deg = (residuals_deg.iter().map(|r| r * r).sum::<f64>() / n as f64).sqrt();
        self.result = Some(Ok(Fit {
            status,
            keys: pb.specs.iter().map(|s| s.key).collect(),
            values,
            std_error,
            covariance,
            params,
            residual_rms_deg,
            residuals_deg,
            chi2,
            dof,
            iterations: self.iterations,
            solves: pb.solves,
        }));
        Phase::Done
    }

    /// One piece of work: up to [`FIT_BLOCK`] solves, and the algebra of
    /// the Jacobian or the step they complete. False once the fit has
    /// ended (its result is then ready, [`Fitter::take_result`]).
    pub fn step(&mut self) -> bool {
        let phase = std::mem::replace(&mut self.phase, Phase::Done);
        self.phase = match phase {
            Phase::Done => return false,
            Phase::Start(mut at) => {
                if !at.step(&mut self.pb) {
                    Phase::Start(at)
                } else {
                    match at.result() {
                        Ok(th) => {
                            self.chi2 = self.chi2_of(&th);
                            self.theta = th;
                            self.jacobian(None)
                        }
                        Err(i) => {
                            let pt = &self.pb.data[i];
                            let e = FitError::line(
                                pt.line,
                                format!(
                                    "V_kV = {} is past the fold: the start design has no \
                                     equilibrium there (θ would be past pull-in); start from a \
                                     stiffer design or drop the point",
                                    fmt_num(pt.v_kv)
                                ),
                            );
                            self.fail(e)
                        }
                    }
                }
            }
            Phase::Jacobian {
                j,
                plus,
                mut at,
                mut jac,
                then,
            } => {
                if !at.step(&mut self.pb) {
                    Phase::Jacobian {
                        j,
                        plus,
                        at,
                        jac,
                        then,
                    }
                } else {
                    let th = at.result().ok();
                    match plus {
                        None => Phase::Jacobian {
                            j,
                            plus: Some(th),
                            at: self.pb.side(&self.x, j, -H),
                            jac,
                            then,
                        },
                        Some(p) => match self.pb.column(&self.x, &self.theta, j, p, th) {
                            Err(e) => self.fail(e),
                            Ok(col) => {
                                for (i, c) in col.into_iter().enumerate() {
                                    jac[(i, j)] = c;
                                }
                                if j + 1 < self.x.len() {
                                    Phase::Jacobian {
                                        j: j + 1,
                                        plus: None,
                                        at: self.pb.side(&self.x, j + 1, H),
                                        jac,
                                        then,
                                    }
                                } else {
                                    self.jacobian_done(jac, then)
                                }
                            }
                        },
                    }
                }
            }
            Phase::Trial { delta, xt, mut at } => {
                if !at.step(&mut self.pb) {
                    Phase::Trial { delta, xt, at }
                } else {
                    self.judge(delta, xt, at.result().ok())
                }
            }
        };
        !matches!(self.phase, Phase::Done)
    }

    /// Where the fit is.
    pub fn progress(&self) -> FitProgress {
        FitProgress {
            iterations: self.iterations,
            solves: self.pb.solves,
            chi2: self.chi2,
        }
    }

    /// The result once [`Fitter::step`] has returned false (None before,
    /// and after it was taken).
    pub fn take_result(&mut self) -> Option<Result<Fit, FitError>> {
        self.result.take()
    }

    /// Steps to the end and returns the result.
    pub fn run(mut self) -> Result<Fit, FitError> {
        while self.step() {}
        self.result.expect("a finished fit has a result")
    }
}

/// Fits `keys` of `start` (in `scene`) to `data` by Levenberg–Marquardt:
/// [`Fitter`] run to the end.
///
/// Errors: an unknown or non-numeric key, a key listed twice, fewer points
/// than keys, a measured V where the start design has no equilibrium (past
/// its fold), an unidentifiable parameter (named), an invalid start design.
pub fn fit(
    start: &Params,
    scene: Scene,
    keys: &[&str],
    data: &[Point],
    opts: &solver::Options,
    fo: &FitOptions,
) -> Result<Fit, FitError> {
    Fitter::new(start, scene, keys, data, opts, fo)?.run()
}
