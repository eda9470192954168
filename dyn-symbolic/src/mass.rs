//! Mass distributions (placeholder).
