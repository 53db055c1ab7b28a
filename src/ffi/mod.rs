//! C ABI (placeholder while the core lands).
