//! The process's resident memory, as Linux reports it, for the suites' peak-memory columns.

/// Resets the process's peak resident memory to its current size (Linux 4.0 and later).
pub fn reset_peak_memory() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// The process's peak resident memory since the last reset, where the system tells it.
pub fn peak_memory() -> Option<u64> {
    status_kilobytes("VmHWM:").map(|kilobytes| kilobytes * 1024)
}

/// Hands the allocator's free memory back to the system, so the resident memory is what is
/// live: a row's peak is then measured from what it starts with, not from what earlier rows
/// freed and the allocator kept.
pub fn release_free_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: malloc_trim only returns free heap pages to the system; it has no preconditions.
    unsafe {
        libc::malloc_trim(0);
    }
}

/// The process's resident memory now.
pub fn resident_memory() -> Option<u64> {
    status_kilobytes("VmRSS:").map(|kilobytes| kilobytes * 1024)
}

/// A byte count in whole megabytes for the suites' tables, or `missing` where the system did
/// not tell it.
pub fn megabytes(bytes: Option<u64>, missing: &str) -> String {
    bytes.map_or_else(|| missing.into(), |b| format!("{:.0}", b as f64 / 1e6))
}

fn status_kilobytes(field: &str) -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find_map(|l| l.strip_prefix(field))?;
    line.trim().trim_end_matches("kB").trim().parse().ok()
}
