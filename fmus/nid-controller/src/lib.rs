//! Placeholder until the FMI layer lands.
