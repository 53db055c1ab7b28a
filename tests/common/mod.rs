//! Fixtures shared by the integration tests: the report's grasp (DESIGN §2).
#![allow(dead_code)]

use graspforce::{Contact, Settings, Solver};

pub const S3: f64 = 1.7320508075688772;

/// The report's grasp matrix with exact entries, column-major 6 x 9 (contact 3's frame is the
/// report's left-handed one).
pub fn report_grasp_matrix() -> Vec<f64> {
    let rows: [[f64; 9]; 6] = [
        [-S3 / 2.0, 0.5, 0.0, 1.0, 0.0, 0.0, -S3 / 2.0, 0.5, 0.0],
        [-0.5, -S3 / 2.0, 0.0, 0.0, 1.0, 0.0, 0.5, S3 / 2.0, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0],
        [0.0, 0.0, 1.5 * S3, 0.0, 0.0, 0.0, 0.0, 0.0, -1.5 * S3],
        [0.0, 0.0, -0.5, 0.0, 0.0, 1.0, 0.0, 0.0, -0.5],
        [2.0, -S3, 0.0, 0.0, -1.0, 0.0, -2.0, S3, 0.0],
    ];
    (0..9).flat_map(|c| (0..6).map(move |r| rows[r][c])).collect()
}

/// The report's contacts as geometry (right-handed frames, so contact 3's `ft2` flips sign).
pub fn report_contacts() -> [Contact; 3] {
    [
        Contact {
            position: [0.5, 1.5 * S3, 0.0],
            normal: [-S3 / 2.0, -0.5, 0.0],
            tangent: [0.5, -S3 / 2.0, 0.0],
            friction: 0.3,
        },
        Contact {
            position: [-1.0, 0.0, 0.0],
            normal: [1.0, 0.0, 0.0],
            tangent: [0.0, 1.0, 0.0],
            friction: 0.3,
        },
        Contact {
            position: [0.5, -1.5 * S3, 0.0],
            normal: [-S3 / 2.0, 0.5, 0.0],
            tangent: [0.5, S3 / 2.0, 0.0],
            friction: 0.3,
        },
    ]
}

pub const EX1: [f64; 6] = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0];
pub const EX2: [f64; 6] = [1.0, -2.0, 5.0, -4.0, 1.0, 2.0];

pub fn report_solver(settings: &Settings) -> Solver {
    Solver::from_grasp_matrix(&report_grasp_matrix(), &[0.3; 3], settings).unwrap()
}

pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}
