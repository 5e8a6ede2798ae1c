//! Periodic orbits by shooting (being written).
