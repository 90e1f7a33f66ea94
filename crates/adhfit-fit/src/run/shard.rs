//! One share of a batch for array jobs on a batch scheduler (`fit --batch --shard K/N`, a
//! SLURM or PBS array task each): [`Shard`] K of N keeps the curves whose position i in the
//! batch (0-based, in the order of the batch's rows: file order, then curve order within a
//! file) satisfies i mod N = K − 1. Round robin rather than contiguous blocks, so that every
//! task gets a similar mix of a map's regions and of the files, and K is 1-based as
//! `SLURM_ARRAY_TASK_ID` runs from 1 in `--array=1-N`. The N shards of a batch together hold
//! each of its curves exactly once.

use std::fmt;
use std::str::FromStr;

use adhfit_core::error::{Error, Result};

/// Share K of N of a batch (1 ≤ K ≤ N); `1/1` is the whole batch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    k: usize,
    n: usize,
}

impl Shard {
    /// The whole batch: `1/1`.
    pub const ALL: Shard = Shard { k: 1, n: 1 };

    /// Share `k` of `n` (1-based `k`).
    ///
    /// # Errors
    /// [`Error::Setting`] on `--shard` unless 1 ≤ k ≤ n.
    pub fn new(k: usize, n: usize) -> Result<Self> {
        if n == 0 || k == 0 || k > n {
            return Err(Error::setting(
                "--shard",
                format!(
                    "{k}/{n}: need K/N with 1 ≤ K ≤ N (K is 1-based, as SLURM_ARRAY_TASK_ID in \
                     --array=1-N)"
                ),
            ));
        }
        Ok(Shard { k, n })
    }

    /// K, 1-based.
    pub fn index(&self) -> usize {
        self.k
    }

    /// N, the number of shards.
    pub fn count(&self) -> usize {
        self.n
    }

    /// Whether the curve at position `i` (0-based) of the batch belongs to this share.
    pub fn keeps(&self, i: usize) -> bool {
        i % self.n == self.k - 1
    }

    /// Whether this is the whole batch.
    pub fn is_all(&self) -> bool {
        self.n == 1
    }
}

impl Default for Shard {
    fn default() -> Self {
        Shard::ALL
    }
}

impl FromStr for Shard {
    type Err = Error;

    /// `K/N`, e.g. `3/8`.
    fn from_str(s: &str) -> Result<Self> {
        let bad = || {
            Error::setting(
                "--shard",
                format!("\"{s}\" is not K/N (two whole numbers, e.g. 3/8)"),
            )
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k = k.trim().parse().map_err(|_| bad())?;
        let n = n.trim().parse().map_err(|_| bad())?;
        Shard::new(k, n)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_batch() {
        let n = 3;
        let shards: Vec<Shard> = (1..=n).map(|k| Shard::new(k, n).unwrap()).collect();
        for i in 0..20 {
            let owners = shards.iter().filter(|s| s.keeps(i)).count();
            assert_eq!(owners, 1, "curve {i}");
        }
        assert!(shards[0].keeps(0) && shards[1].keeps(1) && shards[2].keeps(5));
        assert!((0..7).all(|i| Shard::ALL.keeps(i)));
    }

    #[test]
    fn parses_and_refuses() {
        assert_eq!("2/5".parse::<Shard>().unwrap(), Shard::new(2, 5).unwrap());
        assert_eq!(Shard::new(2, 5).unwrap().to_string(), "2/5");
        for bad in ["0/3", "4/3", "1/0", "3", "a/b", "-1/2"] {
            let e = bad.parse::<Shard>().unwrap_err().to_string();
            assert!(e.starts_with("--shard: "), "{bad}: {e}");
        }
    }
}
