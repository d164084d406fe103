//! The one error type of kinetik-core.
//!
//! Errors are for setup mistakes only: a malformed rig, a wrong-sized θ, a NaN target, an
//! invalid option. A solve that does not converge is *not* an error; it is a
//! [`SolveReport`](crate::SolveReport) with a [`Termination`](crate::Termination) that says so.

/// Everything that can go wrong when building or evaluating an IK problem.
///
/// Every message names the joint, link, term or field concerned, so it can be shown to a user
/// as it is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A link name that the rig does not have.
    #[error("unknown link `{0}`")]
    UnknownLink(String),
    /// A joint name that the rig does not have.
    #[error("unknown joint `{0}`")]
    UnknownJoint(String),
    /// A link or joint id that is out of range for this rig.
    #[error("{what} id {id} is out of range (the rig has {len})")]
    IdOutOfRange {
        /// `"link"` or `"joint"`.
        what: &'static str,
        /// The offending index.
        id: usize,
        /// How many the rig has.
        len: usize,
    },
    /// Two links or two joints with the same name.
    #[error("duplicate {what} name `{name}`")]
    DuplicateName {
        /// `"link"` or `"joint"`.
        what: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A joint whose parent link is neither the root nor the child of another joint.
    #[error("joint `{joint}` has unknown parent link `{parent}`")]
    UnknownParent {
        /// The joint.
        joint: String,
        /// Its parent link, as given.
        parent: String,
    },
    /// A link that is the child of two joints.
    #[error("link `{link}` is the child of both `{first}` and `{second}`")]
    TwoParents {
        /// The link.
        link: String,
        /// One joint naming it as child.
        first: String,
        /// The other.
        second: String,
    },
    /// Joints whose parent chain loops back on itself instead of reaching the root.
    #[error("joint `{joint}` is part of a cycle: its chain of parents never reaches the root")]
    Cycle {
        /// One joint on the cycle.
        joint: String,
    },
    /// A rig with no movable joint where one is needed.
    #[error("the rig has no movable joint")]
    EmptyRig,
    /// A revolute or prismatic joint whose axis has (near) zero length.
    #[error("joint `{joint}` has a zero-length axis")]
    ZeroAxis {
        /// The joint.
        joint: String,
    },
    /// Joint limits with lower > upper, or NaN.
    #[error("joint `{joint}` has invalid limits: lower {lower} > upper {upper} or not a number")]
    InvalidLimits {
        /// The joint (or `dof <i>` for bounds set by index).
        joint: String,
        /// Lower limit given.
        lower: f64,
        /// Upper limit given.
        upper: f64,
    },
    /// A vector of the wrong length (θ, weights, a reference pose, ...).
    #[error("{what} has length {got}, expected {expected}")]
    WrongLength {
        /// What the vector is.
        what: String,
        /// The length needed.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// NaN or infinity where a finite number is needed.
    #[error("{what} is not finite ({value})")]
    NonFinite {
        /// Which value, e.g. `θ[3]` or `target of goal 0 (x)`.
        what: String,
        /// The value.
        value: f64,
    },
    /// A weight below zero.
    #[error("{what} is negative ({value}); weights must be ≥ 0")]
    NegativeWeight {
        /// Which weight.
        what: String,
        /// The value.
        value: f64,
    },
    /// A penalty parameter μ that is not strictly positive (eq. 25 divides by it).
    #[error("penalty parameter μ of `{what}` must be > 0 and finite, got {mu}")]
    InvalidMu {
        /// Which term.
        what: String,
        /// The value.
        mu: f64,
    },
    /// A solver or problem option outside its valid range.
    #[error("option `{name}`: {reason}")]
    InvalidOption {
        /// The option's field name.
        name: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// An evaluation workspace used with a problem of another shape.
    #[error(
        "workspace shape (residuals {ws_rows}, dofs {ws_cols}) does not match the problem (residuals {rows}, dofs {cols}); create it with Problem::workspace"
    )]
    WorkspaceMismatch {
        /// Residual rows the workspace holds.
        ws_rows: usize,
        /// Columns the workspace holds.
        ws_cols: usize,
        /// Residual rows the problem needs.
        rows: usize,
        /// DOFs of the problem.
        cols: usize,
    },
    /// A rotation that is not a unit quaternion (e.g. the zero quaternion of an overflowed
    /// normalisation).
    #[error("{what}: the rotation is not a unit quaternion (norm {norm})")]
    NotUnitRotation {
        /// Which frame.
        what: String,
        /// Its quaternion's norm.
        norm: f64,
    },
    /// A length (an origin, a prismatic limit or value, a target coordinate) beyond
    /// [`LENGTH_LIMIT`](crate::LENGTH_LIMIT), where kinematics and costs would overflow.
    #[error("{what} is {value:e}, beyond the representable range ±{limit:e}")]
    OutOfRange {
        /// Which value, e.g. `origin x of joint `elbow``.
        what: String,
        /// The value.
        value: f64,
        /// The largest magnitude allowed.
        limit: f64,
    },
    /// A rig with more parameters than [`MAX_DOF`](crate::MAX_DOF).
    #[error("the rig has {dof} joint parameters; kinetik handles at most {max}")]
    TooManyDofs {
        /// How many the rig would have.
        dof: usize,
        /// The cap.
        max: usize,
    },
    /// A problem with no residual at all (no goal and no term).
    #[error("the problem has no terms")]
    EmptyProblem,
    /// A term id from another problem.
    #[error("term id {0} does not belong to this problem, or is of another kind")]
    UnknownTerm(usize),
}

/// Shorthand for `Result<T, kinetik_core::Error>`.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Returns an error naming `what` if `v` is not finite.
pub(crate) fn check_finite(what: impl FnOnce() -> String, v: f64) -> Result<()> {
    if v.is_finite() { Ok(()) } else { Err(Error::NonFinite { what: what(), value: v }) }
}

/// Returns an error naming `what` unless `v` is finite and within ±[`LENGTH_LIMIT`](crate::LENGTH_LIMIT).
pub(crate) fn check_length(what: impl Fn() -> String, v: f64) -> Result<()> {
    check_finite(&what, v)?;
    if v.abs() > crate::LENGTH_LIMIT {
        return Err(Error::OutOfRange { what: what(), value: v, limit: crate::LENGTH_LIMIT });
    }
    Ok(())
}

/// Checks every entry of a slice is finite, naming the first that is not as `name[i]`.
pub(crate) fn check_all_finite(name: &str, v: &[f64]) -> Result<()> {
    for (i, &x) in v.iter().enumerate() {
        check_finite(|| format!("{name}[{i}]"), x)?;
    }
    Ok(())
}

/// Checks a weight is finite and ≥ 0.
pub(crate) fn check_weight(what: impl Fn() -> String, w: f64) -> Result<()> {
    check_finite(&what, w)?;
    if w < 0.0 {
        return Err(Error::NegativeWeight { what: what(), value: w });
    }
    Ok(())
}

/// Checks a rotation's quaternion has norm 1 (to 1e-6): `UnitQuaternion::new_unchecked` and an
/// overflowing normalisation can produce others, which would make every residual NaN.
pub(crate) fn check_unit_quaternion(what: &str, q: &nalgebra::UnitQuaternion<f64>) -> Result<()> {
    let norm = q.coords.norm();
    if (norm - 1.0).abs() <= 1e-6 { Ok(()) } else { Err(Error::NotUnitRotation { what: what.to_owned(), norm }) }
}

/// Whether `[lower, upper]` is a valid interval containing a finite number: no NaN, lower ≤
/// upper, and not both ends at the same infinity.
pub(crate) fn valid_interval(lower: f64, upper: f64) -> bool {
    // `lower <= upper` is false for NaN; an interval [±inf, ±inf] holds no finite value.
    lower <= upper && (lower.is_finite() || upper.is_finite() || lower != upper)
}
