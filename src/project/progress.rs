//! How far a project's run has come, for the CLI's progress line and the editor's status: the
//! stage that runs, and where a stage counts its steps (the tile step places patches one by
//! one, 44 s of them for a 2048 build), how many of how many and how long it has taken, so a
//! line can say how long is left.

use std::time::Duration;

use super::run::ProjectStage;

/// A stage, with its steps where it counts them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    pub stage: ProjectStage,
    pub steps: Option<StepCount>,
}

/// Steps done of a stage's total, and the time the stage has taken so far.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepCount {
    pub done: usize,
    pub total: usize,
    pub elapsed: Duration,
}

impl From<ProjectStage> for Progress {
    fn from(stage: ProjectStage) -> Self {
        Self { stage, steps: None }
    }
}

impl StepCount {
    /// The time left at the pace so far; `None` in the stage's first second (the first steps
    /// say little of the pace: a 768 tile's first patch made it 66 s, its 16th 9 s, of 8 s).
    pub fn estimate_left(&self) -> Option<Duration> {
        if self.done == 0 || self.done > self.total || self.elapsed < Duration::from_secs(1) {
            return None;
        }
        let per_step = self.elapsed.as_secs_f64() / self.done as f64;
        Some(Duration::from_secs_f64(
            per_step * (self.total - self.done) as f64,
        ))
    }
}

impl Progress {
    /// "making it tile: 120 of 400 patches, about 31 s left".
    pub fn describe(&self) -> String {
        let stage = self.stage.describe();
        let Some(steps) = self.steps else {
            return stage.to_string();
        };
        let left = match steps.estimate_left() {
            Some(left) if left.as_secs_f64() >= 1.0 => {
                format!(", about {} left", whole_time(left))
            }
            _ => String::new(),
        };
        format!(
            "{stage}: {} of {} {}{left}",
            steps.done,
            steps.total,
            self.stage.step_name()
        )
    }
}

/// "31 s", "2 min 5 s".
fn whole_time(time: Duration) -> String {
    let seconds = time.as_secs_f64().round() as u64;
    match seconds {
        0..60 => format!("{seconds} s"),
        _ => format!("{} min {} s", seconds / 60, seconds % 60),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_counted_stage_says_its_steps_and_the_time_left() {
        let mut progress = Progress {
            stage: ProjectStage::Tile,
            steps: Some(StepCount {
                done: 0,
                total: 400,
                elapsed: Duration::from_secs(1),
            }),
        };
        assert_eq!(progress.describe(), "making it tile: 0 of 400 patches");
        progress.steps = Some(StepCount {
            done: 100,
            total: 400,
            elapsed: Duration::from_secs(10),
        });
        assert_eq!(
            progress.describe(),
            "making it tile: 100 of 400 patches, about 30 s left"
        );
        progress.steps = Some(StepCount {
            done: 10,
            total: 400,
            elapsed: Duration::from_secs(10),
        });
        assert!(progress.describe().ends_with("about 6 min 30 s left"));
        assert_eq!(
            Progress::from(ProjectStage::Linearize).describe(),
            "linearizing"
        );
    }
}
