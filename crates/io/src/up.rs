//! Which way is up in a file's coordinates: the axis a drawing puts at the top of the picture
//! and about which a turntable turns.

use crate::{Cloud, Format};

/// A signed coordinate axis used as "up".
///
/// ```
/// use pitsil_io::UpAxis;
/// let up: UpAxis = "-y".parse().unwrap();
/// assert_eq!(up, UpAxis::NegY);
/// assert_eq!(up.as_str(), "-y");
/// assert_eq!(up.vector(), [0.0, -1.0, 0.0]);
/// assert!("up".parse::<UpAxis>().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum UpAxis {
    /// +X.
    X,
    /// +Y.
    Y,
    /// +Z.
    Z,
    /// −X.
    NegX,
    /// −Y.
    NegY,
    /// −Z.
    NegZ,
}

impl UpAxis {
    /// Every axis, in the order `x, y, z, -x, -y, -z`.
    ///
    /// ```
    /// use pitsil_io::UpAxis;
    /// let names: Vec<&str> = UpAxis::ALL.iter().map(|a| a.as_str()).collect();
    /// assert_eq!(names, ["x", "y", "z", "-x", "-y", "-z"]);
    /// ```
    pub const ALL: [UpAxis; 6] = [
        UpAxis::X,
        UpAxis::Y,
        UpAxis::Z,
        UpAxis::NegX,
        UpAxis::NegY,
        UpAxis::NegZ,
    ];

    /// The short name: `"x"`, `"y"`, `"z"`, `"-x"`, `"-y"` or `"-z"`.
    ///
    /// ```
    /// assert_eq!(pitsil_io::UpAxis::Z.as_str(), "z");
    /// ```
    pub fn as_str(self) -> &'static str {
        match self {
            UpAxis::X => "x",
            UpAxis::Y => "y",
            UpAxis::Z => "z",
            UpAxis::NegX => "-x",
            UpAxis::NegY => "-y",
            UpAxis::NegZ => "-z",
        }
    }

    /// The unit vector of the axis.
    ///
    /// ```
    /// assert_eq!(pitsil_io::UpAxis::NegX.vector(), [-1.0, 0.0, 0.0]);
    /// ```
    pub fn vector(self) -> [f64; 3] {
        let (k, s) = match self {
            UpAxis::X => (0, 1.0),
            UpAxis::Y => (1, 1.0),
            UpAxis::Z => (2, 1.0),
            UpAxis::NegX => (0, -1.0),
            UpAxis::NegY => (1, -1.0),
            UpAxis::NegZ => (2, -1.0),
        };
        let mut v = [0.0; 3];
        v[k] = s;
        v
    }

    /// The axis that azimuth 0 looks from in [`UpAxis::view_direction`]: the next axis after
    /// the up axis in the cycle x → y → z → x, with the up axis's sign (+Z for up +Y, +X for up
    /// +Z, −Z for up −Y). Also the image's "up" when the view looks straight along the up axis.
    ///
    /// ```
    /// use pitsil_io::UpAxis;
    /// assert_eq!(UpAxis::Y.front(), [0.0, 0.0, 1.0]);
    /// assert_eq!(UpAxis::Z.front(), [1.0, 0.0, 0.0]);
    /// assert_eq!(UpAxis::NegY.front(), [0.0, 0.0, -1.0]);
    /// ```
    pub fn front(self) -> [f64; 3] {
        let up = self.vector();
        [up[2], up[0], up[1]]
    }

    /// The unit direction from the centre toward a viewer at `azimuth_deg` about the up axis
    /// and `elevation_deg` above the plane normal to it: azimuth 0 looks from [`UpAxis::front`],
    /// azimuth 90 from `side = up × front` (so that `side × up = front`: a right-handed frame),
    /// elevation 90 from straight above. For up +Y this is `(sin az cos el, sin el, cos az cos el)`.
    ///
    /// ```
    /// use pitsil_io::UpAxis;
    /// let d = UpAxis::Z.view_direction(0.0, 90.0);
    /// assert!((d[2] - 1.0).abs() < 1e-12);
    /// let d = UpAxis::Y.view_direction(90.0, 0.0);
    /// assert!((d[0] - 1.0).abs() < 1e-12);
    /// ```
    pub fn view_direction(self, azimuth_deg: f64, elevation_deg: f64) -> [f64; 3] {
        let (up, front) = (self.vector(), self.front());
        // side = up × front: for up +Y, side is +X.
        let side = [
            up[1] * front[2] - up[2] * front[1],
            up[2] * front[0] - up[0] * front[2],
            up[0] * front[1] - up[1] * front[0],
        ];
        let (a, e) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
        let (cs, cu, cf) = (a.sin() * e.cos(), e.sin(), a.cos() * e.cos());
        [0, 1, 2].map(|k| side[k] * cs + up[k] * cu + front[k] * cf)
    }

    /// The axis closest to the direction `v` (the largest component wins, ties in the order
    /// x, y, z); `None` when `v` is zero or not finite.
    ///
    /// ```
    /// use pitsil_io::UpAxis;
    /// assert_eq!(UpAxis::nearest([0.1, -0.9, 0.3]), Some(UpAxis::NegY));
    /// assert_eq!(UpAxis::nearest([0.0; 3]), None);
    /// ```
    pub fn nearest(v: [f64; 3]) -> Option<UpAxis> {
        if !v.iter().all(|c| c.is_finite()) {
            return None;
        }
        let k = (0..3).fold(0, |best, k| if v[k].abs() > v[best].abs() { k } else { best });
        if v[k] == 0.0 {
            return None;
        }
        match (k, v[k]) {
            (0, c) => Some(if c > 0.0 { UpAxis::X } else { UpAxis::NegX }),
            (1, c) => Some(if c > 0.0 { UpAxis::Y } else { UpAxis::NegY }),
            (_, c) => Some(if c > 0.0 { UpAxis::Z } else { UpAxis::NegZ }),
        }
    }
}

impl std::fmt::Display for UpAxis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The error of parsing an [`UpAxis`]: the text is none of `x, y, z, -x, -y, -z`.
///
/// ```
/// let e = "w".parse::<pitsil_io::UpAxis>().unwrap_err();
/// assert_eq!(e.to_string(), "'w' is not an axis: use x, y, z, -x, -y or -z");
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseUpAxisError(String);

impl std::fmt::Display for ParseUpAxisError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "'{}' is not an axis: use x, y, z, -x, -y or -z", self.0)
    }
}

impl std::error::Error for ParseUpAxisError {}

impl std::str::FromStr for UpAxis {
    type Err = ParseUpAxisError;

    /// Parses `x`, `y`, `z`, `-x`, `-y`, `-z` (also `+x`, ..., any case).
    fn from_str(s: &str) -> Result<UpAxis, ParseUpAxisError> {
        let t = s.trim().to_ascii_lowercase();
        let t = t.strip_prefix('+').unwrap_or(&t);
        UpAxis::ALL
            .into_iter()
            .find(|a| a.as_str() == t)
            .ok_or_else(|| ParseUpAxisError(s.to_string()))
    }
}

/// `rotation * local`.
fn rotate(rotation: &[[f64; 3]; 3], local: [f64; 3]) -> [f64; 3] {
    rotation.map(|row| row[0] * local[0] + row[1] * local[1] + row[2] * local[2])
}

impl Cloud {
    /// The up axis a drawing of this cloud uses unless told otherwise:
    /// - +Z for LAS/LAZ, E57, PTX and raw `.bin` (KITTI): surveying, laser-scanning and
    ///   automotive LiDAR data are Z-up;
    /// - PCD: an organized cloud is a depth-camera frame (x right, y down, z forward), so up is
    ///   its sensor's −Y turned by the `VIEWPOINT` orientation; an unorganized one is ROS-style
    ///   Z-up, its sensor's +Z turned by the orientation (+Z without a `VIEWPOINT`);
    /// - +Y for the others (PLY, OBJ, OFF, XYZ, PTS: meshes and scans of objects, which
    ///   graphics tools store Y-up).
    ///
    /// ```
    /// use pitsil_io::{Cloud, Format, Scan, UpAxis};
    /// let las = Cloud::from_positions(Format::Las, vec![[0.0; 3]]);
    /// assert_eq!(las.up(), UpAxis::Z);
    /// let ply = Cloud::from_positions(Format::Ply, vec![[0.0; 3]]);
    /// assert_eq!(ply.up(), UpAxis::Y);
    /// let mut depth = Cloud::from_positions(Format::Pcd, vec![[0.0; 3]]);
    /// depth.grid = Some((1, 1));
    /// depth.scans.push(Scan { len: 1, sensor: Some([0.0; 3]), ..Scan::default() });
    /// assert_eq!(depth.up(), UpAxis::NegY);
    /// ```
    pub fn up(&self) -> UpAxis {
        match self.format {
            Format::Las | Format::Laz | Format::E57 | Format::Ptx | Format::Bin => UpAxis::Z,
            Format::Pcd => {
                let local = if self.grid.is_some() {
                    [0.0, -1.0, 0.0]
                } else {
                    [0.0, 0.0, 1.0]
                };
                let rotation = self.scans.first().and_then(|s| s.rotation);
                let v = rotation.map_or(local, |r| rotate(&r, local));
                UpAxis::nearest(v).unwrap_or(UpAxis::Z)
            }
            Format::Ply | Format::Xyz | Format::Pts | Format::Obj | Format::Off => UpAxis::Y,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_vectors_are_unit_axes() {
        for a in UpAxis::ALL {
            assert_eq!(a.as_str().parse::<UpAxis>(), Ok(a));
            assert_eq!(UpAxis::nearest(a.vector()), Some(a));
            assert_eq!(a.vector().iter().map(|c| c.abs()).sum::<f64>(), 1.0);
        }
        assert_eq!("+Z".parse::<UpAxis>(), Ok(UpAxis::Z));
        assert!("z+".parse::<UpAxis>().is_err());
        assert!("".parse::<UpAxis>().is_err());
    }

    #[test]
    fn view_frames_are_right_handed_and_match_the_y_up_formula() {
        for a in UpAxis::ALL {
            let (u, f) = (a.vector(), a.front());
            assert_eq!(u.iter().zip(&f).map(|(x, y)| x * y).sum::<f64>(), 0.0);
            let side = a.view_direction(90.0, 0.0);
            // side × up = front.
            let cross = [
                side[1] * u[2] - side[2] * u[1],
                side[2] * u[0] - side[0] * u[2],
                side[0] * u[1] - side[1] * u[0],
            ];
            for k in 0..3 {
                assert!((cross[k] - f[k]).abs() < 1e-12, "{a}: {cross:?} vs {f:?}");
            }
        }
        let (az, el) = (30f64, 20f64);
        let d = UpAxis::Y.view_direction(az, el);
        let (a, e) = (az.to_radians(), el.to_radians());
        let want = [a.sin() * e.cos(), e.sin(), a.cos() * e.cos()];
        for k in 0..3 {
            assert!((d[k] - want[k]).abs() < 1e-15);
        }
    }

    #[test]
    fn pcd_up_follows_the_sensor_orientation() {
        let mut c = Cloud::from_positions(Format::Pcd, vec![[0.0; 3]]);
        assert_eq!(c.up(), UpAxis::Z);
        // A quarter turn about X maps local -Y to -Z... and local +Z to -Y.
        let quarter_x = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]];
        c.scans.push(crate::Scan {
            len: 1,
            sensor: Some([0.0; 3]),
            rotation: Some(quarter_x),
            ..crate::Scan::default()
        });
        assert_eq!(c.up(), UpAxis::NegY);
        c.grid = Some((1, 1));
        assert_eq!(c.up(), UpAxis::NegZ);
    }
}
