//! How much memory a run may use, and what a scene of a given size needs: so that a scene too
//! large for the machine is refused with the estimate before anything is allocated, rather
//! than aborting on a failed allocation; and the process's peak resident memory, which the
//! benchmarks and the reports measure.

use std::sync::OnceLock;

/// Memory a run needs per element [bytes]: elements, beams (about 3–4 per element),
/// per-beam loads, adjacency, the snapshot and the packing's and Delaunay's working arrays.
/// Measured peaks on the 2-core machine: 2.5 KiB per element for `check` of a 70 518-element
/// packed box, 3.5 KiB for `bench` at 10⁶ elements; 4 KiB leaves a margin. Static solves need
/// their factor on top (checked when it is known, after the symbolic analysis).
pub const BYTES_PER_ELEMENT: f64 = 4096.0;

/// Memory a run needs per beam [bytes]: its stiffness, rest frames, release factor, contact
/// flag, end indices, its slot of loads and its adjacency entries (about 0.5 KiB; the margin
/// covers the static solver's pattern).
pub const BYTES_PER_BEAM: f64 = 1024.0;

static LIMIT: OnceLock<f64> = OnceLock::new();

/// Sets the memory limit [bytes] for the rest of the process (the command line's
/// `--memory-limit`); only the first call counts.
pub fn set_limit(bytes: f64) {
    let _ = LIMIT.set(bytes);
}

/// The memory limit [bytes] and where it came from: the one set, else the machine's physical
/// memory (`MemTotal` in /proc/meminfo); None where neither is known.
pub fn limit() -> Option<(f64, &'static str)> {
    if let Some(&l) = LIMIT.get() {
        return Some((l, "--memory-limit"));
    }
    machine_memory().map(|m| (m, "this machine's memory; raise it with --memory-limit GIB"))
}

/// Physical memory of this machine [bytes], from /proc/meminfo.
pub fn machine_memory() -> Option<f64> {
    static TOTAL: OnceLock<Option<f64>> = OnceLock::new();
    *TOTAL.get_or_init(|| {
        let text = std::fs::read_to_string("/proc/meminfo").ok()?;
        parse_mem_total(&text)
    })
}

/// `MemTotal` of a /proc/meminfo text [bytes].
fn parse_mem_total(text: &str) -> Option<f64> {
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// Bytes as GiB [GiB].
pub fn gib(bytes: f64) -> f64 {
    bytes / 1073741824.0
}

/// A size in GiB to read: three significant digits, in powers of ten when large.
fn show(x: f64) -> String {
    if x >= 1e4 {
        format!("{x:.3e}")
    } else {
        format!("{x:.3}")
    }
}

/// More memory asked for than the limit allows: what, how much and the limit.
#[derive(Clone, Debug, PartialEq)]
pub struct OverLimit {
    /// what needs the memory
    pub what: String,
    /// the estimate [bytes]
    pub needed: f64,
    /// the limit [bytes]
    pub limit: f64,
    /// where the limit comes from
    pub origin: &'static str,
}

impl std::fmt::Display for OverLimit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: about {} GiB needed; the memory limit is {} GiB ({})",
            self.what,
            show(gib(self.needed)),
            show(gib(self.limit)),
            self.origin
        )
    }
}

impl std::error::Error for OverLimit {}

impl From<OverLimit> for crate::Error {
    fn from(e: OverLimit) -> Self {
        crate::Error::Input(e.to_string())
    }
}

/// Refuses `needed` bytes for `what` when they exceed the limit, naming both.
pub fn check(what: &str, needed: f64) -> Result<(), OverLimit> {
    match limit() {
        Some((l, source)) if needed > l || !needed.is_finite() => Err(OverLimit {
            what: what.to_string(),
            needed,
            limit: l,
            origin: source,
        }),
        _ => Ok(()),
    }
}

/// Refuses a run of about `elements` elements that would not fit in the limit.
pub fn check_elements(elements: f64) -> Result<(), OverLimit> {
    check(
        &format!(
            "about {elements:.3e} elements ({:.0} KiB each)",
            BYTES_PER_ELEMENT / 1024.0
        ),
        elements * BYTES_PER_ELEMENT,
    )
}

/// The process's peak resident set size (`VmHWM`) [bytes], where /proc tells it.
pub fn peak() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Resets the process's peak resident set size to its present size (Linux ≥ 4.0: `5` into
/// `/proc/self/clear_refs`), so that [`peak`] measures what follows; false where it
/// cannot.
pub fn reset_peak() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_machine_memory_and_refuses_what_exceeds_the_limit() {
        let text = "MemTotal:       24554040 kB\nMemFree:         1000 kB\n";
        assert_eq!(parse_mem_total(text), Some(24554040.0 * 1024.0));
        assert_eq!(parse_mem_total("nothing"), None);
        // 1e12 elements need about 3.7 PiB: more than any limit here.
        let e = check_elements(1e12).unwrap_err().to_string();
        assert!(
            e.contains("about 1.000e12 elements (4 KiB each): about 3.815e6 GiB needed"),
            "{e}"
        );
        assert!(check_elements(1e3).is_ok());
    }

    #[test]
    fn the_peak_memory_resets_to_the_present_size() {
        if !reset_peak() {
            return; // not Linux: nothing to reset, and the reports say "by then"
        }
        let big = vec![1u8; 512 << 20];
        std::hint::black_box(&big);
        drop(big);
        let high = peak().expect("VmHWM where clear_refs works");
        assert!(reset_peak());
        let low = peak().unwrap();
        assert!(
            low + (256 << 20) < high,
            "peak {low} B after the reset, {high} B before"
        );
    }
}
