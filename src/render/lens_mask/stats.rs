//! What a lens-mask view counted (fragments, the longest list, what a full pool lost), read
//! back from the GPU a frame late and published to the main world for the window's readout.

use super::gpu::GpuLensMaskCounters;
use super::{LensMask, LensMaskBudget};
use crate::render::capture::{CaptureView, FrameReports, LensMaskStats};
use bevy::prelude::*;
use bevy::render::render_resource::*;
use bevy::render::sync_world::MainEntity;
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};

/// The latest [`LensMaskStats`] of each lens-mask camera (main-world entity), shared by both
/// worlds; [`publish_lens_mask_readouts`] puts them on the cameras.
#[derive(Resource, Clone, Default)]
pub struct LensMaskReports(Arc<Mutex<Vec<(Entity, LensMaskStats)>>>);

impl LensMaskReports {
    fn publish(&self, camera: Entity, stats: LensMaskStats) {
        let mut reports = self.0.lock().unwrap_or_else(|e| e.into_inner());
        reports.retain(|(c, _)| *c != camera);
        reports.push((camera, stats));
    }
}

/// On a lens-mask camera: what its last read-back frame counted (the window shows it).
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct LensMaskReadout(pub LensMaskStats);

/// Hands the read-back counters of each lens-mask view to the main world.
pub fn publish_lens_mask_readouts(
    mut commands: Commands,
    reports: Res<LensMaskReports>,
    cameras: Query<(Entity, Option<&LensMaskReadout>)>,
) {
    let reports = std::mem::take(&mut *reports.0.lock().unwrap_or_else(|e| e.into_inner()));
    for (camera, stats) in reports {
        if let Ok((entity, current)) = cameras.get(camera)
            && current != Some(&LensMaskReadout(stats))
        {
            commands.entity(entity).insert(LensMaskReadout(stats));
        }
    }
}

/// The counters buffer's size.
pub(super) const COUNTER_BYTES: u64 = size_of::<GpuLensMaskCounters>() as u64;

impl From<GpuLensMaskCounters> for LensMaskStats {
    fn from(c: GpuLensMaskCounters) -> Self {
        LensMaskStats {
            degraded_pixels: c.degraded_pixels,
            lost_fragments: c.lost_fragments,
            fragments: c.fragments,
            longest_list: c.longest_list,
        }
    }
}

// The states of `LensMask::readback`: the buffer is free, holds a frame's counters, is being
// mapped, or is mapped. Counters are copied only into a free buffer, never into a mapped one.
pub(super) const READBACK_IDLE: u8 = 0;
pub(super) const READBACK_COPIED: u8 = 1;
const READBACK_MAPPING: u8 = 2;
const READBACK_MAPPED: u8 = 3;

impl LensMask {
    /// Starts mapping the counters of the frame just submitted, if a copy was made.
    pub(crate) fn request_stats(&self) {
        if self
            .readback
            .compare_exchange(READBACK_COPIED, READBACK_MAPPING, Ordering::AcqRel, Ordering::Acquire)
            .is_ok()
        {
            let state = self.readback.clone();
            self.stats_readback.slice(..).map_async(MapMode::Read, move |result| {
                // A failed map (device lost) leaves the view without statistics, never stuck.
                state.store(if result.is_ok() { READBACK_MAPPED } else { READBACK_IDLE }, Ordering::Release);
            });
        }
    }

    /// The counters, once mapped; grows the pool of a view without a set budget that lost
    /// fragments, and publishes them for the camera.
    pub(crate) fn take_stats(&self, reports: &LensMaskReports, camera: &MainEntity) -> Option<LensMaskStats> {
        if self.readback.load(Ordering::Acquire) != READBACK_MAPPED {
            return None;
        }
        let data = self.stats_readback.slice(..).get_mapped_range();
        let stats = LensMaskStats::from(bytemuck::pod_read_unaligned::<GpuLensMaskCounters>(&data));
        drop(data);
        self.stats_readback.unmap();
        self.readback.store(READBACK_IDLE, Ordering::Release);
        if stats.lost_fragments > 0 && !self.budget_set {
            let grown = self.grown_budget.load(Ordering::Relaxed);
            self.grown_budget.store((grown * 2).min(LensMaskBudget::MAX_GROWN), Ordering::Relaxed);
        }
        reports.publish(camera.id(), stats);
        Some(stats)
    }
}

/// Starts mapping a captured view's counters with its frame, to be read in the same frame.
pub fn request_captured_stats(views: Query<&LensMask, With<CaptureView>>) {
    for mask in &views {
        mask.request_stats();
    }
}

/// Puts a captured view's counters, mapped with its frame, into the frame's reports.
pub fn collect_captured_stats(
    mut views: Query<(&LensMask, &MainEntity, &mut FrameReports)>,
    reports: Res<LensMaskReports>,
) {
    for (mask, camera, mut frame) in &mut views {
        frame.lens_mask = mask.take_stats(&reports, camera);
    }
}

/// Reads back the counters of views no capture waits for, a frame or more late.
pub fn read_lens_mask_stats(
    views: Query<(&LensMask, &MainEntity), Without<CaptureView>>,
    reports: Res<LensMaskReports>,
) {
    for (mask, camera) in &views {
        mask.take_stats(&reports, camera);
        mask.request_stats();
    }
}
