//! The play head: a position in frames that advances at a speed in frames per second and
//! loops, bounces or stops at the ends; and the pair of frames (with a blend weight) it shows.
//! Plain Rust.

/// What happens at the last frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PlayMode {
    /// Back to the first frame (the last frame blends into the first with interpolation).
    #[default]
    Loop,
    /// Turn around at either end.
    Bounce,
    /// Stop at the end.
    Once,
}

impl PlayMode {
    /// Every mode with its name in the panel.
    pub const ALL: [(&'static str, PlayMode); 3] =
        [("loop", PlayMode::Loop), ("bounce", PlayMode::Bounce), ("once", PlayMode::Once)];
}

/// Where playback is in the trajectory and which way it moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlayHead {
    /// Position in frames: frame `floor(position)` blended towards the next.
    pub position: f64,
    /// +1 forwards, -1 backwards (bounce).
    pub direction: f64,
}

impl Default for PlayHead {
    fn default() -> Self {
        Self { position: 0.0, direction: 1.0 }
    }
}

impl PlayHead {
    /// Moves by `frames` (frames per second times seconds) along the current direction.
    /// Returns false when a `Once` head reached the end and playback should stop.
    pub fn advance(&mut self, frames: f64, frame_count: usize, mode: PlayMode) -> bool {
        let last = frame_count.saturating_sub(1) as f64;
        if last == 0.0 {
            self.position = 0.0;
            return false;
        }
        let mut p = self.position + frames * self.direction;
        let keep_playing = match mode {
            PlayMode::Loop => {
                p = p.rem_euclid(frame_count as f64);
                true
            }
            PlayMode::Bounce => {
                // Unfold the back-and-forth into one line of period 2 * last: forwards on its
                // first half, backwards on its second. A long step may cross both ends.
                let period = 2.0 * last;
                let unfolded = if self.direction > 0.0 { self.position } else { period - self.position };
                let u = (unfolded + frames).rem_euclid(period);
                (p, self.direction) = if u <= last { (u, 1.0) } else { (period - u, -1.0) };
                true
            }
            PlayMode::Once => {
                let end = if self.direction > 0.0 { last } else { 0.0 };
                let past = if self.direction > 0.0 { p >= last } else { p <= 0.0 };
                if past {
                    p = end;
                }
                !past
            }
        };
        self.position = p;
        keep_playing
    }

    /// `by` frames from the frame on screen (wrapping in `Loop`).
    pub fn step(&mut self, by: i64, frame_count: usize, mode: PlayMode) {
        let n = frame_count.max(1) as i64;
        let target = self.position.floor() as i64 + by;
        self.position = match mode {
            PlayMode::Loop => target.rem_euclid(n),
            _ => target.clamp(0, n - 1),
        } as f64;
    }

    /// The frames to show and the weight of the second: `(a, b, t)` shows `a + t (b - a)`.
    pub fn frames(&self, frame_count: usize, mode: PlayMode, interpolate: bool) -> (usize, usize, f32) {
        let n = frame_count.max(1);
        let a = (self.position.floor().max(0.0) as usize).min(n - 1);
        let t = (self.position - a as f64).clamp(0.0, 1.0) as f32;
        let b = match mode {
            PlayMode::Loop => (a + 1) % n,
            _ => (a + 1).min(n - 1),
        };
        if !interpolate || t == 0.0 || a == b { (a, a, 0.0) } else { (a, b, t) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loop_wraps_and_blends_the_last_frame_into_the_first() {
        let mut head = PlayHead::default();
        assert!(head.advance(9.5, 10, PlayMode::Loop));
        assert_eq!(head.frames(10, PlayMode::Loop, true), (9, 0, 0.5));
        assert_eq!(head.frames(10, PlayMode::Loop, false), (9, 9, 0.0));
        head.advance(1.0, 10, PlayMode::Loop);
        assert!((head.position - 0.5).abs() < 1e-9);
    }

    #[test]
    fn bounce_turns_around_at_both_ends() {
        let mut head = PlayHead::default();
        head.advance(11.0, 10, PlayMode::Bounce);
        assert_eq!((head.position, head.direction), (7.0, -1.0));
        head.advance(8.0, 10, PlayMode::Bounce);
        assert_eq!((head.position, head.direction), (1.0, 1.0));
        // A step longer than the whole trajectory still lands inside it.
        head.advance(40.5, 10, PlayMode::Bounce);
        assert!((0.0..=9.0).contains(&head.position));
    }

    #[test]
    fn once_stops_at_the_end() {
        let mut head = PlayHead::default();
        assert!(head.advance(5.0, 10, PlayMode::Once));
        assert!(!head.advance(5.0, 10, PlayMode::Once));
        assert_eq!(head.position, 9.0);
        assert_eq!(head.frames(10, PlayMode::Once, true), (9, 9, 0.0));
    }

    #[test]
    fn steps_wrap_in_loop_and_clamp_otherwise() {
        let mut head = PlayHead { position: 9.4, direction: 1.0 };
        head.step(1, 10, PlayMode::Loop);
        assert_eq!(head.position, 0.0);
        head.step(-1, 10, PlayMode::Once);
        assert_eq!(head.position, 0.0);
        head.step(3, 10, PlayMode::Bounce);
        assert_eq!(head.position, 3.0);
        // From between frames, a step goes to the neighbour of the frame on screen.
        let mut between = PlayHead { position: 5.7, direction: 1.0 };
        between.step(-1, 10, PlayMode::Loop);
        assert_eq!(between.position, 4.0);
        let mut single = PlayHead::default();
        assert!(!single.advance(3.0, 1, PlayMode::Loop));
        assert_eq!(single.frames(1, PlayMode::Loop, true), (0, 0, 0.0));
    }
}
