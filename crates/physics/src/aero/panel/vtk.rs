//! VTK PolyData (`.vtp`, ASCII XML) output of the lattice and the wake, for ParaView.

use super::solver::PanelSolver;
use std::fmt::Write as _;

/// Write the bound rings and wake rings of both wings at the solver's last step as quads
/// with cell data `gamma` (ring strength, m²/s) and `wake` (0 bound, 1 wake).
pub fn write_vtp(solver: &PanelSolver, path: &std::path::Path) -> std::io::Result<()> {
    std::fs::write(path, vtp_string(solver))
}

/// The `.vtp` document as a string.
pub fn vtp_string(solver: &PanelSolver) -> String {
    let mut pts = String::new();
    let mut conn = String::new();
    let mut offs = String::new();
    let mut gam = String::new();
    let mut kind = String::new();
    let (mut base, mut ncell) = (0usize, 0usize);
    for (grid, gamma, nb) in solver.lattices() {
        for i in 0..grid.x.len() {
            let _ = writeln!(pts, "{:.9e} {:.9e} {:.9e}", grid.x[i], grid.y[i], grid.z[i]);
        }
        let cols = grid.cols;
        let ring_rows = grid.rows().saturating_sub(1);
        for r in 0..ring_rows {
            for j in 0..cols - 1 {
                let v = |r: usize, c: usize| base + r * cols + c;
                let _ = writeln!(
                    conn,
                    "{} {} {} {}",
                    v(r, j),
                    v(r, j + 1),
                    v(r + 1, j + 1),
                    v(r + 1, j)
                );
                ncell += 1;
                let _ = writeln!(offs, "{}", 4 * ncell);
                let _ = writeln!(
                    gam,
                    "{:.9e}",
                    gamma.get(r * (cols - 1) + j).copied().unwrap_or(0.0)
                );
                let _ = writeln!(kind, "{}", u8::from(r >= nb));
            }
        }
        base += grid.x.len();
    }
    format!(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n\
<PolyData>\n<Piece NumberOfPoints=\"{base}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"{ncell}\">\n\
<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n{pts}</DataArray>\n</Points>\n\
<CellData Scalars=\"gamma\">\n<DataArray type=\"Float64\" Name=\"gamma\" format=\"ascii\">\n{gam}</DataArray>\n\
<DataArray type=\"UInt8\" Name=\"wake\" format=\"ascii\">\n{kind}</DataArray>\n</CellData>\n\
<Polys>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n{conn}</DataArray>\n\
<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n{offs}</DataArray>\n</Polys>\n\
</Piece>\n</PolyData>\n</VTKFile>\n"
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::panel::{PanelConfig, PanelSolver};
    use crate::aero::BodyMotion;
    use crate::kinematics::WingKinematics;

    #[test]
    fn vtp_is_well_formed_and_counts_agree() {
        let mut cfg = PanelConfig::reference();
        cfg.steps_per_cycle = 20;
        let mut s = PanelSolver::new(cfg, WingKinematics::paper(), 0.0);
        for _ in 0..5 {
            s.step(&BodyMotion::wind_tunnel(8.0, 0.0));
        }
        let doc = vtp_string(&s);
        // Parse the XML and count the numbers in each data array.
        let mut reader = quick_xml::Reader::from_str(&doc);
        let mut arrays = Vec::new();
        let mut depth = 0;
        loop {
            match reader.read_event().expect("well-formed XML") {
                quick_xml::events::Event::Start(_) => depth += 1,
                quick_xml::events::Event::End(_) => depth -= 1,
                quick_xml::events::Event::Text(t) => {
                    let bytes = t.into_inner();
                    let n = bytes.split_whitespace().count();
                    if n > 0 {
                        arrays.push(n);
                    }
                }
                quick_xml::events::Event::Eof => break,
                _ => {}
            }
        }
        assert_eq!(depth, 0);
        // Both wings: 4 bound + 5 wake ring rows of 12, on (4 + 6) × 13 vertices each.
        let (cells, points) = (2 * 9 * 12, 2 * 10 * 13);
        assert_eq!(arrays, vec![3 * points, cells, cells, 4 * cells, cells]);
    }
}
