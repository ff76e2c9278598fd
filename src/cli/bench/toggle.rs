//! What switching on a feature of the look costs each mode: the frame time of the sharp frame,
//! coverage, lens-mask and the reference without and with it, in the standard views, lit and
//! flat, drawn in turn so that the ratios hold while the machine's speed drifts (`bench
//! occlusion`, `bench outlines`).

use super::data;
use super::suite::{STANDARD_EYE, STANDARD_TARGET, STANDARD_VIEWS, device_name, reference, settings};
use crate::cli::stats::{median, ms};
use crate::headless::HeadlessRenderer;
use crate::optics::{Lens, LookAt};
use crate::render::{DofMode, Shading};
use crate::scene::Molecule;
use bevy::math::Vec3;
use std::error::Error;
use std::time::Duration;

/// Switches the feature off (false) or on (true) on a renderer.
pub type Switch<'a> = dyn FnMut(&mut HeadlessRenderer, bool) -> Result<(), Box<dyn Error>> + 'a;

/// Prints each mode's frame with and without `feature` (switched by `switch`) in the standard
/// views, and `note` under the table.
pub fn frame_costs(
    (width, height): (u32, u32),
    frames: usize,
    feature: &str,
    note: &str,
    switch: &mut Switch,
) -> Result<(), Box<dyn Error>> {
    let adk = Molecule::new("adk_open.pdb", data::load("adk_open.pdb")?);
    let mut renderer = HeadlessRenderer::new(width, height)?;
    renderer.set_molecule(adk);
    renderer.set_camera(&LookAt { eye: STANDARD_EYE, target: STANDARD_TARGET, up: Vec3::Y, fov_y_degrees: 40.0 })?;
    println!("frame times at {width}x{height} on {}, ms without / with {feature} (ratio)", device_name(&mut renderer));
    println!(
        "{:<9} {:<5} {:>20} {:>20} {:>20} {:>20}",
        "view", "light", "sharp", "coverage", "lens-mask 64", "reference 16"
    );
    for (view, aperture) in STANDARD_VIEWS {
        let lens = Lens { focus_distance: 120.0, aperture_radius: aperture };
        for shading in [Shading::Flat, Shading::Lit] {
            renderer.set_shading(shading);
            let mut cells = Vec::new();
            for (mode, samples) in
                [(DofMode::Off, 1), (DofMode::Coverage, 1), (DofMode::LensMask, 64), (DofMode::Reference, 16)]
            {
                let (off, with) = with_and_without(&mut renderer, switch, lens, (mode, samples), frames)?;
                cells.push(format!("{:.1} / {:.1} ({:.2})", ms(off), ms(with), with.as_secs_f64() / off.as_secs_f64()));
            }
            let light = if shading == Shading::Lit { "lit" } else { "flat" };
            println!("{view:<9} {light:<5} {:>20} {:>20} {:>20} {:>20}", cells[0], cells[1], cells[2], cells[3]);
        }
    }
    println!(
        "(medians of {frames} rounds drawing a frame without and one with {feature} in turn, so that the ratios hold while the machine's speed drifts; the reference accumulated over one frame, {} rounds; {note})",
        reference_rounds(frames)
    );
    Ok(())
}

/// The reference accumulates all its samples in a frame, a slow one on a CPU rasterizer.
fn reference_rounds(frames: usize) -> usize {
    frames.div_ceil(2)
}

/// Median frame times of one mode without and with the feature, drawn in turn. What the switch
/// changes reaches the render world before the timing starts.
fn with_and_without(
    renderer: &mut HeadlessRenderer,
    switch: &mut Switch,
    lens: Lens,
    (mode, samples): (DofMode, u32),
    frames: usize,
) -> Result<(Duration, Duration), Box<dyn Error>> {
    let mut times = [Vec::new(), Vec::new()];
    if mode == DofMode::Reference {
        for _ in 0..reference_rounds(frames) {
            for (on, times) in [false, true].into_iter().zip(&mut times) {
                switch(renderer, on)?;
                renderer.update_main_world();
                times.push(reference(renderer, lens, samples)?.0);
            }
        }
    } else {
        renderer.set_depth_of_field(settings(mode, lens, samples))?;
        renderer.render()?;
        renderer.set_benchmark_mode(true);
        for _ in 0..frames {
            for (on, times) in [false, true].into_iter().zip(&mut times) {
                switch(renderer, on)?;
                renderer.timed_frame();
                times.push(renderer.timed_frame());
            }
        }
        renderer.set_benchmark_mode(false);
    }
    let [off, with] = times.map(median);
    Ok((off, with))
}
