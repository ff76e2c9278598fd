//! `molfocus join FOLDER -o movie.mp4`: the movie from the shards `record --shard K/N -o FOLDER`
//! rendered, checked whole before anything is written (every shard there and finished, every
//! frame as its shard wrote it), then encoded as `record` encodes one movie: the same frames
//! through the same encoder settings.

use crate::movie::record::Sink;
use crate::movie::shard;
use clap::Args;
use std::error::Error;
use std::path::PathBuf;

/// `molfocus join`: a movie from the shards of `record --shard`.
#[derive(Args)]
pub struct JoinArgs {
    /// The folder the shards were rendered into.
    pub folder: PathBuf,
    /// Output: a .mp4 or .gif file, or a PNG pattern such as frames/%05d.png.
    #[arg(short, long, value_name = "OUT")]
    pub output: String,
}

/// Checks the shards, writes the movie and says so.
pub fn run(args: JoinArgs) -> Result<(), Box<dyn Error>> {
    let checked = write_movie(&args)?;
    println!(
        "joined {} frames ({}x{}, {} fps) from {} into {}",
        checked.frames.len(),
        checked.width,
        checked.height,
        checked.fps,
        args.folder.display(),
        args.output
    );
    Ok(())
}

/// Checks the shards and writes the movie; a movie that cannot be finished leaves nothing under
/// its name.
pub fn write_movie(args: &JoinArgs) -> Result<shard::Checked, Box<dyn Error>> {
    let checked = shard::check(&args.folder)?;
    let mut sink = Sink::open(&args.output, checked.width, checked.height, checked.fps)?;
    let written = (|| -> Result<(), Box<dyn Error>> {
        for (k, path) in checked.frames.iter().enumerate() {
            let image = image::open(path).map_err(|e| format!("{}: {e}", path.display()))?.into_rgba8();
            if image.dimensions() != (checked.width, checked.height) {
                return Err(format!(
                    "{}: {}x{}, the movie is {}x{}",
                    path.display(),
                    image.width(),
                    image.height(),
                    checked.width,
                    checked.height
                )
                .into());
            }
            sink.write(k, &image)?;
        }
        Ok(())
    })();
    match written {
        Ok(()) => sink.finish()?,
        Err(error) => {
            sink.abandon();
            return Err(error);
        }
    }
    Ok(checked)
}
