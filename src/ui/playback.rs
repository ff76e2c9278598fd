//! Trajectory controls: play / pause, step, first / last, a scrub slider, speed, what happens
//! at the end, interpolation, and the frame and time shown.

use crate::interact::ViewerCommand;
use crate::playback::{PlayMode, Playback};
use bevy::prelude::*;
use bevy_egui::egui;

pub fn playback_section(
    ui: &mut egui::Ui,
    playback: &mut ResMut<Playback>,
    commands: &mut MessageWriter<ViewerCommand>,
) {
    let n = playback.frame_count;
    let name = playback.path.file_name().map_or_else(String::new, |f| f.to_string_lossy().into_owned());
    ui.label(egui::RichText::new(format!("{name} · {n} frames")).strong());
    let (a, b, t) = playback.shown.unwrap_or((0, 0, 0.0));
    let time = playback.time_ps.map_or_else(String::new, |ps| format!(" · t = {ps:.1} ps"));
    let blend = if a != b { format!(" (+{:.0}% of {})", t * 100.0, b + 1) } else { String::new() };
    ui.label(format!("frame {} / {n}{blend}{time}", a + 1));
    ui.horizontal(|ui| {
        let play = if playback.playing { "⏸ pause" } else { "▶ play" };
        for (label, command) in [
            ("⏮", ViewerCommand::FirstFrame),
            ("◀", ViewerCommand::StepBack),
            (play, ViewerCommand::PlayPause),
            ("▶|", ViewerCommand::StepForward),
            ("⏭", ViewerCommand::LastFrame),
        ] {
            if ui.button(label).clicked() {
                commands.write(command);
            }
        }
    });
    let mut frame = playback.head.position as f32 + 1.0;
    let scrubbed = ui.add(
        egui::Slider::new(&mut frame, 1.0..=n.max(1) as f32)
            .step_by(if playback.interpolate { 0.0 } else { 1.0 })
            .text("frame"),
    );
    if scrubbed.changed() {
        playback.head.position = (frame as f64 - 1.0).clamp(0.0, n.saturating_sub(1) as f64);
    }
    let mut fps = playback.frames_per_second;
    ui.add(egui::Slider::new(&mut fps, 0.1..=120.0).logarithmic(true).suffix(" frames/s").text("speed"));
    let mut mode = playback.mode;
    let mut interpolate = playback.interpolate;
    ui.horizontal(|ui| {
        for (label, value) in PlayMode::ALL {
            ui.selectable_value(&mut mode, value, label);
        }
        ui.checkbox(&mut interpolate, "interpolate");
    });
    if (fps, mode, interpolate) != (playback.frames_per_second, playback.mode, playback.interpolate) {
        (playback.frames_per_second, playback.mode, playback.interpolate) = (fps, mode, interpolate);
    }
    let problems = playback.warnings.len() + playback.errors.len();
    if problems > 0 {
        ui.collapsing(format!("{problems} trajectory problem(s)"), |ui| {
            for line in playback.warnings.iter().chain(&playback.errors) {
                ui.colored_label(super::theme::ERROR_COLOR, line);
            }
        });
    }
}
