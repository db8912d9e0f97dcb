//! Piecewise-linear interpolation in a strictly increasing table, shared by the temperature and
//! frequency tables.

/// Where `x` falls in the strictly increasing, non-empty `xs`: indices `(i, j)` and weight `t`
/// such that the interpolated value is `v[i] + t (v[j] − v[i])`. Outside the table the end entry
/// is held (`i = j`, `t = 0`). A NaN `x` gives `(0, 0, NaN)`, so that the interpolated value is
/// NaN, never a table entry: the public accessors reject a NaN `x` before (issue 12).
pub(crate) fn locate(xs: &[f64], x: f64) -> (usize, usize, f64) {
    let (Some(&first), Some(&last)) = (xs.first(), xs.last()) else {
        return (0, 0, f64::NAN);
    };
    if x.is_nan() {
        return (0, 0, f64::NAN);
    }
    let end = xs.len() - 1;
    if x <= first {
        return (0, 0, 0.0);
    }
    if x >= last {
        return (end, end, 0.0);
    }
    // xs[0] < x < xs[end]: at least one entry is ≤ x, and xs[i + 1] > x exists.
    let i = xs
        .partition_point(|&xi| xi <= x)
        .saturating_sub(1)
        .min(end - 1);
    (i, i + 1, (x - xs[i]) / (xs[i + 1] - xs[i]))
}

#[cfg(test)]
mod tests {
    use super::locate;

    #[test]
    fn nan_and_the_ends_do_not_index_out_of_the_table() {
        let xs = [0.0, 1.0, 3.0];
        assert!(locate(&xs, f64::NAN).2.is_nan());
        assert!(locate(&[2.0], f64::NAN).2.is_nan());
        assert!(locate(&[], 1.0).2.is_nan());
        assert_eq!(locate(&xs, f64::NEG_INFINITY), (0, 0, 0.0));
        assert_eq!(locate(&xs, f64::INFINITY), (2, 2, 0.0));
        assert_eq!(locate(&xs, 2.0), (1, 2, 0.5));
        assert_eq!(locate(&xs, 1.0), (1, 2, 0.0));
        assert_eq!(locate(&[2.0], 5.0), (0, 0, 0.0));
    }
}
