//! Discrete-time LTI systems x_{k+1} = A x_k + B u_k, y_k = C x_k + D u_k
//! with named input and output groups (u, v, f, w … of the seeds), and their
//! interconnections: enough to build "plant + residual filter" as seed 000
//! eq. (11) does.

use crate::error::LinsysError;
use crate::matrix::{block2, check, check_square, max_nan};
use faer::{Mat, MatRef};
use std::ops::Range;

/// A named, contiguous range of a system's inputs or outputs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SignalGroup {
    /// The group's name, e.g. "u", "f", "w".
    pub name: String,
    /// The indices it covers.
    pub range: Range<usize>,
}

/// A validated discrete-time state-space system with sample time `dt` (seconds).
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    a: Mat<f64>,
    b: Mat<f64>,
    c: Mat<f64>,
    d: Mat<f64>,
    dt: f64,
    inputs: Vec<SignalGroup>,
    outputs: Vec<SignalGroup>,
}

fn single_group(name: &str, n: usize) -> Vec<SignalGroup> {
    vec![SignalGroup { name: name.to_string(), range: 0..n }]
}

fn groups_from_sizes(kind: &str, total: usize, sizes: &[(&str, usize)]) -> Result<Vec<SignalGroup>, LinsysError> {
    let sum: usize = sizes.iter().map(|s| s.1).sum();
    if sum != total {
        return Err(LinsysError::Signals(format!("{kind} groups cover {sum} signals, the system has {total}")));
    }
    let mut start = 0;
    let mut out = Vec::with_capacity(sizes.len());
    for &(name, len) in sizes {
        if out.iter().any(|g: &SignalGroup| g.name == name) {
            return Err(LinsysError::Signals(format!("{kind} group {name:?} is named twice")));
        }
        out.push(SignalGroup { name: name.to_string(), range: start..start + len });
        start += len;
    }
    Ok(out)
}

fn find<'g>(kind: &str, groups: &'g [SignalGroup], name: &str) -> Result<&'g SignalGroup, LinsysError> {
    groups.iter().find(|g| g.name == name).ok_or_else(|| {
        let known: Vec<&str> = groups.iter().map(|g| g.name.as_str()).collect();
        LinsysError::Signals(format!("no {kind} group {name:?} (the system has {known:?})"))
    })
}

fn shift(groups: &[SignalGroup], by: usize) -> Vec<SignalGroup> {
    groups.iter().map(|g| SignalGroup { name: g.name.clone(), range: g.range.start + by..g.range.end + by }).collect()
}

impl StateSpace {
    /// Validates dimensions (A n×n, B n×m, C p×n, D p×m), finiteness and the
    /// sample time.  Inputs and outputs start as single groups "u" and "y".
    ///
    /// # Errors
    /// [`LinsysError::NotSquare`], [`LinsysError::DimensionMismatch`] naming
    /// the matrix and both shapes, [`LinsysError::NonFinite`], or an invalid `dt`.
    ///
    /// # Examples
    /// ```
    /// use fdcert_linsys::{StateSpace, faer::mat};
    /// let g = StateSpace::new(mat![[0.9]].as_ref(), mat![[1.0]].as_ref(), mat![[0.5]].as_ref(), mat![[0.0]].as_ref(), 0.01).unwrap();
    /// assert_eq!((g.n_states(), g.n_inputs(), g.n_outputs()), (1, 1, 1));
    /// ```
    ///
    /// [ref: support]
    pub fn new(
        a: MatRef<'_, f64>,
        b: MatRef<'_, f64>,
        c: MatRef<'_, f64>,
        d: MatRef<'_, f64>,
        dt: f64,
    ) -> Result<Self, LinsysError> {
        let n = check_square("A", a)?;
        let m = b.ncols();
        let p = c.nrows();
        check("B", b, n, m)?;
        check("C", c, p, n)?;
        check("D", d, p, m)?;
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(LinsysError::InvalidParameter {
                name: "dt",
                value: dt,
                expected: "a positive, finite sample time",
            });
        }
        Ok(StateSpace {
            a: a.to_owned(),
            b: b.to_owned(),
            c: c.to_owned(),
            d: d.to_owned(),
            dt,
            inputs: single_group("u", m),
            outputs: single_group("y", p),
        })
    }

    /// Replaces the group partitions (crate-internal: the caller keeps the sizes).
    pub(crate) fn set_groups(&mut self, inputs: Vec<SignalGroup>, outputs: Vec<SignalGroup>) {
        self.inputs = inputs;
        self.outputs = outputs;
    }

    /// A static gain y = D u (no states).
    ///
    /// # Errors
    /// A non-finite entry or an invalid `dt`.
    ///
    /// [ref: support]
    pub fn gain(d: MatRef<'_, f64>, dt: f64) -> Result<Self, LinsysError> {
        let (p, m) = (d.nrows(), d.ncols());
        Self::new(Mat::zeros(0, 0).as_ref(), Mat::zeros(0, m).as_ref(), Mat::zeros(p, 0).as_ref(), d, dt)
    }

    /// The state matrix A.
    ///
    /// [ref: support]
    pub fn a(&self) -> MatRef<'_, f64> {
        self.a.as_ref()
    }
    /// The input matrix B.
    ///
    /// [ref: support]
    pub fn b(&self) -> MatRef<'_, f64> {
        self.b.as_ref()
    }
    /// The output matrix C.
    ///
    /// [ref: support]
    pub fn c(&self) -> MatRef<'_, f64> {
        self.c.as_ref()
    }
    /// The feedthrough matrix D.
    ///
    /// [ref: support]
    pub fn d(&self) -> MatRef<'_, f64> {
        self.d.as_ref()
    }
    /// The sample time in seconds.
    ///
    /// [ref: support]
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// n, the number of states.
    ///
    /// [ref: support]
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }
    /// m, the number of inputs.
    ///
    /// [ref: support]
    pub fn n_inputs(&self) -> usize {
        self.b.ncols()
    }
    /// p, the number of outputs.
    ///
    /// [ref: support]
    pub fn n_outputs(&self) -> usize {
        self.c.nrows()
    }
    /// The input groups, in order.
    ///
    /// [ref: support]
    pub fn input_groups(&self) -> &[SignalGroup] {
        &self.inputs
    }
    /// The output groups, in order.
    ///
    /// [ref: support]
    pub fn output_groups(&self) -> &[SignalGroup] {
        &self.outputs
    }

    /// Names consecutive input groups by size, e.g. `[("u", 2), ("f", 1), ("v", 3)]`.
    ///
    /// # Errors
    /// [`LinsysError::Signals`] if the sizes do not add up to the inputs or a name repeats.
    ///
    /// [ref: support]
    pub fn with_inputs(mut self, sizes: &[(&str, usize)]) -> Result<Self, LinsysError> {
        self.inputs = groups_from_sizes("input", self.n_inputs(), sizes)?;
        Ok(self)
    }

    /// Names consecutive output groups by size.
    ///
    /// # Errors
    /// [`LinsysError::Signals`] if the sizes do not add up to the outputs or a name repeats.
    ///
    /// [ref: support]
    pub fn with_outputs(mut self, sizes: &[(&str, usize)]) -> Result<Self, LinsysError> {
        self.outputs = groups_from_sizes("output", self.n_outputs(), sizes)?;
        Ok(self)
    }

    /// The index range of an input group.
    ///
    /// # Errors
    /// [`LinsysError::Signals`] for an unknown name.
    ///
    /// [ref: support]
    pub fn input_range(&self, name: &str) -> Result<Range<usize>, LinsysError> {
        Ok(find("input", &self.inputs, name)?.range.clone())
    }

    /// The index range of an output group.
    ///
    /// # Errors
    /// [`LinsysError::Signals`] for an unknown name.
    ///
    /// [ref: support]
    pub fn output_range(&self, name: &str) -> Result<Range<usize>, LinsysError> {
        Ok(find("output", &self.outputs, name)?.range.clone())
    }

    /// The system seen from the named input groups only (the others removed), in the given order.
    ///
    /// # Errors
    /// [`LinsysError::Signals`] for an unknown name.
    ///
    /// [ref: support]
    pub fn select_inputs(&self, names: &[&str]) -> Result<Self, LinsysError> {
        let ranges: Vec<Range<usize>> = names.iter().map(|n| self.input_range(n)).collect::<Result<_, _>>()?;
        let idx: Vec<usize> = ranges.iter().flat_map(|r| r.clone()).collect();
        let pick = |m: &Mat<f64>| Mat::from_fn(m.nrows(), idx.len(), |i, j| m[(i, idx[j])]);
        let sizes: Vec<(&str, usize)> = names.iter().zip(&ranges).map(|(n, r)| (*n, r.len())).collect();
        let mut out = self.clone();
        out.b = pick(&self.b);
        out.d = pick(&self.d);
        out.inputs = groups_from_sizes("input", idx.len(), &sizes)?;
        Ok(out)
    }

    /// The system with only the named output groups, in the given order.
    ///
    /// # Errors
    /// [`LinsysError::Signals`] for an unknown name.
    ///
    /// [ref: support]
    pub fn select_outputs(&self, names: &[&str]) -> Result<Self, LinsysError> {
        let ranges: Vec<Range<usize>> = names.iter().map(|n| self.output_range(n)).collect::<Result<_, _>>()?;
        let idx: Vec<usize> = ranges.iter().flat_map(|r| r.clone()).collect();
        let pick = |m: &Mat<f64>| Mat::from_fn(idx.len(), m.ncols(), |i, j| m[(idx[i], j)]);
        let sizes: Vec<(&str, usize)> = names.iter().zip(&ranges).map(|(n, r)| (*n, r.len())).collect();
        let mut out = self.clone();
        out.c = pick(&self.c);
        out.d = pick(&self.d);
        out.outputs = groups_from_sizes("output", idx.len(), &sizes)?;
        Ok(out)
    }

    fn same_dt(&self, other: &StateSpace) -> Result<(), LinsysError> {
        if self.dt == other.dt {
            Ok(())
        } else {
            Err(LinsysError::InvalidParameter {
                name: "dt of the second system",
                value: other.dt,
                expected: "the first system's dt",
            })
        }
    }

    /// `next` after `self`: u → self → next → y (state order: self's, then next's).
    ///
    /// # Errors
    /// [`LinsysError::DimensionMismatch`] if `next` does not take self's outputs; different `dt`.
    ///
    /// [ref: support]
    pub fn series(&self, next: &StateSpace) -> Result<Self, LinsysError> {
        self.same_dt(next)?;
        if next.n_inputs() != self.n_outputs() {
            return Err(LinsysError::DimensionMismatch {
                what: "inputs of the second system in series",
                expected: (self.n_outputs(), 1),
                found: (next.n_inputs(), 1),
            });
        }
        let (n1, n2) = (self.n_states(), next.n_states());
        let a = block2(self.a(), Mat::zeros(n1, n2).as_ref(), (next.b() * self.c()).as_ref(), next.a());
        let b = Mat::from_fn(n1 + n2, self.n_inputs(), |i, j| if i < n1 { self.b[(i, j)] } else { 0.0 });
        let bd = next.b() * self.d();
        let b = Mat::from_fn(b.nrows(), b.ncols(), |i, j| if i < n1 { b[(i, j)] } else { bd[(i - n1, j)] });
        let dc = next.d() * self.c();
        let c = Mat::from_fn(next.n_outputs(), n1 + n2, |i, j| if j < n1 { dc[(i, j)] } else { next.c[(i, j - n1)] });
        let d = next.d() * self.d();
        let mut out = Self::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), self.dt)?;
        out.inputs = self.inputs.clone();
        out.outputs = next.outputs.clone();
        Ok(out)
    }

    /// `self + other` on common inputs: y = y1 + y2.
    ///
    /// # Errors
    /// [`LinsysError::DimensionMismatch`] for different input or output counts; different `dt`.
    ///
    /// [ref: support]
    pub fn parallel(&self, other: &StateSpace) -> Result<Self, LinsysError> {
        self.same_dt(other)?;
        if (other.n_inputs(), other.n_outputs()) != (self.n_inputs(), self.n_outputs()) {
            return Err(LinsysError::DimensionMismatch {
                what: "second system in parallel (outputs, inputs)",
                expected: (self.n_outputs(), self.n_inputs()),
                found: (other.n_outputs(), other.n_inputs()),
            });
        }
        let (n1, n2) = (self.n_states(), other.n_states());
        let a = block2(self.a(), Mat::zeros(n1, n2).as_ref(), Mat::zeros(n2, n1).as_ref(), other.a());
        let b =
            Mat::from_fn(n1 + n2, self.n_inputs(), |i, j| if i < n1 { self.b[(i, j)] } else { other.b[(i - n1, j)] });
        let c =
            Mat::from_fn(self.n_outputs(), n1 + n2, |i, j| if j < n1 { self.c[(i, j)] } else { other.c[(i, j - n1)] });
        let d = &self.d + &other.d;
        let mut out = Self::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), self.dt)?;
        out.inputs = self.inputs.clone();
        out.outputs = self.outputs.clone();
        Ok(out)
    }

    /// Block-diagonal stacking: inputs [u1; u2], outputs [y1; y2]; the second
    /// system's group names are kept, shifted.
    ///
    /// # Errors
    /// Different `dt`, or a group name that appears in both systems.
    ///
    /// [ref: support]
    pub fn append(&self, other: &StateSpace) -> Result<Self, LinsysError> {
        self.same_dt(other)?;
        let (n1, n2) = (self.n_states(), other.n_states());
        let (m1, p1) = (self.n_inputs(), self.n_outputs());
        let z = |r, c| Mat::<f64>::zeros(r, c);
        let a = block2(self.a(), z(n1, n2).as_ref(), z(n2, n1).as_ref(), other.a());
        let b = block2(self.b(), z(n1, other.n_inputs()).as_ref(), z(n2, m1).as_ref(), other.b());
        let c = block2(self.c(), z(p1, n2).as_ref(), z(other.n_outputs(), n1).as_ref(), other.c());
        let d = block2(self.d(), z(p1, other.n_inputs()).as_ref(), z(other.n_outputs(), m1).as_ref(), other.d());
        let mut out = Self::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), self.dt)?;
        let mut inputs = self.inputs.clone();
        inputs.extend(shift(&other.inputs, m1));
        let mut outputs = self.outputs.clone();
        outputs.extend(shift(&other.outputs, p1));
        let sizes = |g: &[SignalGroup]| g.iter().map(|s| (s.name.clone(), s.range.len())).collect::<Vec<_>>();
        let (si, so) = (sizes(&inputs), sizes(&outputs));
        let si: Vec<(&str, usize)> = si.iter().map(|(n, l)| (n.as_str(), *l)).collect();
        let so: Vec<(&str, usize)> = so.iter().map(|(n, l)| (n.as_str(), *l)).collect();
        out.inputs = groups_from_sizes("input", out.n_inputs(), &si)?;
        out.outputs = groups_from_sizes("output", out.n_outputs(), &so)?;
        Ok(out)
    }

    /// Negative feedback of `self` (forward) with `k` (feedback path):
    /// u = r - k(y), y = self(u).  Inputs r and outputs y keep self's groups.
    ///
    /// # Errors
    /// [`LinsysError::IllPosed`] if I + D_self D_k is singular; dimension or `dt` mismatches.
    ///
    /// [ref: support]
    pub fn feedback(&self, k: &StateSpace) -> Result<Self, LinsysError> {
        self.same_dt(k)?;
        if (k.n_inputs(), k.n_outputs()) != (self.n_outputs(), self.n_inputs()) {
            return Err(LinsysError::DimensionMismatch {
                what: "feedback system (outputs, inputs)",
                expected: (self.n_inputs(), self.n_outputs()),
                found: (k.n_outputs(), k.n_inputs()),
            });
        }
        let (n1, n2) = (self.n_states(), k.n_states());
        let (m, p) = (self.n_inputs(), self.n_outputs());
        // y = E (C1 x1 - D1 C2 x2 + D1 r), E = (I + D1 D2)^-1.
        let loop_m = Mat::<f64>::identity(p, p) + self.d() * k.d();
        let e = invert_checked("feedback loop", "(-D_forward D_feedback)", loop_m.as_ref())?;
        let d1c2 = self.d() * k.c();
        let cy_raw = Mat::from_fn(p, n1 + n2, |i, j| if j < n1 { self.c[(i, j)] } else { -d1c2[(i, j - n1)] });
        let cy = &e * &cy_raw;
        let dy = &e * self.d();
        // u = [0, -C2] x + r - D2 y.
        let d2cy = k.d() * &cy;
        let cu = Mat::from_fn(m, n1 + n2, |i, j| if j < n1 { 0.0 } else { -k.c[(i, j - n1)] } - d2cy[(i, j)]);
        let du = Mat::<f64>::identity(m, m) - k.d() * &dy;
        let b1cu = self.b() * &cu;
        let b2cy = k.b() * &cy;
        let a = Mat::from_fn(n1 + n2, n1 + n2, |i, j| {
            let blk = match (i < n1, j < n1) {
                (true, true) => self.a[(i, j)],
                (false, false) => k.a[(i - n1, j - n1)],
                _ => 0.0,
            };
            blk + if i < n1 { b1cu[(i, j)] } else { b2cy[(i - n1, j)] }
        });
        let b1du = self.b() * &du;
        let b2dy = k.b() * &dy;
        let b = Mat::from_fn(n1 + n2, m, |i, j| if i < n1 { b1du[(i, j)] } else { b2dy[(i - n1, j)] });
        let mut out = Self::new(a.as_ref(), b.as_ref(), cy.as_ref(), dy.as_ref(), self.dt)?;
        out.inputs = self.inputs.clone();
        out.outputs = self.outputs.clone();
        Ok(out)
    }
}

/// The inverse of a square matrix I − L, or [`LinsysError::IllPosed`] (naming
/// `what` and the loop gain L) when its reciprocal condition number
/// (smallest / largest singular value) is at most 1e-13.
///
/// # Errors
/// As above; a non-square matrix; a failed SVD.
///
/// [ref: support]
pub fn invert_checked(
    what: &'static str,
    loop_gain: &'static str,
    m: MatRef<'_, f64>,
) -> Result<Mat<f64>, LinsysError> {
    let n = m.nrows();
    if m.ncols() != n {
        return Err(LinsysError::NotSquare { what, rows: n, cols: m.ncols() });
    }
    if n == 0 {
        return Ok(Mat::zeros(0, 0));
    }
    let sv = m.singular_values().map_err(|_| LinsysError::Decomposition { what, decomposition: "SVD" })?;
    let (hi, lo) =
        (sv.iter().copied().fold(0.0, max_nan), sv.iter().copied().fold(f64::INFINITY, |a, b| -max_nan(-a, -b)));
    let rcond = if hi > 0.0 { lo / hi } else { 0.0 };
    if rcond.is_nan() || rcond <= 1e-13 {
        return Err(LinsysError::IllPosed { what, loop_gain, rcond });
    }
    use faer::linalg::solvers::Solve;
    Ok(m.partial_piv_lu().solve(Mat::<f64>::identity(n, n)))
}
