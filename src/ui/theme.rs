//! The colours the panels share.

use bevy_egui::egui;

/// Text that reports a problem (a selection that does not read, a file that does not load).
pub const ERROR_COLOR: egui::Color32 = egui::Color32::from_rgb(255, 110, 100);
