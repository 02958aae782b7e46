//! How much memory a request may take: every size that comes from a user (a map, a render, a
//! synthesis, a capture) is checked against it before anything is allocated, so an impossible
//! request is refused with the memory it would need instead of aborting the process.

use crate::error::{Error, Result};

/// What is assumed where the system does not say how much memory is free.
const FALLBACK_BYTES: u64 = 4 << 30;

/// Bytes this process may plan to allocate: `SHADINGMAP_MEMORY_LIMIT_MB` where set, otherwise
/// the memory the system reports as available (Linux `MemAvailable`), otherwise 4 GiB.
pub fn available_bytes() -> u64 {
    if let Some(megabytes) = std::env::var("SHADINGMAP_MEMORY_LIMIT_MB")
        .ok()
        .and_then(|text| text.trim().parse::<u64>().ok())
    {
        return megabytes.saturating_mul(1 << 20);
    }
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|text| {
            text.lines()
                .find_map(|line| line.strip_prefix("MemAvailable:"))
                .and_then(|rest| {
                    rest.trim()
                        .trim_end_matches("kB")
                        .trim()
                        .parse::<u64>()
                        .ok()
                })
        })
        .map(|kilobytes| kilobytes.saturating_mul(1024))
        .unwrap_or(FALLBACK_BYTES)
}

/// Refuses `what` when it would need more than [`available_bytes`]. `bytes` is computed by the
/// caller with saturating arithmetic, so an absurd size cannot overflow into a small one.
pub fn check_fits(what: impl std::fmt::Display, bytes: u64) -> Result<()> {
    let available = available_bytes();
    if bytes <= available {
        return Ok(());
    }
    Err(Error::TooLarge {
        what: what.to_string(),
        needed: describe_bytes(bytes),
        available: describe_bytes(available),
    })
}

/// Bytes of `count` items of `item_bytes` each over `width` x `height`, saturating.
pub fn grid_bytes(width: u32, height: u32, count: usize, item_bytes: usize) -> u64 {
    (width as u64)
        .saturating_mul(height as u64)
        .saturating_mul(count as u64)
        .saturating_mul(item_bytes as u64)
}

/// A byte count for people: "3.2 GB", "140 MB".
pub fn describe_bytes(bytes: u64) -> String {
    const UNITS: [&str; 5] = ["bytes", "KB", "MB", "GB", "TB"];
    let mut value = bytes as f64;
    let mut unit = 0;
    while value >= 1000.0 && unit < UNITS.len() - 1 {
        value /= 1000.0;
        unit += 1;
    }
    if unit == 0 {
        format!("{bytes} bytes")
    } else {
        format!("{value:.1} {}", UNITS[unit])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absurd_sizes_saturate_and_are_refused() {
        let bytes = grid_bytes(u32::MAX, u32::MAX, usize::MAX, 12);
        assert_eq!(bytes, u64::MAX);
        let message = check_fits("a test map", bytes).unwrap_err().to_string();
        assert!(message.contains("a test map"), "{message}");
        assert!(check_fits("nothing", 0).is_ok());
        assert_eq!(describe_bytes(3_200_000_000), "3.2 GB");
    }
}
