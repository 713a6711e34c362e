//! Conversions to and from nalgebra and ndarray matrices (cargo features `nalgebra` and
//! `ndarray`). The toolkit computes with `faer::Mat<f64>`; these are copies at the boundary.

/// nalgebra interop (feature `nalgebra`).
#[cfg(feature = "nalgebra")]
pub mod nalgebra {
    use crate::{Result, StateSpace};
    use ::nalgebra::DMatrix;
    use faer::Mat;

    /// A faer matrix with the entries of a nalgebra `DMatrix`.
    pub fn from_nalgebra(m: &DMatrix<f64>) -> Mat<f64> {
        Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
    }

    /// A nalgebra `DMatrix` with the entries of a faer matrix.
    pub fn to_nalgebra(m: &Mat<f64>) -> DMatrix<f64> {
        DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
    }

    impl StateSpace {
        /// A model from nalgebra matrices (validated as [`StateSpace::new`]).
        ///
        /// # Errors
        /// As [`StateSpace::new`].
        pub fn from_nalgebra(
            a: &DMatrix<f64>,
            b: &DMatrix<f64>,
            c: &DMatrix<f64>,
            d: &DMatrix<f64>,
        ) -> Result<Self> {
            StateSpace::new(
                from_nalgebra(a),
                from_nalgebra(b),
                from_nalgebra(c),
                from_nalgebra(d),
            )
        }

        /// (A, B, C, D) as nalgebra matrices.
        pub fn to_nalgebra(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
            (
                to_nalgebra(self.a()),
                to_nalgebra(self.b()),
                to_nalgebra(self.c()),
                to_nalgebra(self.d()),
            )
        }
    }
}

/// ndarray interop (feature `ndarray`).
#[cfg(feature = "ndarray")]
pub mod ndarray {
    use crate::{Result, StateSpace};
    use ::ndarray::Array2;
    use faer::Mat;

    /// A faer matrix with the entries of an ndarray `Array2`.
    pub fn from_ndarray(m: &Array2<f64>) -> Mat<f64> {
        Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[[i, j]])
    }

    /// An ndarray `Array2` with the entries of a faer matrix.
    pub fn to_ndarray(m: &Mat<f64>) -> Array2<f64> {
        Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)])
    }

    impl StateSpace {
        /// A model from ndarray matrices (validated as [`StateSpace::new`]).
        ///
        /// # Errors
        /// As [`StateSpace::new`].
        pub fn from_ndarray(
            a: &Array2<f64>,
            b: &Array2<f64>,
            c: &Array2<f64>,
            d: &Array2<f64>,
        ) -> Result<Self> {
            StateSpace::new(
                from_ndarray(a),
                from_ndarray(b),
                from_ndarray(c),
                from_ndarray(d),
            )
        }

        /// (A, B, C, D) as ndarray matrices.
        pub fn to_ndarray(&self) -> (Array2<f64>, Array2<f64>, Array2<f64>, Array2<f64>) {
            (
                to_ndarray(self.a()),
                to_ndarray(self.b()),
                to_ndarray(self.c()),
                to_ndarray(self.d()),
            )
        }
    }
}

#[cfg(test)]
mod tests {
    #[allow(unused_imports)]
    use crate::StateSpace;

    #[cfg(feature = "nalgebra")]
    #[test]
    fn nalgebra_round_trip() {
        let a = ::nalgebra::DMatrix::from_row_slice(2, 2, &[-1.0, 2.0, 0.0, -3.0]);
        let b = ::nalgebra::DMatrix::from_row_slice(2, 1, &[1.0, 1.0]);
        let c = ::nalgebra::DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
        let d = ::nalgebra::DMatrix::from_row_slice(1, 1, &[0.5]);
        let s = StateSpace::from_nalgebra(&a, &b, &c, &d).unwrap();
        assert_eq!(s.a()[(0, 1)], 2.0);
        let (a2, _, _, d2) = s.to_nalgebra();
        assert_eq!(a2, a);
        assert_eq!(d2, d);
        assert!(StateSpace::from_nalgebra(&a, &c, &c, &d).is_err());
    }

    #[cfg(feature = "ndarray")]
    #[test]
    fn ndarray_round_trip() {
        let a = ::ndarray::arr2(&[[-1.0, 2.0], [0.0, -3.0]]);
        let b = ::ndarray::arr2(&[[1.0], [1.0]]);
        let c = ::ndarray::arr2(&[[1.0, 0.0]]);
        let d = ::ndarray::arr2(&[[0.5]]);
        let s = StateSpace::from_ndarray(&a, &b, &c, &d).unwrap();
        assert_eq!(s.a()[(0, 1)], 2.0);
        let (a2, b2, _, _) = s.to_ndarray();
        assert_eq!(a2, a);
        assert_eq!(b2, b);
        assert!(StateSpace::from_ndarray(&a, &c, &c, &d).is_err());
    }
}
