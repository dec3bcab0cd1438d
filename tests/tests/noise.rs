//! The noise estimate on real depth-camera frames, whose depth is quantized: PCL's Kinect
//! samples in `../shared/data/extra`, reduced in range mode from their sensors.

use pitsil_core::noise::NoiseScale;
use pitsil_core::{DVec3, ReduceOptions};

/// Organized Kinect frames (640 x 480, sensor at the origin) whose depth comes in steps.
const FRAMES: [&str; 3] = [
    "extra/pcl_office1.pcd",
    "extra/pcl_five_people.pcd",
    "extra/pcldata_pairwise_capture0001.pcd",
];

#[test]
fn quantized_depth_frames_read_as_noisy_and_their_pits_are_capped() {
    let Some(data) = pitsil_tests::shared_data() else {
        return;
    };
    let o = ReduceOptions::default().with_range(true);
    for name in FRAMES {
        let pts = pitsil_tests::load_points(&data.join(name));
        let noise = NoiseScale::of(&pts);
        // Most neighbourhoods lie in one depth layer (residual 0); the steps are noise.
        assert!((0.2..0.5).contains(&noise.ratio), "{name}: {noise:?}");
        assert_eq!(noise.noise_part(), noise.ratio, "{name}: {noise:?}");
        let r = pitsil_core::reduce(&pts, DVec3::ZERO, &o).unwrap();
        let kept = r.selected_indices.len() as f64 / pts.len() as f64;
        println!("{name}: ρ {:.3}, kept {kept:.3}", noise.ratio);
        // With the noise read as 0 the frames kept 86-87%; capped, 48-59%.
        assert!(kept < 0.65, "{name}: kept {kept}");
    }
}
