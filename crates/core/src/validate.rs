//! The hull validator (stub: being written).
