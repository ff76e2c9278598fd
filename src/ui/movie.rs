//! The movie section: keyframes from the current view, their times, order and easing, a
//! preview, and the path file.

use crate::interact::ViewerCommand;
use crate::movie::Easing;
use crate::movie::preview::MovieDraft;
use crate::occlusion::OcclusionSettings;
use crate::playback::Playback;
use crate::scene::Molecule;
use bevy::prelude::*;
use bevy_egui::egui;

pub fn movie_section(
    ui: &mut egui::Ui,
    draft: &mut ResMut<MovieDraft>,
    molecule: Option<&Molecule>,
    playback: Option<&Playback>,
    occlusion: OcclusionSettings,
    commands: &mut MessageWriter<ViewerCommand>,
) {
    ui.collapsing(format!("movie ({} keyframes)", draft.path.keyframes.len()), |ui| {
        ui.horizontal(|ui| {
            if ui.button("add keyframe (K)").clicked() {
                commands.write(ViewerCommand::AddKeyframe);
            }
            let previewing = draft.preview.is_some_and(|(_, playing)| playing);
            if ui.button(if previewing { "stop" } else { "▶ preview" }).clicked() {
                draft.preview = if previewing { None } else { Some((0.0, true)) };
            }
        });
        let mut edit: Option<(usize, Edit)> = None;
        egui::Grid::new("keyframes").striped(true).show(ui, |ui| {
            for (i, key) in draft.path.keyframes.iter().enumerate() {
                ui.label(format!("{}", i + 1));
                let mut time = key.time;
                if ui.add(egui::DragValue::new(&mut time).speed(0.05).range(0.0..=3600.0).suffix(" s")).changed() {
                    edit = Some((i, Edit::Time(time)));
                }
                let mut easing = key.easing;
                egui::ComboBox::from_id_salt(("easing", i)).width(70.0).selected_text(format!("{easing:?}")).show_ui(
                    ui,
                    |ui| {
                        for option in [Easing::Smooth, Easing::EaseInOut, Easing::Linear] {
                            ui.selectable_value(&mut easing, option, format!("{option:?}"));
                        }
                    },
                );
                if easing != key.easing {
                    edit = Some((i, Edit::Easing(easing)));
                }
                for (label, action) in
                    [("go", Edit::Go), ("up", Edit::Up), ("down", Edit::Down), ("delete", Edit::Delete)]
                {
                    if ui.small_button(label).clicked() {
                        edit = Some((i, action));
                    }
                }
                ui.end_row();
            }
        });
        if let Some((i, action)) = edit {
            apply(draft, i, action);
        }
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut draft.file).desired_width(120.0));
            if ui.button("save").clicked() {
                draft.save(molecule, playback, occlusion);
            }
            if ui.button("load").clicked() {
                draft.load();
            }
        });
        if let Some(message) = &draft.message {
            ui.small(message);
        }
        ui.small("record it: molfocus record FILE.ron -o movie.mp4");
    });
}

enum Edit {
    Time(f32),
    Easing(Easing),
    Go,
    Up,
    Down,
    Delete,
}

fn apply(draft: &mut MovieDraft, i: usize, edit: Edit) {
    let keys = &mut draft.path.keyframes;
    match edit {
        Edit::Time(t) => keys[i].time = t,
        Edit::Easing(e) => keys[i].easing = e,
        Edit::Go => draft.preview = Some((keys[i].time, false)),
        // Moving a keyframe swaps it with its neighbour and keeps the times where they were.
        Edit::Up | Edit::Down => {
            let j = if matches!(edit, Edit::Up) { i.checked_sub(1) } else { Some(i + 1).filter(|&j| j < keys.len()) };
            if let Some(j) = j {
                let (ti, tj) = (keys[i].time, keys[j].time);
                keys.swap(i, j);
                (keys[i].time, keys[j].time) = (ti, tj);
            }
        }
        Edit::Delete => {
            keys.remove(i);
        }
    }
}
