//! How much memory a request may take: every size that comes from a user (a map, a render, a
//! synthesis, a capture) is checked against it before anything is allocated, so an impossible
//! request is refused with the memory it would need instead of aborting the process.

use crate::error::{Error, Result};

/// What is assumed where the system does not say how much memory is free.
const FALLBACK_BYTES: u64 = 4 << 30;

/// The environment variable that sets the memory a request may take, in megabytes.
pub const MEMORY_LIMIT_VARIABLE: &str = "SHADINGMAP_MEMORY_LIMIT_MB";

/// Bytes this process may plan to allocate: `SHADINGMAP_MEMORY_LIMIT_MB` where set (a limit
/// that does not parse is an error, not ignored), otherwise the least of the memory the system
/// reports as available (Linux `MemAvailable`) and what the container's cgroup leaves
/// (`memory.max` less `memory.current`, or cgroup v1's `limit_in_bytes` less its usage),
/// otherwise 4 GiB.
pub fn available_bytes() -> Result<u64> {
    if let Ok(text) = std::env::var(MEMORY_LIMIT_VARIABLE) {
        return match text.trim().parse::<u64>() {
            Ok(megabytes) if megabytes > 0 => Ok(megabytes.saturating_mul(1 << 20)),
            _ => Err(Error::parameter(
                MEMORY_LIMIT_VARIABLE,
                format!("{text:?}"),
                "a whole number of megabytes above 0 (or unset, to use what the system has)",
            )),
        };
    }
    let system = system_available_bytes();
    Ok(match (system, cgroup_available_bytes()) {
        (Some(system), Some(cgroup)) => system.min(cgroup),
        (system, cgroup) => system.or(cgroup).unwrap_or(FALLBACK_BYTES),
    })
}

fn system_available_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kilobytes = text
        .lines()
        .find_map(|line| line.strip_prefix("MemAvailable:"))?
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse::<u64>()
        .ok()?;
    Some(kilobytes.saturating_mul(1024))
}

/// What this process's memory cgroup still allows, where it has a limit.
fn cgroup_available_bytes() -> Option<u64> {
    let membership = std::fs::read_to_string("/proc/self/cgroup").ok()?;
    let read_number = |path: &str| -> Option<u64> {
        std::fs::read_to_string(path)
            .ok()?
            .trim()
            .parse::<u64>()
            .ok()
    };
    // cgroup v2 ("0::/path"), then v1 ("N:memory:/path"); inside a container the mount often
    // shows the cgroup's own files at the root, so both places are tried.
    let mut candidates = Vec::new();
    for line in membership.lines() {
        let mut fields = line.splitn(3, ':');
        let (_, controllers, path) = (fields.next()?, fields.next()?, fields.next()?);
        if controllers.is_empty() {
            for root in [format!("/sys/fs/cgroup{path}"), "/sys/fs/cgroup".into()] {
                candidates.push((
                    format!("{root}/memory.max"),
                    format!("{root}/memory.current"),
                ));
            }
        } else if controllers.split(',').any(|c| c == "memory") {
            for root in [
                format!("/sys/fs/cgroup/memory{path}"),
                "/sys/fs/cgroup/memory".into(),
            ] {
                candidates.push((
                    format!("{root}/memory.limit_in_bytes"),
                    format!("{root}/memory.usage_in_bytes"),
                ));
            }
        }
    }
    candidates.iter().find_map(|(limit, usage)| {
        // "max" (v2) does not parse: no limit there. v1 says "no limit" with a huge number.
        let limit = read_number(limit).filter(|&limit| limit < 1 << 60)?;
        // The usage counts the page cache; its inactive part is given back on demand.
        let stat = std::path::Path::new(usage).with_file_name("memory.stat");
        let reclaimable = std::fs::read_to_string(stat)
            .ok()
            .and_then(|text| {
                text.lines().find_map(|line| {
                    let (key, value) = line.split_once(' ')?;
                    matches!(key, "inactive_file" | "total_inactive_file")
                        .then(|| value.trim().parse::<u64>().ok())
                        .flatten()
                })
            })
            .unwrap_or(0);
        let used = read_number(usage).unwrap_or(0).saturating_sub(reclaimable);
        Some(limit.saturating_sub(used))
    })
}

/// Refuses `what` when it would need more than [`available_bytes`]. `bytes` is computed by the
/// caller with saturating arithmetic, so an absurd size cannot overflow into a small one.
pub fn check_fits(what: impl std::fmt::Display, bytes: u64) -> Result<()> {
    let available = available_bytes()?;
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
