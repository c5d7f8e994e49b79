//! A minimal NumPy `.npy` (format 1.0, little-endian float64, C order) writer for
//! externalized matrices.

/// Encodes a row-major matrix (every row as long as the first; missing cells are
/// zero) as `.npy` bytes.
pub fn encode(rows: &[Vec<f64>]) -> Vec<u8> {
    let r = rows.len();
    let c = rows.first().map_or(0, Vec::len);
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({r}, {c}), }}");
    // Magic (6) + version (2) + length (2) + header + '\n' is a multiple of 64.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    let len = u16::try_from(header.len()).unwrap_or(u16::MAX);
    out.extend_from_slice(&len.to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    for row in rows {
        for j in 0..c {
            out.extend_from_slice(&row.get(j).copied().unwrap_or(0.0).to_le_bytes());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn header_is_aligned_and_data_follows() {
        let b = super::encode(&[vec![1.0, 2.0], vec![3.0, 4.0]]);
        assert_eq!(&b[..6], b"\x93NUMPY");
        let hl = u16::from_le_bytes([b[8], b[9]]) as usize;
        assert_eq!((10 + hl) % 64, 0);
        assert_eq!(b.len(), 10 + hl + 32);
    }
}
