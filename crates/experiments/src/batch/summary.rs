//! The one summary of a group of runs: counts by outcome and the mean and median of each
//! metric over the runs that reached the target. The batch table (per scenario and method,
//! medians) and the suite tables (per family and method, means; per level) group the runs
//! their own way and read these same numbers, so the two can never count differently.

use crate::experiment::{RunOutcome, RunSummary};

/// The mean and median of one metric's finite values (`None` when there are none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Statistic {
    /// Arithmetic mean, summed in the runs' order.
    pub mean: Option<f64>,
    /// Median (mean of the middle two for an even count).
    pub median: Option<f64>,
}

impl Statistic {
    /// The statistic of `values`, non-finite ones left out.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Self {
        let finite: Vec<f64> = values.into_iter().filter(|v| v.is_finite()).collect();
        let mean = (!finite.is_empty()).then(|| finite.iter().sum::<f64>() / finite.len() as f64);
        Statistic {
            mean,
            median: median(finite),
        }
    }
}

/// The median of finite values (mean of the middle two for an even count).
fn median(mut values: Vec<f64>) -> Option<f64> {
    values.retain(|v| v.is_finite());
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    Some(if n % 2 == 1 {
        values[n / 2]
    } else {
        (values[n / 2 - 1] + values[n / 2]) / 2.0
    })
}

/// How a run ended, as the tables count it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ending {
    Reached,
    Collided,
    /// Timed out because the loop detector fired.
    Loop,
    /// Timed out at the time limit.
    TimeLimit,
    /// Timed out for another reason.
    TimedOut,
    /// Still running (not a finished run).
    Other,
}

impl Ending {
    /// The one place the summaries read a run's outcome.
    fn of(run: &RunSummary) -> Self {
        match run.outcome {
            RunOutcome::Reached => Ending::Reached,
            RunOutcome::Collided => Ending::Collided,
            RunOutcome::TimedOut => match run.reason.as_deref() {
                Some("loop") => Ending::Loop,
                Some("time_limit") => Ending::TimeLimit,
                _ => Ending::TimedOut,
            },
            RunOutcome::Running => Ending::Other,
        }
    }
}

/// Counts and metric statistics of one group of runs.
#[derive(Debug, Clone, PartialEq)]
pub struct RunStats {
    /// Runs in the group.
    pub runs: usize,
    /// Runs that reached the target.
    pub reached: usize,
    /// Runs that ended in a collision.
    pub collided: usize,
    /// Runs that timed out, for whatever reason.
    pub timed_out: usize,
    /// Timed out because the loop detector fired.
    pub loops: usize,
    /// Timed out at the time limit.
    pub(crate) time_limits: usize,
    /// Course length Lt (m) over the runs that reached the target.
    pub lt_m: Statistic,
    /// Course duration Dc (s) over the runs that reached the target.
    pub(crate) dc_s: Statistic,
    /// Rate of oscillations Ro (rad/s) over the runs that reached the target.
    pub(crate) ro_rad_s: Statistic,
    /// Path efficiency L_optimal / Lt over the runs that reached the target.
    pub efficiency: Statistic,
    /// Arrival-time ratio Dc / (L_optimal / v_max) over the runs that reached the target.
    pub(crate) arrival_ratio: Statistic,
}

impl RunStats {
    /// The summary of `runs`, in their order.
    pub fn of<'a>(runs: impl IntoIterator<Item = &'a RunSummary>) -> Self {
        let runs: Vec<&RunSummary> = runs.into_iter().collect();
        let endings: Vec<Ending> = runs.iter().map(|r| Ending::of(r)).collect();
        let count = |wanted: &[Ending]| endings.iter().filter(|e| wanted.contains(e)).count();
        let reached: Vec<&RunSummary> = runs
            .iter()
            .zip(&endings)
            .filter(|(_, e)| **e == Ending::Reached)
            .map(|(r, _)| *r)
            .collect();
        let stat = |f: fn(&RunSummary) -> f64| Statistic::of(reached.iter().map(|r| f(r)));
        RunStats {
            runs: runs.len(),
            reached: reached.len(),
            collided: count(&[Ending::Collided]),
            timed_out: count(&[Ending::Loop, Ending::TimeLimit, Ending::TimedOut]),
            loops: count(&[Ending::Loop]),
            time_limits: count(&[Ending::TimeLimit]),
            lt_m: stat(|r| r.course_length_m),
            dc_s: stat(|r| r.course_duration_s),
            ro_rad_s: stat(|r| r.rate_of_oscillations_rad_s),
            efficiency: Statistic::of(reached.iter().filter_map(|r| r.path_efficiency)),
            arrival_ratio: Statistic::of(reached.iter().filter_map(|r| r.arrival_time_ratio)),
        }
    }

    /// Reached / runs on [0, 1]; 0 for no runs: what every summary prints as "success".
    pub fn success_rate(&self) -> f64 {
        if self.runs == 0 {
            0.0
        } else {
            self.reached as f64 / self.runs as f64
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians() {
        assert_eq!(median(vec![]), None);
        assert_eq!(median(vec![3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(vec![f64::NAN, 1.0]), Some(1.0));
    }

    #[test]
    fn statistics_leave_out_what_is_not_finite() {
        let s = Statistic::of([1.0, f64::INFINITY, 2.0, 6.0]);
        assert_eq!(s.mean, Some(3.0));
        assert_eq!(s.median, Some(2.0));
        assert_eq!(Statistic::of([f64::NAN]).mean, None);
    }
}
