//! The depth-of-field modes a camera can be in, and their lens-sample limits. Plain Rust, so
//! that camera paths and command lines name modes without the renderer.

/// How depth of field is drawn. The command line names the modes as `ALL` does (clap's
/// kebab-case of the variants; a test ties the two).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize, clap::ValueEnum)]
pub enum DofMode {
    /// Pinhole camera: everything sharp.
    #[default]
    Off,
    /// Coverage-based opacity (Kottravel et al. 2015): one draw of every atom.
    Coverage,
    /// Accumulation over lens samples: the physically correct ground truth.
    Reference,
    /// Exact lens samples from the enlarged impostors: equals the reference with the same
    /// samples (`lens_mask`).
    LensMask,
    /// Bevy's image-based Gaussian blur (the baseline).
    BevyGaussian,
    /// Bevy's image-based hexagonal bokeh (the baseline).
    BevyBokeh,
}

impl DofMode {
    /// Every mode with its command-line name.
    pub const ALL: [(&'static str, DofMode); 6] = [
        ("off", DofMode::Off),
        ("coverage", DofMode::Coverage),
        ("reference", DofMode::Reference),
        ("lens-mask", DofMode::LensMask),
        ("bevy-gaussian", DofMode::BevyGaussian),
        ("bevy-bokeh", DofMode::BevyBokeh),
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        Self::ALL.iter().find(|(_, m)| *m == self).map_or("off", |(n, _)| n)
    }

    /// Lens samples when none are asked for: the reference converges, lens-mask equals the
    /// reference with its samples at a fraction of the cost.
    pub fn default_samples(self) -> u32 {
        match self {
            DofMode::LensMask => 64,
            _ => 256,
        }
    }

    /// The most lens samples the mode takes.
    pub fn max_samples(self) -> u32 {
        match self {
            DofMode::LensMask => MAX_LENS_MASK_SAMPLES,
            _ => MAX_SAMPLES,
        }
    }
}

/// The most lens samples the lens-mask mode takes: its masks are `MAX_LENS_MASK_SAMPLES / 32`
/// words (shaders get both as the shader defs `LENS_MASK_MAX_SAMPLES` and `LENS_MASK_MAX_WORDS`,
/// src/render/shaders.rs).
pub const MAX_LENS_MASK_SAMPLES: u32 = 256;

/// The most lens samples the reference accepts.
pub const MAX_SAMPLES: u32 = 65536;

const _: () = assert!(MAX_LENS_MASK_SAMPLES.is_multiple_of(32));

#[cfg(test)]
mod tests {
    use super::*;
    use clap::ValueEnum;

    #[test]
    fn the_command_line_names_modes_as_the_panel_does() {
        let derived: Vec<String> =
            DofMode::value_variants().iter().map(|m| m.to_possible_value().unwrap().get_name().to_string()).collect();
        let listed: Vec<&str> = DofMode::ALL.iter().map(|(name, _)| *name).collect();
        assert_eq!(derived, listed);
        for (name, mode) in DofMode::ALL {
            assert_eq!(DofMode::from_str(name, false), Ok(mode));
        }
    }
}
