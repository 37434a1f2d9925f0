//! The memory a reduction will need, estimated from its FE size before the work starts, and
//! checked against what the machine has.
//!
//! The estimate is the measured peak of the reduction per FE node (Hex20 bars of 11 061 and
//! 25 013 nodes: 84 kB per node, dominated by the sparse Cholesky factors and the Lanczos
//! blocks; docs/performance_offline.md), rounded up to 100 kB. The limit is the machine's
//! available memory (`MemAvailable` of /proc/meminfo), or `THERMOFLEX_MEMORY_LIMIT` when set
//! (bytes, or with a suffix k, M, G: "8G"), e.g. for a share of a cluster node. A reduction
//! over the limit is refused before it starts, with the estimate; [`allow_over_budget`]
//! (the commands' `--force`) lets it go on anyway.

use std::sync::atomic::{AtomicBool, Ordering};

/// Bytes of reduction memory per FE node (see the module docs).
pub const BYTES_PER_NODE: f64 = 1e5;

static OVER_BUDGET_ALLOWED: AtomicBool = AtomicBool::new(false);

/// Let reductions go on past the memory limit (the commands' `--force`).
pub fn allow_over_budget(allowed: bool) {
    OVER_BUDGET_ALLOWED.store(allowed, Ordering::SeqCst);
}

/// The estimated peak memory of reducing a model of `nodes` FE nodes, bytes.
pub fn estimated_bytes(nodes: usize) -> f64 {
    BYTES_PER_NODE * nodes as f64
}

/// The memory a reduction may use, bytes, and where the figure comes from; `None` when
/// neither the environment nor the system says.
pub fn memory_limit() -> Result<Option<(f64, &'static str)>, String> {
    if let Ok(text) = std::env::var("THERMOFLEX_MEMORY_LIMIT") {
        return parse_bytes(&text)
            .map(|b| Some((b, "THERMOFLEX_MEMORY_LIMIT")))
            .ok_or_else(|| format!("THERMOFLEX_MEMORY_LIMIT = `{text}`: expected bytes, e.g. 8000000000 or 8G"));
    }
    let available = std::fs::read_to_string("/proc/meminfo").ok().and_then(|t| {
        let line = t.lines().find(|l| l.starts_with("MemAvailable:"))?;
        let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kb * 1024.0)
    });
    Ok(available.map(|b| (b, "the machine's available memory")))
}

/// Refuse a reduction of `nodes` FE nodes whose estimated memory passes the limit (unless
/// [`allow_over_budget`]); the message gives both figures and the way on.
pub fn check(nodes: usize) -> Result<(), String> {
    if OVER_BUDGET_ALLOWED.load(Ordering::SeqCst) {
        return Ok(());
    }
    let need = estimated_bytes(nodes);
    match memory_limit()? {
        Some((limit, what)) if need > limit => Err(format!(
            "the reduction of {nodes} nodes ({} dofs) needs about {} of memory, more than {what} ({}): use a coarser \
             mesh, or --force to try anyway",
            4 * nodes,
            gigabytes(need),
            gigabytes(limit)
        )),
        _ => Ok(()),
    }
}

fn gigabytes(bytes: f64) -> String {
    format!("{:.2} GB", bytes / 1e9)
}

/// "8G", "512M", "64k" or plain bytes.
fn parse_bytes(text: &str) -> Option<f64> {
    let t = text.trim();
    let (number, scale) = match t.char_indices().last()? {
        (i, 'k' | 'K') => (&t[..i], 1e3),
        (i, 'm' | 'M') => (&t[..i], 1e6),
        (i, 'g' | 'G') => (&t[..i], 1e9),
        _ => (t, 1.0),
    };
    let v: f64 = number.trim().parse().ok()?;
    (v.is_finite() && v > 0.0).then_some(v * scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_and_without_suffix() {
        assert_eq!(parse_bytes("8G"), Some(8e9));
        assert_eq!(parse_bytes(" 512M "), Some(5.12e8));
        assert_eq!(parse_bytes("1000"), Some(1e3));
        assert_eq!(parse_bytes("-1G"), None);
        assert_eq!(parse_bytes("lots"), None);
        assert_eq!(parse_bytes(""), None);
    }
}
