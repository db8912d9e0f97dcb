//! Piecewise-linear interpolation in a strictly increasing table, shared by the temperature and
//! frequency tables.

/// Where `x` falls in the strictly increasing, non-empty `xs`: indices `(i, j)` and weight `t`
/// such that the interpolated value is `v[i] + t (v[j] − v[i])`. Outside the table the end entry
/// is held (`i = j`, `t = 0`).
pub(crate) fn locate(xs: &[f64], x: f64) -> (usize, usize, f64) {
    let last = xs.len().saturating_sub(1);
    if x <= xs[0] {
        return (0, 0, 0.0);
    }
    if x >= xs[last] {
        return (last, last, 0.0);
    }
    // xs[i] < x < xs[i + 1]
    let i = xs.partition_point(|&xi| xi <= x) - 1;
    (i, i + 1, (x - xs[i]) / (xs[i + 1] - xs[i]))
}
