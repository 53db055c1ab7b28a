//! The reduction `f_p = -G^+ w`, `N` against nalgebra's SVD, on random grasp matrices of full
//! and deficient rank (raw matrices: any 6 x 3n, not only those of contact geometry).

mod common;
use common::*;
use graspforce::{Settings, Solver};
use nalgebra::{DMatrix, DVector};

/// A random 6 x 3n matrix of the given rank, column-major.
fn random_matrix(rng: &mut SplitMix, cols: usize, rank: usize) -> Vec<f64> {
    let a = DMatrix::from_fn(6, rank, |_, _| rng.normal());
    let b = DMatrix::from_fn(rank, cols, |_, _| rng.normal());
    (a * b).as_slice().to_vec()
}

#[test]
fn particular_solution_and_null_space_agree_with_nalgebra() {
    let mut rng = SplitMix::new(7);
    let mut cases = 0;
    for n in 1..=8 {
        for rank in 1..=6.min(3 * n) {
            let cols = 3 * n;
            let g = random_matrix(&mut rng, cols, rank);
            let mut s = Solver::from_grasp_matrix(&g, &vec![0.5; n], &Settings::default()).unwrap();
            let gm = DMatrix::from_column_slice(6, cols, &g);
            let svd = gm.clone().svd(true, true);
            let smax = svd.singular_values.max();
            let want_rank = svd.singular_values.iter().filter(|&&x| x > 1e-10 * smax).count();
            assert_eq!(s.rank(), want_rank, "n {n} rank {rank}");
            assert_eq!(want_rank, rank);

            // N: orthonormal rows of N^T, orthogonal to the row space of G, right dimension.
            let (nt, d) = s.null_space_transpose();
            assert_eq!(d, cols - rank);
            let ntm = DMatrix::from_column_slice(d, cols, nt);
            assert!((&ntm * ntm.transpose() - DMatrix::identity(d, d)).amax() < 1e-13);
            assert!((&gm * ntm.transpose()).amax() < 1e-12 * gm.amax());

            // f_p = -G^+ w for a wrench in range(G).
            let x = DVector::from_fn(cols, |_, _| rng.normal());
            let w_in = &gm * &x;
            let w: [f64; 6] = std::array::from_fn(|k| w_in[k]);
            s.set_wrench(&w).unwrap();
            let pinv = gm.clone().pseudo_inverse(1e-10 * smax).unwrap();
            let fp_ref = -(pinv * DVector::from_column_slice(&w));
            let fp = s.particular_forces();
            let scale = fp_ref.amax().max(1e-300);
            assert!(max_abs_diff(fp, fp_ref.as_slice()) < 1e-10 * scale, "n {n} rank {rank}");
            cases += 1;
        }
    }
    assert!(cases > 30);
}

/// `f_p` is given in the units of the inputs even when the problem is solved scaled up (a
/// wrench below 2^-300): it is linear in the wrench, before and after a solve that needed it,
/// and after one that did not (a warm start from an unchanged active set).
#[test]
fn particular_forces_are_linear_in_the_wrench_down_to_tiny_wrenches() {
    let mut s = report_solver(&Settings::default());
    s.set_wrench(&EX2).unwrap();
    let unit = s.particular_forces().to_vec();
    for size in [1e-200, 1e-305, 3.0] {
        s.set_wrench(&EX2.map(|x| x * size)).unwrap();
        assert_eq!(s.solve().status, graspforce::Status::Optimal);
        for _ in 0..2 {
            let fp = s.particular_forces().to_vec();
            let want: Vec<f64> = unit.iter().map(|x| x * size).collect();
            assert!(
                max_abs_diff(&fp, &want) <= 1e-14 * size,
                "size {size}: {fp:?} vs {want:?}"
            );
            // The same wrench again: the second solve starts from the active set's map.
            s.set_wrench(&EX2.map(|x| x * size)).unwrap();
            assert_eq!(s.solve().status, graspforce::Status::Optimal);
        }
    }
}
