//! VTK XML unstructured grids (`.vtu`, ASCII) for ParaView: elements as points with their
//! radius, beams as lines.

use glam::DVec3;
use std::io::Write;
use std::path::Path;

/// Writes points with a `radius` [m] point array and lines between point pairs.
pub fn write_lattice_vtu(path: &Path, centres: &[DVec3], radii: &[f64], pairs: &[(usize, usize)]) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(f, r#"<?xml version="1.0"?>"#)?;
    writeln!(f, r#"<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian">"#)?;
    writeln!(f, r#"<UnstructuredGrid><Piece NumberOfPoints="{}" NumberOfCells="{}">"#, centres.len(), pairs.len())?;
    writeln!(f, r#"<PointData Scalars="radius"><DataArray type="Float64" Name="radius" format="ascii">"#)?;
    for r in radii {
        writeln!(f, "{r:e}")?;
    }
    writeln!(f, "</DataArray></PointData>")?;
    writeln!(f, r#"<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">"#)?;
    for c in centres {
        writeln!(f, "{:e} {:e} {:e}", c.x, c.y, c.z)?;
    }
    writeln!(f, "</DataArray></Points>")?;
    writeln!(f, r#"<Cells><DataArray type="Int64" Name="connectivity" format="ascii">"#)?;
    for (i, j) in pairs {
        writeln!(f, "{i} {j}")?;
    }
    writeln!(f, r#"</DataArray><DataArray type="Int64" Name="offsets" format="ascii">"#)?;
    for k in 0..pairs.len() {
        writeln!(f, "{}", 2 * (k + 1))?;
    }
    writeln!(f, r#"</DataArray><DataArray type="UInt8" Name="types" format="ascii">"#)?;
    for _ in 0..pairs.len() {
        writeln!(f, "3")?; // VTK_LINE
    }
    writeln!(f, "</DataArray></Cells>")?;
    writeln!(f, "</Piece></UnstructuredGrid></VTKFile>")?;
    f.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vtu_counts_match() {
        let p = std::env::temp_dir().join(format!("shellcrack-vtu-{}.vtu", std::process::id()));
        write_lattice_vtu(&p, &[DVec3::ZERO, DVec3::X, DVec3::Y], &[0.5; 3], &[(0, 1), (1, 2)]).unwrap();
        let t = std::fs::read_to_string(&p).unwrap();
        assert!(t.contains(r#"NumberOfPoints="3" NumberOfCells="2""#));
        assert!(t.contains("0 1\n1 2\n") && t.contains("2\n4\n"));
        std::fs::remove_file(p).unwrap();
    }
}
