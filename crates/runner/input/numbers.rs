//! The one parser of numbers and ranges on command lines and in files: a
//! number (`0.3`, `-1e-3`), a fraction (`1/100`), a comma list of them, or
//! a range `A:B:N` of N evenly spaced values from A to B inclusive (in
//! equal steps, or in equal ratios for a logarithmic range). Basis sizes
//! are counts: one (`4`), a comma list (`1,2,4`), an inclusive range (`1-8`)
//! or a list of both (`1-3,6`).

use anyhow::{Result, anyhow, bail};

/// A finite number, also written as a fraction `p/q`.
pub fn parse_number(text: &str) -> Result<f64> {
    let t = text.trim();
    let value = match t.split_once('/') {
        Some((p, q)) => {
            let p: f64 = p.trim().parse().map_err(|_| anyhow!("{p:?} is not a number"))?;
            let q: f64 = q.trim().parse().map_err(|_| anyhow!("{q:?} is not a number"))?;
            p / q
        }
        None => t.parse().map_err(|_| anyhow!("{t:?} is not a number"))?,
    };
    if !value.is_finite() {
        bail!("{t:?} is not a finite number");
    }
    Ok(value)
}

/// A positive finite number (or fraction); `what` names it in messages.
pub fn parse_positive(text: &str, what: &str) -> Result<f64> {
    let value = parse_number(text).map_err(|e| anyhow!("{what} {text:?}: {e}"))?;
    if value <= 0.0 {
        bail!("{what} {text:?}: must be a positive finite number");
    }
    Ok(value)
}

/// A range `A:B:N` as written: its ends and number of values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// First value.
    pub start: f64,
    /// Last value.
    pub end: f64,
    /// Number of values, at least 2.
    pub count: usize,
}

/// Whether a value list is written as a range (`A:B:N`) rather than a list.
pub fn is_range(text: &str) -> bool {
    text.contains(':')
}

impl Range {
    /// Parses `A:B:N` with `start < end`, `2 <= N <= max_count`; `example`
    /// is shown in the message for a malformed range.
    pub fn parse(text: &str, max_count: usize, example: &str) -> Result<Range> {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            bail!("range {text:?}: expected A:B:N, e.g. {example}");
        }
        let start = parse_number(parts[0]).map_err(|e| anyhow!("range {text:?}: start {e}"))?;
        let end = parse_number(parts[1]).map_err(|e| anyhow!("range {text:?}: end {e}"))?;
        let count: usize = parts[2]
            .trim()
            .parse()
            .map_err(|_| anyhow!("range {text:?}: N = {:?} is not a count", parts[2]))?;
        if count < 2 {
            bail!("range {text:?}: N must be at least 2");
        }
        if count > max_count {
            bail!("range {text:?}: N = {count} is more than {max_count} points");
        }
        if start >= end {
            bail!("range {text:?}: the start must be below the end");
        }
        Ok(Range { start, end, count })
    }

    /// The values in equal steps.
    pub fn linear(&self) -> Vec<f64> {
        let (a, b, n) = (self.start, self.end, self.count);
        (0..n).map(|i| a + (b - a) * (i as f64 / (n - 1) as f64)).collect()
    }

    /// The values in equal steps, each rounded to 12 decimals, so that
    /// labels read like the numbers meant (`0.05`, not `0.05000000000000004`).
    pub fn linear_rounded(&self) -> Vec<f64> {
        let (a, b, n) = (self.start, self.end, self.count);
        (0..n)
            .map(|i| {
                let v = a + (b - a) * i as f64 / (n - 1) as f64;
                let rounded: f64 = format!("{v:.12}").parse().unwrap_or(v);
                if rounded == 0.0 { 0.0 } else { rounded }
            })
            .collect()
    }

    /// The values in equal ratios (both ends positive).
    pub fn log(&self) -> Vec<f64> {
        let (a, b, n) = (self.start, self.end, self.count);
        (0..n).map(|i| a * (b / a).powf(i as f64 / (n - 1) as f64)).collect()
    }
}

/// A comma list of numbers (`0.2,0.3`, `1/3,2/3`).
pub fn parse_list(text: &str) -> Result<Vec<f64>> {
    text.split(',').map(parse_number).collect()
}

/// Most particles per cell of a search (a cell of N particles needs memory
/// and work that grow with N; the published searches use N ≤ 6).
pub const MAX_BASIS: usize = 10_000;

/// Most seeds of a search (or of a sweep point).
pub const MAX_SEEDS: u64 = 10_000;

/// Basis sizes: a count, a comma list of counts and inclusive ranges
/// `A-B` (`4`, `1,2,4`, `1-8`, `1-3,6`), ascending; refuses 0, a repeated
/// size and an empty range.
pub fn parse_sizes(text: &str) -> Result<Vec<usize>> {
    let count = |t: &str| -> Result<usize> {
        let n: usize = t.trim().parse().map_err(|_| anyhow!("basis {text:?}: {t:?} is not a count"))?;
        if n == 0 {
            bail!("basis {text:?}: each basis must be at least 1 particle");
        }
        if n > MAX_BASIS {
            bail!("basis {text:?}: {n} particles per cell is more than the limit of {MAX_BASIS}");
        }
        Ok(n)
    };
    let mut sizes = Vec::new();
    for part in text.split(',') {
        // (Else "-2" would read as a range from nothing to 2.)
        if part.trim().starts_with('-') {
            bail!("basis {text:?}: {:?} is negative; each basis is at least 1 particle", part.trim());
        }
        match part.split_once('-') {
            Some((a, b)) => {
                let (a, b) = (count(a)?, count(b)?);
                if a > b {
                    bail!("basis {text:?}: the range {part:?} runs downwards");
                }
                sizes.extend(a..=b);
            }
            None => sizes.push(count(part)?),
        }
    }
    sizes.sort_unstable();
    if let Some(w) = sizes.windows(2).find(|w| w[0] == w[1]) {
        bail!("basis {text:?}: size {} is listed twice", w[0]);
    }
    Ok(sizes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_fractions() {
        assert_eq!(parse_number(" 0.25 ").unwrap(), 0.25);
        assert_eq!(parse_number("1/4").unwrap(), 0.25);
        assert!(parse_number("abc").unwrap_err().to_string().contains("is not a number"));
        assert!(parse_number("1/0").unwrap_err().to_string().contains("not a finite number"));
        assert!(parse_positive("-1", "--aspect").unwrap_err().to_string().contains("positive"));
        assert_eq!(parse_list("0.2,1/2").unwrap(), [0.2, 0.5]);
    }

    #[test]
    fn basis_sizes_are_counts_lists_and_ranges() {
        assert_eq!(parse_sizes("4").unwrap(), [4]);
        assert_eq!(parse_sizes("4,1, 2").unwrap(), [1, 2, 4]);
        assert_eq!(parse_sizes("1-4").unwrap(), [1, 2, 3, 4]);
        assert_eq!(parse_sizes("1-3,6").unwrap(), [1, 2, 3, 6]);
        for (bad, why) in [
            ("0", "at least 1"),
            ("1-0", "at least 1"),
            ("3-1", "downwards"),
            ("1,x", "not a count"),
            ("1-3,2", "listed twice"),
            ("-2", "\"-2\" is negative; each basis is at least 1 particle"),
            ("1,-3", "\"-3\" is negative"),
        ] {
            let e = parse_sizes(bad).unwrap_err().to_string();
            assert!(e.contains(why), "{bad}: {e}");
        }
    }

    #[test]
    fn ranges_are_inclusive_and_round() {
        let v = Range::parse("-0.9:0.95:38", 10_000, "").unwrap().linear_rounded();
        assert_eq!(v.len(), 38);
        assert_eq!(v[0], -0.9);
        assert_eq!(v[37], 0.95);
        assert_eq!(v[18], 0.0); // -0.9 + 18 × 0.05, rounded
        assert!(v.iter().all(|x| format!("{x}").len() <= 6), "{v:?}");
        let log = Range::parse("1/100:100:5", 10, "").unwrap().log();
        assert!((log[2] - 1.0).abs() < 1e-12 && (log[4] - 100.0).abs() < 1e-9, "{log:?}");
        for bad in ["1:2", "2:1:3", "1:2:1", "1:2:x", "1:2:11"] {
            assert!(Range::parse(bad, 10, "").is_err(), "{bad}");
        }
    }
}
