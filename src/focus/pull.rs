//! The focus pull: how the focal plane moves to a new distance, the way a focus puller turns
//! the ring: a critically damped spring, so it glides, never jumps, never overshoots when it
//! starts from rest, and keeps up smoothly with a target that moves (a residue during playback,
//! a camera being orbited). Plain Rust.

/// Distance to the target (Å) below which the pull snaps onto it.
const SNAP_ANGSTROM: f32 = 0.01;
/// Spring rate per pull duration: the remaining fraction after one duration is
/// (1 + 12) e^-12 = 8e-5, so pulls of up to about 125 Å arrive within the duration.
const RATE_PER_DURATION: f32 = 12.0;

/// A focus pull: the focus distance easing towards a target that may move while it does.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct FocusPull {
    /// Current focus distance, Å.
    pub value: f32,
    /// Å per second.
    pub velocity: f32,
}

impl FocusPull {
    /// A pull resting at `value`.
    pub fn at(value: f32) -> Self {
        Self { value, velocity: 0.0 }
    }

    /// Advances the pull by `dt` seconds towards `target`; `duration` (s) sets how long a pull
    /// takes (0: jump). Exact integration of the spring, so any frame rate gives the same path.
    pub fn step(&mut self, target: f32, dt: f32, duration: f32) -> f32 {
        if duration <= 0.0 || !target.is_finite() {
            *self = Self::at(if target.is_finite() { target } else { self.value });
            return self.value;
        }
        let omega = RATE_PER_DURATION / duration;
        let y = self.value - target;
        let decay = (-omega * dt).exp();
        let new_y = (y + (self.velocity + omega * y) * dt) * decay;
        let new_velocity = (self.velocity - omega * (self.velocity + omega * y) * dt) * decay;
        if new_y.abs() < SNAP_ANGSTROM && new_velocity.abs() < SNAP_ANGSTROM * omega {
            *self = Self::at(target);
        } else {
            *self = Self { value: target + new_y, velocity: new_velocity };
        }
        self.value
    }

    /// Whether the pull has arrived at `target`.
    pub fn settled(&self, target: f32) -> bool {
        self.value == target && self.velocity == 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pull_glides_monotonically_and_arrives_within_its_duration() {
        for (from, to) in [(100.0f32, 160.0f32), (160.0, 40.0), (120.0, 120.5)] {
            let mut pull = FocusPull::at(from);
            let (dt, duration) = (1.0 / 60.0, 0.5);
            let mut previous = from;
            let mut arrived_at = None;
            for frame in 1..=60 {
                let v = pull.step(to, dt, duration);
                assert!((v - previous) * (to - from) >= 0.0, "monotonic: {previous} -> {v}");
                assert!((v - from).abs() <= (to - from).abs() + 1e-4, "no overshoot: {v}");
                if arrived_at.is_none() && pull.settled(to) {
                    arrived_at = Some(frame as f32 * dt);
                }
                previous = v;
            }
            let t = arrived_at.expect("arrives");
            assert!(t <= duration + 1e-6, "{from} -> {to} took {t} s");
            // Not a jump: the first frame moves only a little of the way.
            let mut first = FocusPull::at(from);
            let v = first.step(to, dt, duration);
            assert!((v - from).abs() < 0.1 * (to - from).abs());
        }
    }

    #[test]
    fn frame_rate_does_not_change_the_path() {
        let (mut a, mut b) = (FocusPull::at(0.0), FocusPull::at(0.0));
        for _ in 0..10 {
            a.step(50.0, 0.01, 1.0);
        }
        b.step(50.0, 0.1, 1.0);
        assert!((a.value - b.value).abs() < 1e-3, "{} vs {}", a.value, b.value);
        let mut jump = FocusPull::at(3.0);
        assert_eq!(jump.step(9.0, 0.016, 0.0), 9.0);
    }
}
