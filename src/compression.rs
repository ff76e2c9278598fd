//! Compressed input: gzip, bzip2, xz and zstd streams, told by their magic bytes (not by the
//! file's name), undone within bounds, as MDAnalysis, VMD's plugins and gemmi open them. Plain
//! Rust, shared by the structure and trajectory rooms.
//!
//! Memory stays bounded whatever a file claims: output stops at [`MAX_TEXT_BYTES`], and past the
//! first [`CHECK_AFTER`] bytes a stream must keep a ratio that text can have
//! ([`MAX_RATIO`]), so that a decompression bomb is refused within its first tens of megabytes;
//! xz's and zstd's own window allocations are capped by the decoders ([`XZ_MEMORY`], ruzstd's
//! 100 MiB window limit).

use std::cell::Cell;
use std::io::{self, BufRead, BufReader, Read, Seek, Write};

/// The most text molfocus reads from one file, compressed or not: 16 times a 1.5-million-atom
/// PDB file (81 bytes an atom), far past what fits on a GPU as spheres.
pub const MAX_TEXT_BYTES: u64 = 2 << 30;

/// Past this much output, a stream must keep a ratio that text can have.
pub const CHECK_AFTER: u64 = 32 << 20;
/// Structure and trajectory text compresses 3-20 times (xz -9 of a tiled water box: 17.5); a
/// bomb (a long run of one byte) hundreds or thousands of times.
pub const MAX_RATIO: u64 = 64;
/// The most an xz stream's decoder may allocate (xz -9 asks 65 MiB; a forged header, GiBs).
const XZ_MEMORY: u64 = 256 << 20;

/// The compressed formats molfocus reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Codec {
    /// gzip (RFC 1952), concatenated members too.
    Gzip,
    /// bzip2, concatenated streams too.
    Bzip2,
    /// xz (LZMA2), concatenated streams too.
    Xz,
    /// Zstandard, concatenated and skippable frames too.
    Zstd,
}

impl Codec {
    /// Every codec, in the order messages list them.
    pub const ALL: [Codec; 4] = [Codec::Gzip, Codec::Bzip2, Codec::Xz, Codec::Zstd];

    /// The format's name, for messages.
    pub fn name(self) -> &'static str {
        match self {
            Codec::Gzip => "gzip",
            Codec::Bzip2 => "bzip2",
            Codec::Xz => "xz",
            Codec::Zstd => "zstd",
        }
    }

    /// The file extension its tools write, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Codec::Gzip => "gz",
            Codec::Bzip2 => "bz2",
            Codec::Xz => "xz",
            Codec::Zstd => "zst",
        }
    }

    /// A decoder of this format over `input`.
    fn decoder<'a>(self, input: impl BufRead + 'a) -> io::Result<Box<dyn Read + 'a>> {
        Ok(match self {
            Codec::Gzip => Box::new(flate2::bufread::MultiGzDecoder::new(input)),
            Codec::Bzip2 => Box::new(bzip2::bufread::MultiBzDecoder::new(input)),
            Codec::Xz => {
                let stream = liblzma::stream::Stream::new_stream_decoder(XZ_MEMORY, liblzma::stream::CONCATENATED)
                    .map_err(io::Error::other)?;
                Box::new(liblzma::bufread::XzDecoder::new_stream(input, stream))
            }
            Codec::Zstd => {
                Box::new(ZstdFrames { source: input, decoder: ruzstd::decoding::FrameDecoder::new(), in_frame: false })
            }
        })
    }
}

/// What a file's first bytes say it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sniffed {
    /// Not a compressed stream (text, or a binary trajectory).
    Plain,
    /// A stream molfocus undoes.
    Compressed(Codec),
    /// A tar archive (ustar), which may hold one structure file ([`tar_member`]).
    Tar,
    /// An archive or compressed format molfocus does not read, by name.
    Unsupported(&'static str),
}

/// Bytes of a file's start [`sniff`] needs to tell every format apart (tar's magic is at 257).
pub const SNIFF_BYTES: usize = 512;

/// Tells the format from a file's first bytes (at least [`SNIFF_BYTES`] where the file has them).
pub fn sniff(head: &[u8]) -> Sniffed {
    let compressed = match head {
        [0x1f, 0x8b, ..] => Codec::Gzip,
        [b'B', b'Z', b'h', b'1'..=b'9', ..] => Codec::Bzip2,
        [0xfd, b'7', b'z', b'X', b'Z', 0x00, ..] => Codec::Xz,
        [0x28, 0xb5, 0x2f, 0xfd, ..] => Codec::Zstd,
        // A zstd skippable frame (0x184D2A50..=0x184D2A5F, little-endian) may open a stream.
        [0x50..=0x5f, 0x2a, 0x4d, 0x18, ..] => Codec::Zstd,
        [b'P', b'K', 0x03, 0x04, ..] => return Sniffed::Unsupported("a zip archive"),
        [0x1f, 0x9d, ..] => return Sniffed::Unsupported("Unix compress (.Z) data"),
        [0x04, 0x22, 0x4d, 0x18, ..] => return Sniffed::Unsupported("LZ4 data"),
        [b'7', b'z', 0xbc, 0xaf, 0x27, 0x1c, ..] => return Sniffed::Unsupported("a 7-Zip archive"),
        [b'R', b'a', b'r', b'!', ..] => return Sniffed::Unsupported("a RAR archive"),
        [0x5d, 0x00, 0x00, ..] => return Sniffed::Unsupported("legacy LZMA (.lzma) data"),
        _ if head.get(257..262) == Some(b"ustar") => return Sniffed::Tar,
        _ => return Sniffed::Plain,
    };
    Sniffed::Compressed(compressed)
}

/// The one regular file a tar archive holds (MDAnalysisTests ships PDB files so, under a
/// `.pdb.bz2` name), or why there is not one. A tar is 512-byte headers, each followed by its
/// file padded to 512 bytes; the size is octal text at byte 124, the type a byte at 156.
pub fn tar_member(archive: &[u8]) -> Result<&[u8], String> {
    let mut members = Vec::new();
    let mut at = 0usize;
    while let Some(header) = archive.get(at..at + 512) {
        if header.iter().all(|&b| b == 0) {
            break;
        }
        let size = std::str::from_utf8(&header[124..136])
            .ok()
            .and_then(|t| u64::from_str_radix(t.trim_matches(|c: char| c == '\0' || c == ' '), 8).ok())
            .and_then(|n| usize::try_from(n).ok())
            .ok_or("a tar archive with an unreadable header")?;
        let data = at + 512;
        let contents = archive.get(data..data.saturating_add(size)).ok_or("a tar archive cut short")?;
        // Regular files ('0', or NUL in old archives); pax and GNU long-name records describe
        // the next member, directories and links hold no structure.
        if matches!(header[156], b'0' | 0) {
            members.push(contents);
        }
        at = data + size.div_ceil(512) * 512;
    }
    match members[..] {
        [one] => Ok(one),
        _ => Err(format!("a tar archive of {} files (unpack it first)", members.len())),
    }
}

/// What molfocus says of a file in a format it does not read ([`Sniffed::Unsupported`]).
pub fn not_read(what: &str) -> String {
    format!(
        "{what}, which molfocus does not read; it reads gzip, bzip2, xz and zstd compressed files (unpack the file first)"
    )
}

/// `name` without the extension of a compressed format, if it has one (`1abc.pdb.bz2` ->
/// `1abc.pdb`), so that the extension inside still picks the reader.
pub fn strip_extension(name: &str) -> &str {
    Codec::ALL
        .iter()
        .find_map(|codec| {
            let dot = name.len().checked_sub(codec.extension().len() + 1)?;
            let (stem, tail) = (name.get(..dot)?, name.get(dot..)?);
            (tail.starts_with('.') && tail[1..].eq_ignore_ascii_case(codec.extension())).then_some(stem)
        })
        .unwrap_or(name)
}

/// Why a compressed stream could not be undone (the caller names the file).
#[derive(Debug, thiserror::Error)]
pub enum DecompressError {
    /// Corrupt or truncated data, or a read failure.
    #[error("not a complete {} stream: {source}", codec.name())]
    Corrupt {
        /// The format.
        codec: Codec,
        /// What the decoder said.
        #[source]
        source: io::Error,
    },
    /// Output far beyond what text compresses to.
    #[error(
        "refused while decompressing {}: {consumed} compressed bytes gave {inflated} bytes, more than a structure or trajectory file holds (a decompression bomb, or not molecular data)",
        codec.name()
    )]
    Bomb {
        /// The format.
        codec: Codec,
        /// Bytes produced when it was refused.
        inflated: u64,
        /// Compressed bytes read by then.
        consumed: u64,
    },
    /// Writing the output failed (a full disk for a spooled trajectory).
    #[error("cannot keep the decompressed data: {0}")]
    Write(#[source] io::Error),
}

/// Undoes `codec` on `input` into `out`, refusing output past [`MAX_TEXT_BYTES`] or, after the
/// first [`CHECK_AFTER`] bytes, at a ratio above [`MAX_RATIO`]. Returns the bytes written.
pub fn decompress(codec: Codec, input: impl Read, out: &mut impl Write) -> Result<u64, DecompressError> {
    let read = Cell::new(0u64);
    let mut decoder = codec
        .decoder(BufReader::with_capacity(1 << 16, Counting { inner: input, read: &read }))
        .map_err(|source| DecompressError::Corrupt { codec, source })?;
    let mut chunk = vec![0u8; 1 << 16];
    let mut inflated = 0u64;
    loop {
        let n = match decoder.read(&mut chunk) {
            Ok(0) => return Ok(inflated),
            Ok(n) => n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(source) => return Err(DecompressError::Corrupt { codec, source }),
        };
        out.write_all(&chunk[..n]).map_err(DecompressError::Write)?;
        inflated += n as u64;
        // What has been read counts the decoder's read-ahead too (at most 64 KiB).
        let consumed = read.get().max(1);
        if inflated > MAX_TEXT_BYTES || (inflated > CHECK_AFTER && inflated / consumed > MAX_RATIO) {
            return Err(DecompressError::Bomb { codec, inflated, consumed });
        }
    }
}

/// `bytes` compressed as `codec`'s command-line tool compresses by default (gzip -6, bzip2 -9,
/// xz -6; zstd at ruzstd's one level, about zstd -1, where the tool's default is -3), by the
/// crates whose decoders molfocus reads with: for benchmarks and tests.
pub fn compress(codec: Codec, bytes: &[u8]) -> io::Result<Vec<u8>> {
    Ok(match codec {
        Codec::Gzip => {
            let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
            e.write_all(bytes)?;
            e.finish()?
        }
        Codec::Bzip2 => {
            let mut e = bzip2::write::BzEncoder::new(Vec::new(), bzip2::Compression::best());
            e.write_all(bytes)?;
            e.finish()?
        }
        Codec::Xz => {
            let mut e = liblzma::write::XzEncoder::new(Vec::new(), 6);
            e.write_all(bytes)?;
            e.finish()?
        }
        Codec::Zstd => ruzstd::encoding::compress_to_vec(bytes, ruzstd::encoding::CompressionLevel::Fastest),
    })
}

/// Counts the bytes read through it.
struct Counting<'a, R> {
    inner: R,
    read: &'a Cell<u64>,
}

impl<R: Read> Read for Counting<'_, R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.read.set(self.read.get() + n as u64);
        Ok(n)
    }
}

/// Zstandard frames one after another (as `cat a.zst b.zst` makes them), skippable frames
/// passed over, each frame's content checksum checked where it has one: ruzstd's
/// `StreamingDecoder` reads one frame and does not check.
struct ZstdFrames<R> {
    source: R,
    decoder: ruzstd::decoding::FrameDecoder,
    in_frame: bool,
}

impl<R: BufRead> Read for ZstdFrames<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        use ruzstd::decoding::BlockDecodingStrategy;
        use ruzstd::decoding::errors::{FrameDecoderError, ReadFrameHeaderError};
        if buf.is_empty() {
            return Ok(0);
        }
        loop {
            if self.in_frame {
                // As StreamingDecoder reads: decode until enough can be collected.
                while self.decoder.can_collect() < buf.len() && !self.decoder.is_finished() {
                    let wanted = BlockDecodingStrategy::UptoBytes(buf.len() - self.decoder.can_collect());
                    self.decoder.decode_blocks(&mut self.source, wanted).map_err(io::Error::other)?;
                }
                let n = self.decoder.read(buf)?;
                if n > 0 {
                    return Ok(n);
                }
                if let (Some(stored), Some(computed)) =
                    (self.decoder.get_checksum_from_data(), self.decoder.get_calculated_checksum())
                    && stored != computed
                {
                    return Err(io::Error::new(
                        io::ErrorKind::InvalidData,
                        "a frame's content checksum does not match",
                    ));
                }
                self.in_frame = false;
            }
            if self.source.fill_buf()?.is_empty() {
                return Ok(0);
            }
            match self.decoder.reset(&mut self.source) {
                Ok(()) => self.in_frame = true,
                Err(FrameDecoderError::ReadFrameHeaderError(ReadFrameHeaderError::SkipFrame { length, .. })) => {
                    let skipped = io::copy(&mut (&mut self.source).take(length.into()), &mut io::sink())?;
                    if skipped < u64::from(length) {
                        return Err(io::Error::new(io::ErrorKind::UnexpectedEof, "a skippable frame is cut short"));
                    }
                }
                Err(e) => return Err(io::Error::new(io::ErrorKind::InvalidData, e.to_string())),
            }
        }
    }
}

/// Decompressed data kept for random access (a trajectory's frame index seeks in it): in
/// memory up to [`SPOOL_IN_MEMORY`] bytes, past that in an unnamed temporary file, so that a
/// long compressed trajectory costs disk, not memory.
pub enum Spooled {
    /// Small data, in memory.
    Memory(io::Cursor<Vec<u8>>),
    /// Large data, in a temporary file already unlinked (it goes when it is closed).
    File(std::fs::File),
}

/// The most decompressed data a [`Spooled`] keeps in memory.
pub const SPOOL_IN_MEMORY: usize = 64 << 20;

impl Spooled {
    /// Undoes `codec` on `input` into a spool, within [`decompress`]'s bounds.
    pub fn decompress(codec: Codec, input: impl Read) -> Result<Self, DecompressError> {
        let mut spool = Spooled::Memory(io::Cursor::new(Vec::new()));
        decompress(codec, input, &mut spool)?;
        spool.rewind().map_err(DecompressError::Write)?;
        Ok(spool)
    }

    /// A new unlinked temporary file holding `bytes`.
    fn spill(bytes: &[u8]) -> io::Result<std::fs::File> {
        use std::sync::atomic::{AtomicU64, Ordering};
        static NEXT: AtomicU64 = AtomicU64::new(0);
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let path = std::env::temp_dir().join(format!("molfocus-{}-{n}.decompressed", std::process::id()));
        let mut file = std::fs::OpenOptions::new().read(true).write(true).create_new(true).open(&path)?;
        // Unlinked at once: the open file stays readable and is freed when dropped, even if
        // molfocus is killed.
        let _ = std::fs::remove_file(&path);
        file.write_all(bytes)?;
        Ok(file)
    }
}

impl Write for Spooled {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if let Spooled::Memory(cursor) = self
            && cursor.get_ref().len() + buf.len() > SPOOL_IN_MEMORY
        {
            *self = Spooled::File(Self::spill(cursor.get_ref())?);
        }
        match self {
            Spooled::Memory(cursor) => cursor.write(buf),
            Spooled::File(file) => file.write(buf),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match self {
            Spooled::Memory(_) => Ok(()),
            Spooled::File(file) => file.flush(),
        }
    }
}

impl Read for Spooled {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        match self {
            Spooled::Memory(cursor) => cursor.read(buf),
            Spooled::File(file) => file.read(buf),
        }
    }
}

impl Seek for Spooled {
    fn seek(&mut self, to: io::SeekFrom) -> io::Result<u64> {
        match self {
            Spooled::Memory(cursor) => cursor.seek(to),
            Spooled::File(file) => file.seek(to),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &[u8] = b"ATOM      1  CA  ALA A   1       1.000   2.000   3.000  1.00  0.00           C\nEND\n";

    fn compressed(codec: Codec, bytes: &[u8]) -> Vec<u8> {
        compress(codec, bytes).unwrap()
    }

    fn undo(codec: Codec, bytes: &[u8]) -> Result<Vec<u8>, DecompressError> {
        let mut out = Vec::new();
        decompress(codec, bytes, &mut out)?;
        Ok(out)
    }

    #[test]
    fn each_codec_is_told_by_its_magic_and_undone() {
        for codec in Codec::ALL {
            let data = compressed(codec, TEXT);
            assert_eq!(sniff(&data), Sniffed::Compressed(codec), "{codec:?}");
            assert_eq!(undo(codec, &data).unwrap(), TEXT, "{codec:?}");
            // Concatenated streams (members, frames) are one text, as their tools read them.
            assert_eq!(undo(codec, &data.repeat(3)).unwrap(), TEXT.repeat(3), "{codec:?}");
        }
        assert_eq!(sniff(TEXT), Sniffed::Plain);
        assert_eq!(sniff(b"PK\x03\x04rest"), Sniffed::Unsupported("a zip archive"));
        assert_eq!(sniff(b""), Sniffed::Plain);
    }

    /// A tar of one file, as GNU tar writes it: the file's bytes come back.
    #[test]
    fn a_tar_of_one_file_gives_that_file() {
        let mut header = [0u8; 512];
        header[..10].copy_from_slice(b"x.pdb\0\0\0\0\0");
        header[124..136].copy_from_slice(format!("{:011o}\0", TEXT.len()).as_bytes());
        header[156] = b'0';
        header[257..263].copy_from_slice(b"ustar ");
        let mut tar = header.to_vec();
        tar.extend_from_slice(TEXT);
        tar.resize(tar.len().div_ceil(512) * 512 + 1024, 0);
        assert_eq!(sniff(&tar), Sniffed::Tar);
        assert_eq!(tar_member(&tar).unwrap(), TEXT);
        let two = [&tar[..1024], &tar[..]].concat();
        assert_eq!(tar_member(&two).unwrap_err(), "a tar archive of 2 files (unpack it first)");
        assert!(tar_member(&tar[..512 + TEXT.len() / 2]).is_err(), "cut short");
    }

    #[test]
    fn names_lose_only_a_compression_extension() {
        assert_eq!(strip_extension("a/1abc.pdb.bz2"), "a/1abc.pdb");
        assert_eq!(strip_extension("x.GRO.ZST"), "x.GRO");
        assert_eq!(strip_extension("x.gro.xz"), "x.gro");
        assert_eq!(strip_extension("x.pdb.gz"), "x.pdb");
        assert_eq!(strip_extension("x.pdb"), "x.pdb");
        assert_eq!(strip_extension("gz"), "gz");
        assert_eq!(strip_extension("é.xz"), "é");
    }

    #[test]
    fn truncated_and_corrupt_streams_are_errors() {
        let long: Vec<u8> = (0..20_000).flat_map(|i| format!("line {i} {}\n", i * 7919 % 1000).into_bytes()).collect();
        for codec in Codec::ALL {
            let data = compressed(codec, &long);
            for cut in [data.len() / 2, data.len() - 1] {
                let err = undo(codec, &data[..cut]).map(|o| o.len()).unwrap_err();
                assert!(matches!(err, DecompressError::Corrupt { .. }), "{codec:?} cut at {cut}: {err}");
            }
            let mut flipped = data.clone();
            let middle = flipped.len() / 2;
            flipped[middle] ^= 0x55;
            assert!(
                undo(codec, &flipped).map(|o| o != long).unwrap_or(true),
                "{codec:?}: a flipped byte goes unnoticed"
            );
        }
    }

    /// 256 MiB of blanks, in each format: refused within the first 32 MiB beyond the check.
    #[test]
    fn bombs_are_refused_early() {
        let blanks = vec![b' '; 16 << 20];
        for codec in Codec::ALL {
            let bomb = compressed(codec, &blanks).repeat(16);
            let started = std::time::Instant::now();
            let err = decompress(codec, &bomb[..], &mut io::sink()).unwrap_err();
            assert!(
                matches!(err, DecompressError::Bomb { inflated, .. } if inflated < CHECK_AFTER + (1 << 20)),
                "{codec:?}: {err}"
            );
            assert!(started.elapsed().as_secs_f32() < 1.0, "{codec:?}: {:?}", started.elapsed());
        }
    }

    #[test]
    fn a_large_spool_goes_to_disk_and_reads_back() {
        let lines: Vec<u8> = (0..4_000_000u32).flat_map(|i| format!("{i:>19}\n").into_bytes()).collect();
        let data = compressed(Codec::Zstd, &lines);
        let mut spool = Spooled::decompress(Codec::Zstd, &data[..]).unwrap();
        assert!(matches!(spool, Spooled::File(_)), "{} bytes stay in memory", lines.len());
        let mut back = Vec::new();
        spool.read_to_end(&mut back).unwrap();
        assert!(back == lines);
        use io::Seek;
        spool.seek(io::SeekFrom::Start(20 * 1000)).unwrap();
        let mut line = [0u8; 20];
        spool.read_exact(&mut line).unwrap();
        assert_eq!(&line, format!("{:>19}\n", 1000).as_bytes());
    }
}
