//! Shares of a sweep for job arrays: which runs of the plan one task makes, from
//! `--shard i/n` or the job array's environment. Plans nothing and runs nothing.

/// Why a shard could not be chosen.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// Said after clap's "invalid value '…' for '--shard <i/n>'".
    #[error("not i/n with 0 <= i < n (e.g. 0/4)")]
    BadSpec(String),
    #[error("{variable}={value:?} is not a whole number")]
    NotANumber { variable: String, value: String },
    #[error("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not")]
    NoSlurmCount,
    #[error("SLURM_ARRAY_TASK_ID {id} is below SLURM_ARRAY_TASK_MIN {min}")]
    BelowMin { id: usize, min: usize },
    /// `sbatch --array=3 …` (a task submitted again on its own) is an array of one task,
    /// which Slurm's variables would make the whole sweep.
    #[error(
        "SLURM_ARRAY_TASK_ID {id} is the only task of its array (a task submitted again on its own?), which would make it the whole sweep: give its share with --shard {id}/N, N the task count of the original array"
    )]
    LoneTask { id: usize },
    #[error(
        "JOB_COMPLETION_INDEX is set: give the number of shards in GAITMAP_SHARD_COUNT or use --shard i/n"
    )]
    NoShardCount,
    #[error(
        "shard {index} of {count} from {variables} is out of range (the array must be contiguous)"
    )]
    OutOfRange {
        index: usize,
        count: usize,
        variables: &'static str,
    },
}

/// One share of a sweep's runs: run `i` of the plan belongs to shard `i mod count`. The
/// plan order interleaves robots, σ, resolutions and operators, so every shard gets the
/// same number of runs (±1) and a like mix of cheap and expensive ones, and the split
/// depends only on the configuration — never on which machine runs which shard.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = ShardError;

    /// `i/n` with 0 ≤ i < n.
    fn from_str(s: &str) -> Result<Shard, ShardError> {
        let bad = || ShardError::BadSpec(s.to_string());
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let shard = Shard {
            index: i.trim().parse().map_err(|_| bad())?,
            count: n.trim().parse().map_err(|_| bad())?,
        };
        if shard.count == 0 || shard.index >= shard.count {
            return Err(bad());
        }
        Ok(shard)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// The shard a job array assigns through the environment: Slurm's
    /// `SLURM_ARRAY_TASK_ID` (less `SLURM_ARRAY_TASK_MIN`) of `SLURM_ARRAY_TASK_COUNT`, or
    /// Kubernetes' `JOB_COMPLETION_INDEX` of `GAITMAP_SHARD_COUNT` (an indexed Job's
    /// completions, which Kubernetes does not export). None outside a job array.
    pub(crate) fn from_env(
        var: impl Fn(&str) -> Option<String>,
    ) -> Result<Option<Shard>, ShardError> {
        let number = |name: &str| -> Result<Option<usize>, ShardError> {
            var(name)
                .map(|v| {
                    v.trim().parse().map_err(|_| ShardError::NotANumber {
                        variable: name.to_string(),
                        value: v.clone(),
                    })
                })
                .transpose()
        };
        let (index, count, variables) = if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
            let count = number("SLURM_ARRAY_TASK_COUNT")?.ok_or(ShardError::NoSlurmCount)?;
            let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            if count == 1 && id != 0 {
                return Err(ShardError::LoneTask { id });
            }
            let index = id
                .checked_sub(min)
                .ok_or(ShardError::BelowMin { id, min })?;
            (
                index,
                count,
                "SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_COUNT",
            )
        } else if let Some(index) = number("JOB_COMPLETION_INDEX")? {
            let count = number("GAITMAP_SHARD_COUNT")?.ok_or(ShardError::NoShardCount)?;
            (index, count, "JOB_COMPLETION_INDEX, GAITMAP_SHARD_COUNT")
        } else {
            return Ok(None);
        };
        if count == 0 || index >= count {
            return Err(ShardError::OutOfRange {
                index,
                count,
                variables,
            });
        }
        Ok(Some(Shard { index, count }))
    }

    pub fn contains(&self, plan_index: usize) -> bool {
        plan_index % self.count == self.index
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{Preset, plan};

    #[test]
    fn shards_parse_and_reject_out_of_range() {
        assert_eq!(
            "2/5".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 5 }
        );
        for bad in ["5/5", "0/0", "-1/3", "1", "a/b", "1/3/4"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    #[test]
    fn the_environment_of_a_job_array_picks_the_shard() {
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |name: &str| {
                pairs
                    .iter()
                    .find(|(k, _)| *k == name)
                    .map(|(_, v)| v.to_string())
            }
        };
        assert_eq!(Shard::from_env(env(&[])).unwrap(), None);
        assert_eq!(
            Shard::from_env(env(&[
                ("SLURM_ARRAY_TASK_ID", "4"),
                ("SLURM_ARRAY_TASK_COUNT", "10")
            ]))
            .unwrap(),
            Some(Shard {
                index: 4,
                count: 10
            })
        );
        // An array declared --array=1-10 counts from 1.
        assert_eq!(
            Shard::from_env(env(&[
                ("SLURM_ARRAY_TASK_ID", "10"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "10")
            ]))
            .unwrap(),
            Some(Shard {
                index: 9,
                count: 10
            })
        );
        assert_eq!(
            Shard::from_env(env(&[
                ("JOB_COMPLETION_INDEX", "0"),
                ("GAITMAP_SHARD_COUNT", "3")
            ]))
            .unwrap(),
            Some(Shard { index: 0, count: 3 })
        );
        assert!(Shard::from_env(env(&[("JOB_COMPLETION_INDEX", "0")])).is_err());
        // Task 2 submitted again alone (`sbatch --array=2`): not the whole sweep.
        let err = Shard::from_env(env(&[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_MIN", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "1"),
        ]))
        .unwrap_err();
        assert_eq!(err, ShardError::LoneTask { id: 2 });
        assert!(err.to_string().contains("--shard 2/N"), "{err}");
        assert!(
            Shard::from_env(env(&[
                ("SLURM_ARRAY_TASK_ID", "3"),
                ("SLURM_ARRAY_TASK_COUNT", "3")
            ]))
            .is_err()
        );
    }

    #[test]
    fn the_paper_sweep_splits_evenly_over_a_job_array() {
        let runs = plan(&Preset::Paper.config());
        assert_eq!(runs.len(), 2880);
        let count = 1000;
        let mut sizes = vec![0usize; count];
        for i in 0..runs.len() {
            let shard = (0..count)
                .find(|&k| Shard { index: k, count }.contains(i))
                .unwrap();
            sizes[shard] += 1;
        }
        let (min, max) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
        assert!(max - min <= 1, "shard sizes {min}..{max}");
        // Each run is in exactly one shard.
        assert_eq!(sizes.iter().sum::<usize>(), 2880);
        // 100 shards: every shard holds runs of every robot (costs are mixed, not lumped).
        for k in 0..100 {
            let s = Shard {
                index: k,
                count: 100,
            };
            let mut names: Vec<&str> = runs
                .iter()
                .enumerate()
                .filter(|(i, _)| s.contains(*i))
                .map(|(_, r)| r.robot.as_str())
                .collect();
            names.sort();
            names.dedup();
            assert_eq!(names.len(), 4, "shard {k} holds only {names:?}");
        }
    }
}
