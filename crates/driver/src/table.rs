//! Time tables: a scalar signal given at strictly increasing times.

use crate::error::{DriverError, require_finite};

/// How a [`TimeTable`] fills the time between two of its entries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Straight line between neighbouring entries.
    Linear,
    /// Zero-order hold: the value of an entry holds until the next entry's time, where the
    /// signal jumps to the next value.
    Step,
}

/// A scalar signal of time: values at strictly increasing times, interpolated in between.
///
/// Before the first time the signal is the first value, after the last time the last value
/// (it never extrapolates). A table with a single entry is a constant. Built and validated
/// by [`TimeTable::new`]; immutable afterwards.
///
/// Lookups: [`TimeTable::value_at`] is a binary search (O(log n)); the `*_with` variants take
/// a [`TableCursor`] that remembers the segment of the previous lookup, which makes lookups at
/// advancing times O(1) (they fall back to the binary search after a jump). Neither
/// allocates.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeTable {
    times_s: Vec<f64>,
    values: Vec<f64>,
    interpolation: Interpolation,
}

/// Where the last lookup of a [`TimeTable`] landed: a hint for the next one.
///
/// A cursor works with any table (an index past the end is simply a bad hint), but it only
/// saves time when it is used with one table.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TableCursor {
    segment: usize,
}

/// The segment of a table a time falls in.
enum Locus {
    /// Before the first time (or a single-entry table).
    Before,
    /// In `[times[i], times[i + 1])`.
    Within(usize),
    /// At or after the last time.
    After,
}

impl TimeTable {
    /// A table from its times (s, strictly increasing) and values.
    ///
    /// # Errors
    ///
    /// [`DriverError::TooFew`] for an empty `times_s`, [`DriverError::LengthMismatch`] when
    /// `values` has another length, [`DriverError::InvalidField`] naming `times_s[i]` or
    /// `values[i]` for a non-finite entry, [`DriverError::NotIncreasing`] when a time is not
    /// above the one before it.
    pub fn new(
        times_s: Vec<f64>,
        values: Vec<f64>,
        interpolation: Interpolation,
    ) -> Result<Self, DriverError> {
        if times_s.is_empty() {
            return Err(DriverError::TooFew {
                field: "times_s".into(),
                count: 0,
                min: 1,
            });
        }
        if values.len() != times_s.len() {
            return Err(DriverError::LengthMismatch {
                field: "values".into(),
                len: values.len(),
                other_field: "times_s".into(),
                other_len: times_s.len(),
            });
        }
        for (i, &t) in times_s.iter().enumerate() {
            require_finite(&format!("times_s[{i}]"), t)?;
        }
        for (i, &v) in values.iter().enumerate() {
            require_finite(&format!("values[{i}]"), v)?;
        }
        for (i, pair) in times_s.windows(2).enumerate() {
            if pair[1] <= pair[0] {
                return Err(DriverError::NotIncreasing {
                    field: "times_s".into(),
                    index: i + 1,
                    value: pair[1],
                    previous: pair[0],
                });
            }
        }
        Ok(Self {
            times_s,
            values,
            interpolation,
        })
    }

    /// The constant signal `value`.
    ///
    /// # Errors
    ///
    /// [`DriverError::InvalidField`] naming `values[0]` when `value` is not finite.
    pub fn constant(value: f64) -> Result<Self, DriverError> {
        Self::new(vec![0.0], vec![value], Interpolation::Step)
    }

    /// The times, s.
    #[must_use]
    pub fn times_s(&self) -> &[f64] {
        &self.times_s
    }

    /// The values.
    #[must_use]
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The interpolation between entries.
    #[must_use]
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }

    /// Time of the first entry, s.
    #[must_use]
    pub fn start_s(&self) -> f64 {
        self.times_s[0]
    }

    /// Time of the last entry, s.
    #[must_use]
    pub fn end_s(&self) -> f64 {
        self.times_s[self.times_s.len() - 1]
    }

    /// The value at `time_s` (binary search).
    #[must_use]
    pub fn value_at(&self, time_s: f64) -> f64 {
        let locus = self.locate_by_search(time_s);
        self.value_in(locus, time_s)
    }

    /// The value at `time_s`, starting the search from `cursor` and leaving it on the
    /// segment found.
    pub fn value_at_with(&self, time_s: f64, cursor: &mut TableCursor) -> f64 {
        let locus = self.locate(time_s, cursor);
        self.value_in(locus, time_s)
    }

    /// The time derivative of the signal at `time_s`: the slope of the current segment for
    /// [`Interpolation::Linear`], zero outside the table and everywhere for
    /// [`Interpolation::Step`] (its jumps are not represented).
    pub fn slope_at_with(&self, time_s: f64, cursor: &mut TableCursor) -> f64 {
        match (self.interpolation, self.locate(time_s, cursor)) {
            (Interpolation::Linear, Locus::Within(i)) => {
                (self.values[i + 1] - self.values[i]) / (self.times_s[i + 1] - self.times_s[i])
            }
            _ => 0.0,
        }
    }

    fn value_in(&self, locus: Locus, time_s: f64) -> f64 {
        match locus {
            Locus::Before => self.values[0],
            Locus::After => self.values[self.values.len() - 1],
            Locus::Within(i) => match self.interpolation {
                Interpolation::Step => self.values[i],
                Interpolation::Linear => {
                    let (t0, t1) = (self.times_s[i], self.times_s[i + 1]);
                    let (v0, v1) = (self.values[i], self.values[i + 1]);
                    let u = (time_s - t0) / (t1 - t0);
                    v0 + (v1 - v0) * u
                }
            },
        }
    }

    /// The segment of `time_s`, trying the cursor's segment and the next one before a
    /// binary search; updates the cursor. A NaN time reads as before the table.
    fn locate(&self, time_s: f64, cursor: &mut TableCursor) -> Locus {
        let t = &self.times_s;
        let n = t.len();
        // `n >= 1`: a table is never empty.
        if time_s.is_nan() || time_s < t[0] {
            cursor.segment = 0;
            return Locus::Before;
        }
        if time_s >= t[n - 1] {
            cursor.segment = n - 1;
            return Locus::After;
        }
        // Here n >= 2 and t[0] <= time_s < t[n - 1]: a segment exists.
        for i in [cursor.segment, cursor.segment + 1] {
            if i + 1 < n && t[i] <= time_s && time_s < t[i + 1] {
                cursor.segment = i;
                return Locus::Within(i);
            }
        }
        let locus = self.locate_by_search(time_s);
        if let Locus::Within(i) = locus {
            cursor.segment = i;
        }
        locus
    }

    fn locate_by_search(&self, time_s: f64) -> Locus {
        let t = &self.times_s;
        let n = t.len();
        if time_s.is_nan() || time_s < t[0] {
            return Locus::Before;
        }
        if time_s >= t[n - 1] {
            return Locus::After;
        }
        // First index with t > time_s is in 1..n; the segment starts one before it.
        let above = t.partition_point(|&ti| ti <= time_s);
        Locus::Within(above - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(interpolation: Interpolation) -> TimeTable {
        TimeTable::new(vec![1.0, 2.0, 4.0], vec![10.0, 20.0, -20.0], interpolation).unwrap()
    }

    #[test]
    fn linear_interpolates_and_holds_the_ends() {
        let tab = table(Interpolation::Linear);
        let mut c = TableCursor::default();
        for (t, want) in [
            (-5.0, 10.0),
            (1.0, 10.0),
            (1.25, 12.5),
            (2.0, 20.0),
            (3.0, 0.0),
            (3.5, -10.0),
            (4.0, -20.0),
            (100.0, -20.0),
        ] {
            assert!((tab.value_at(t) - want).abs() < 1e-12, "t = {t}");
            assert!(
                (tab.value_at_with(t, &mut c) - want).abs() < 1e-12,
                "t = {t}"
            );
        }
        assert!((tab.slope_at_with(3.0, &mut c) + 20.0).abs() < 1e-12);
        assert_eq!(tab.slope_at_with(0.0, &mut c), 0.0);
        assert_eq!(tab.slope_at_with(9.0, &mut c), 0.0);
    }

    #[test]
    fn step_holds_the_previous_value_until_the_next_time() {
        let tab = table(Interpolation::Step);
        for (t, want) in [
            (0.0, 10.0),
            (1.0, 10.0),
            (1.999, 10.0),
            (2.0, 20.0),
            (3.999, 20.0),
            (4.0, -20.0),
            (7.0, -20.0),
        ] {
            assert_eq!(tab.value_at(t), want, "t = {t}");
        }
    }

    #[test]
    fn cursor_agrees_with_search_forwards_backwards_and_after_jumps() {
        let times: Vec<f64> = (0..200).map(|i| f64::from(i) * 0.37).collect();
        let values: Vec<f64> = (0..200).map(|i| f64::from(i * i % 17)).collect();
        let tab = TimeTable::new(times, values, Interpolation::Linear).unwrap();
        let mut c = TableCursor::default();
        let probes = (0..3000)
            .map(|k| f64::from(k) * 0.025 - 1.0)
            .chain((0..3000).rev().map(|k| f64::from(k) * 0.025 - 1.0))
            .chain([50.0, 3.0, 70.0, -3.0, 20.0]);
        for t in probes {
            assert_eq!(tab.value_at_with(t, &mut c), tab.value_at(t), "t = {t}");
        }
    }

    #[test]
    fn single_entry_is_a_constant() {
        let tab = TimeTable::constant(3.5).unwrap();
        let mut c = TableCursor::default();
        for t in [-1.0, 0.0, 1.0e6] {
            assert_eq!(tab.value_at_with(t, &mut c), 3.5);
        }
    }

    #[test]
    fn validation_names_the_field_and_rule() {
        let e = TimeTable::new(vec![], vec![], Interpolation::Linear).unwrap_err();
        assert_eq!(e.field(), "times_s");
        assert!(matches!(e, DriverError::TooFew { min: 1, .. }));

        let e = TimeTable::new(vec![0.0, 1.0], vec![0.0], Interpolation::Linear).unwrap_err();
        assert_eq!(e.field(), "values");
        assert!(matches!(
            e,
            DriverError::LengthMismatch {
                len: 1,
                other_len: 2,
                ..
            }
        ));

        let e = TimeTable::new(vec![0.0, 1.0, 1.0], vec![0.0; 3], Interpolation::Step).unwrap_err();
        assert_eq!(e.field(), "times_s");
        assert!(matches!(e, DriverError::NotIncreasing { index: 2, .. }));
        assert!(e.to_string().contains("strictly increasing"), "{e}");

        let e = TimeTable::new(vec![0.0, f64::NAN], vec![0.0; 2], Interpolation::Step).unwrap_err();
        assert_eq!(e.field(), "times_s[1]");
        let e = TimeTable::new(
            vec![0.0, 1.0],
            vec![0.0, f64::INFINITY],
            Interpolation::Step,
        )
        .unwrap_err();
        assert_eq!(e.field(), "values[1]");
        assert_eq!(e.to_string(), "driver `values[1]` = inf must be finite");
        assert_eq!(
            TimeTable::constant(f64::NAN)
                .unwrap_err()
                .within("brake")
                .field(),
            "brake.values[0]"
        );
    }
}
