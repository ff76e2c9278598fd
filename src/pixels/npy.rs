//! NumPy's `.npy` format (version 1.0) for one row-major float32 image, as `numpy.load` reads
//! it: the magic `\x93NUMPY`, the version, a little-endian header length, a Python dict
//! literal naming the dtype (`<f4`), the order and the shape, padded with spaces and ended by
//! a newline so that the data starts on a multiple of 64 bytes, then the values.

/// Header and data start are aligned to this many bytes, as NumPy writes them.
const ALIGNMENT: usize = 64;
const MAGIC: &[u8] = b"\x93NUMPY\x01\x00";

/// `values` (`height` rows of `width`, top row first) as the bytes of a `.npy` file.
pub fn npy_f32(height: usize, width: usize, values: &[f32]) -> Vec<u8> {
    assert_eq!(values.len(), height * width, "an image of {height}x{width} has that many values");
    let dict = format!("{{'descr': '<f4', 'fortran_order': False, 'shape': ({height}, {width}), }}");
    // Magic, two bytes of length, the dict and a newline, padded to the alignment.
    let unpadded = MAGIC.len() + 2 + dict.len() + 1;
    let header_len = dict.len() + 1 + (ALIGNMENT - unpadded % ALIGNMENT) % ALIGNMENT;
    let mut bytes = Vec::with_capacity(MAGIC.len() + 2 + header_len + 4 * values.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&(header_len as u16).to_le_bytes());
    bytes.extend_from_slice(dict.as_bytes());
    bytes.resize(MAGIC.len() + 2 + header_len - 1, b' ');
    bytes.push(b'\n');
    bytes.extend(values.iter().flat_map(|v| v.to_le_bytes()));
    bytes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_the_header_numpy_reads_and_the_values_after_it() {
        let values = [1.5f32, f32::NAN, -0.0, 3.25e4, 7.0, 8.0];
        let bytes = npy_f32(2, 3, &values);
        assert_eq!(&bytes[..8], MAGIC);
        let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        let data_start = 10 + header_len;
        assert_eq!(data_start % ALIGNMENT, 0, "data aligned as NumPy aligns it");
        let header = std::str::from_utf8(&bytes[10..data_start]).unwrap();
        assert!(header.starts_with("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }"), "{header}");
        assert!(header.ends_with('\n') && header.trim_end().ends_with('}'));
        let read: Vec<f32> =
            bytes[data_start..].chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
        assert_eq!(read.len(), 6);
        assert!(read.iter().zip(&values).all(|(a, b)| a.to_bits() == b.to_bits()), "every value, NaN and -0 too");
    }
}
