//! VTK XML unstructured grids (`.vtu`) for ParaView: elements as points, beams as lines, with
//! data arrays, written in the appended raw binary form (optionally in zlib blocks) or as
//! ASCII ([`VtkFormat`]); and `.pvd` collections that make a time series of them.

use glam::DVec3;
use std::io::Write;
use std::path::Path;

/// How a `.vtu` file holds its arrays.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum VtkFormat {
    /// appended raw binary (little-endian, UInt64 block headers): small, and read fast
    #[default]
    Binary,
    /// appended raw binary in zlib-compressed blocks of 32 KiB (`vtkZLibDataCompressor`)
    Compressed,
    /// text, one value per line: readable, about three times the size
    Ascii,
}

/// A named data array of a `.vtu` file.
pub enum Array<'a> {
    /// one value per point or cell
    Scalars(&'a str, &'a [f64]),
    /// three components per point or cell
    Vectors(&'a str, &'a [DVec3]),
    /// one small whole number per point or cell (UInt8: flags, states)
    Bytes(&'a str, &'a [u8]),
    /// one whole number per point or cell (Int64: indices)
    Ints(&'a str, &'a [i64]),
}

impl Array<'_> {
    /// The array's VTK type, name and components.
    fn head(&self) -> (&'static str, &str, usize) {
        match self {
            Array::Scalars(n, _) => ("Float64", n, 1),
            Array::Vectors(n, _) => ("Float64", n, 3),
            Array::Bytes(n, _) => ("UInt8", n, 1),
            Array::Ints(n, _) => ("Int64", n, 1),
        }
    }

    /// The values as little-endian bytes.
    fn bytes(&self) -> Vec<u8> {
        match self {
            Array::Scalars(_, v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Array::Vectors(_, v) => v
                .iter()
                .flat_map(|x| x.to_array())
                .flat_map(|x| x.to_le_bytes())
                .collect(),
            Array::Bytes(_, v) => v.to_vec(),
            Array::Ints(_, v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
        }
    }

    /// The values as text, one tuple per line (`{:e}`: shortest text that reads back to the
    /// same double).
    fn write_text(&self, f: &mut impl Write) -> std::io::Result<()> {
        match self {
            Array::Scalars(_, v) => v.iter().try_for_each(|x| writeln!(f, "{x:e}")),
            Array::Vectors(_, v) => v.iter().try_for_each(|x| writeln!(f, "{:e} {:e} {:e}", x.x, x.y, x.z)),
            Array::Bytes(_, v) => v.iter().try_for_each(|x| writeln!(f, "{x}")),
            Array::Ints(_, v) => v.iter().try_for_each(|x| writeln!(f, "{x}")),
        }
    }
}

/// Uncompressed bytes per zlib block (VTK's own writers' size).
const BLOCK: usize = 32768;

/// The bytes of one array in the appended section: a UInt64 byte count and the bytes, or (zlib)
/// the block header `[blocks, block size, last block size, compressed sizes…]` and the blocks.
fn appended_block(raw: &[u8], compressed: bool) -> std::io::Result<Vec<u8>> {
    let mut out = Vec::new();
    if !compressed {
        out.extend((raw.len() as u64).to_le_bytes());
        out.extend(raw);
        return Ok(out);
    }
    let blocks: Vec<Vec<u8>> = raw
        .chunks(BLOCK)
        .map(|c| {
            let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::fast());
            z.write_all(c)?;
            z.finish()
        })
        .collect::<std::io::Result<_>>()?;
    let last = raw.len() - BLOCK * blocks.len().saturating_sub(1);
    let header = [
        blocks.len(),
        BLOCK.min(raw.len()),
        if blocks.is_empty() { 0 } else { last },
    ]
    .into_iter()
    .chain(blocks.iter().map(Vec::len));
    for h in header {
        out.extend((h as u64).to_le_bytes());
    }
    for b in blocks {
        out.extend(b);
    }
    Ok(out)
}

/// Writes the `<DataArray>` of `a`: inline text (ASCII), or a reference to its block, appended
/// to `appended`.
fn write_array(f: &mut impl Write, a: &Array, format: VtkFormat, appended: &mut Vec<u8>) -> std::io::Result<()> {
    let (ty, name, n) = a.head();
    let name = if name.is_empty() {
        String::new()
    } else {
        format!(r#" Name="{name}""#)
    };
    let comps = if n > 1 {
        format!(r#" NumberOfComponents="{n}""#)
    } else {
        String::new()
    };
    match format {
        VtkFormat::Ascii => {
            writeln!(f, r#"<DataArray type="{ty}"{name}{comps} format="ascii">"#)?;
            a.write_text(f)?;
            writeln!(f, "</DataArray>")
        }
        VtkFormat::Binary | VtkFormat::Compressed => {
            let offset = appended.len();
            appended.extend(appended_block(&a.bytes(), format == VtkFormat::Compressed)?);
            writeln!(
                f,
                r#"<DataArray type="{ty}"{name}{comps} format="appended" offset="{offset}"/>"#
            )
        }
    }
}

/// Writes points with point arrays and lines between point pairs with cell arrays, in
/// `format`.
pub fn write_vtu(
    path: &Path,
    points: &[DVec3],
    point_data: &[Array],
    pairs: &[(usize, usize)],
    cell_data: &[Array],
    format: VtkFormat,
) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut appended = Vec::new();
    let compressor = if format == VtkFormat::Compressed {
        r#" compressor="vtkZLibDataCompressor""#
    } else {
        ""
    };
    writeln!(f, r#"<?xml version="1.0"?>"#)?;
    writeln!(
        f,
        r#"<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64"{compressor}>"#
    )?;
    writeln!(
        f,
        r#"<UnstructuredGrid><Piece NumberOfPoints="{}" NumberOfCells="{}">"#,
        points.len(),
        pairs.len()
    )?;
    writeln!(f, "<PointData>")?;
    for a in point_data {
        write_array(&mut f, a, format, &mut appended)?;
    }
    writeln!(f, "</PointData><CellData>")?;
    for a in cell_data {
        write_array(&mut f, a, format, &mut appended)?;
    }
    writeln!(f, "</CellData><Points>")?;
    write_array(&mut f, &Array::Vectors("", points), format, &mut appended)?;
    writeln!(f, "</Points><Cells>")?;
    let connectivity: Vec<i64> = pairs.iter().flat_map(|&(i, j)| [i as i64, j as i64]).collect();
    let offsets: Vec<i64> = (1..=pairs.len() as i64).map(|k| 2 * k).collect();
    let types = vec![3u8; pairs.len()]; // VTK_LINE
    write_array(
        &mut f,
        &Array::Ints("connectivity", &connectivity),
        format,
        &mut appended,
    )?;
    write_array(&mut f, &Array::Ints("offsets", &offsets), format, &mut appended)?;
    write_array(&mut f, &Array::Bytes("types", &types), format, &mut appended)?;
    writeln!(f, "</Cells>")?;
    writeln!(f, "</Piece></UnstructuredGrid>")?;
    if format != VtkFormat::Ascii {
        // The section starts after an underscore; a newline ends it.
        write!(f, "<AppendedData encoding=\"raw\">\n_")?;
        f.write_all(&appended)?;
        writeln!(f, "\n</AppendedData>")?;
    }
    writeln!(f, "</VTKFile>")?;
    f.flush()
}

/// Writes points with a `radius` [m] point array and lines between point pairs.
pub fn write_lattice_vtu(
    path: &Path,
    centres: &[DVec3],
    radii: &[f64],
    pairs: &[(usize, usize)],
    format: VtkFormat,
) -> std::io::Result<()> {
    write_vtu(path, centres, &[Array::Scalars("radius", radii)], pairs, &[], format)
}

/// A beam's state as the VTK files give it: 0 intact (λ = 1), 1 releasing (0 < λ < 1), 2
/// released (λ = 0).
pub fn beam_state(factor: f64) -> u8 {
    if factor == 1.0 {
        0
    } else if factor > 0.0 {
        1
    } else {
        2
    }
}

/// Writes the state of a world: elements at their current positions with `radius` [m],
/// `displacement` [m], `velocity` [m/s], `rotation` (the rotation vector of the orientation,
/// axis × angle) [rad] and `angular_velocity` [rad/s]; beams with their `release_factor` λ
/// [-], `state` (0 intact, 1 releasing, 2 released), `axial_force` N (tension positive) [N],
/// `bending_moment` (its magnitude at the end where it is larger) [N·m], `axial_stress` N/A
/// (tension positive: what the viewer's `axial` colouring draws) [Pa] and `crack_path` (1 for
/// the beams of the imposed crack's path, else 0); loads with the release factors applied.
pub fn write_state_vtu(path: &Path, w: &crate::dem::World, format: VtkFormat) -> std::io::Result<()> {
    let e = &w.elements;
    let b = &w.beams;
    let disp: Vec<DVec3> = (0..e.len()).map(|k| e.displacement(k)).collect();
    let rotation: Vec<DVec3> = e.orientation.iter().map(|q| q.to_scaled_axis()).collect();
    let pairs: Vec<(usize, usize)> = (0..b.len()).map(|k| (b.i[k] as usize, b.j[k] as usize)).collect();
    let state: Vec<u8> = b.factor.iter().map(|&f| beam_state(f)).collect();
    let loads = w.beam_section_loads();
    let column = |f: fn(&crate::dem::SectionLoad) -> f64| loads.iter().map(f).collect::<Vec<f64>>();
    let mut on_path = vec![0u8; b.len()];
    for &k in w.crack.iter().flat_map(|c| &c.beams) {
        on_path[k as usize] = 1;
    }
    write_vtu(
        path,
        &e.position,
        &[
            Array::Scalars("radius", &e.radius),
            Array::Vectors("displacement", &disp),
            Array::Vectors("velocity", &e.velocity),
            Array::Vectors("rotation", &rotation),
            Array::Vectors("angular_velocity", &e.angular_velocity),
        ],
        &pairs,
        &[
            Array::Scalars("release_factor", &b.factor),
            Array::Bytes("state", &state),
            Array::Scalars("axial_force", &column(|l| l.axial_force)),
            Array::Scalars("bending_moment", &column(|l| l.bending_moment)),
            Array::Scalars("axial_stress", &column(|l| l.axial_stress)),
            Array::Bytes("crack_path", &on_path),
        ],
        format,
    )
}

/// Writes a ParaView collection (`.pvd`) of `(time [s], file name)` frames.
pub fn write_pvd(path: &Path, frames: &[(f64, String)]) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(f, r#"<?xml version="1.0"?>"#)?;
    writeln!(
        f,
        r#"<VTKFile type="Collection" version="0.1" byte_order="LittleEndian"><Collection>"#
    )?;
    for (t, file) in frames {
        writeln!(f, r#"<DataSet timestep="{t:e}" group="" part="0" file="{file}"/>"#)?;
    }
    writeln!(f, "</Collection></VTKFile>")?;
    f.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> std::path::PathBuf {
        std::env::temp_dir().join(format!("shellcrack-{name}-{}.vtu", std::process::id()))
    }

    #[test]
    fn ascii_counts_match() {
        let p = temp("ascii");
        let pts = [DVec3::ZERO, DVec3::X, DVec3::Y];
        write_lattice_vtu(&p, &pts, &[0.5; 3], &[(0, 1), (1, 2)], VtkFormat::Ascii).unwrap();
        let t = std::fs::read_to_string(&p).unwrap();
        assert!(t.contains(r#"NumberOfPoints="3" NumberOfCells="2""#));
        assert!(t.contains("0\n1\n1\n2\n") && t.contains("2\n4\n"));
        std::fs::remove_file(p).unwrap();
    }

    /// The appended section of a file: its bytes after the underscore, to the last newline.
    fn appended(bytes: &[u8]) -> &[u8] {
        let start = bytes.windows(2).position(|w| w == b"\n_").unwrap() + 2;
        let end = bytes.windows(16).rposition(|w| w == b"</AppendedData>\n").unwrap() - 1;
        &bytes[start..end]
    }

    /// The offsets the XML gives the arrays, in order.
    fn offsets(bytes: &[u8]) -> Vec<usize> {
        let text = String::from_utf8_lossy(bytes);
        text.split("offset=\"")
            .skip(1)
            .map(|s| s[..s.find('"').unwrap()].parse().unwrap())
            .collect()
    }

    #[test]
    fn binary_blocks_hold_the_values_to_the_bit() {
        let p = temp("binary");
        let radii = [0.5, 1.0 / 3.0, f64::MIN_POSITIVE];
        write_lattice_vtu(
            &p,
            &[DVec3::ZERO, DVec3::X, DVec3::Y],
            &radii,
            &[(0, 1), (1, 2)],
            VtkFormat::Binary,
        )
        .unwrap();
        let bytes = std::fs::read(&p).unwrap();
        let data = appended(&bytes);
        // radius, points, connectivity, offsets, types: each a UInt64 count and its bytes.
        let sizes = [24, 72, 32, 16, 2];
        let mut at = 0;
        for (k, (&size, &offset)) in sizes.iter().zip(&offsets(&bytes)).enumerate() {
            assert_eq!(offset, at, "array {k} at its offset");
            assert_eq!(u64::from_le_bytes(data[at..at + 8].try_into().unwrap()), size as u64);
            at += 8 + size;
        }
        assert_eq!(at, data.len());
        let r: Vec<f64> = data[8..32]
            .chunks(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(r, radii);
        let conn: Vec<i64> = data[120..152]
            .chunks(8)
            .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(conn, [0, 1, 1, 2]);
        std::fs::remove_file(p).unwrap();
    }

    #[test]
    fn zlib_blocks_split_at_32_kib_and_inflate_to_the_values() {
        use std::io::Read;
        // 5000 doubles: 40 000 bytes, one full block and one of 7232.
        let v: Vec<f64> = (0..5000).map(|k| k as f64 * 0.25).collect();
        let block = appended_block(&v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<_>>(), true).unwrap();
        let h: Vec<u64> = block[..40]
            .chunks(8)
            .map(|c| u64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(&h[..3], &[2, 32768, 40000 - 32768]);
        let mut raw = Vec::new();
        let mut at = 40;
        for &size in &h[3..] {
            flate2::read::ZlibDecoder::new(&block[at..at + size as usize])
                .read_to_end(&mut raw)
                .unwrap();
            at += size as usize;
        }
        assert_eq!(at, block.len());
        let back: Vec<f64> = raw
            .chunks(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(back, v);
        // An empty array has no blocks.
        assert_eq!(appended_block(&[], true).unwrap(), [0u8; 24]);
    }
}
