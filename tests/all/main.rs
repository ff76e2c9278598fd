//! The one integration-test binary (each file in tests/ would link Bevy again).

mod cli;
mod depth_of_field;
mod rendering;
mod structures;
mod support;
