//! The seeds' example systems, shared by the CLI and `cargo xtask reproduce`.

pub mod aileron;
pub mod duplex;
pub mod f100;
pub mod pitot;
