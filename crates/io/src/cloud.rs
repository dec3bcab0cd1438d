//! The in-memory point cloud: positions in file order, attributes, scans and sensor poses.

use crate::attributes::{Attrs, Ty};
use crate::{Format, Info};
use std::fmt;

/// The original LAS/LAZ point records, kept for LAS/LAZ output.
#[cfg(feature = "las")]
#[derive(Clone, Debug)]
pub(crate) struct LasSource {
    pub(crate) header: las::Header,
    pub(crate) record_len: usize,
    pub(crate) records: Vec<u8>,
}

/// One scan (sensor station) of a cloud: a run of consecutive records with its sensor pose.
///
/// ```
/// use pitsil_io::Scan;
/// // Records 100..150 measured from a sensor at the origin, as a 10 x 5 grid.
/// let scan = Scan { start: 100, len: 50, sensor: Some([0.0; 3]), grid: Some((10, 5)), ..Scan::default() };
/// assert_eq!(scan.name, None);
/// assert_eq!(scan.start + scan.len, 150);
/// ```
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Scan {
    /// The scan's name in the file, if any.
    pub name: Option<String>,
    /// First record of the scan.
    pub start: usize,
    /// Number of records of the scan: records `[start, start + len)`.
    pub len: usize,
    /// Sensor position in the file's coordinate frame.
    pub sensor: Option<[f64; 3]>,
    /// Sensor orientation: maps sensor-local directions to the file frame
    /// (`file = rotation * local + sensor`), row-major.
    pub rotation: Option<[[f64; 3]; 3]>,
    /// Organized width x height of the scan, when it is a grid.
    pub grid: Option<(usize, usize)>,
}

/// A point cloud read from a file: positions in file order plus every per-point attribute.
///
/// ```
/// use pitsil_io::{read_bytes, Format, ReadOptions};
/// use std::path::Path;
/// let cloud = read_bytes(Path::new("c.xyz"), b"0 0 0 9\n1 1 1 7\n", Format::Xyz, &ReadOptions::default()).unwrap();
/// assert_eq!(cloud.format, Format::Xyz);
/// assert_eq!(cloud.positions, vec![[0.0; 3], [1.0; 3]]);
/// let fourth = &cloud.attribute_names()[0];
/// assert_eq!(cloud.attribute_values(fourth), Some(vec![9.0, 7.0]));
/// assert!(cloud.scans.is_empty() && cloud.grid.is_none());
/// ```
#[derive(Clone)]
pub struct Cloud {
    /// The format the cloud was read from.
    pub format: Format,
    /// One position per record in file order. Records with invalid coordinates are kept as NaN
    /// (never dropped), so indices refer to file records.
    pub positions: Vec<[f64; 3]>,
    /// Organized width x height (PCD organized, PTX, E57 structured, PLY range_grid).
    pub grid: Option<(usize, usize)>,
    /// Scans with their sensor poses (the one home of a sensor the file states: E57 poses,
    /// PTX headers, PCD `VIEWPOINT`); empty when the file says nothing about sensors.
    pub scans: Vec<Scan>,
    /// Per-point attributes other than x, y, z.
    pub(crate) attrs: Attrs,
    /// The type x, y, z had in the file (used when writing PLY).
    pub(crate) pos_ty: Ty,
    /// Original LAS records.
    #[cfg(feature = "las")]
    pub(crate) las: Option<LasSource>,
}

impl fmt::Debug for Cloud {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Cloud")
            .field("format", &self.format)
            .field("points", &self.positions.len())
            .field("grid", &self.grid)
            .field("scans", &self.scans)
            .field("attributes", &self.attribute_names())
            .finish()
    }
}

impl Cloud {
    /// A cloud of bare positions (no attributes), e.g. made in memory.
    ///
    /// ```
    /// use pitsil_io::{Cloud, Format};
    /// let c = Cloud::from_positions(Format::Ply, vec![[1.0, 2.0, 3.0]]);
    /// assert_eq!(c.len(), 1);
    /// assert!(c.attribute_names().is_empty());
    /// ```
    pub fn from_positions(format: Format, positions: Vec<[f64; 3]>) -> Cloud {
        Cloud::new(format, positions, Attrs::default(), Ty::F64)
    }

    pub(crate) fn new(format: Format, positions: Vec<[f64; 3]>, attrs: Attrs, pos_ty: Ty) -> Cloud {
        Cloud {
            format,
            positions,
            grid: None,
            scans: Vec::new(),
            attrs,
            pos_ty,
            #[cfg(feature = "las")]
            las: None,
        }
    }

    /// Number of records (points, including invalid ones).
    ///
    /// ```
    /// use pitsil_io::{Cloud, Format};
    /// assert_eq!(Cloud::from_positions(Format::Xyz, vec![[0.0; 3], [f64::NAN; 3]]).len(), 2);
    /// ```
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// True when there is no record.
    ///
    /// ```
    /// use pitsil_io::{Cloud, Format};
    /// assert!(Cloud::from_positions(Format::Xyz, vec![]).is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Number of records whose three coordinates are finite.
    ///
    /// ```
    /// use pitsil_io::{Cloud, Format};
    /// let c = Cloud::from_positions(Format::Xyz, vec![[0.0; 3], [f64::NAN, 0.0, 0.0], [1.0; 3]]);
    /// assert_eq!(c.finite_count(), 2);
    /// ```
    pub fn finite_count(&self) -> usize {
        self.positions.iter().filter(|p| is_finite(p)).count()
    }

    /// Axis-aligned bounds `(min, max)` of the finite points, `None` when there is none.
    ///
    /// ```
    /// use pitsil_io::{Cloud, Format};
    /// let c = Cloud::from_positions(Format::Xyz, vec![[0.0, 5.0, 1.0], [f64::NAN; 3], [2.0, -1.0, 1.0]]);
    /// assert_eq!(c.bounding_box(), Some(([0.0, -1.0, 1.0], [2.0, 5.0, 1.0])));
    /// assert_eq!(Cloud::from_positions(Format::Xyz, vec![[f64::NAN; 3]]).bounding_box(), None);
    /// ```
    pub fn bounding_box(&self) -> Option<([f64; 3], [f64; 3])> {
        let mut it = self.positions.iter().filter(|p| is_finite(p));
        let first = *it.next()?;
        let (mut lo, mut hi) = (first, first);
        for p in it {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        Some((lo, hi))
    }

    /// Names of the per-point attributes other than x, y, z, in file order.
    ///
    /// ```
    /// use pitsil_io::{read_bytes, Format, ReadOptions};
    /// use std::path::Path;
    /// let ply = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty float intensity\nend_header\n0 0 0 255 0.5\n";
    /// let c = read_bytes(Path::new("a.ply"), ply, Format::Ply, &ReadOptions::default()).unwrap();
    /// assert_eq!(c.attribute_names(), ["red", "intensity"]);
    /// ```
    pub fn attribute_names(&self) -> Vec<String> {
        self.attrs.fields.iter().map(|f| f.name.clone()).collect()
    }

    /// The values of one attribute (by case-insensitive name) as f64, one per record.
    ///
    /// ```
    /// use pitsil_io::{read_bytes, Format, ReadOptions};
    /// use std::path::Path;
    /// let ply = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nproperty uchar Red\nend_header\n0 0 0 255\n1 1 1 3\n";
    /// let c = read_bytes(Path::new("a.ply"), ply, Format::Ply, &ReadOptions::default()).unwrap();
    /// assert_eq!(c.attribute_values("red"), Some(vec![255.0, 3.0]));
    /// assert_eq!(c.attribute_values("green"), None);
    /// ```
    pub fn attribute_values(&self, name: &str) -> Option<Vec<f64>> {
        let f = self.attrs.find(name)?;
        Some((0..self.len()).map(|i| self.attrs.value(i, f)).collect())
    }

    /// The sensor position the file states for the whole cloud (PCD `VIEWPOINT`, an E57 or
    /// PTX file with one posed scan): the sensor of its only scan, `None` otherwise.
    ///
    /// ```
    /// use pitsil_io::{Cloud, Format, Scan};
    /// let mut c = Cloud::from_positions(Format::Pcd, vec![[0.0, 0.0, 1.0]]);
    /// assert_eq!(c.viewpoint(), None);
    /// c.scans.push(Scan { len: 1, sensor: Some([0.5, 0.0, 0.0]), ..Scan::default() });
    /// assert_eq!(c.viewpoint(), Some([0.5, 0.0, 0.0]));
    /// ```
    pub fn viewpoint(&self) -> Option<[f64; 3]> {
        match self.scans.as_slice() {
            [only] => only.sensor,
            _ => None,
        }
    }

    /// Whether the scans are range data, every point measured from its scan's sensor (E57,
    /// PTX, an organized PCD): what a reduction in range mode needs. An unorganized PCD's
    /// `VIEWPOINT` only says where the cloud was acquired, so it is not range data.
    ///
    /// ```
    /// use pitsil_io::{Cloud, Format, Scan};
    /// let scan = Scan { len: 1, sensor: Some([0.0; 3]), ..Scan::default() };
    /// let mut pcd = Cloud::from_positions(Format::Pcd, vec![[0.0, 0.0, 1.0]]);
    /// pcd.scans.push(scan.clone());
    /// assert!(!pcd.is_range_data());
    /// pcd.grid = Some((1, 1));
    /// assert!(pcd.is_range_data());
    /// let mut e57 = Cloud::from_positions(Format::E57, vec![[0.0, 0.0, 1.0]]);
    /// assert!(!e57.is_range_data());
    /// e57.scans.push(scan);
    /// assert!(e57.is_range_data());
    /// ```
    pub fn is_range_data(&self) -> bool {
        self.scans.iter().any(|s| s.sensor.is_some()) && !(self.format == Format::Pcd && self.grid.is_none())
    }

    /// A summary of the cloud.
    ///
    /// ```
    /// use pitsil_io::{Cloud, Format, UpAxis};
    /// let info = Cloud::from_positions(Format::Las, vec![[0.0; 3], [f64::NAN; 3]]).info();
    /// assert_eq!((info.points, info.finite), (2, 1));
    /// assert_eq!(info.up, UpAxis::Z);
    /// ```
    pub fn info(&self) -> Info {
        Info {
            format: self.format,
            points: self.len(),
            finite: self.finite_count(),
            bbox: self.bounding_box(),
            grid: self.grid,
            scans: self.scans.clone(),
            viewpoint: self.viewpoint(),
            up: self.up(),
            attributes: self.attribute_names(),
        }
    }
}

#[inline]
pub(crate) fn is_finite(p: &[f64; 3]) -> bool {
    p[0].is_finite() && p[1].is_finite() && p[2].is_finite()
}
