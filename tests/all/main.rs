//! The one integration-test binary (each file in tests/ would link Bevy again).

mod annotations;
mod antialiasing;
mod bonds;
mod cartoon;
mod cli;
mod depth_of_field;
mod fuzz;
mod movies;
mod occlusion;
mod outlines;
mod periodic;
mod rendering;
mod secondary;
mod selections;
mod structures;
mod support;
mod surfaces;
mod trajectories;
mod window;
