//! Point-cloud file formats for pitsil (being written).
